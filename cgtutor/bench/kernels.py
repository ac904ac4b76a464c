"""The benchmarked kernels: for each, the input maker of the ``typical`` and ``stress`` families
and every method (exact, float64 robust, float64 textbook, float32, Mesa uint8), gathered in
:data:`KERNELS`; numpy and the math modules are imported inside functions only."""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Sequence
from decimal import Decimal
from fractions import Fraction
from typing import Any

from cgtutor.bench.exact import _ctx, _dec, _dsqrt, _fdot, _fr, _fvec, _power_dec, _tidy
from cgtutor.records import Record

FAMILIES = ("typical", "stress")
METHODS = ("exact", "float64-robust", "float64-textbook", "float32", "uint8-mesa")

SEED = 20240505

Array = Any  # numpy arrays (numpy is imported lazily)


def _logu(rng: Any, lo: float, hi: float, n: int) -> Array:
    """10 ** uniform(lo, hi)."""
    return 10.0 ** rng.uniform(lo, hi, n)


def _rand_unit(rng: Any, n: int) -> Array:
    import numpy as np

    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def _perp(rng: Any, N: Array) -> Array:
    """Unit vectors (nearly) perpendicular to the unit vectors N."""
    import numpy as np

    r = rng.normal(size=N.shape)
    t = r - np.sum(r * N, axis=1, keepdims=True) * N
    return t / np.linalg.norm(t, axis=1, keepdims=True)


def _one_decimal(rng: Any, shape: tuple[int, ...], lo: int = 0, hi: int = 10) -> Array:
    return rng.integers(lo, hi + 1, shape) / 10.0


# ---- diffuse ---------------------------------------------------------------------------------


def _make_lighting(family: str, n: int, rng: Any, specular: bool) -> dict[str, Any]:
    import numpy as np

    if family == "typical":
        x = rng.integers(-3, 4, (n, 3)).astype(float)
        x[:, 2] = 0.0
        nrm = rng.integers(-2, 3, (n, 3)).astype(float)
        nrm[:, 2] = rng.integers(1, 3, n)
        d = rng.integers(-6, 7, (n, 3)).astype(float)
        flip = np.sum(d * nrm, axis=1) <= 0
        d[flip] = -d[flip]
        d[np.sum(d * nrm, axis=1) == 0] += nrm[np.sum(d * nrm, axis=1) == 0]
        light = x + d
        eye = x + rng.integers(-6, 7, (n, 3)) + 3 * nrm
        eye[np.all(eye == x, axis=1)] += nrm[np.all(eye == x, axis=1)]
        r = _one_decimal(rng, (n, 3))
        col = _one_decimal(rng, (n, 3), 5, 10)
        m = rng.choice([1.0, 2.0, 5.0, 10.0, 20.0, 50.0], n)
    else:
        N = _rand_unit(rng, n)
        T = _perp(rng, N)
        scale = _logu(rng, -12, 12, n)[:, None]
        x = rng.normal(size=(n, 3)) * _logu(rng, -12, 12, n)[:, None]
        x[: n // 4] = 0.0
        # grazing light: N·L within 1e-12 of 0 (both signs), or ordinary directions
        kind = rng.integers(0, 3, n)
        delta = rng.choice([-1.0, 1.0], n) * _logu(rng, -16, -12, n)
        d = T + delta[:, None] * N
        ordinary = kind == 2
        d[ordinary] = _rand_unit(rng, int(ordinary.sum())) + N[ordinary]
        dist = np.maximum(scale, np.max(np.abs(x), axis=1, keepdims=True) * 1e-4)
        light = x + d * dist
        if specular:
            # eye near the mirror direction R (x^m sensitive), or anywhere
            R = 2 * np.sum(N * d, axis=1, keepdims=True) * N - d
            jitter = _rand_unit(rng, n) * _logu(rng, -8, -1, n)[:, None]
            eye = x + (R + jitter) * dist
            away = rng.random(n) < 0.2
            eye[away] = x[away] + (_rand_unit(rng, int(away.sum())) + N[away]) * dist[away]
        else:
            eye = x + N * dist
        nscale = _logu(rng, -200, 200, n)[:, None]
        nscale[: n // 2] = 1.0
        nrm = N * nscale
        r = _one_decimal(rng, (n, 3))
        col = _one_decimal(rng, (n, 3), 1, 10)
        m = rng.choice([1.0, 10.0, 100.0, 1000.0, 10000.0], n)
    return {"x": x, "n": nrm, "light": light, "eye": eye, "r": r, "col": col, "m": m}


def _make_diffuse(family: str, n: int, rng: Any) -> dict[str, Any]:
    return _make_lighting(family, n, rng, specular=False)


def _make_specular(family: str, n: int, rng: Any) -> dict[str, Any]:
    return _make_lighting(family, n, rng, specular=True)


def _diffuse_exact_item(x: Any, nv: Any, lv: Any, r: Any, col: Any) -> tuple[Fraction, ...]:
    X, Nn, Lp = _fvec(x), _fvec(nv), _fvec(lv)
    d = [a - b for a, b in zip(Lp, X)]
    nd = _fdot(Nn, d)
    if nd <= 0:
        return (Fraction(0),) * 3
    cos = Fraction(_ctx().divide(_dec(nd), _dsqrt(_fdot(Nn, Nn) * _fdot(d, d))))
    return tuple(_fr(a) * _fr(b) * cos for a, b in zip(r, col))


def _diffuse_exact(inp: dict[str, Any]) -> list[tuple[Fraction, ...]]:
    rows = zip(*(inp[k].tolist() for k in ("x", "n", "light", "r", "col")))
    return [_diffuse_exact_item(*row) for row in rows]


def _diffuse_robust(inp: dict[str, Any]) -> Array:
    from cgtutor.math import lighting

    N = lighting.normalize(inp["n"])
    L = lighting.normalize(inp["light"] - inp["x"])
    return lighting.diffuse(N, L, inp["r"], inp["col"])


def _diffuse_textbook(inp: dict[str, Any], dtype: Any = None) -> Array:
    import numpy as np

    dt = np.float64 if dtype is None else dtype
    with np.errstate(all="ignore"):
        x, n, lp, r, c = (np.asarray(inp[k], dtype=dt) for k in ("x", "n", "light", "r", "col"))
        N = n / np.linalg.norm(n, axis=-1, keepdims=True)
        L = lp - x
        L = L / np.linalg.norm(L, axis=-1, keepdims=True)
        k = np.maximum(np.sum(N * L, axis=-1, keepdims=True), dt(0))
        return r * c * k


def _diffuse_f32(inp: dict[str, Any]) -> Array:
    import numpy as np

    return _diffuse_textbook(inp, np.float32)


# ---- specular ------------------------------------------------------------------------------


def _specular_exact_item(
    x: Any, nv: Any, lv: Any, ev: Any, r: Any, col: Any, m: float
) -> tuple[Fraction, ...]:
    X, Nn, Lp, Ep = _fvec(x), _fvec(nv), _fvec(lv), _fvec(ev)
    d = [a - b for a, b in zip(Lp, X)]
    e = [a - b for a, b in zip(Ep, X)]
    nd = _fdot(Nn, d)
    if nd <= 0:  # OpenGL backface rule (docs/conventions.md §1)
        return (Fraction(0),) * 3
    c = _ctx()
    nn, dd, ee = _fdot(Nn, Nn), _fdot(d, d), _fdot(e, e)
    # R·E = 2 (N·L)(N·E) − L·E = (2 (n·d)(n·e) − (n·n)(d·e)) / (|n|² |d| |e|)
    num = 2 * nd * _fdot(Nn, e) - nn * _fdot(d, e)
    den = c.multiply(_dec(nn), _dsqrt(dd * ee))
    xre = c.divide(_dec(num), den)
    if xre > 1:
        xre = Decimal(1)
    p = _power_dec(xre, m)
    return tuple(_tidy(c.multiply(c.multiply(Decimal(a), Decimal(b)), p)) for a, b in zip(r, col))


def _specular_exact(inp: dict[str, Any]) -> list[tuple[Fraction, ...]]:
    keys = ("x", "n", "light", "eye", "r", "col", "m")
    return [_specular_exact_item(*row) for row in zip(*(inp[k].tolist() for k in keys))]


def _by_m(inp: dict[str, Any], fn: Callable[[dict[str, Any], float], Array]) -> Array:
    """Evaluate ``fn`` once per distinct shininess (the math API takes one m per call)."""
    import numpy as np

    m = inp["m"]
    out: Array = None
    for mv in np.unique(m):
        sel = m == mv
        part = fn({k: v[sel] for k, v in inp.items()}, float(mv))
        if out is None:
            out = np.zeros((len(m), 3), dtype=part.dtype)
        out[sel] = part
    return out


def _specular_robust(inp: dict[str, Any]) -> Array:
    from cgtutor.math import lighting

    def one(d: dict[str, Any], m: float) -> Array:
        N = lighting.normalize(d["n"])
        L = lighting.normalize(d["light"] - d["x"])
        E = lighting.normalize(d["eye"] - d["x"])
        return lighting.specular(N, L, E, d["r"], d["col"], m)

    return _by_m(inp, one)


def _specular_textbook(inp: dict[str, Any], dtype: Any = None) -> Array:
    import numpy as np

    dt = np.float64 if dtype is None else dtype
    with np.errstate(all="ignore"):
        x, n, lp, ep, r, c, m = (
            np.asarray(inp[k], dtype=dt) for k in ("x", "n", "light", "eye", "r", "col", "m")
        )
        N = n / np.linalg.norm(n, axis=-1, keepdims=True)
        L = lp - x
        L = L / np.linalg.norm(L, axis=-1, keepdims=True)
        E = ep - x
        E = E / np.linalg.norm(E, axis=-1, keepdims=True)
        nl = np.sum(N * L, axis=-1, keepdims=True)
        R = 2 * nl * N - L
        xr = np.sum(R * E, axis=-1, keepdims=True)
        s = np.where((xr > 0) & (nl > 0), np.abs(xr) ** m[:, None], dt(0))
        return r * c * s


def _specular_f32(inp: dict[str, Any]) -> Array:
    import numpy as np

    return _specular_textbook(inp, np.float32)


# ---- full Phong over many lights -------------------------------------------------------------

PHONG_LIGHTS = 8


def _make_phong(family: str, n: int, rng: Any) -> dict[str, Any]:
    import numpy as np

    J = PHONG_LIGHTS
    if family == "typical":
        x = np.c_[rng.integers(-5, 6, (n, 2)), np.zeros(n)].astype(float)
        nrm = np.c_[rng.integers(-1, 2, (n, 2)), rng.integers(1, 3, n)].astype(float)
        lights = np.c_[rng.integers(-8, 9, (J, 2)), rng.integers(1, 9, J)].astype(float)
        eye = np.array([0.0, -3.0, 8.0])
        m = 10.0
        cols = _one_decimal(rng, (J, 3), 2, 10)
    else:
        x = np.c_[rng.normal(size=(n, 2)) * _logu(rng, -12, 12, n)[:, None], np.zeros(n)]
        tilt = rng.normal(size=(n, 2)) * _logu(rng, -14, -1, n)[:, None]
        nrm = np.c_[tilt, np.ones(n)] * _logu(rng, -200, 200, n)[:, None]
        far = 1e13
        ang = rng.uniform(0, 2 * np.pi, J)
        z = np.r_[
            rng.choice([-1.0, 1.0], J // 2) * 1e-12 * far, rng.uniform(0.1, 1, J - J // 2) * far
        ]
        lights = np.c_[far * np.cos(ang), far * np.sin(ang), z]
        eye = np.array([1e12, -2e12, 3e12])
        m = 10000.0
        cols = _one_decimal(rng, (J, 3), 1, 10)
    shared = {
        "lights": lights,
        "cols": cols,
        "eye": eye,
        "m": m,
        "r_a": np.array([0.1, 0.1, 0.1]),
        "r_d": np.array([0.5, 0.6, 0.7]),
        "r_s": np.array([0.3, 0.3, 0.3]),
        "L_a": np.array([0.2, 0.2, 0.2]),
    }
    return {"x": x, "n": nrm, "shared": shared}


def _phong_exact_item(x: Any, nv: Any, sh: dict[str, Any]) -> tuple[Fraction, ...]:
    X, Nn, Ep = _fvec(x), _fvec(nv), _fvec(sh["eye"].tolist())
    c = _ctx()
    e = [a - b for a, b in zip(Ep, X)]
    nn, ee = _fdot(Nn, Nn), _fdot(e, e)
    ne = _fdot(Nn, e)
    r_a, r_d, r_s, L_a = (sh[k].tolist() for k in ("r_a", "r_d", "r_s", "L_a"))
    total = [c.multiply(Decimal(a), Decimal(b)) for a, b in zip(r_a, L_a)]
    for lp, col in zip(sh["lights"].tolist(), sh["cols"].tolist()):
        d = [a - b for a, b in zip(_fvec(lp), X)]
        nd = _fdot(Nn, d)
        if nd <= 0:
            continue
        dd = _fdot(d, d)
        cos = c.divide(_dec(nd), _dsqrt(nn * dd))
        num = 2 * nd * ne - nn * _fdot(d, e)
        xre = c.divide(_dec(num), c.multiply(_dec(nn), _dsqrt(dd * ee)))
        p = _power_dec(min(xre, Decimal(1)), float(sh["m"]))
        for k in range(3):
            C = Decimal(col[k])
            term = c.add(c.multiply(c.multiply(Decimal(r_d[k]), C), cos),
                         c.multiply(c.multiply(Decimal(r_s[k]), C), p))  # fmt: skip
            total[k] = c.add(total[k], term)
    return tuple(_tidy(t) for t in total)


def _phong_exact(inp: dict[str, Any]) -> list[tuple[Fraction, ...]]:
    sh = inp["shared"]
    return [_phong_exact_item(a, b, sh) for a, b in zip(inp["x"].tolist(), inp["n"].tolist())]


def _phong_kw(sh: dict[str, Any]) -> dict[str, Any]:
    return {"r_a": sh["r_a"], "r_d": sh["r_d"], "r_s": sh["r_s"], "m": sh["m"],
            "ambient_light": sh["L_a"]}  # fmt: skip


def _phong_robust(inp: dict[str, Any]) -> Array:
    from cgtutor.math import lighting

    sh = inp["shared"]
    return lighting.phong(inp["x"], inp["n"], sh["eye"], sh["lights"], sh["cols"], **_phong_kw(sh))


def _phong_numpy(
    points: Array, normals: Array, eye: Array, lights: Array, cols: Array, *, r_a: Array,
    r_d: Array, r_s: Array, m: float, ambient_light: Array, dtype: Any = None,
) -> Array:  # fmt: skip
    """The shortest numpy Phong (OpenGL backface rule), in ``dtype``."""
    import numpy as np

    dt = np.float64 if dtype is None else dtype
    with np.errstate(all="ignore"):
        X = np.asarray(points, dt)[:, None, :]
        N = np.asarray(normals, dt)[:, None, :]
        N = N / np.linalg.norm(N, axis=-1, keepdims=True)
        L = np.asarray(lights, dt) - X
        L = L / np.linalg.norm(L, axis=-1, keepdims=True)
        E = np.asarray(eye, dt) - X
        E = E / np.linalg.norm(E, axis=-1, keepdims=True)
        nl = np.sum(N * L, axis=-1, keepdims=True)
        x = np.sum((2 * nl * N - L) * E, axis=-1, keepdims=True)
        spec = np.where((x > 0) & (nl > 0), np.abs(x) ** dt(m), dt(0))
        C = np.asarray(cols, dt)
        terms = np.asarray(r_d, dt) * C * np.maximum(nl, dt(0)) + np.asarray(r_s, dt) * C * spec
        return np.asarray(r_a, dt) * np.asarray(ambient_light, dt) + np.sum(terms, axis=-2)


def _phong_textbook(inp: dict[str, Any]) -> Array:
    from cgtutor.math import lighting

    sh = inp["shared"]
    ref = getattr(lighting, "phong_reference_float", None)
    if ref is None:
        return _phong_numpy(inp["x"], inp["n"], sh["eye"], sh["lights"], sh["cols"],
                            **_phong_kw(sh))  # fmt: skip
    import numpy as np

    with np.errstate(all="ignore"):
        return ref(inp["x"], inp["n"], sh["eye"], sh["lights"], sh["cols"], **_phong_kw(sh))


def _phong_f32(inp: dict[str, Any]) -> Array:
    import numpy as np

    sh = inp["shared"]
    return _phong_numpy(inp["x"], inp["n"], sh["eye"], sh["lights"], sh["cols"],
                        dtype=np.float32, **_phong_kw(sh))  # fmt: skip


# ---- barycentric -----------------------------------------------------------------------------


def _make_barycentric(family: str, n: int, rng: Any) -> dict[str, Any]:
    import numpy as np

    if family == "typical":
        a, b, c = (rng.integers(0, 11, (n, 2)).astype(float) for _ in range(3))
        for _ in range(100):
            A = (b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]
            bad = A == 0
            if not bad.any():
                break
            b[bad] = rng.integers(0, 11, (int(bad.sum()), 2))
            c[bad] = rng.integers(0, 11, (int(bad.sum()), 2))
        w = rng.integers(0, 5, (n, 3)).astype(float) + 1
        w /= w.sum(axis=1, keepdims=True)
        x = np.round((w[:, :1] * a + w[:, 1:2] * b + w[:, 2:] * c) * 2) / 2
    else:
        theta = _logu(rng, -9, -1, n)  # sliver angle at a, down to 1e-9 rad
        phi = rng.uniform(0, 2 * np.pi, n)
        offset = rng.normal(size=(n, 2)) * _logu(rng, -12, 12, n)[:, None]
        size = np.maximum(_logu(rng, -12, 12, n), np.max(np.abs(offset), axis=1) * 1e-3)
        a = offset
        b = a + size[:, None] * np.c_[np.cos(phi), np.sin(phi)]
        c = a + (size * rng.uniform(0.3, 1.5, n))[:, None] * np.c_[np.cos(phi + theta),
                                                                  np.sin(phi + theta)]  # fmt: skip
        w = rng.dirichlet([1, 1, 1], n)
        edge = rng.random(n) < 0.3
        w[edge, 0] = 0.0
        w[edge] /= w[edge].sum(axis=1, keepdims=True)
        out = rng.random(n) < 0.2
        w[out] = w[out] * 3 - 1
        x = w[:, :1] * a + w[:, 1:2] * b + w[:, 2:] * c
    return {"a": a, "b": b, "c": c, "x": x}


def _barycentric_exact(inp: dict[str, Any]) -> list[tuple[Fraction, ...] | None]:
    from cgtutor.errors import CgtutorError
    from cgtutor.math import texture

    out: list[tuple[Fraction, ...] | None] = []
    for a, b, c, x in zip(*(inp[k].tolist() for k in ("a", "b", "c", "x"))):
        try:
            out.append(texture.barycentric_exact(a, b, c, x))
        except CgtutorError:
            out.append(None)
    return out


def _barycentric_robust(inp: dict[str, Any]) -> Array:
    from cgtutor.math import texture

    return texture.barycentric(inp["a"], inp["b"], inp["c"], inp["x"])


def _barycentric_textbook(inp: dict[str, Any]) -> Array:
    from cgtutor.math import texture

    return texture.barycentric_cramer(inp["a"], inp["b"], inp["c"], inp["x"])


def _barycentric_f32(inp: dict[str, Any]) -> Array:
    """The edge-function form (as texture.barycentric, without its scaling) in float32."""
    import numpy as np

    with np.errstate(all="ignore"):
        a, b, c, x = (np.asarray(inp[k], np.float32) for k in ("a", "b", "c", "x"))

    def cross(p: Array, q: Array) -> Array:
        return p[:, 0] * q[:, 1] - p[:, 1] * q[:, 0]

    with np.errstate(all="ignore"):
        ab, ac, ax, bc, bx = b - a, c - a, x - a, c - b, x - b
        A = cross(ab, ac)
        return np.stack([cross(bc, bx), cross(ax, ac), cross(ab, ax)], axis=-1) / A[:, None]


# ---- texel selection (wrap + GL_NEAREST) on decimal input -----------------------------------

WRAPS = ("repeat", "mirrored_repeat", "clamp_to_edge", "clamp_to_border")


def _decimal_text(q: Fraction) -> str:
    """A terminating decimal's text (q must have denominator 2^a 5^b)."""
    sign = "-" if q < 0 else ""
    q = abs(q)
    k = 0
    while (q * 10**k).denominator != 1:
        k += 1
    digits = str((q * 10**k).numerator).rjust(k + 1, "0")
    return sign + (digits[:-k] + "." + digits[-k:] if k else digits)


def _make_texel(family: str, n: int, rng: Any) -> dict[str, Any]:
    import numpy as np

    if family == "typical":
        w = rng.choice([2, 4, 5, 8, 10, 16], n)
        s = [_decimal_text(Fraction(int(v), 100)) for v in rng.integers(-200, 301, n)]
    else:
        w = rng.choice([2, 4, 5, 8, 10, 16, 20, 25, 50, 100, 1000], n)
        s = []
        for i in range(n):
            wi = int(w[i])
            kind = int(rng.integers(0, 4))
            k = Fraction(int(rng.integers(-3 * wi, 4 * wi + 1)), wi)  # texel boundary
            if kind == 1:  # huge coordinates on a boundary
                k += int(rng.choice([-1, 1])) * 10 ** int(rng.integers(6, 13))
            elif kind == 2:  # within 1e-12 of a boundary
                k += Fraction(int(rng.choice([-1, 1])), 10 ** int(rng.integers(9, 13)))
            elif kind == 3:  # tiny coordinates
                k = Fraction(int(rng.choice([-1, 1])) * int(rng.integers(1, 10)),
                             10 ** int(rng.integers(9, 13)))  # fmt: skip
            s.append(_decimal_text(k))
    mode = rng.choice(np.array(WRAPS, dtype=object), n)
    return {"s": np.array(s, dtype=object), "w": np.asarray(w, np.int64), "mode": mode}


def _texel_exact(inp: dict[str, Any]) -> list[tuple[int]]:
    from cgtutor.math import texture

    return [
        (texture.nearest_texel_exact(s, int(w), m),)
        for s, w, m in zip(inp["s"], inp["w"].tolist(), inp["mode"])
    ]


def _groups(inp: dict[str, Any], keys: Sequence[str]) -> list[tuple[tuple[Any, ...], Array]]:
    import numpy as np

    cols = [inp[k] for k in keys]
    seen: dict[tuple[Any, ...], list[int]] = {}
    for i, key in enumerate(zip(*(c.tolist() for c in cols))):
        seen.setdefault(key, []).append(i)
    return [(k, np.asarray(v)) for k, v in seen.items()]


def _texel_robust(inp: dict[str, Any]) -> Array:
    import numpy as np

    from cgtutor.math import texture

    s = np.array([float(v) for v in inp["s"]])
    out = np.empty((len(s), 1), np.int64)
    for (w, m), idx in _groups(inp, ("w", "mode")):
        out[idx, 0] = texture.nearest_texel(s[idx], int(w), m)
    return out


def _texel_formula(s: Array, w: int, mode: str, dtype: Any) -> Array:
    """Textbook coordinate-space wrap, then i = ⌊s'·w⌋ (docs/conventions.md §5 tables), in dtype."""
    import numpy as np

    s = s.astype(dtype)
    wd = dtype(w)
    with np.errstate(all="ignore"):
        if mode == "repeat":
            sp = s - np.floor(s)
        elif mode == "mirrored_repeat":
            f = np.floor(s)
            fr = s - f
            sp = np.where(np.mod(f, 2) == 0, fr, dtype(1) - fr)
        elif mode == "clamp_to_edge":
            sp = np.clip(s, dtype(1) / (2 * wd), dtype(1) - dtype(1) / (2 * wd))
        else:
            i = np.floor(s * wd)
            return np.where((s < 0) | (s > 1) | (i >= w), -1, np.clip(i, 0, w - 1)).astype(np.int64)
        return np.floor(sp * wd).astype(np.int64)


def _texel_textbook(inp: dict[str, Any], dtype: Any = None) -> Array:
    import numpy as np

    dt = np.float64 if dtype is None else dtype
    s = np.array([float(v) for v in inp["s"]])
    out = np.empty((len(s), 1), np.int64)
    for (w, m), idx in _groups(inp, ("w", "mode")):
        out[idx, 0] = _texel_formula(s[idx], int(w), str(m), dt)
    return out


def _texel_f32(inp: dict[str, Any]) -> Array:
    """GPU-style: s as float32, i = ⌊s·w⌋ in float32, index-space wrap (Vulkan)."""
    import numpy as np

    from cgtutor.math import texture

    s = np.array([float(v) for v in inp["s"]], dtype=np.float32)
    out = np.empty((len(s), 1), np.int64)
    for (w, m), idx in _groups(inp, ("w", "mode")):
        if m == "mirrored_repeat":
            out[idx, 0] = _texel_formula(s[idx], int(w), str(m), np.float32)
        else:
            with np.errstate(all="ignore"):
                i = np.floor(s[idx] * np.float32(w)).astype(np.float64)
            out[idx, 0] = texture.wrap_index(i, int(w), m)
    return out


# ---- bilinear sampling -------------------------------------------------------------------------

BILINEAR_SIZE = 8
BILINEAR_WRAPS = ("repeat", "mirrored_repeat", "clamp_to_edge")


def _make_bilinear(family: str, n: int, rng: Any) -> dict[str, Any]:
    import numpy as np

    W = BILINEAR_SIZE
    if family == "typical":
        tex = rng.integers(0, 256, (W, W)).astype(float)
        st = [[_decimal_text(Fraction(int(v), 100)) for v in rng.integers(-100, 201, n)]
              for _ in range(2)]  # fmt: skip
    else:
        tex = rng.choice([0.0, 255.0], (W, W))
        st = []
        for _ in range(2):
            col = []
            for _ in range(n):
                k = Fraction(int(rng.integers(-3 * 2 * W, 4 * 2 * W + 1)), 2 * W)  # centres/edges
                kind = int(rng.integers(0, 4))
                if kind == 1:
                    k += int(rng.choice([-1, 1])) * 10 ** int(rng.integers(3, 13))
                elif kind == 2:
                    k += Fraction(int(rng.choice([-1, 1])), 10 ** int(rng.integers(9, 13)))
                col.append(_decimal_text(k))
            st.append(col)
    mode = rng.choice(np.array(BILINEAR_WRAPS, dtype=object), n)
    return {"s": np.array(st[0], dtype=object), "t": np.array(st[1], dtype=object),
            "mode": mode, "shared": {"tex": tex}}  # fmt: skip


def _bilinear_exact(inp: dict[str, Any], rounded: bool = True) -> list[tuple[Fraction]]:
    """Exact GL_LINEAR of the float64 value of each coordinate (``rounded``) or of its text."""
    from cgtutor.math import texture

    tex = [[Fraction(v) for v in row] for row in inp["shared"]["tex"].tolist()]
    H, W = len(tex), len(tex[0])
    out = []
    for s, t, m in zip(inp["s"], inp["t"], inp["mode"]):
        sv, tv = (float(s), float(t)) if rounded else (s, t)
        i0, i1, a = texture.linear_texels_exact(sv, W, m)
        j0, j1, b = texture.linear_texels_exact(tv, H, m)
        v = ((1 - a) * (1 - b) * tex[j0][i0] + a * (1 - b) * tex[j0][i1]
             + (1 - a) * b * tex[j1][i0] + a * b * tex[j1][i1])  # fmt: skip
        out.append((v,))
    return out


def _bilinear_robust(inp: dict[str, Any]) -> Array:
    import numpy as np

    from cgtutor.math import texture

    s = np.array([float(v) for v in inp["s"]])
    t = np.array([float(v) for v in inp["t"]])
    out = np.empty((len(s), 1))
    for (m,), idx in _groups(inp, ("mode",)):
        out[idx, 0] = texture.sample(inp["shared"]["tex"], s[idx], t[idx], wrap_s=m,
                                     filter="linear")  # fmt: skip
    return out


def _bilinear_formula(tex: Array, s: Array, t: Array, mode: str, dt: Any) -> Array:
    import numpy as np

    H, W = tex.shape
    tx = tex.astype(dt)

    def axis(c: Array, n: int) -> tuple[Array, Array, Array]:
        u = c.astype(dt) * dt(n) - dt(0.5)
        f = np.floor(u)
        a = u - f
        i0 = f.astype(np.int64)
        i1 = i0 + 1

        def wrap(i: Array) -> Array:
            if mode == "repeat":
                return np.mod(i, n)
            if mode == "clamp_to_edge":
                return np.clip(i, 0, n - 1)
            k = np.mod(i, 2 * n) - n  # Vulkan mirrored repeat, index space
            return (n - 1) - np.where(k >= 0, k, -(1 + k))

        return wrap(i0), wrap(i1), a

    with np.errstate(all="ignore"):
        i0, i1, a = axis(s, W)
        j0, j1, b = axis(t, H)
        one = dt(1)
        return ((one - a) * (one - b) * tx[j0, i0] + a * (one - b) * tx[j0, i1]
                + (one - a) * b * tx[j1, i0] + a * b * tx[j1, i1])  # fmt: skip


def _bilinear_textbook(inp: dict[str, Any], dtype: Any = None) -> Array:
    import numpy as np

    dt = np.float64 if dtype is None else dtype
    s = np.array([float(v) for v in inp["s"]])
    t = np.array([float(v) for v in inp["t"]])
    out = np.empty((len(s), 1), dtype=dt)
    for (m,), idx in _groups(inp, ("mode",)):
        out[idx, 0] = _bilinear_formula(inp["shared"]["tex"], s[idx], t[idx], str(m), dt)
    return out


def _bilinear_f32(inp: dict[str, Any]) -> Array:
    import numpy as np

    return _bilinear_textbook(inp, np.float32)


# ---- mip-map pyramids ----------------------------------------------------------------------


def _make_mipmap(family: str, n: int, rng: Any) -> dict[str, Any]:
    import numpy as np

    from cgtutor.math import mipmap

    if family == "typical":
        size = 4
        prng = random.Random(int(rng.integers(0, 2**31)))
        tex = np.array([mipmap.make_integral_channel(prng, size) for _ in range(min(n, 64))],
                       dtype=float)  # fmt: skip
        tex = tex[np.arange(n) % len(tex)]
    else:
        size = 16
        tex = rng.choice([0.0, 255.0], (n, size, size))
        frac = rng.random(n) < 0.5  # float textures: values with long binary fractions
        tex[frac] = rng.uniform(0, 255, (int(frac.sum()), size, size))
    return {"tex": tex}


def _flat_levels(levels: Sequence[Any], n: int) -> Array:
    import numpy as np

    return np.concatenate([np.asarray(lv).reshape(n, -1) for lv in levels], axis=1)


def _mipmap_exact(inp: dict[str, Any]) -> list[tuple[Fraction, ...]]:
    from cgtutor.math import mipmap

    out = []
    for t in inp["tex"].tolist():
        levels = mipmap.pyramid(t)
        out.append(tuple(v for lv in levels for row in lv for v in row))
    return out


def _mipmap_robust(inp: dict[str, Any]) -> Array:
    from cgtutor.math import mipmap

    return _flat_levels(mipmap.pyramid_float(inp["tex"]), len(inp["tex"]))


def _mipmap_textbook(inp: dict[str, Any], dtype: Any = None) -> Array:
    import numpy as np

    a = np.asarray(inp["tex"], dtype=np.float64 if dtype is None else dtype)
    levels = [a]
    while a.shape[-1] > 1:
        a = (a[:, 0::2, 0::2] + a[:, 1::2, 0::2] + a[:, 0::2, 1::2] + a[:, 1::2, 1::2]) / 4
        levels.append(a)
    return _flat_levels(levels, len(inp["tex"]))


def _mipmap_f32(inp: dict[str, Any]) -> Array:
    import numpy as np

    return _mipmap_textbook(inp, np.float32)


def _mipmap_mesa(inp: dict[str, Any]) -> Array:
    import numpy as np

    from cgtutor.math import mipmap

    tex = np.clip(np.rint(inp["tex"]), 0, 255).astype(np.uint8)
    return _flat_levels(mipmap.mesa_u8_pyramid(tex), len(tex)).astype(np.float64)


# ---- pixel coverage --------------------------------------------------------------------------

COVERAGE_SIZE = 16


def _make_coverage(family: str, n: int, rng: Any) -> dict[str, Any]:
    import numpy as np

    S = COVERAGE_SIZE
    if family == "typical":
        v = rng.integers(0, S + 1, (n, 3, 2)).astype(float)
        half = rng.random(n) < 0.3
        v[half] += 0.5
        tris = [[(_exact_text(x), _exact_text(y)) for x, y in t] for t in v.tolist()]
    else:
        tris = []
        for _ in range(n):
            t: list[tuple[Any, Any]]
            c: tuple[Any, Any]
            kind = int(rng.integers(0, 4))
            if kind == 0:  # vertices on pixel centres: edges run through centres
                t = [(int(rng.integers(0, S)) + 0.5, int(rng.integers(0, S)) + 0.5)
                     for _ in range(3)]  # fmt: skip
            elif kind == 1:  # a far vertex (up to 1e12) on a line through pixel centres
                c = (Fraction(int(rng.integers(0, S)) * 2 + 1, 2),
                     Fraction(int(rng.integers(0, S)) * 2 + 1, 2))  # fmt: skip
                K = Fraction(10 ** int(rng.integers(3, 13)), 3)
                p, q = (int(rng.choice([-3, -2, -1, 1, 2, 3])) for _ in "pq")
                far = (c[0] + K * p, c[1] + K * q)
                other = (
                    Fraction(int(rng.integers(0, 4 * S)), 4),
                    Fraction(int(rng.integers(0, 4 * S)), 4),
                )
                t = [c, far, other]
            elif kind == 2:  # centres within 1e-12 of an edge
                c = (int(rng.integers(2, S - 2)) + 0.5, int(rng.integers(2, S - 2)) + 0.5)
                d = float(rng.choice([-1, 1])) * float(10 ** rng.uniform(-13, -9))
                t = [(c[0] - 5 + d, c[1] - 5), (c[0] + 5 + d, c[1] + 5),
                     (c[0] - 5, c[1] + 3)]  # fmt: skip
            else:  # decimal vertices (0.1 is not a binary fraction): thin triangles
                x0 = Fraction(int(rng.integers(0, 10 * S)), 10)
                y0 = Fraction(int(rng.integers(0, 10 * S)), 10)
                dx, dy = (
                    Fraction(int(rng.integers(1, 60)), 10),
                    Fraction(int(rng.integers(1, 60)), 10),
                )
                e = Fraction(int(rng.choice([-1, 1])), 10)
                t = [(x0, y0), (x0 + dx, y0 + dy), (x0 + 2 * dx + e, y0 + 2 * dy)]
            tris.append([(_exact_text(x), _exact_text(y)) for x, y in t])
    return {"tri": np.array(tris, dtype=object)}


def _exact_text(v: Any) -> str:
    """Exact text of a coordinate: decimal where it terminates, else ``p/q``."""
    q = Fraction(v)
    d = q.denominator
    while d % 2 == 0:
        d //= 2
    while d % 5 == 0:
        d //= 5
    return _decimal_text(q) if d == 1 else f"{q.numerator}/{q.denominator}"


def _coverage_oracle(tri: Sequence[Sequence[float]], w: int, h: int) -> Array:
    """Pixel-by-pixel Fraction edge functions with the top-left tie rule (docs/conventions.md
    §3)."""
    import numpy as np

    P = [(Fraction(x), Fraction(y)) for x, y in tri]  # exact text (decimal or p/q)
    area2 = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[2][0] - P[0][0]) * (P[1][1] - P[0][1])
    mask = np.zeros((h, w), dtype=bool)
    if area2 == 0:
        return mask
    if area2 < 0:
        P[1], P[2] = P[2], P[1]
    xs, ys = [p[0] for p in P], [p[1] for p in P]
    i0, i1 = (
        max(0, math.ceil(min(xs) - Fraction(1, 2))),
        min(w - 1, math.floor(max(xs) - Fraction(1, 2))),
    )  # noqa: E501
    j0, j1 = (
        max(0, math.ceil(min(ys) - Fraction(1, 2))),
        min(h - 1, math.floor(max(ys) - Fraction(1, 2))),
    )  # noqa: E501
    edges = []
    for k in range(3):
        (xa, ya), (xb, yb) = P[k], P[(k + 1) % 3]
        dx, dy = xb - xa, yb - ya
        edges.append((xa, ya, dx, dy, dy < 0 or (dy == 0 and dx > 0)))
    for j in range(j0, j1 + 1):
        py = j + Fraction(1, 2)
        for i in range(i0, i1 + 1):
            px = i + Fraction(1, 2)
            ok = True
            for xa, ya, dx, dy, incl in edges:
                E = dx * (py - ya) - dy * (px - xa)
                if not (E >= 0 if incl else E > 0):
                    ok = False
                    break
            mask[j, i] = ok
    return mask


def _coverage_exact(inp: dict[str, Any]) -> list[Array]:
    S = COVERAGE_SIZE
    return [_coverage_oracle(t, S, S) for t in inp["tri"].tolist()]


def _coverage_robust(inp: dict[str, Any]) -> list[Array]:
    from cgtutor.math import shading

    S = COVERAGE_SIZE
    return [shading.coverage([tuple(p) for p in t], S, S).mask for t in inp["tri"].tolist()]


def _coverage_textbook(inp: dict[str, Any]) -> list[Array]:
    from cgtutor.math import shading

    S = COVERAGE_SIZE
    return [shading.coverage_float([tuple(p) for p in t], S, S).mask for t in inp["tri"].tolist()]


def _coverage_f32_one(tri: Array, w: int, h: int) -> Array:
    import numpy as np

    f = np.float32
    P = [(f(float(Fraction(x))), f(float(Fraction(y)))) for x, y in tri]
    mask = np.zeros((h, w), dtype=bool)
    with np.errstate(all="ignore"):
        area2 = (P[1][0] - P[0][0]) * (P[2][1] - P[0][1]) - (P[2][0] - P[0][0]) * (
            P[1][1] - P[0][1]
        )
        if not area2 or not np.isfinite(area2):
            return mask
        if area2 < 0:
            P[1], P[2] = P[2], P[1]
        px = np.arange(w, dtype=f)[None, :] + f(0.5)
        py = np.arange(h, dtype=f)[:, None] + f(0.5)
        inside = np.ones((h, w), dtype=bool)
        for k in range(3):
            (xa, ya), (xb, yb) = P[k], P[(k + 1) % 3]
            dx, dy = xb - xa, yb - ya
            E = dx * (py - ya) - dy * (px - xa)
            inside &= (E >= 0) if (dy < 0 or (dy == 0 and dx > 0)) else (E > 0)
    return inside


def _coverage_f32(inp: dict[str, Any]) -> list[Array]:
    S = COVERAGE_SIZE
    return [_coverage_f32_one(t, S, S) for t in inp["tri"]]


# ---- answer checking -----------------------------------------------------------------------

ANSWER_PLACES = 2


def _make_answers(family: str, n: int, rng: Any) -> dict[str, Any]:
    import numpy as np

    texts, keys = [], []
    half = Fraction(1, 2 * 10**ANSWER_PLACES)
    for _ in range(n):
        if family == "typical":
            key = Fraction(int(rng.integers(-3000, 3001)), int(rng.choice([7, 8, 16, 1000, 3])))
            base = round(key * 100) / Fraction(100)
            given = base + Fraction(int(rng.choice([-2, -1, 0, 0, 0, 1, 2])), 100)
        else:
            kind = int(rng.integers(0, 3))
            mag = [Fraction(1), Fraction(10**12), Fraction(1, 10**12)][kind]
            if kind == 2:
                key = Fraction(int(rng.integers(-999, 1000)), 10**15)
                given = Fraction(int(rng.choice([-1, 0, 1])), 100)
            else:
                # key on a rounding tie: the answers on both sides are exactly ½·10^−p away
                cents = Fraction(int(rng.integers(-(10**6), 10**6)), 100) + mag
                key = cents + half
                given = cents + Fraction(int(rng.choice([-1, 0, 1, 2])), 100)
        keys.append(key)
        texts.append(_decimal_text(given))
    return {"text": np.array(texts, dtype=object), "key": np.array(keys, dtype=object)}


def _answers_exact(inp: dict[str, Any]) -> list[tuple[bool]]:
    half = Fraction(1, 2 * 10**ANSWER_PLACES)
    return [(abs(Fraction(t) - k) <= half,) for t, k in zip(inp["text"], inp["key"])]


def _answers_robust(inp: dict[str, Any]) -> Array:
    import numpy as np

    from cgtutor import answers

    tol = answers.Tolerance.places(ANSWER_PLACES)
    out = [
        tol.accepts(answers.parse_answer(t, expected_count=1).values[0], k)
        for t, k in zip(inp["text"], inp["key"])
    ]
    return np.array(out, dtype=bool)[:, None]


def _answers_textbook(inp: dict[str, Any], dtype: Any = None) -> Array:
    import numpy as np

    dt = np.float64 if dtype is None else dtype
    g = np.array([float(t) for t in inp["text"]], dtype=dt)
    k = np.array([float(v) for v in inp["key"]], dtype=dt)
    return (np.abs(g - k) <= dt(0.5 * 10.0**-ANSWER_PLACES))[:, None]


def _answers_f32(inp: dict[str, Any]) -> Array:
    import numpy as np

    return _answers_textbook(inp, np.float32)


# ---- the registry ----------------------------------------------------------------------------


class Kernel(Record):
    """One benchmarked computation: how to draw inputs, and each way to compute it."""

    name: str
    title: str
    discrete: bool
    make: Callable[[str, int, Any], dict[str, Any]]
    methods: tuple[tuple[str, str, Callable[[dict[str, Any]], Any]], ...]
    #: fraction of the batch size (per-item Python loops get smaller batches)
    share: float = 1.0


KERNELS: dict[str, Kernel] = {
    k.name: k
    for k in (
        Kernel(
            "diffuse",
            "diffuse term",
            False,
            _make_diffuse,
            (
                ("exact", "Fraction + 40-digit sqrt", _diffuse_exact),
                ("float64-robust", "lighting.normalize + diffuse", _diffuse_robust),
                ("float64-textbook", "np.linalg.norm", _diffuse_textbook),
                ("float32", "np.linalg.norm, float32", _diffuse_f32),
            ),
        ),
        Kernel(
            "specular",
            "specular term (Phong)",
            False,
            _make_specular,
            (
                ("exact", "Fraction + 40-digit sqrt/ln/exp", _specular_exact),
                ("float64-robust", "lighting.normalize + specular", _specular_robust),
                ("float64-textbook", "np.linalg.norm, x**m", _specular_textbook),
                ("float32", "np.linalg.norm, float32", _specular_f32),
            ),
        ),
        Kernel(
            "phong",
            f"full Phong, {PHONG_LIGHTS} lights",
            False,
            _make_phong,
            (
                ("exact", "Fraction + 40-digit sqrt/ln/exp", _phong_exact),
                ("float64-robust", "lighting.phong", _phong_robust),
                ("float64-textbook", "lighting.phong_reference_float", _phong_textbook),
                ("float32", "numpy one-liner, float32", _phong_f32),
            ),
            share=0.5,
        ),
        Kernel(
            "barycentric",
            "barycentric coordinates",
            False,
            _make_barycentric,
            (
                ("exact", "texture.barycentric_exact", _barycentric_exact),
                ("float64-robust", "texture.barycentric (edge form)", _barycentric_robust),
                ("float64-textbook", "texture.barycentric_cramer", _barycentric_textbook),
                ("float32", "edge form, float32", _barycentric_f32),
            ),
        ),
        Kernel(
            "texel",
            "wrap + GL_NEAREST texel",
            True,
            _make_texel,
            (
                ("exact", "texture.nearest_texel_exact (decimal text)", _texel_exact),
                ("float64-robust", "texture.nearest_texel(float(s))", _texel_robust),
                ("float64-textbook", "s − ⌊s⌋ then ⌊s'·w⌋", _texel_textbook),
                ("float32", "⌊s·w⌋ in float32 (GPU)", _texel_f32),
            ),
            share=0.5,
        ),
        Kernel(
            "bilinear",
            "bilinear sampling",
            False,
            _make_bilinear,
            (
                ("exact", "linear_texels_exact + Fractions", _bilinear_exact),
                ("float64-robust", "texture.sample(linear)", _bilinear_robust),
                ("float64-textbook", "u = s·w − ½, index wrap", _bilinear_textbook),
                ("float32", "same, float32", _bilinear_f32),
            ),
            share=0.5,
        ),
        Kernel(
            "mipmap",
            "mip-map pyramid",
            False,
            _make_mipmap,
            (
                ("exact", "mipmap.pyramid (Fractions)", _mipmap_exact),
                ("float64-robust", "mipmap.pyramid_float", _mipmap_robust),
                ("float64-textbook", "sum of 4 slices / 4", _mipmap_textbook),
                ("float32", "same, float32", _mipmap_f32),
                ("uint8-mesa", "mipmap.mesa_u8_pyramid", _mipmap_mesa),
            ),
            share=0.1,
        ),
        Kernel(
            "coverage",
            "pixel coverage",
            True,
            _make_coverage,
            (
                ("exact", "Fraction edge functions per pixel", _coverage_exact),
                ("float64-robust", "shading.coverage (integer)", _coverage_robust),
                ("float64-textbook", "shading.coverage_float", _coverage_textbook),
                ("float32", "float32 edge functions", _coverage_f32),
            ),
            share=0.05,
        ),
        Kernel(
            "answers",
            "answer checking",
            True,
            _make_answers,
            (
                ("exact", "Fraction(text) vs key", _answers_exact),
                ("float64-robust", "answers.parse_answer + Tolerance", _answers_robust),
                ("float64-textbook", "|float(a) − key| ≤ ½·10^−p", _answers_textbook),
                ("float32", "same, float32", _answers_f32),
            ),
            share=0.1,
        ),
    )  # fmt: skip
}


def make_inputs(kernel: str, family: str, n: int, seed: int = SEED) -> dict[str, Any]:
    """Inputs of ``kernel`` for ``family`` (``"typical"`` or ``"stress"``), ``n`` items.

    Example
    -------
    >>> len(make_inputs("answers", "stress", 5)["text"])
    5
    """
    import numpy as np

    rng = np.random.default_rng([seed, FAMILIES.index(family), list(KERNELS).index(kernel)])
    return KERNELS[kernel].make(family, n, rng)


def take(inp: dict[str, Any], idx: Any) -> dict[str, Any]:
    """The items ``idx`` of a batch (shared values are kept)."""
    return {k: (v if k == "shared" else v[idx]) for k, v in inp.items()}


def batch_size(inp: dict[str, Any]) -> int:
    return len(next(v for k, v in inp.items() if k != "shared"))


def reference(kernel: str, inp: dict[str, Any]) -> list[Any]:
    """The exact results of ``kernel`` on ``inp`` (None where the exact path refuses)."""
    return list(KERNELS[kernel].methods[0][2](inp))
