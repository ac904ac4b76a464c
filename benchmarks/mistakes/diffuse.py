"""Mistakes in the diffuse term r_d ⊙ L_d,j · max(N·L_j, 0) (kind ``diffuse``).

Sources: teaching experience with the lecture's exercise 1 (the slides' ``diffus``) and the
errors the graphics-education literature reports for the Phong model: vectors left
unnormalised or pointing the wrong way, the clamp forgotten, colours combined like vectors,
the observer put into the diffuse term, intermediate values rounded early.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from benchmarks.mistakes import Model, Values, model
from benchmarks.mistakes._light import asked, n_lights, num, terms

KIND = "diffuse"


def _d(p: Mapping[str, Any], *mistakes: str) -> Values:
    return terms(p, *mistakes).diffuse_sum(asked(p))


@model("L-not-normalised", "L = l − x used without dividing by |l − x|", "light-not-normalized")
def l_raw(p: Mapping[str, Any]) -> Values:
    return _d(p, "L-raw")


@model("N-not-normalised", "n used as N although |n| ≠ 1", "normal-not-normalized")
def n_raw(p: Mapping[str, Any]) -> Values:
    return _d(p, "N-raw")


@model("nothing-normalised", "neither n (|n| ≠ 1) nor l − x normalised: n·(l − x)",
       "nothing-normalized")  # fmt: skip
def both_raw(p: Mapping[str, Any]) -> Values:
    if sum(num(c) ** 2 for c in p["normal"]) == 1:
        return None  # then it is "L not normalised" alone
    return _d(p, "L-raw", "N-raw")


@model("L-reversed", "L from the light to the point (x − l), clamped: the lit side turns dark",
       "vector-reversed")  # fmt: skip
def l_rev(p: Mapping[str, Any]) -> Values:
    return _d(p, "L-reversed")


@model("L-reversed-unclamped", "L = x − l and no max(…, 0): a negative colour",
       "vector-reversed")  # fmt: skip
def l_rev_raw(p: Mapping[str, Any]) -> Values:
    return _d(p, "L-reversed", "no-clamp")


@model("no-clamp", "max(N·L, 0) forgotten: a light behind the surface subtracts", "no-clamp")
def no_clamp(p: Mapping[str, Any]) -> Values:
    return _d(p, "no-clamp")


@model("observer-in-diffuse", "N·E (the observer) used instead of N·L", "observer-in-diffuse")
def n_e(p: Mapping[str, Any]) -> Values:
    return None if "observer" not in p else _d(p, "NE-diffuse")


@model("colours-dot-product", "r_d · L_d as a dot product in every channel, not ⊙",
       "color-not-componentwise")  # fmt: skip
def dot_colours(p: Mapping[str, Any]) -> Values:
    return _d(p, "dot-colours")


@model("light-colour-ignored", "the light's colour left out (as if white)", "light-color-ignored")
def white(p: Mapping[str, Any]) -> Values:
    return _d(p, "white-light")


@model("reflectance-ignored", "r_d left out: L_d · N·L", "reflectance-forgotten")
def no_refl(p: Mapping[str, Any]) -> Values:
    return _d(p, "no-reflectance")


@model("position-as-direction", "L = normalize(l), the light's position as its direction",
       "position-as-direction")  # fmt: skip
def l_pos(p: Mapping[str, Any]) -> Values:
    return _d(p, "L-position")


@model("rounded-early", "N·L rounded to 2 places, then multiplied", "rounded-early")
def rounded(p: Mapping[str, Any]) -> Values:
    return _d(p, "round-2")


@model("only-first-light", "all lights asked, only the first one summed", "only-first-light")
def first(p: Mapping[str, Any]) -> Values:
    if p.get("light") != "all":
        return None
    return terms(p).diffuse[0]


@model("all-lights-summed", "one light asked, every light summed", "all-lights-summed")
def all_summed(p: Mapping[str, Any]) -> Values:
    if p.get("light", 1) == "all" or n_lights(p) < 2:
        return None
    return terms(p).diffuse_sum(range(n_lights(p)))


@model("last-light", "one of several lights asked, the last listed one taken", "wrong-light")
def last_light(p: Mapping[str, Any]) -> Values:
    j = p.get("light", 1)
    if j == "all" or n_lights(p) < 2 or int(j) == n_lights(p):
        return None
    return terms(p).diffuse[-1]


MODELS: list[Model] = [
    l_raw, n_raw, both_raw, l_rev, l_rev_raw, no_clamp, n_e, dot_colours, white, no_refl,
    l_pos, rounded, first, all_summed, last_light,
]  # fmt: skip
