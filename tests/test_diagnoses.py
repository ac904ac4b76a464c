"""The mistakes students make, named truly (issue 21): the diagnostics benchmark
(benchmarks/diagnose_bench.py) on the lighting and shading kinds, and some of its mistakes
worked out by hand.

The benchmark's catalogue (benchmarks/mistakes/) computes each mistaken answer with code of
its own; these tests hold the kinds to the issue's targets on it: at least 80 % of the
mistaken answers get a true named diagnosis, at most 1 % a false one. The quick depth runs a
few seeds per kind; the full depth the 200 seeds that docs/diagnoses.md reports.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from cgtutor.kinds import get_kind

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import diagnose_bench as bench  # noqa: E402
from benchmarks.mistakes import catalogue  # noqa: E402

#: The kinds of this part of issue 21 (texturing and maps have their own catalogues).
KINDS = ("diffuse", "specular", "phong", "shading-count", "mesh-count", "gouraud", "phong-shading")
QUICK_SEEDS = 12
FULL_SEEDS = 200


def _assert_targets(seeds: int) -> None:
    results = bench.run(KINDS, seeds)
    for name, (t, per) in results.items():
        assert t.answers > 0, name
        assert t.pct(t.true) >= bench.TRUE_TARGET, (name, t.row())
        assert t.pct(t.false) <= bench.FALSE_TARGET, (name, t.row())
        assert t.accepted <= t.answers // 100, (name, t.row())  # a mistake is never right
        assert len(per) >= 10, name


def test_targets_on_a_few_seeds():
    _assert_targets(QUICK_SEEDS)


@pytest.mark.full
def test_targets_on_200_seeds():
    _assert_targets(FULL_SEEDS)


def test_catalogue_has_ten_models_a_kind_with_known_codes():
    cat = catalogue()
    for name in KINDS:
        models = cat[name]
        assert len(models) >= 10, name
        k = get_kind(name)
        for m in models:
            assert m.about.strip() and m.true_codes, (name, m.name)
            # every true code is one the kind can name (its messages) or a shared one
            assert m.true_codes <= set(k.messages) | {"all-zero", "copied-input"}, (name, m)


def test_classify():
    class R:
        def __init__(self, code, cands):
            self.code, self.candidates = code, cands

    t = frozenset({"eye-not-normalized"})
    assert bench.classify(R("eye-not-normalized", ("eye-not-normalized",)), t) == "true"
    # several candidates, one true: the feedback says which ones could have given it
    both = ("light-not-normalized", "eye-not-normalized")
    assert bench.classify(R("light-not-normalized", both), t) == "true"
    assert bench.classify(R("light-not-normalized", ("light-not-normalized",)), t) == "false"
    assert bench.classify(R("imprecise", ("imprecise",)), t) == "false"
    for code in (None, "format", "wrong-count"):
        assert bench.classify(R(code, ()), t) == "none"


# -- by hand ------------------------------------------------------------------------------------


def test_eye_not_normalised_names_both_where_the_lengths_agree():
    # light (3,0,4), observer (0,0,5): |l − x| = |e − x| = 5. L = (3,0,4)/5, N·L = 4/5,
    # R = (−3/5, 0, 4/5), E = (0,0,1): R·E = 4/5, key 0.5·(4/5)² = 0.32. E not normalised:
    # R·(0,0,5) = 4, 0.5·16 = 8; L not normalised: R = 8·(0,0,1) − (3,0,4), R·E = 4: 8 too.
    k = get_kind("specular")
    p = k.validate({
        "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [0, 0, 5],
        "lights": [{"position": [3, 0, 4], "color": [1, 1, 1]}],
        "reflectance": {"specular": [0.5, 0.5, 0.5]}, "shininess": 2,
    })  # fmt: skip
    assert k.expected(p).values == pytest.approx((0.32,) * 3)
    res = k.check(p, "8 8 8", "en")
    assert set(res.candidates) == {"light-not-normalized", "eye-not-normalized"}
    assert res.feedback.startswith("This answer is what several mistakes give")
    assert "observer" in res.feedback and res.score == 0


def test_phong_diffuse_left_out_and_eye_not_normalised():
    # tests/test_kind_phong.py's TWO: ambient 0.5·0.2 = 0.1 per channel; diffuse: light 1
    # (red) N·L1 = 4/5 → 0.4, light 2 (green) N·L2 = 1 → 0.5; specular: R1·E = 1 → 0.5 red,
    # R2 = (0,0,1), R2·E = 4/5 → 0.5·16/25 = 0.32 green. Key (1.0, 0.92, 0.1).
    k = get_kind("phong")
    p = k.validate({
        "point": [0, 0, 0], "normal": [0, 0, 1], "observer": [-3, 0, 4],
        "ambient_light": [0.2, 0.2, 0.2],
        "reflectance": {"ambient": [0.5, 0.5, 0.5], "diffuse": [0.5, 0.5, 0.5],
                        "specular": [0.5, 0.5, 0.5]},
        "lights": [{"position": [3, 0, 4], "color": [1, 0, 0]},
                   {"position": [0, 0, 2], "color": [0, 1, 0]}],
        "shininess": 2,
    })  # fmt: skip
    assert k.expected(p).values == pytest.approx((1.0, 0.92, 0.1))
    # without the diffuse term: (1.0 − 0.4, 0.92 − 0.5, 0.1)
    res = k.check(p, "0.6 0.42 0.1", "en")
    assert res.candidates == ("missing-diffuse",) and res.score == 0
    assert res.feedback == k.message("missing-diffuse", "en")
    # E = (−3,0,4) not normalised: R1·E = 5 → 0.5·25 = 12.5, R2·E = 4 → 0.5·16 = 8
    res = k.check(p, "13 8.6 0.1", "en")
    assert res.candidates == ("eye-not-normalized",)
    # Blinn-Phong for Phong: H1 = normalize((3,0,4)/5 + (−3,0,4)/5) = (0,0,1), N·H1 = 1 → 0.5;
    # H2 = normalize((0,0,1) + (−3/5,0,4/5)) = (−1,0,3)/√10, (N·H2)² = 9/10 → 0.45
    res = k.check(p, "1.0 1.05 0.1", "en")
    assert res.candidates == ("blinn-for-phong",)


def test_shading_count_corner_and_ties_give_the_same_count():
    # a = (0,0), b = (4,0), c = (0,4). Centres (i + ½, j + ½) inside: i + j ≤ 2, 6 pixels; the
    # 4 centres with i + j = 3 lie on the right edge b–c (the top-left rule drops them).
    # Corners (i, j): i + j ≤ 3 with the left and bottom edges kept, 10 points; counting every
    # centre on an edge also gives 6 + 4 = 10: both mistakes are named.
    k = get_kind("shading-count")
    p = k.validate({"triangle": [[0, 0], [4, 0], [0, 4]], "viewport": [8, 8]})
    assert k.expected(p).values == (1, 3, 6)
    res = k.check(p, "1 3 10", "en")
    assert set(res.candidates) == {"corner-sampled", "ties-counted-twice"}
    assert "several" in res.feedback
    assert k.check(p, "3 3 6", "en").candidates == ("flat-per-vertex",)
    assert k.check(p, "1 6 6", "en").candidates == ("gouraud-per-pixel",)


def test_mesh_count_sphere_miscounted():
    # UV sphere 16 × 9: T = 2·16·8 = 256, V = 16·8 + 2 = 130; 40 fragments per triangle.
    k = get_kind("mesh-count")
    p = k.validate({"sphere": {"slices": 16, "rings": 9}, "fragments_per_triangle": 40})
    assert k.expected(p).values == (256, 130, 10240)
    assert k.check(p, "256 128 10240", "en").code == "vertices-poles-forgotten"
    assert k.check(p, "256 160 10240", "en").code == "vertices-poles-per-slice"  # 16·10
    assert k.check(p, "144 130 5760", "en").code == "triangles-as-quads"  # 16·9, 40·144
    assert k.check(p, "288 130 11520", "en").code == "triangles-caps-as-quads"  # 2·16·9
    assert k.check(p, "256 130 5200", "en").code == "phong-fragments-per-vertex"  # 40·130


def test_gouraud_pixel_corner():
    # a = (1,1), b = (7,2), c = (3,6): twice the area 6·5 − 2·1 = 28. At the corner (3,3) of
    # the pixel (3,3): λ_a = 12/28, λ_b = 6/28, λ_c = 10/28; with the colours red, green and
    # blue that is the colour itself.
    k = get_kind("gouraud")
    p = k.validate({
        "triangle": [[1, 1], [7, 2], [3, 6]], "pixel": [3, 3],
        "colors": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
    })  # fmt: skip
    res = k.check(p, "0.429 0.214 0.357", "en")
    assert "pixel-corner" in res.candidates and res.score == 0
