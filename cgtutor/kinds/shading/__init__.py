"""The shading kinds: how often flat, Gouraud and Phong shading evaluate the lighting model,
and what Gouraud and Phong shading show at a pixel."""
