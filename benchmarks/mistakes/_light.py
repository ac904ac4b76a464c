"""The Phong model of the lecture, evaluated afresh for the mistake catalogue of the lighting
kinds, with switches for the mistakes students make (plain floats; no code of cgtutor).

    L_j = normalize(l_j − x), N = normalize(n), E = normalize(e − x)
    diffuse_j  = r_d ⊙ L_d,j · max(N·L_j, 0)
    specular_j = r_s ⊙ L_s,j · max(R_j·E, 0)^m,  R_j = 2(N·L_j)N − L_j   (Phong)
               = r_s ⊙ L_s,j · max(N·H_j, 0)^m,  H_j = normalize(L_j + E)  (Blinn-Phong)
    (no highlight where N·L_j ≤ 0, the OpenGL rule); ambient = r_a ⊙ L_a
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

V = tuple[float, float, float]


def num(x: Any) -> float:
    """A parameter's number (an int, or a text like "0.5" or "4/5")."""
    return float(Fraction(str(x)))


def vec(v: Sequence[Any]) -> V:
    return (num(v[0]), num(v[1]), num(v[2]))


def sub(a: V, b: V) -> V:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def add(a: V, b: V) -> V:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def mul(k: float, a: V) -> V:
    return (k * a[0], k * a[1], k * a[2])


def dot(a: V, b: V) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def had(a: V, b: V) -> V:
    return (a[0] * b[0], a[1] * b[1], a[2] * b[2])


def unit(a: V) -> V:
    n = math.sqrt(dot(a, a))
    return a if n == 0 else mul(1 / n, a)


WHITE: V = (1.0, 1.0, 1.0)
ZERO: V = (0.0, 0.0, 0.0)


class Scene:
    def __init__(self, p: Mapping[str, Any]):
        self.x = vec(p["point"])
        self.n = vec(p["normal"])
        self.e = vec(p["observer"]) if "observer" in p else None
        self.lights = [
            (vec(li["position"]), vec(li["color"]), vec(li.get("specular", li["color"])))
            for li in p["lights"]
        ]
        refl = p.get("reflectance", {})
        z = [0, 0, 0]
        self.r_a = vec(refl.get("ambient", z))
        self.r_d = vec(refl.get("diffuse", z))
        self.r_s = vec(refl.get("specular", z))
        self.L_a = vec(p.get("ambient_light", z))
        self.m = num(p.get("shininess", 1))
        self.blinn = p.get("model", "phong") == "blinn-phong"
        self.slides_backface = p.get("backface", "opengl") == "slides"
        light = p.get("light", 1)
        self.asked = list(range(len(self.lights))) if light == "all" else [int(light) - 1]


#: The switches (a student's mistakes); every one off is the lecture's model.
FLAGS = frozenset(
    {
        "L-raw",  # L = l − x, not normalised
        "N-raw",  # N = n, not normalised
        "E-raw",  # E = e − x, not normalised
        "L-reversed",  # L = x − l (from the light to the point)
        "E-reversed",  # E = x − e
        "L-position",  # L = normalize(l): the position taken as the direction
        "E-position",  # E = normalize(e)
        "no-clamp",  # diffuse N·L not clamped at 0
        "NE-diffuse",  # N·E in the diffuse term
        "white-light",  # the light's colour left out (white)
        "no-reflectance",  # the reflectance left out (1)
        "dot-colours",  # r · c as a dot product in every channel
        "R-plus",  # R = 2(N·L)N + L
        "R-glsl",  # R = L − 2(N·L)N (GLSL reflect(L, N))
        "swap-model",  # the other specular model
        "H-raw",  # H = L + E, not normalised
        "no-exponent",  # m = 1
        "exponent-outside",  # (r_s ⊙ L_s · cos)^m
        "exponent-times",  # m · cos instead of cos^m
        "diffuse-colour-in-specular",  # L_d,j where L_s,j belongs
        "NL-in-specular",  # (N·L)^m as the specular cosine
        "round-2",  # cosines rounded to 2 places before going on
        "no-backface-rule",  # a highlight also from a light behind the surface
        "ambient-r_d",  # r_d ⊙ L_a as the ambient term
    }
)


class Terms:
    def __init__(self, ambient: V, diffuse: list[V], specular: list[V]):
        self.ambient = ambient
        self.diffuse = diffuse
        self.specular = specular

    def diffuse_sum(self, js: Sequence[int]) -> V:
        out = ZERO
        for j in js:
            out = add(out, self.diffuse[j])
        return out

    def total(self, js: Sequence[int], *, ambient: bool = True, diffuse: bool = True,
              specular: bool = True) -> V:  # fmt: skip
        out = self.ambient if ambient else ZERO
        for j in js:
            if diffuse:
                out = add(out, self.diffuse[j])
            if specular:
                out = add(out, self.specular[j])
        return out


def terms(p: Mapping[str, Any], *mistakes: str) -> Terms:
    mk = frozenset(mistakes)
    unknown = mk - FLAGS
    if unknown:
        raise ValueError(f"unknown mistakes {sorted(unknown)}")
    sc = Scene(p)
    N = sc.n if "N-raw" in mk else unit(sc.n)
    eye = sc.e if sc.e is not None else add(sc.x, sc.n)
    if "E-position" in mk:
        e_dir = eye
    elif "E-reversed" in mk:
        e_dir = sub(sc.x, eye)
    else:
        e_dir = sub(eye, sc.x)
    E = e_dir if "E-raw" in mk else unit(e_dir)

    def cut(c: float) -> float:
        return round(c, 2) if "round-2" in mk else c

    def colour(r: V, c: V) -> V:
        if "white-light" in mk:
            c = WHITE
        if "no-reflectance" in mk:
            r = WHITE
        if "dot-colours" in mk:
            s = dot(r, c)
            return (s, s, s)
        return had(r, c)

    blinn = sc.blinn != ("swap-model" in mk)
    diffs: list[V] = []
    specs: list[V] = []
    for pos, col, spec_col in sc.lights:
        if "L-position" in mk:
            d = pos
        elif "L-reversed" in mk:
            d = sub(sc.x, pos)
        else:
            d = sub(pos, sc.x)
        L = d if "L-raw" in mk else unit(d)
        nl = cut(dot(N, L))
        kd = cut(dot(N, E)) if "NE-diffuse" in mk else nl
        if "no-clamp" not in mk:
            kd = max(kd, 0.0)
        diffs.append(mul(kd, colour(sc.r_d, col)))
        if "NL-in-specular" in mk:
            cos = nl
        elif blinn:
            H = add(L, E)
            if "H-raw" not in mk:
                H = unit(H)
            cos = cut(dot(N, H))
        else:
            R = sub(mul(2 * nl, N), L)
            if "R-plus" in mk:
                R = add(mul(2 * nl, N), L)
            if "R-glsl" in mk:
                R = mul(-1.0, R)
            cos = cut(dot(R, E))
        m = 1.0 if "no-exponent" in mk else sc.m
        ks = colour(sc.r_s, col if "diffuse-colour-in-specular" in mk else spec_col)
        lit = nl > 0 or "no-backface-rule" in mk or sc.slides_backface
        if cos <= 0 or not lit:
            specs.append(ZERO)
        elif "exponent-outside" in mk:
            specs.append(tuple(max(k * cos, 0.0) ** m for k in ks))  # type: ignore[arg-type]
        elif "exponent-times" in mk:
            specs.append(mul(m * cos, ks))
        else:
            specs.append(mul(cos**m if m else 1.0, ks))
    r_amb = sc.r_d if "ambient-r_d" in mk else sc.r_a
    amb = colour(r_amb, sc.L_a) if ("dot-colours" in mk) else had(r_amb, sc.L_a)
    return Terms(amb, diffs, specs)


def asked(p: Mapping[str, Any]) -> list[int]:
    return Scene(p).asked


def n_lights(p: Mapping[str, Any]) -> int:
    return len(p["lights"])
