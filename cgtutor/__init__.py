"""cgtutor: a terminal tutor for "Lokale Beleuchtungsrechnung und Texturen".

The math lives in small pure modules (numpy and the standard library only):
:mod:`cgtutor.math.lighting`, :mod:`cgtutor.math.shading`, :mod:`cgtutor.math.texture`,
:mod:`cgtutor.math.mipmap`; exact twins that need sympy live in :mod:`cgtutor.math.exact`
and are imported only when a worked solution is built.
"""

__version__ = "0.1.0"
