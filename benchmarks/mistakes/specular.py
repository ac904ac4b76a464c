"""Mistakes in the specular term r_s ⊙ L_s · max(R·E, 0)^m, or (N·H)^m (kind ``specular``).

Sources: teaching experience with the lecture's specular exercises and the errors the
graphics-education literature reports: Phong and Blinn-Phong confused, the reflection formula's
sign, GLSL's reflect(I, N) fed with L instead of −L, vectors unnormalised or reversed, the
exponent forgotten or applied to the wrong factor, the light's diffuse colour used for the
highlight.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from benchmarks.mistakes import Model, Values, model
from benchmarks.mistakes._light import Scene, terms

KIND = "specular"


def _s(p: Mapping[str, Any], *mistakes: str) -> Values:
    j = Scene(p).asked[0]
    return terms(p, *mistakes).specular[j]


def _blinn(p: Mapping[str, Any]) -> bool:
    return p.get("model", "phong") == "blinn-phong"


@model("models-swapped", "Blinn-Phong's (N·H)^m where Phong's (R·E)^m is asked, or the other way",
       "blinn-for-phong", "phong-for-blinn")  # fmt: skip
def swapped(p: Mapping[str, Any]) -> Values:
    return _s(p, "swap-model")


@model("R-plus", "R = 2(N·L)N + L", "reflect-plus")
def r_plus(p: Mapping[str, Any]) -> Values:
    return None if _blinn(p) else _s(p, "R-plus")


@model("glsl-reflect", "R = reflect(L, N) = L − 2(N·L)N, the GLSL call fed with L: no highlight",
       "glsl-reflect-sign", "no-highlight")  # fmt: skip
def glsl(p: Mapping[str, Any]) -> Values:
    return None if _blinn(p) else _s(p, "R-glsl")


@model("H-not-normalised", "H = L + E without dividing by |L + E|", "halfway-not-normalized")
def h_raw(p: Mapping[str, Any]) -> Values:
    return _s(p, "H-raw") if _blinn(p) else None


@model("no-exponent", "the cosine not raised to m", "no-exponent")
def no_exp(p: Mapping[str, Any]) -> Values:
    return _s(p, "no-exponent")


@model("exponent-outside", "(r_s ⊙ L_s · cos)^m: the colour raised to m too",
       "exponent-on-colour")  # fmt: skip
def exp_out(p: Mapping[str, Any]) -> Values:
    return _s(p, "exponent-outside")


@model("exponent-as-factor", "m · cos instead of cos^m", "exponent-as-factor")
def exp_times(p: Mapping[str, Any]) -> Values:
    return _s(p, "exponent-times")


@model("L-not-normalised", "L = l − x not normalised", "light-not-normalized")
def l_raw(p: Mapping[str, Any]) -> Values:
    return _s(p, "L-raw")


@model("E-not-normalised", "E = e − x not normalised (issue 21: named 'L not normalised')",
       "eye-not-normalized")  # fmt: skip
def e_raw(p: Mapping[str, Any]) -> Values:
    return _s(p, "E-raw")


@model("L-reversed", "L = x − l: the highlight vanishes (Phong) or moves (Blinn-Phong)",
       "vector-reversed")  # fmt: skip
def l_rev(p: Mapping[str, Any]) -> Values:
    return _s(p, "L-reversed", "no-backface-rule")


@model("E-reversed", "E = x − e, from the observer to the point", "eye-reversed")
def e_rev(p: Mapping[str, Any]) -> Values:
    return _s(p, "E-reversed")


@model("light-colour-ignored", "L_s left out (as if white)", "light-color-ignored")
def white(p: Mapping[str, Any]) -> Values:
    return _s(p, "white-light")


@model("diffuse-colour-for-specular", "the light's diffuse colour L_d used instead of L_s",
       "specular-color-from-diffuse")  # fmt: skip
def ld_for_ls(p: Mapping[str, Any]) -> Values:
    return _s(p, "diffuse-colour-in-specular")


@model("reflectance-ignored", "r_s left out", "reflectance-forgotten")
def no_refl(p: Mapping[str, Any]) -> Values:
    return _s(p, "no-reflectance")


@model("position-as-direction", "L = normalize(l)", "position-as-direction")
def l_pos(p: Mapping[str, Any]) -> Values:
    return _s(p, "L-position")


@model("eye-position-as-direction", "E = normalize(e)", "eye-position-as-direction")
def e_pos(p: Mapping[str, Any]) -> Values:
    return _s(p, "E-position")


@model("NL-for-specular", "the diffuse cosine N·L raised to m as the highlight",
       "diffuse-cosine-in-specular")  # fmt: skip
def nl_spec(p: Mapping[str, Any]) -> Values:
    return _s(p, "NL-in-specular")


@model("rounded-early", "the cosines rounded to 2 places before going on", "rounded-early")
def rounded(p: Mapping[str, Any]) -> Values:
    return _s(p, "round-2")


MODELS: list[Model] = [
    swapped, r_plus, glsl, h_raw, no_exp, exp_out, exp_times, l_raw, e_raw, l_rev, e_rev, white,
    ld_for_ls, no_refl, l_pos, e_pos, nl_spec, rounded,
]  # fmt: skip
