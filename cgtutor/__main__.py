from cgtutor.cli import main

main()
