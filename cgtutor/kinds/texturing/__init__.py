"""The texturing and filtering kinds: mapping a rectangle, texture coordinates, wrap modes,
mip-maps, the level of detail, GL_LINEAR and GL_LINEAR_MIPMAP_LINEAR."""
