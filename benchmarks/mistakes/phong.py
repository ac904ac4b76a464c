"""Mistakes in the full Phong model r_a ⊙ L_a + Σ_j (diffuse_j + specular_j) (kind ``phong``).

Sources: teaching experience with the lecture's exercise on several coloured lights and the
errors the graphics-education literature reports: a term left out (ambient, diffuse,
specular), the ambient term added per light, only the first light, Phong and Blinn-Phong
swapped, vectors unnormalised, the clamp forgotten, colours combined like vectors, the light's
diffuse colour used for the highlight.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from benchmarks.mistakes import Model, Values, model
from benchmarks.mistakes._light import add, mul, terms

KIND = "phong"


def _all(p: Mapping[str, Any]) -> list[int]:
    return list(range(len(p["lights"])))


def _t(p: Mapping[str, Any], *mistakes: str) -> Values:
    return terms(p, *mistakes).total(_all(p))


def _blinn(p: Mapping[str, Any]) -> bool:
    return p.get("model", "phong") == "blinn-phong"


@model("diffuse-left-out", "ambient + specular only: the diffuse term forgotten (issue 21)",
       "missing-diffuse")  # fmt: skip
def no_diffuse(p: Mapping[str, Any]) -> Values:
    return terms(p).total(_all(p), diffuse=False)


@model("specular-left-out", "ambient + diffuse only", "missing-specular")
def no_spec(p: Mapping[str, Any]) -> Values:
    return terms(p).total(_all(p), specular=False)


@model("ambient-left-out", "the lights' terms only", "missing-ambient")
def no_amb(p: Mapping[str, Any]) -> Values:
    return terms(p).total(_all(p), ambient=False)


@model("ambient-per-light", "r_a ⊙ L_a added once per light", "ambient-per-light")
def amb_each(p: Mapping[str, Any]) -> Values:
    t = terms(p)
    return add(t.total(_all(p)), mul(len(_all(p)) - 1, t.ambient))


@model("only-first-light", "ambient + the first light's terms only", "only-first-light")
def first(p: Mapping[str, Any]) -> Values:
    return terms(p).total([0])


@model("models-swapped", "Blinn-Phong's (N·H)^m where Phong's is asked, or the other way "
       "(issue 21)", "blinn-for-phong", "phong-for-blinn")  # fmt: skip
def swapped(p: Mapping[str, Any]) -> Values:
    return _t(p, "swap-model")


@model("L-not-normalised", "every L_j = l_j − x not normalised", "light-not-normalized")
def l_raw(p: Mapping[str, Any]) -> Values:
    return _t(p, "L-raw")


@model("E-not-normalised", "E = e − x not normalised (issue 21: named 'L not normalised', 17 %)",
       "eye-not-normalized")  # fmt: skip
def e_raw(p: Mapping[str, Any]) -> Values:
    return _t(p, "E-raw")


@model("no-clamp", "max(N·L, 0) forgotten: a light behind subtracts", "no-clamp")
def no_clamp(p: Mapping[str, Any]) -> Values:
    return _t(p, "no-clamp")


@model("colours-dot-product", "every r ⊙ c as a dot product", "color-not-componentwise")
def dot_colours(p: Mapping[str, Any]) -> Values:
    return _t(p, "dot-colours")


@model("light-colour-ignored", "the lights' colours left out (white)", "light-color-ignored")
def white(p: Mapping[str, Any]) -> Values:
    return _t(p, "white-light")


@model("diffuse-colour-for-specular", "L_d,j used for the highlight instead of L_s,j",
       "specular-color-from-diffuse")  # fmt: skip
def ld_for_ls(p: Mapping[str, Any]) -> Values:
    return _t(p, "diffuse-colour-in-specular")


@model("R-plus", "R = 2(N·L)N + L", "reflect-plus")
def r_plus(p: Mapping[str, Any]) -> Values:
    return None if _blinn(p) else _t(p, "R-plus")


@model("no-exponent", "the specular cosines not raised to m", "no-exponent")
def no_exp(p: Mapping[str, Any]) -> Values:
    return _t(p, "no-exponent")


@model("H-not-normalised", "H = L + E not normalised", "halfway-not-normalized")
def h_raw(p: Mapping[str, Any]) -> Values:
    return _t(p, "H-raw") if _blinn(p) else None


@model("position-as-direction", "L_j = normalize(l_j)", "position-as-direction")
def l_pos(p: Mapping[str, Any]) -> Values:
    return _t(p, "L-position")


@model("eye-position-as-direction", "E = normalize(e)", "eye-position-as-direction")
def e_pos(p: Mapping[str, Any]) -> Values:
    return _t(p, "E-position")


@model("ambient-with-r_d", "r_d ⊙ L_a as the ambient term", "ambient-with-diffuse-reflectance")
def amb_rd(p: Mapping[str, Any]) -> Values:
    return _t(p, "ambient-r_d")


@model("rounded-early", "the cosines rounded to 2 places before going on", "rounded-early")
def rounded(p: Mapping[str, Any]) -> Values:
    return _t(p, "round-2")


@model("clamped-to-one", "each channel of the sum cut at 1", "clamped-to-one")
def clamped(p: Mapping[str, Any]) -> Values:
    v = _t(p)
    assert v is not None
    return tuple(min(c, 1.0) for c in v)


MODELS: list[Model] = [
    no_diffuse, no_spec, no_amb, amb_each, first, swapped, l_raw, e_raw, no_clamp, dot_colours,
    white, ld_for_ls, r_plus, no_exp, h_raw, l_pos, e_pos, amb_rd, rounded, clamped,
]  # fmt: skip
