"""The stated error bounds of the default (float64 robust) paths (the named ``*_BOUND``
constants that tests/test_stability.py checks and docs/accuracy.md quotes), and the per-item bound
units and ratios that measure a result against them."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from cgtutor.bench.exact import _ctx, _dec, _dsqrt, _fdot, _fvec

#: float64 unit roundoff ε = 2^−52 (machine epsilon).
EPS64 = 2.0**-52

#: Stated error bounds of the default (float64 robust) paths on the stress families; the
#: measured maxima (`cgtutor bench --json`, docs/accuracy.md) are at least four times smaller.
#: Diffuse: |error| ≤ DIFFUSE_ABS_BOUND · ε · max(r_d ⊙ L_d), componentwise.
DIFFUSE_ABS_BOUND = 32.0
#: Specular (Phong, OpenGL backface rule): |error| ≤ SPECULAR_ABS_BOUND · ε · (1 + m) ·
#: max(r_s ⊙ L_s) (x^m multiplies the error of x by m, docs/conventions.md §8).
SPECULAR_ABS_BOUND = 32.0
#: Full Phong over J lights: |error| ≤ PHONG_ABS_BOUND · ε · Σ_j (max(r_d ⊙ L_d,j) + (1 + m) ·
#: max(r_s ⊙ L_s,j)) + ε·|ambient|.
PHONG_ABS_BOUND = 4.0
#: Barycentric (edge form): max_k |λ_k − λ_k*| ≤ BARYCENTRIC_REL_BOUND · ε · κ · (1 + max|λ*|),
#: κ = (|ab_x·ac_y| + |ab_y·ac_x|) / |A| ≈ 1/sin θ for a sliver of angle θ (docs/conventions.md §4).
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
