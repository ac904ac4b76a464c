from cgtutor.cli import entry

entry()
