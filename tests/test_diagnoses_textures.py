"""The mistakes students make, named truly (issue 21): the diagnostics benchmark
(benchmarks/diagnose_bench.py) on the texturing and maps kinds, and some of its mistakes worked
out by hand.

The catalogue (benchmarks/mistakes/) computes each mistaken answer with arithmetic of its own;
these tests hold the kinds to the issue's targets on it (at least 80 % true named diagnoses,
at most 1 % false ones), and hold the catalogue's own arithmetic to the kinds' keys (each
catalogue module's ``key`` gives the right answer, so its mistakes start from the same
reading of the exercise). The quick depth runs a few seeds per kind; the full depth the 200
seeds that docs/diagnoses.md reports.
"""

from __future__ import annotations

import importlib
import random
import sys
from pathlib import Path

import pytest

from cgtutor.kinds import get_kind

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from benchmarks import diagnose_bench as bench  # noqa: E402
from benchmarks.mistakes import catalogue  # noqa: E402

#: The texturing and maps kinds, with their catalogue modules.
KINDS = {
    "texture-mapping": "texture_mapping",
    "texcoord": "texcoord",
    "wrap": "wrap",
    "mipmap": "mipmap",
    "lod": "lod",
    "bilinear": "bilinear",
    "trilinear": "trilinear",
    "lightmap": "lightmap",
    "bump": "bump",
    "envmap": "envmap",
    "atlas": "atlas",
}
QUICK_SEEDS = 8
FULL_SEEDS = 200


def _assert_targets(seeds: int) -> None:
    results = bench.run(list(KINDS), seeds)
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
            assert m.true_codes <= set(k.messages) | {"all-zero", "copied-input"}, (name, m)


@pytest.mark.parametrize("name", list(KINDS))
def test_catalogue_arithmetic_gives_the_key(name):
    """The catalogue's own arithmetic (not the kind's) reproduces the kind's answer key."""
    mod = importlib.import_module(f"benchmarks.mistakes.{KINDS[name]}")
    k = get_kind(name)
    for seed in range(QUICK_SEEDS * 3):
        params = k.generate(random.Random(seed))
        mine = mod.key(params)
        if mine is None:  # a multiple-choice variant the catalogue does not model
            continue
        exp = k.expected(params)
        assert len(mine) == len(exp.values), (seed, mine)
        assert all(
            exp.tolerance.accepts_number(a, b) for a, b in zip(mine, exp.values, strict=True)
        ), (seed, exp.text_for(mine), exp.canonical())


# -- by hand ------------------------------------------------------------------------------------


def _code(name: str, params: dict, text: str) -> tuple[str | None, tuple[str, ...]]:
    k = get_kind(name)
    res = k.check(k.validate(params), text, "en")
    return res.code, res.candidates


def test_wrap_index_rounded_or_truncated():
    # w = 4, GL_REPEAT: s·w = 5.2, −0.8, 11.6, −4.4 → ⌊⌋ = 5, −1, 11, −5 → 1 3 3 3 (the key);
    # rounded 5, −1, 12, −4 → 1 3 0 0; cut toward zero 5, 0, 11, −4 → 1 0 3 0; from 1 → 2 4 4 4
    p = {"width": 4, "coords": ["1.3", "-0.2", "2.9", "-1.1"], "modes": ["GL_REPEAT"]}
    assert get_kind("wrap").check(get_kind("wrap").validate(p), "1 3 3 3", "en").correct
    assert _code("wrap", p, "1 3 0 0")[0] == "rounded-not-floored"
    # here −0.2 and −1.1 give the same with the sign of the fraction dropped (0.2·4, 0.1·4):
    # both mistakes are named, the feedback says that the answer cannot tell them apart
    assert _code("wrap", p, "1 0 3 0")[1] == ("negative-mod", "truncated-toward-zero")
    k = get_kind("wrap")
    assert "several" in k.check(k.validate(p), "1 0 3 0", "en").feedback
    assert _code("wrap", p, "2 4 4 4")[0] == "one-based"


def test_lod_with_ln_or_log10_is_named():
    # 256 texels on 64 pixels: ρ = 4, λ = log₂ 4 = 2; ln 4 = 1.39 (NEAREST ⌈1.89⌉ − 1 = 1,
    # LINEAR 1 and 2, w = 0.39); log₁₀ 4 = 0.60 (NEAREST 1, LINEAR 0 and 1, w = 0.60)
    p = {"texture": [256, 256], "quad": [64, 64]}
    k = get_kind("lod")
    assert k.check(k.validate(p), "4, 2, 2, 2, 3, 0", "en").correct
    code, _ = _code("lod", p, "4, 1.39, 1, 1, 2, 0.39")
    assert code == "lambda-ln"
    res = k.check(k.validate(p), "4, 1.39, 1, 1, 2, 0.39", "en")
    assert res.basis[1] == "mistake"  # λ earns nothing
    assert _code("lod", p, "4, 0.60, 1, 0, 1, 0.60")[0] == "lambda-log10"


def test_envmap_face_sign_and_st_without_the_one():
    # N = (0,0,1), E = (2,3,6)/7: R = 12/7·N − E = (−2/7, −3/7, 6/7), face +Z, sc = R_x,
    # tc = −R_y, ma = 6/7: s = ½(−1/3 + 1) = 1/3, t = ½(1/2 + 1) = 3/4. On −Z (the sign
    # wrong): sc = −R_x: s = 2/3; without the + 1: s = −1/6, t = 1/4.
    p = {"normal": [0, 0, 1], "eye": [2, 3, 6]}
    k = get_kind("envmap")
    assert k.check(k.validate(p), "-0.29 -0.43 0.86; +Z; 0.33 0.75", "en").correct
    assert _code("envmap", p, "-0.29 -0.43 0.86; -Z; 0.67 0.75")[0] == "face-sign"
    assert _code("envmap", p, "-0.29 -0.43 0.86; +Z; -0.17 0.25")[0] == "st-no-plus-one"
    assert _code("envmap", p, "-0.29 -0.43 0.86; +Z; 0.67 1.50")[0] == "st-no-half"


def test_bilinear_rows_read_from_the_printed_top():
    # 2×3 texture, rows t = 0 first: (0, 100), (40, 80), (200, 220). (s, t) = (0.5, 0.25):
    # u = 0.5·2 − ½ = ½ → i 0 1, α = ½; v = 0.25·3 − ½ = ¼ → j 0 1, β = ¼.
    # τ = ¾·½(0 + 100) + ¼·½(40 + 80) = 37.5 + 15 = 52.5. Read from the printed top (the
    # table's first line, row 2, taken as row 0): ¾·½(200 + 220) + ¼·½(40 + 80) = 172.5.
    p = {"texture": [[0, 100], [40, 80], [200, 220]], "s": "0.5", "t": "0.25",
         "wrap": "GL_CLAMP_TO_EDGE"}  # fmt: skip
    k = get_kind("bilinear")
    assert k.check(k.validate(p), "0 1; 0 1; 0.50 0.25; 52.50", "en").correct
    code, cands = _code("bilinear", p, "0 1; 0 1; 0.50 0.25; 172.50")
    assert code == "rows-from-top" and cands == ("rows-from-top",)


def test_mipmap_halved_two_texels_and_v_flipped():
    # the slides' channel: level 1 = 158 133 / 113 108, level 2 = 128 (exact averages)
    ch = [[159, 160, 133, 133], [157, 156, 133, 133], [110, 113, 8, 107], [116, 113, 208, 109]]
    p = {"channel": ch}
    k = get_kind("mipmap")
    assert k.check(k.validate(p), "158 133; 113 108; 128", "en").correct
    # ÷2: 316 266 / 226 216, then (316 + 266 + 226 + 216)/2 = 512
    assert _code("mipmap", p, "316 266; 226 216; 512")[0] == "divided-by-2"
    # two texels of each block's top row: 159.5 133 / 111.5 57.5, then (159.5 + 133)/2
    assert _code("mipmap", p, "159.5 133; 111.5 57.5; 146.25")[0] == "two-texels-averaged"
    assert _code("mipmap", p, "113 108; 158 133; 128")[0] == "v-flipped"
