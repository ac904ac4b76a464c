"""The lighting kinds: the Phong model's diffuse and specular terms and the whole model."""
