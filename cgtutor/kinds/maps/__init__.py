"""The map kinds: light maps, bump maps, environment maps and texture atlases."""
