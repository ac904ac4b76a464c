"""cgtutor: a terminal tutor for "Lokale Beleuchtungsrechnung und Texturen".

The math lives in small pure modules (numpy and the standard library only):
:mod:`cgtutor.lighting`, :mod:`cgtutor.shading`, :mod:`cgtutor.texture`,
:mod:`cgtutor.mipmap`; exact twins that need sympy live in :mod:`cgtutor.exact`
and are imported only when a worked solution is built.
"""

__version__ = "0.1.0"
