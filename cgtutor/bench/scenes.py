"""Scene timings: the work a scene does not need (skipped lights, zero reflectances, mip levels
not asked for, coverage outside the bounding box), and batched full Phong against plain numpy.
"""

from __future__ import annotations

import functools
from typing import Any

from cgtutor.bench.kernels import SEED, _phong_numpy
from cgtutor.bench.timing import _timed_pair, best_time

#: Skip target: skip=True at least this much faster (64 lights, 3/4 facing away).
SKIP_TARGET_RATIO = 3.0
#: Batched target: phong within this factor of the plain-numpy expression.
BATCHED_TARGET_RATIO = 2.0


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
    kw0: dict[str, Any] = dict(kw, r_s=[0.0] * 3)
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
