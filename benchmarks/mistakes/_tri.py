"""Triangles in the image plane for the mistake catalogue of the shading kinds, computed
afresh (exact fractions; no code of cgtutor): barycentric weights, the slides' scan-line
interpolation, pixel coverage with the top-left rule, a directional Phong model."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

P = tuple[Fraction, Fraction]
HALF = Fraction(1, 2)


def fr(x: Any) -> Fraction:
    return Fraction(str(x))


def tri(p: Mapping[str, Any]) -> list[P]:
    return [(fr(a), fr(b)) for a, b in p["triangle"]]


def centre(p: Mapping[str, Any]) -> P:
    i, j = p["pixel"]
    return (Fraction(i) + HALF, Fraction(j) + HALF)


def corner(p: Mapping[str, Any]) -> P:
    i, j = p["pixel"]
    return (Fraction(i), Fraction(j))


def cross(a: P, b: P, c: P) -> Fraction:
    return (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])


def bary(t: Sequence[P], x: P) -> list[Fraction]:
    """λ_a, λ_b, λ_c of x: the (signed) partial area opposite each corner over the whole."""
    a, b, c = t
    whole = cross(a, b, c)
    return [cross(x, b, c) / whole, cross(a, x, c) / whole, cross(a, b, x) / whole]


def areas(t: Sequence[P], x: P) -> list[Fraction]:
    """The partial areas opposite a, b, c (halves of the cross products, unsigned)."""
    a, b, c = t
    return [abs(cross(x, b, c)) / 2, abs(cross(a, x, c)) / 2, abs(cross(a, b, x)) / 2]


def blend(w: Sequence[Any], vs: Sequence[Sequence[Any]]) -> tuple[Any, ...]:
    n = len(vs[0])
    return tuple(sum((w[k] * vs[k][i] for k in range(3)), Fraction(0) * 0) for i in range(n))


def scanline(t: Sequence[P], x: P, vals: Sequence[Sequence[Any]], *, swap_span: bool = False,
             swap_edges: bool = False) -> tuple[Any, ...] | None:  # fmt: skip
    """The slides' way: along the two edges the scan line y = x_y crosses, then along it."""
    y = x[1]
    ends = []
    for p, q in ((0, 1), (1, 2), (2, 0)):
        (xp, yp), (xq, yq) = t[p], t[q]
        if yp == yq or not (min(yp, yq) <= y <= max(yp, yq)):
            continue
        s = (y - yp) / (yq - yp)
        if s in (0, 1):
            return None  # a corner on the scan line: not this model's business
        w_p, w_q = (s, 1 - s) if swap_edges else (1 - s, s)
        val = tuple(w_p * a + w_q * b for a, b in zip(vals[p], vals[q], strict=True))
        ends.append((xp + s * (xq - xp), val))
    if len(ends) != 2:
        return None
    (xl, cl), (xr, cr) = sorted(ends, key=lambda e: e[0])
    u = (x[0] - xl) / (xr - xl)
    w_l, w_r = (u, 1 - u) if swap_span else (1 - u, u)
    return tuple(w_l * a + w_r * b for a, b in zip(cl, cr, strict=True))


def nearest(t: Sequence[P], x: P) -> int | None:
    d = [(p[0] - x[0]) ** 2 + (p[1] - x[1]) ** 2 for p in t]
    return d.index(min(d)) if d.count(min(d)) == 1 else None


# -- coverage --------------------------------------------------------------------------------
def covered(t: Sequence[P], w: int, h: int, *, offset: Fraction = HALF, ties: str = "top-left"
            ) -> int:  # fmt: skip
    """Sample points (i + offset, j + offset) inside the triangle; on an edge: ``top-left``
    (y up: an edge running downward, or a horizontal one running right, keeps its points),
    ``y-down`` (the rule's words for y down taken literally with y up: the left edges and the
    top ones, running leftward), ``all``, ``none``."""
    a, b, c = t
    if cross(a, b, c) < 0:
        a, b, c = a, c, b
    # on integers: every coordinate times one common denominator D > 0 (signs unchanged)
    D = math.lcm(*(Fraction(v).denominator for v in (*a, *b, *c, offset)))
    a, b, c = ((int(p[0] * D), int(p[1] * D)) for p in (a, b, c))
    off = int(offset * D)
    edges = ((a, b), (b, c), (c, a))
    n = 0
    for j in range(h):
        for i in range(w):
            pt = (i * D + off, j * D + off)
            ok = True
            for p, q in edges:
                e = cross(p, q, pt)
                if e > 0:
                    continue
                if e < 0:
                    ok = False
                    break
                dx, dy = q[0] - p[0], q[1] - p[1]
                if ties == "all":
                    continue
                if ties == "none":
                    ok = False
                    break
                keep = dy < 0 or (dy == 0 and dx > 0)
                if ties == "y-down":
                    keep = dy < 0 or (dy == 0 and dx < 0)
                if not keep:
                    ok = False
                    break
            n += ok
    return n


# -- a directional Phong model (the shading kinds' lighting) -----------------------------------
def unit(v: Sequence[Any]) -> tuple[float, ...]:
    n = math.sqrt(sum(float(c) ** 2 for c in v))
    return tuple(float(c) / n for c in v)


def fdot(a: Sequence[Any], b: Sequence[Any]) -> float:
    return sum(float(x) * float(y) for x, y in zip(a, b, strict=True))


class Light:
    def __init__(self, p: Mapping[str, Any]):
        self.normals = [tuple(fr(c) for c in n) for n in p["normals"]]
        self.l = [fr(c) for c in p["light"]]
        self.e = [fr(c) for c in p["observer"]] if "observer" in p else None
        refl = p["reflectance"]
        z = [0, 0, 0]
        col = [fr(c) for c in p.get("color", [1, 1, 1])]
        self.kd = [fr(r) * c for r, c in zip(refl.get("diffuse", z), col, strict=True)]
        self.ks = [fr(r) * c for r, c in zip(refl.get("specular", z), col, strict=True)]
        self.m = int(p.get("shininess", 0))

    def diffuse(self, n: Sequence[Any], *, renorm: bool = True, l_raw: bool = False
                ) -> tuple[float, ...]:  # fmt: skip
        N = unit(n) if renorm else tuple(float(c) for c in n)
        L = tuple(float(c) for c in self.l) if l_raw else unit(self.l)
        k = max(fdot(N, L), 0.0)
        return tuple(k * float(c) for c in self.kd)

    def specular(self, n: Sequence[Any], *, renorm: bool = True, m: int | None = None,
                 plus: bool = False, blinn: bool = False) -> tuple[float, ...]:  # fmt: skip
        if self.e is None:
            return (0.0, 0.0, 0.0)
        N = unit(n) if renorm else tuple(float(c) for c in n)
        L, E = unit(self.l), unit(self.e)
        nl = fdot(N, L)
        if blinn:
            cos = fdot(N, unit([a + b for a, b in zip(L, E, strict=True)]))
        else:
            sign = 1 if plus else -1
            R = [2 * nl * a + sign * b for a, b in zip(N, L, strict=True)]
            cos = fdot(R, E)
        mm = self.m if m is None else m
        if nl <= 0 or cos <= 0:
            return (0.0, 0.0, 0.0)
        f = cos**mm if mm else 1.0
        return tuple(f * float(c) for c in self.ks)

    def colour(self, n: Sequence[Any], **kw: Any) -> tuple[float, ...]:
        d = self.diffuse(n, renorm=kw.get("renorm", True))
        s = self.specular(n, **kw)
        return tuple(a + b for a, b in zip(d, s, strict=True))
