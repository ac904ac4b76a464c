"""Conformance of the envmap kind with a real OpenGL driver (Mesa llvmpipe).

The cube face, (s, t) and texel of cgtutor.math.envmap (OpenGL 4.6 §8.13, Table 8.19, Mesa's tie
rule of docs/conventions.md §7) against what Mesa samples from a cube map whose texels encode
their own face and index (GL_NEAREST) or their own centre (GL_LINEAR), and the reflection vector
against GLSL's reflect. Marked ``gl``; without a context the module is skipped, except under
``CI=true``, where that is an error.
"""

from __future__ import annotations

import os
import random
from fractions import Fraction

import numpy as np
import pytest

from cgtutor.gl import envmap as glenv
from cgtutor.gl import render as glrender
from cgtutor.math import envmap as em

pytestmark = pytest.mark.gl

#: Exact s·n (t·n) closer than this to a whole number is left out: Mesa divides in float32.
BOUNDARY_MARGIN = 1e-3
#: Two axes whose magnitudes differ by less than this (relative) count as a tie in float32.
TIE_MARGIN = 1e-4
#: (s, t) read back with GL_LINEAR from a 64-texel face, and R from GLSL: float32 rounding.
ST_TOLERANCE = 2e-5
R_TOLERANCE = 2e-6


@pytest.fixture(scope="module", autouse=True)
def gl_context() -> None:
    ok, why = glrender.gl_available()
    if not ok:
        if os.environ.get("CI") == "true":
            pytest.fail(f"CI=true but the OpenGL conformance tests cannot run: {why}")
        pytest.skip(why)


def _random_directions(seed: int, k: int, n: int) -> list[tuple[Fraction, Fraction, Fraction]]:
    """Integer directions off ties and off texel boundaries of an n×n face."""
    rng = random.Random(seed)
    out: list[tuple[Fraction, Fraction, Fraction]] = []
    while len(out) < k:
        r = (
            Fraction(rng.randint(-40, 40)),
            Fraction(rng.randint(-40, 40)),
            Fraction(rng.randint(-40, 40)),
        )
        mags = sorted((abs(c) for c in r), reverse=True)
        if mags[0] == 0 or mags[0] - mags[1] <= TIE_MARGIN * mags[0]:
            continue
        _, _, _, s, t = em.cube_coords(r)
        if any(abs(x * n - round(x * n)) < BOUNDARY_MARGIN for x in (s, t)):
            continue
        out.append(r)
    return out


def test_hand_worked_direction() -> None:
    """r = (1, −2, −4): |r_z| largest and negative → −Z; sc = −r_x = −1, tc = −r_y = 2, ma = −4;
    s = ½(−1/4 + 1) = 3/8, t = ½(2/4 + 1) = 3/4; on a 10×10 face ⌊3.75⌋ = 3, ⌊7.5⌋ = 7."""
    r = (Fraction(1), Fraction(-2), Fraction(-4))
    assert em.major_axis(r) == -3
    assert em.cube_coords(r)[3:] == (Fraction(3, 8), Fraction(3, 4))
    assert glenv.sample_cube_faces([[1, -2, -4]], 10).tolist() == [[-3, 3, 7]]
    s, t = glenv.sample_cube_st([[1, -2, -4]])[0]
    assert abs(s - 0.375) < ST_TOLERANCE and abs(t - 0.75) < ST_TOLERANCE


@pytest.mark.parametrize("n", [1, 4, 8, 16])
def test_face_and_texel_random_directions(n: int) -> None:
    dirs = _random_directions(n, 400, n)
    got = glenv.sample_cube_faces([[float(c) for c in r] for r in dirs], n)
    bad = []
    for r, (face, i, j) in zip(dirs, got.tolist(), strict=True):
        f = em.major_axis(r)
        _, _, _, s, t = em.cube_coords(r, f)
        key = [f, *em.cube_texel(s, t, n)]
        if key != [face, i, j]:
            bad.append(([str(c) for c in r], key, [face, i, j]))
    assert not bad, bad[:5]


def test_st_random_directions() -> None:
    n = glenv.ST_FACE_SIZE
    dirs = [
        r for r in _random_directions(99, 600, n)
        if all(Fraction(1, 2 * n) <= x <= 1 - Fraction(1, 2 * n) for x in em.cube_coords(r)[3:])
    ]  # fmt: skip
    got = glenv.sample_cube_st([[float(c) for c in r] for r in dirs])
    keys = np.array([[float(x) for x in em.cube_coords(r)[3:]] for r in dirs])
    assert np.max(np.abs(got - keys)) < ST_TOLERANCE
    print(f"envmap (s, t): {len(dirs)} directions, worst {np.max(np.abs(got - keys)):.1e}")


@pytest.mark.parametrize(
    ("direction", "face"),
    [
        ((1, 1, 0), 2),  # |x| = |y| > |z|: y wins (+Y)
        ((-3, -3, 1), -2),  # |x| = |y| > |z|: −Y
        ((2, -1, 2), 3),  # |x| = |z|: z wins (+Z)
        ((1, 5, -5), -3),  # |y| = |z|: z wins (−Z)
        ((1, 1, 1), 3),  # all equal: +Z
        ((-1, -1, -1), -3),  # all equal: −Z
    ],
)
def test_ties_follow_mesa_rule(direction: tuple[int, int, int], face: int) -> None:
    """docs/conventions.md §7: z wins when |z| ≥ max(|x|, |y|); else x only if |x| > |y|."""
    assert em.major_axis([Fraction(c) for c in direction]) == face
    got = glenv.sample_cube_faces([list(map(float, direction))], 4)
    assert int(got[0, 0]) == face


def test_reflect_matches_glsl() -> None:
    rng = random.Random(5)
    bases = ((3, 4, 0), (1, 2, 2), (2, 3, 6), (1, 4, 8), (0, 0, 1))
    ns, es, keys = [], [], []
    for _ in range(300):
        n = [c * rng.choice((1, -1)) for c in rng.sample(rng.choice(bases), 3)]
        e = [c * rng.choice((1, -1)) for c in rng.sample(rng.choice(bases), 3)]
        nu, eu = em.unit([Fraction(c) for c in n]), em.unit([Fraction(c) for c in e])
        ns.append([float(c) for c in nu])
        es.append([float(c) for c in eu])
        keys.append([float(c) for c in em.reflect_unit(nu, eu)])
    got = glenv.reflect_on_gpu(ns, es)
    assert np.max(np.abs(got - np.array(keys))) < R_TOLERANCE
    print(f"envmap R: 300 pairs, worst {np.max(np.abs(got - np.array(keys))):.1e} from GLSL")


def test_generated_exercises_agree_with_mesa() -> None:
    """``cgtutor gl envmap@SEED``: every row of the comparison agrees on generated exercises."""
    from cgtutor.kinds.glcheck import compare
    from cgtutor.sheets.sheet import generate

    for seed in range(40):
        ex = generate("envmap", seed)
        out = compare("envmap", ex.params, "en")
        assert out.rows and out.agree, (seed, ex.params, out.rows)


def test_generated_atlas_exercises_agree_with_mesa() -> None:
    """``cgtutor gl atlas@SEED``: Mesa's GL_NEAREST texel and GL_LINEAR blend on an atlas whose
    texels hold their own index agree with the atlas kind's key (the wrap mode on the atlas)."""
    from cgtutor.kinds.glcheck import compare
    from cgtutor.sheets.sheet import generate

    for seed in range(30):
        ex = generate("atlas", seed)
        out = compare("atlas", ex.params, "en")
        assert len(out.rows) == 4 and out.agree, (seed, ex.params, out.rows)


#: Seeded draws of N and E of any length (integer components −9 … 9: mostly irrational
#: lengths), per wrap mode; the key's face and texel from the exact direction.
ANY_LENGTH_DRAWS = 600


def _any_length_cases(seed: int, k: int, n: int) -> list[tuple[list[int], list[int]]]:
    rng = random.Random(seed)
    out: list[tuple[list[int], list[int]]] = []
    while len(out) < k:
        nn = [rng.randint(-9, 9) for _ in range(3)]
        ee = [rng.randint(-9, 9) for _ in range(3)]
        if not any(nn) or not any(ee) or sum(a * b for a, b in zip(nn, ee, strict=True)) <= 0:
            continue
        d = em.reflect_direction(nn, ee)
        mags = sorted((abs(c) for c in d), reverse=True)
        if 0 < mags[0] - mags[1] <= TIE_MARGIN * mags[0]:
            continue  # a near tie (exact ties are kept: the float R keeps them)
        _, _, _, s, t = em.cube_coords(d)
        if any(abs(x * n - round(x * n)) < BOUNDARY_MARGIN for x in (s, t)):
            continue
        out.append((nn, ee))
    return out


@pytest.mark.parametrize("wrap", ["GL_REPEAT", "GL_MIRRORED_REPEAT", "GL_CLAMP_TO_EDGE",
                                  "GL_CLAMP_TO_BORDER"])  # fmt: skip
def test_any_length_face_and_texel_under_every_wrap_mode(wrap: str) -> None:
    """The envmap key for N, E of any length (face and texel exact from d = |E|·R) against
    what Mesa samples at the float R the kind sends, with the cube map's wrap mode set to
    ``wrap``: Mesa clamps to the edge whatever the mode (docs/conventions.md §7)."""
    from cgtutor.kinds import get_kind

    kind = get_kind("envmap")
    n = 8
    cases = _any_length_cases(len(wrap), ANY_LENGTH_DRAWS, n)
    keys, dirs = [], []
    for nn, ee in cases:
        p = kind.validate({"normal": nn, "eye": ee, "size": n, "wrap": wrap})
        v = kind.expected(p).values
        keys.append([int(v[3]), int(v[6]), int(v[7])])
        dirs.append([float(c) for c in v[:3]])
    got = glenv.sample_cube_faces(dirs, n, wrap).tolist()
    bad = [(c, k, g) for c, k, g in zip(cases, keys, got, strict=True) if k != g]
    print(f"envmap any length, {wrap}: {len(cases) - len(bad)} of {len(cases)} agree")
    assert not bad, bad[:5]


def test_done_when_envmap_irrational() -> None:
    """Issue 25: N = (0, 1, 1), E = (1, 2, 3) (|N| = √2, |E| = √14) through ``cgtutor gl``."""
    from cgtutor.kinds.glcheck import compare

    out = compare("envmap", {"normal": [0, 1, 1], "eye": [1, 2, 3], "map": "cube", "size": 8,
                             "wrap": "GL_REPEAT"}, "en")  # fmt: skip
    assert out.agree, out.rows
