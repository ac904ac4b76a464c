"""Benchmarks: time per item and error against exact references (issue 5).

For each kernel (lighting, barycentric coordinates, texel selection, bilinear sampling,
mip-map pyramids, pixel coverage, answer checking) and each way of computing it,

- ``exact``: rationals (:class:`~fractions.Fraction`), with square roots, logarithms and
  exponentials to :data:`EXACT_DIGITS` significant digits (:mod:`decimal`) where the result
  is irrational;
- ``float64-robust``: the default path of the math modules;
- ``float64-textbook``: the textbook formula (Gram/Cramer barycentric form, ``np.linalg.norm``,
  float edge functions, float texel selection on decimal input, ...);
- ``float32``: the same formulas with the inputs cast to float32;
- ``uint8-mesa`` (mip-maps only): Mesa's 8-bit box filter model,

on two input families (``typical``: like the exercise generators; ``stress``: slivers, huge and
tiny coordinates, grazing light, high shininess, centres on edges, coordinates on texel
boundaries, 8-bit extremes), the time per item and the error against the exact result.
Exact references are computed on a subsample; float paths are timed on the whole batch, the
exact path on the subsample. Timings use :func:`time.perf_counter`, best of a few repeats;
nothing here passes or fails on time.

It also times what a scene does not need (skipped lights, zero reflectances, mip levels not
asked for, coverage outside the bounding box), the command-line start-up, and full Phong over
a million (point, light) pairs against the shortest numpy expression.

The error bounds the default paths meet on the stress families (checked by
tests/test_stability.py) are the ``*_BOUND`` constants below.

This module imports numpy, sympy and the math modules inside functions only.

Example
-------
>>> report = run_bench(quick=True, kernels=["answers"], items=40, subsample=10,
...                    startup_runs=0, scenes=False)
>>> sorted({r["method"] for r in report["results"]})
['exact', 'float32', 'float64-robust', 'float64-textbook']
"""

from __future__ import annotations

import functools
import math
import random
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from decimal import Context, Decimal
from fractions import Fraction
from typing import Any

from cgtutor.records import Record

# --------------------------------------------------------------------------------------------
# Constants
# --------------------------------------------------------------------------------------------

#: Significant digits of the decimal square roots, logarithms and exponentials of the exact
#: references (the rational parts are exact).
EXACT_DIGITS = 40

#: float64 unit roundoff ε = 2^−52 (machine epsilon).
EPS64 = 2.0**-52

#: Stated error bounds of the default (float64 robust) paths on the stress families; the
#: measured maxima (`cgtutor bench --json`, README "Accuracy") are at least four times smaller.
#: Diffuse: |error| ≤ DIFFUSE_ABS_BOUND · ε · max(r_d ⊙ L_d), componentwise.
DIFFUSE_ABS_BOUND = 32.0
#: Specular (Phong, OpenGL backface rule): |error| ≤ SPECULAR_ABS_BOUND · ε · (1 + m) ·
#: max(r_s ⊙ L_s) (x^m multiplies the error of x by m, REFERENCE.md §7).
SPECULAR_ABS_BOUND = 32.0
#: Full Phong over J lights: |error| ≤ PHONG_ABS_BOUND · ε · Σ_j (max(r_d ⊙ L_d,j) + (1 + m) ·
#: max(r_s ⊙ L_s,j)) + ε·|ambient|.
PHONG_ABS_BOUND = 4.0
#: Barycentric (edge form): max_k |λ_k − λ_k*| ≤ BARYCENTRIC_REL_BOUND · ε · κ · (1 + max|λ*|),
#: κ = (|ab_x·ac_y| + |ab_y·ac_x|) / |A| ≈ 1/sin θ for a sliver of angle θ (REFERENCE.md §4).
BARYCENTRIC_REL_BOUND = 4.0
#: Bilinear sampling: |error| ≤ BILINEAR_ABS_BOUND · ε · (1 + |s|·w + |t|·h) · max|τ|
#: (the weight α = s·w − ½ − ⌊·⌋ carries the rounding of s·w).
BILINEAR_ABS_BOUND = 1.0
#: Mip-map pyramids (float64): |error| ≤ MIPMAP_REL_BOUND · ε · level · max|τ| (8-bit input:
#: exactly 0, every partial sum is an exact binary fraction).
MIPMAP_REL_BOUND = 1.0
#: Discrete outputs (coverage, texel index, answer decision) of the default paths: wrong
#: results allowed on the stress families (against Fractions).
DISCRETE_WRONG_BOUND = 0

#: Names of the bounds (for the report).
BOUNDS: dict[str, float] = {
    "DIFFUSE_ABS_BOUND": DIFFUSE_ABS_BOUND,
    "SPECULAR_ABS_BOUND": SPECULAR_ABS_BOUND,
    "PHONG_ABS_BOUND": PHONG_ABS_BOUND,
    "BARYCENTRIC_REL_BOUND": BARYCENTRIC_REL_BOUND,
    "BILINEAR_ABS_BOUND": BILINEAR_ABS_BOUND,
    "MIPMAP_REL_BOUND": MIPMAP_REL_BOUND,
    "DISCRETE_WRONG_BOUND": DISCRETE_WRONG_BOUND,
    "SPECULAR_SIGN_BAND": 64.0 * EPS64,
}

FAMILIES = ("typical", "stress")
METHODS = ("exact", "float64-robust", "float64-textbook", "float32", "uint8-mesa")

#: Items per batch, exact subsample and repeats: (quick, full).
QUICK_ITEMS, FULL_ITEMS = 4_000, 40_000
QUICK_SUBSAMPLE, FULL_SUBSAMPLE = 150, 600
QUICK_REPEATS, FULL_REPEATS = 3, 5
QUICK_STARTUP_RUNS, FULL_STARTUP_RUNS = 5, 15
#: Start-up target: ``cgtutor check`` within this factor of ``import numpy, click, rich``.
STARTUP_TARGET_RATIO = 1.3
#: Skip target: skip=True at least this much faster (64 lights, 3/4 facing away).
SKIP_TARGET_RATIO = 3.0
#: Batched target: phong within this factor of the plain-numpy expression.
BATCHED_TARGET_RATIO = 2.0

SEED = 20240505

Array = Any  # numpy arrays (numpy is imported lazily)


def _ctx() -> Context:
    return Context(prec=EXACT_DIGITS)


def _dec(q: Fraction) -> Decimal:
    return _ctx().divide(Decimal(q.numerator), Decimal(q.denominator))


def _dsqrt(q: Fraction) -> Decimal:
    return _ctx().sqrt(_dec(q))


def _fr(x: float) -> Fraction:
    return Fraction(float(x))


def _fvec(v: Sequence[float]) -> list[Fraction]:
    return [Fraction(float(c)) for c in v]


def _fdot(a: Sequence[Fraction], b: Sequence[Fraction]) -> Fraction:
    return sum((x * y for x, y in zip(a, b)), Fraction(0))


def best_time(fn: Callable[[], object], repeats: int) -> float:
    """The best (minimum) wall time of ``repeats`` calls of ``fn``, in seconds.

    Example
    -------
    >>> best_time(lambda: sum(range(10)), 3) >= 0.0
    True
    """
    best = math.inf
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


# --------------------------------------------------------------------------------------------
# Kernels: inputs, exact references and the float paths
# --------------------------------------------------------------------------------------------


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


#: References below this magnitude are taken as 0 (far below float64's smallest subnormal;
#: keeps the rationals small).
NEGLIGIBLE = Decimal("1e-400")


def _tidy(d: Decimal) -> Fraction:
    return Fraction(0) if abs(d) < NEGLIGIBLE else Fraction(d)


def _power_dec(x: Decimal, m: float) -> Decimal:
    if x <= 0:
        return Decimal(0)
    if m == 0:
        return Decimal(1)
    c = _ctx()
    p = c.exp(c.multiply(Decimal(m), c.ln(x)))
    return Decimal(0) if p < NEGLIGIBLE else p


def _specular_exact_item(
    x: Any, nv: Any, lv: Any, ev: Any, r: Any, col: Any, m: float
) -> tuple[Fraction, ...]:
    X, Nn, Lp, Ep = _fvec(x), _fvec(nv), _fvec(lv), _fvec(ev)
    d = [a - b for a, b in zip(Lp, X)]
    e = [a - b for a, b in zip(Ep, X)]
    nd = _fdot(Nn, d)
    if nd <= 0:  # OpenGL backface rule (REFERENCE.md §1)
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
    """Textbook coordinate-space wrap, then i = ⌊s'·w⌋ (REFERENCE.md §5 tables), in dtype."""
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
    """Pixel-by-pixel Fraction edge functions with the top-left tie rule (REFERENCE.md §3)."""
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


# --------------------------------------------------------------------------------------------
# Running one method and measuring its error
# --------------------------------------------------------------------------------------------


def _accepted(fn: Callable[[dict[str, Any]], Any], inp: dict[str, Any], idx: Any) -> list[int]:
    """Items of ``idx`` the method accepts (bisection on the batch when it raises)."""
    from cgtutor.errors import CgtutorError

    try:
        fn(take(inp, idx))
        return list(idx)
    except (CgtutorError, ValueError, ArithmeticError):
        if len(idx) == 1:
            return []
        mid = len(idx) // 2
        return _accepted(fn, inp, idx[:mid]) + _accepted(fn, inp, idx[mid:])


def _stats(values: list[float]) -> tuple[float | None, float | None]:
    if not values:
        return None, None
    return max(values), statistics.median(values)


def _errors(kernel: Kernel, out: Any, ref: list[Any], ulp_dtype: Any) -> dict[str, Any]:
    """Error figures of ``out`` (per item) against ``ref`` (exact, None = skip)."""
    import numpy as np

    res: dict[str, Any] = {"compared": 0, "nonfinite": 0}
    if kernel.discrete:
        wrong_items = wrong_el = elements = 0
        for y, r in zip(out, ref):
            if r is None:
                continue
            ya, ra = np.asarray(y).ravel(), np.asarray(r).ravel()
            res["compared"] += 1
            bad = int(np.count_nonzero(ya != ra))
            wrong_items += bad > 0
            wrong_el += bad
            elements += ra.size
        frac = wrong_items / res["compared"] if res["compared"] else None
        res.update(wrong_items=wrong_items, wrong_elements=wrong_el, elements=elements,
                   wrong_fraction=frac)  # fmt: skip
        return res
    abs_e: list[float] = []
    rel_e: list[float] = []
    ulp_e: list[float] = []
    for y, r in zip(out, ref):
        if r is None:
            continue
        res["compared"] += 1
        ya = np.asarray(y, dtype=np.float64).ravel()
        if not np.all(np.isfinite(ya)):
            res["nonfinite"] += 1
            continue
        err = max(
            (abs(Fraction(float(a)) - b) for a, b in zip(ya.tolist(), r)), default=Fraction(0)
        )
        scale = max((abs(b) for b in r), default=Fraction(0))
        e = float(err)
        abs_e.append(e)
        if scale > 0:
            rel_e.append(float(err / scale))
            ulp = float(np.spacing(ulp_dtype(float(scale))))
            ulp_e.append(e / ulp if ulp > 0 else 0.0)
    res["abs_max"], res["abs_median"] = _stats(abs_e)
    res["rel_max"], res["rel_median"] = _stats(rel_e)
    res["ulp_max"], res["ulp_median"] = _stats(ulp_e)
    res["ulp_of"] = np.dtype(ulp_dtype).name
    return res


def _finite_or_none(x: float | None) -> float | None:
    return x if x is None or math.isfinite(x) else None


def bench_kernel(
    name: str, family: str, items: int, subsample: int, repeats: int
) -> list[dict[str, Any]]:
    """Time and error of every method of kernel ``name`` on one input family."""
    import numpy as np

    kernel = KERNELS[name]
    n = max(4, int(items * kernel.share))
    inp = make_inputs(name, family, n)
    n = batch_size(inp)
    sub = np.linspace(0, n - 1, min(n, max(2, subsample))).astype(int)
    sub = np.unique(sub)
    sub_inp = take(inp, sub)
    rows: list[dict[str, Any]] = []
    ref: list[Any] = []
    t_robust = None
    for method, label, fn in kernel.methods:
        row: dict[str, Any] = {"kernel": name, "method": method, "label": label, "family": family}
        if method == "exact":
            ref = list(fn(sub_inp))
            t = best_time(functools.partial(fn, sub_inp), min(repeats, 2))
            row.update(items_timed=len(sub), seconds_per_item=t / len(sub), refused=0,
                       compared=sum(r is not None for r in ref))  # fmt: skip
            row.update(_errors(kernel, ref, ref, np.float64))
            rows.append(row)
            continue
        ok = _accepted(fn, inp, np.arange(n))
        ok_arr = np.asarray(ok, dtype=int)
        timed = take(inp, ok_arr)
        t = best_time(functools.partial(fn, timed), repeats) if ok else math.nan
        ok_set = set(ok)
        sub_ok = np.array([i for i in sub if i in ok_set], dtype=int)
        sub_ref = [r for i, r in zip(sub, ref) if i in ok_set]
        out = list(fn(take(inp, sub_ok))) if len(sub_ok) else []
        dt = np.float32 if method == "float32" else np.float64
        row.update(items_timed=len(ok), seconds_per_item=_finite_or_none(t / max(1, len(ok))),
                   refused=n - len(ok), refused_in_subsample=len(sub) - len(sub_ok))  # fmt: skip
        row.update(_errors(kernel, out, sub_ref, dt))
        if name == "texel":
            # separate decimal-input rounding from the algorithm: exact on the rounded input
            rounded = [
                (_texel_exact_rounded(s, w, m, np.float32 if method == "float32" else float),)
                for s, w, m in zip(sub_inp["s"], sub_inp["w"].tolist(), sub_inp["mode"])
            ]
            keep = [r for i, r in zip(sub, rounded) if i in ok_set]
            row["wrong_items_vs_rounded_input"] = _errors(kernel, out, keep, dt)["wrong_items"]
        if method == "float64-robust":
            t_robust = row["seconds_per_item"]
            if name in KERNEL_BOUND:
                ratios = bound_ratios(name, take(inp, sub_ok), out, sub_ref)
                row["bound_name"] = next(k for k, v in BOUNDS.items() if k.startswith(name.upper()))
                row["bound"] = KERNEL_BOUND[name]
                row["bound_ratio_max"] = _finite_or_none(max(ratios, default=0.0))
        rows.append(row)
    for row in rows:
        t = row["seconds_per_item"]
        row["time_vs_robust"] = t / t_robust if t and t_robust else None
    return rows


def _texel_exact_rounded(s: str, w: int, mode: str, cast: Any) -> int:
    from cgtutor.math import texture

    return texture.nearest_texel_exact(float(cast(float(s))), w, mode)


# --------------------------------------------------------------------------------------------
# Skip what a scene does not need; batched Phong; start-up
# --------------------------------------------------------------------------------------------


def _timed_pair(
    f: Callable[[], object], g: Callable[[], object], repeats: int
) -> tuple[float, float]:
    """Best times of f and g, interleaved so that load changes hit both alike."""
    tf = tg = math.inf
    for _ in range(max(1, repeats)):
        tf = min(tf, best_time(f, 1))
        tg = min(tg, best_time(g, 1))
    return tf, tg


def bench_scenes(quick: bool, repeats: int, scale: float = 1.0) -> dict[str, Any]:
    """Timings of the work a scene does not need (issue 5, "Skip what a scene does not need")."""
    import numpy as np

    from cgtutor.math import lighting, mipmap, shading

    rng = np.random.default_rng(SEED)
    out: dict[str, Any] = {}
    # 64 lights, three quarters below the plane (facing away from every point)
    P = max(64, int((20_000 if quick else 100_000) * scale))
    J, away = 64, 48
    pts = np.c_[rng.uniform(-10, 10, (P, 2)), np.zeros(P)]
    nrm = np.tile([0.0, 0.0, 1.0], (P, 1))
    heights = np.r_[rng.uniform(1, 10, J - away), rng.uniform(-10, -1, away)]
    lights = np.c_[rng.uniform(-20, 20, (J, 2)), heights]
    cols = rng.uniform(0.1, 1, (J, 3))
    eye = [0.0, 0.0, 30.0]
    kw: dict[str, Any] = {"r_a": [0.1] * 3, "r_d": [0.5, 0.6, 0.7], "r_s": [0.3] * 3, "m": 20.0,
                          "ambient_light": [1.0] * 3}  # fmt: skip
    a = lighting.phong(pts, nrm, eye, lights, cols, skip=True, **kw)
    b = lighting.phong(pts, nrm, eye, lights, cols, skip=False, **kw)
    t_skip, t_full = _timed_pair(
        lambda: lighting.phong(pts, nrm, eye, lights, cols, skip=True, **kw),
        lambda: lighting.phong(pts, nrm, eye, lights, cols, skip=False, **kw), repeats)  # fmt: skip
    out["lighting_skip"] = {
        "points": P, "lights": J, "facing_away": away,
        "seconds_skip": t_skip, "seconds_no_skip": t_full, "ratio": t_full / t_skip,
        "target_ratio": SKIP_TARGET_RATIO, "array_equal": bool(np.array_equal(a, b)),
    }  # fmt: skip
    # zero reflectances / zero light colours, every light in front
    front = np.c_[rng.uniform(-20, 20, (J, 2)), rng.uniform(1, 10, J)]
    kw0 = dict(kw, r_s=[0.0] * 3)
    t_rs, t_rs0 = _timed_pair(
        lambda: lighting.phong(pts, nrm, eye, front, cols, **kw),
        lambda: lighting.phong(pts, nrm, eye, front, cols, **kw0), repeats)  # fmt: skip
    dark = np.zeros_like(cols)
    t_lit, t_dark = _timed_pair(
        lambda: lighting.phong(pts, nrm, eye, front, cols, **kw),
        lambda: lighting.phong(pts, nrm, eye, front, dark, **kw), repeats)  # fmt: skip
    t_amb = best_time(lambda: lighting.phong(pts, nrm, eye, front, dark, **kw0), repeats)
    out["zero_terms"] = {
        "points": P, "lights": J,
        "seconds_r_s_nonzero": t_rs, "seconds_r_s_zero": t_rs0, "ratio_r_s": t_rs / t_rs0,
        "seconds_colours_nonzero": t_lit, "seconds_colours_zero": t_dark,
        "ratio_colours": t_lit / t_dark, "seconds_all_zero": t_amb,
    }  # fmt: skip
    # mip-maps: only the levels asked
    big = int(1024 * min(1.0, scale) ** 0.5) or 2
    big = 1 << max(1, big.bit_length() - 1)
    tex = rng.integers(0, 256, (big, big)).astype(float)
    t1, tall = _timed_pair(lambda: mipmap.pyramid_float(tex, max_level=1),
                           lambda: mipmap.pyramid_float(tex), repeats)  # fmt: skip
    ex = 256 if quick else 1024
    ex = min(ex, big)
    lst = tex[:ex, :ex].tolist()
    e1, eall = _timed_pair(lambda: mipmap.pyramid(lst, max_level=1), lambda: mipmap.pyramid(lst),
                           1 if not quick else 1)  # fmt: skip
    out["mipmap_levels"] = {
        "float_size": big, "float_seconds_level1": t1, "float_seconds_all": tall,
        "float_ratio": tall / t1, "exact_size": ex, "exact_seconds_level1": e1,
        "exact_seconds_all": eall, "exact_ratio": eall / e1,
    }  # fmt: skip
    # coverage: only the bounding box
    V = 4096
    small = [(100, 100), (110, 103), (104, 112)]
    large = [(1, 1), (4090, 300), (700, 4095)]
    ts, tl = _timed_pair(lambda: shading.coverage(small, V, V),
                         lambda: shading.coverage(large, V, V), repeats)  # fmt: skip
    fs, fl = _timed_pair(lambda: shading.coverage_float(small, V, V),
                         lambda: shading.coverage_float(large, V, V), repeats)  # fmt: skip
    out["coverage_bbox"] = {
        "viewport": V, "small_pixels": shading.coverage(small, V, V).count,
        "large_pixels": shading.coverage(large, V, V).count,
        "seconds_small": ts, "seconds_large": tl, "ratio": tl / ts,
        "float_seconds_small": fs, "float_seconds_large": fl, "float_ratio": fl / fs,
    }  # fmt: skip
    return out


def bench_batched(quick: bool, repeats: int, scale: float = 1.0) -> dict[str, Any]:
    """Full Phong over a million (point, light) pairs: lighting.phong vs the numpy one-liner."""
    import numpy as np

    from cgtutor.math import lighting

    rng = np.random.default_rng(SEED + 1)
    pairs = max(64, int(1_000_000 * scale))
    shapes = [(pairs, 1), (pairs // 10, 10), (pairs // 64, 64)]
    if quick:
        shapes = shapes[:1] + shapes[2:]
    eye = [0.0, 0.0, 30.0]
    kw: dict[str, Any] = {"r_a": [0.1] * 3, "r_d": [0.5, 0.6, 0.7], "r_s": [0.3] * 3, "m": 20.0,
                          "ambient_light": [1.0] * 3}  # fmt: skip
    ref = getattr(lighting, "phong_reference_float", None)
    runs = []
    for P, J in shapes:
        P = max(1, P)
        pts = np.c_[rng.uniform(-10, 10, (P, 2)), np.zeros(P)]
        nrm = np.c_[rng.uniform(-0.3, 0.3, (P, 2)), np.ones(P)]
        lts = np.c_[rng.uniform(-20, 20, (J, 2)), rng.uniform(1, 10, J)]
        cols = rng.uniform(0, 1, (J, 3))

        def base(pts: Any = pts, nrm: Any = nrm, lts: Any = lts, cols: Any = cols) -> Any:
            if ref is not None:
                return ref(pts, nrm, eye, lts, cols, **kw)
            return _phong_numpy(pts, nrm, eye, lts, cols, **kw)

        t_ph, t_ref = _timed_pair(
            functools.partial(lighting.phong, pts, nrm, eye, lts, cols, **kw), base, repeats
        )
        same = float(np.max(np.abs(lighting.phong(pts, nrm, eye, lts, cols, **kw) - base())))
        runs.append({"points": P, "lights": J, "seconds_phong": t_ph, "seconds_numpy": t_ref,
                     "ratio": t_ph / t_ref, "max_abs_difference": same})  # fmt: skip
    return {"baseline": "lighting.phong_reference_float" if ref else "bench._phong_numpy",
            "target_ratio": BATCHED_TARGET_RATIO, "runs": runs}  # fmt: skip


def _entry() -> list[str]:
    """How a person starts cgtutor: the console script installed beside this interpreter
    (run by this interpreter, so a pyenv shim adds nothing), else ``-m cgtutor``."""
    from pathlib import Path

    script = Path(sys.executable).with_name("cgtutor")
    try:
        is_python_script = script.read_bytes()[:2] == b"#!"
    except OSError:
        is_python_script = False
    return [str(script)] if is_python_script else ["-m", "cgtutor"]


_CLI = _entry()
BARE = "bare import numpy, click, rich"
BARE_CODE = "import numpy, click, rich"
#: The same bare import with one BLAS thread, as cgtutor's one-exercise commands run
#: (:data:`cgtutor.cli.ONE_EXERCISE_COMMANDS`): shows that the ratio is not bought by a slower
#: baseline.
BARE_ONE_THREAD = "bare import, OPENBLAS_NUM_THREADS=1"
STARTUP_OTHER: dict[str, list[str]] = {
    "new mipmap --seed 1": [*_CLI, "new", "mipmap", "--seed", "1"],
    "show slides#mipmap": [*_CLI, "show", "slides#mipmap"],
    "solve slides#mipmap": [*_CLI, "solve", "slides#mipmap"],
}


def startup_commands() -> dict[str, list[str]]:
    """The timed commands: the bare import, ``check`` of every shipped slide exercise with the
    key's own canonical answer (so each exits 0), then ``new``, ``show`` and ``solve``."""
    from cgtutor.kinds import get_kind
    from cgtutor.sheets.refs import shipped_sheet

    cmds: dict[str, list[str]] = {
        BARE: ["-c", BARE_CODE],
        BARE_ONE_THREAD: ["-c", f"import os; os.environ['OPENBLAS_NUM_THREADS']='1'; {BARE_CODE}"],
    }
    for ex in shipped_sheet("slides").exercises:
        answer = get_kind(ex.kind).expected(ex.params).canonical(ex.lang)
        cmds[f"check slides#{ex.id}"] = [*_CLI, "check", f"slides#{ex.id}", answer]
    return {**cmds, **STARTUP_OTHER}


def _startup_env(cache_dir: str) -> dict[str, str]:
    """The environment of the start-up runs: bytecode cached (in ``cache_dir``, so nothing is
    written into the package), as on an installed machine. Without it every run would
    compile cgtutor's modules from source while numpy, click and rich come precompiled."""
    import os

    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = cache_dir
    return env


def _run_once(args: list[str], env: dict[str, str] | None = None) -> tuple[float, int]:
    t0 = time.perf_counter()
    p = subprocess.run(  # noqa: S603
        [sys.executable, *args], capture_output=True, check=False, env=env
    )
    return time.perf_counter() - t0, p.returncode


def _import_times(
    args: list[str], env: dict[str, str] | None = None
) -> dict[str, tuple[float, float]]:
    """module -> (self, cumulative) seconds from ``python -X importtime``."""
    p = subprocess.run([sys.executable, "-X", "importtime", *args], capture_output=True,  # noqa: S603
                       text=True, check=False, env=env)  # fmt: skip
    out: dict[str, tuple[float, float]] = {}
    for line in p.stderr.splitlines():
        if not line.startswith("import time:") or "cumulative" in line:
            continue
        self_us, cum_us, name = line[len("import time:") :].split("|", 2)
        out[name.strip()] = (int(self_us) / 1e6, int(cum_us) / 1e6)
    return out


def import_costs(
    args: list[str], baseline: list[str], top: int = 15, env: dict[str, str] | None = None
) -> dict[str, Any]:
    """What ``args`` imports beyond ``baseline`` (both via ``python -X importtime``, in
    ``env``): the extra modules' self times, grouped (cgtutor modules one by one, others by
    package)."""
    mine, base = _import_times(args, env), _import_times(baseline, env)
    extra: dict[str, float] = {}
    count: dict[str, int] = {}
    for mod, (self_s, _) in mine.items():
        if mod in base:
            continue
        key = mod if mod.startswith("cgtutor") else mod.split(".")[0]
        extra[key] = extra.get(key, 0.0) + self_s
        count[key] = count.get(key, 0) + 1
    rows = sorted(extra.items(), key=lambda kv: -kv[1])
    return {
        "extra_self_seconds_total": sum(extra.values()),
        "baseline_self_seconds_total": sum(s for s, _ in base.values()),
        "extra_modules": [{"module": k, "self_s": v, "modules": count[k]} for k, v in rows[:top]],
    }


def bench_startup(runs: int) -> dict[str, Any]:
    """Start-up of the commands (subprocess, best of ``runs``) against the bare import.

    The target holds when every ``check`` (one per shipped slide exercise) is within
    :data:`STARTUP_TARGET_RATIO` of the bare import and exits 0; when it does not, the
    report says what the slowest ``check`` imports beyond the bare import."""
    import tempfile

    commands = startup_commands()
    checks = [k for k in commands if k.startswith("check ")]
    best = dict.fromkeys(commands, math.inf)
    codes = dict.fromkeys(commands, 0)
    res: dict[str, Any] = {
        "runs": runs,
        "python": sys.executable,
        "commands": {},
        "bytecode": "cached (PYTHONPYCACHEPREFIX, one warm-up run each)",
        "target_ratio": STARTUP_TARGET_RATIO,
    }
    with tempfile.TemporaryDirectory(prefix="cgtutor-pycache-") as cache:
        env = _startup_env(cache)
        for args in commands.values():
            _run_once(args, env)  # warm-up: writes the bytecode cache
        # Interleaved rounds, so that a change of load hits every command alike.
        for _ in range(runs):
            for name, args in commands.items():
                t, codes[name] = _run_once(args, env)
                best[name] = min(best[name], t)
        for name in commands:
            res["commands"][name] = {"seconds": best[name], "exit_code": codes[name],
                                     "ratio_to_bare": best[name] / best[BARE]}  # fmt: skip
        worst = _worst_check(best)
        res["check_worst"] = worst
        res["check_worst_ratio"] = res["commands"][worst]["ratio_to_bare"]
        res["check_meets_target"] = all(
            res["commands"][k]["ratio_to_bare"] <= STARTUP_TARGET_RATIO and codes[k] == 0
            for k in checks
        )
        if not res["check_meets_target"]:
            res["check_imports"] = import_costs(commands[worst], commands[BARE], env=env)
    return res


def _worst_check(seconds: Mapping[str, float]) -> str:
    return max((k for k in seconds if k.startswith("check ")), key=lambda k: seconds[k])


# --------------------------------------------------------------------------------------------
# Everything
# --------------------------------------------------------------------------------------------


def run_bench(
    *,
    quick: bool = False,
    kernels: Sequence[str] | None = None,
    items: int | None = None,
    subsample: int | None = None,
    repeats: int | None = None,
    startup_runs: int | None = None,
    scenes: bool = True,
    progress: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Run the benchmark; every figure in a JSON-serialisable dict.

    Parameters
    ----------
    quick
        Smaller batches and fewer repeats (under 30 s on a 2-core machine).
    kernels
        Names from :data:`KERNELS` (default: all).
    items, subsample, repeats, startup_runs
        Override the batch size, the exact subsample, the timing repeats, the start-up runs
        (0: no start-up measurement).
    scenes
        Also time the scene effects, batched Phong and (if ``startup_runs``) start-up.
    """
    import numpy as np

    names = list(kernels) if kernels else list(KERNELS)
    unknown = [k for k in names if k not in KERNELS]
    if unknown:
        raise ValueError(f"Unknown kernel(s) {', '.join(unknown)}; known: {', '.join(KERNELS)}.")
    n = items or (QUICK_ITEMS if quick else FULL_ITEMS)
    sub = subsample or (QUICK_SUBSAMPLE if quick else FULL_SUBSAMPLE)
    rep = repeats or (QUICK_REPEATS if quick else FULL_REPEATS)
    srun = (
        (QUICK_STARTUP_RUNS if quick else FULL_STARTUP_RUNS)
        if startup_runs is None
        else startup_runs
    )
    say = progress or (lambda s: None)
    t0 = time.perf_counter()
    results = []
    for name in names:
        for fam in FAMILIES:
            say(f"{name} / {fam}")
            results.extend(bench_kernel(name, fam, n, sub, rep))
    report: dict[str, Any] = {
        "meta": {"quick": quick, "items": n, "subsample": sub, "repeats": rep,
                 "python": sys.version.split()[0], "numpy": np.__version__,
                 "exact_digits": EXACT_DIGITS, "timer": "time.perf_counter, best of repeats"},
        "bounds": dict(BOUNDS),
        "results": results,
    }  # fmt: skip
    if scenes:
        scale = min(1.0, n / (QUICK_ITEMS if quick else FULL_ITEMS))
        say("scenes")
        report["scenes"] = bench_scenes(quick, rep, scale)
        say("batched")
        report["batched"] = bench_batched(quick, rep, scale)
    if srun:
        say("start-up")
        report["startup"] = bench_startup(srun)
    report["meta"]["seconds_total"] = time.perf_counter() - t0
    return report


def pareto(points: Sequence[tuple[float, float]]) -> list[bool]:
    """Which (time, error) points no other point beats in both (ties count as not beaten).

    Example
    -------
    >>> pareto([(1, 1), (2, 0), (3, 3), (1, 2)])
    [True, True, False, False]
    """
    flags = []
    for i, (t, e) in enumerate(points):
        beaten = any(
            (t2 <= t and e2 <= e) and (t2 < t or e2 < e)
            for j, (t2, e2) in enumerate(points)
            if j != i
        )
        flags.append(not beaten)
    return flags


def headline_error(row: dict[str, Any]) -> float:
    """The error plotted: wrong fraction (discrete), else max normwise relative error; inf
    when the method returned NaN/inf for some item."""
    if row.get("nonfinite"):
        return math.inf
    if "wrong_fraction" in row:
        return float(row["wrong_fraction"] or 0.0)
    v = row.get("rel_max")
    return float(v) if v is not None else float(row.get("abs_max") or 0.0)


# --------------------------------------------------------------------------------------------
# Error bounds of the default paths (used by tests/test_stability.py)
# --------------------------------------------------------------------------------------------

#: Specular under the OpenGL rule jumps at N·L = 0; where the exact |N·L| is below this
#: band, float64 may land on either side (0 or the full highlight) and both are accepted.
SPECULAR_SIGN_BAND = 64.0 * EPS64


def _maxabs(v: Any) -> float:
    return max((abs(float(c)) for c in v), default=0.0)


def _exact_cos_nl(x: Any, nv: Any, lv: Any) -> float:
    X, Nn, Lp = _fvec(x), _fvec(nv), _fvec(lv)
    d = [a - b for a, b in zip(Lp, X)]
    nd = _fdot(Nn, d)
    if nd == 0:
        return 0.0
    return float(_ctx().divide(_dec(nd), _dsqrt(_fdot(Nn, Nn) * _fdot(d, d))))


def bound_units(kernel: str, inp: dict[str, Any], i: int) -> float:
    """The unit of item ``i``'s stated error bound: the bound is ``<KERNEL>_BOUND`` times this.

    diffuse: ε·max(r⊙L); specular: ε·(1+m)·max(r⊙L); phong: ε·(Σ_j max(r_d⊙L_j) + (1+m)·
    max(r_s⊙L_j)) + ε·|ambient|; barycentric: ε·κ·(1+max|λ*|) without the last factor (the
    caller multiplies); bilinear: ε·(1+|s|w+|t|h)·max|τ|; mipmap: ε·(levels)·max|τ|.
    """
    import numpy as np

    if kernel == "diffuse":
        return EPS64 * _maxabs(inp["r"][i] * inp["col"][i])
    if kernel == "specular":
        return EPS64 * (1 + float(inp["m"][i])) * _maxabs(inp["r"][i] * inp["col"][i])
    if kernel == "phong":
        sh = inp["shared"]
        per = sum(_maxabs(sh["r_d"] * c) + (1 + sh["m"]) * _maxabs(sh["r_s"] * c)
                  for c in sh["cols"])  # fmt: skip
        return EPS64 * (per + _maxabs(sh["r_a"] * sh["L_a"]))
    if kernel == "barycentric":
        a, b, c = (_fvec(inp[k][i]) for k in ("a", "b", "c"))
        ab = [b[0] - a[0], b[1] - a[1]]
        ac = [c[0] - a[0], c[1] - a[1]]
        A = ab[0] * ac[1] - ab[1] * ac[0]
        M = abs(ab[0] * ac[1]) + abs(ab[1] * ac[0])
        return EPS64 * float(M / abs(A))
    if kernel == "bilinear":
        tex = inp["shared"]["tex"]
        H, W = tex.shape
        s, t = abs(float(inp["s"][i])), abs(float(inp["t"][i]))
        return EPS64 * (1 + s * W + t * H) * float(np.max(np.abs(tex)))
    if kernel == "mipmap":
        tex = inp["tex"][i]
        return EPS64 * math.log2(tex.shape[-1]) * float(np.max(np.abs(tex)))
    raise ValueError(f"Kernel {kernel!r} has no continuous error bound.")


KERNEL_BOUND = {
    "diffuse": DIFFUSE_ABS_BOUND,
    "specular": SPECULAR_ABS_BOUND,
    "phong": PHONG_ABS_BOUND,
    "barycentric": BARYCENTRIC_REL_BOUND,
    "bilinear": BILINEAR_ABS_BOUND,
    "mipmap": MIPMAP_REL_BOUND,
}


def bound_ratios(kernel: str, inp: dict[str, Any], out: Any, ref: list[Any]) -> list[float]:
    """Per item: max_k |out_k − ref_k| divided by the bound unit (:func:`bound_units`); the
    stated bound holds when every ratio is at most ``KERNEL_BOUND[kernel]``. Specular items
    inside :data:`SPECULAR_SIGN_BAND` that returned 0 count as 0 (either side of the jump).
    """
    import numpy as np

    ratios = []
    for i, (y, r) in enumerate(zip(out, ref)):
        if r is None:
            continue
        ya = np.asarray(y, dtype=np.float64).ravel()
        if not np.all(np.isfinite(ya)):
            ratios.append(math.inf)
            continue
        err = float(max(abs(Fraction(float(a)) - b) for a, b in zip(ya.tolist(), r)))
        if (kernel == "specular" and not np.any(ya)
                and abs(_exact_cos_nl(inp["x"][i], inp["n"][i], inp["light"][i])) <= SPECULAR_SIGN_BAND):  # fmt: skip # noqa: E501
            err = 0.0
        unit = bound_units(kernel, inp, i)
        if kernel == "barycentric":
            unit *= 1 + max(abs(float(v)) for v in r)
        ratios.append(err / unit if unit > 0 else (0.0 if err == 0 else math.inf))
    return ratios
