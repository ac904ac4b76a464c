"""The lighting kinds' answer key (:func:`key_terms`, through
:func:`cgtutor.math.lighting.phong_terms`), the mistaken evaluator (:func:`mistaken_terms`),
and which mistakes and null answers grading can tell apart.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any, ClassVar

from cgtutor.answers import Tolerance, fraction_text
from cgtutor.kinds.base import (
    COPIED_INPUT,
    Expected,
    Kind,
    Misconception,
    Number,
    variant_cache,
)
from cgtutor.kinds.kit import more_mistakes, separated_mistakes
from cgtutor.kinds.kit import well_separated as kb_well_separated
from cgtutor.math import lighting
from cgtutor.math.lighting import Backface, SpecularModel
from cgtutor.math.rational import rational_sqrt
from cgtutor.records import Record

if TYPE_CHECKING:  # pragma: no cover
    pass
from cgtutor.kinds.lighting._codes import (
    AMBIENT_WITH_DIFFUSE_REFLECTANCE,
    BLINN_FOR_PHONG,
    CACHE_SIZE,
    CHANNELS,
    COLOR_NOT_COMPONENTWISE,
    DIFFUSE_COSINE_IN_SPECULAR,
    EARLY_PLACES,
    EXPONENT_AS_FACTOR,
    EXPONENT_ON_COLOR,
    EYE_NOT_NORMALIZED,
    EYE_POSITION_AS_DIRECTION,
    EYE_REVERSED,
    GLSL_REFLECT_SIGN,
    HALFWAY_NOT_NORMALIZED,
    LIGHT_COLOR_IGNORED,
    LIGHT_NOT_NORMALIZED,
    MAX_MISCONCEPTION_MAGNITUDE,
    NO_CLAMP,
    NO_EXPONENT,
    NORMAL_NOT_NORMALIZED,
    OBSERVER_IN_DIFFUSE,
    PHONG_FOR_BLINN,
    POSITION_AS_DIRECTION,
    REFLECT_PLUS,
    REFLECTANCE_FORGOTTEN,
    ROUNDED_EARLY,
    SEPARATION_FACTOR,
    SPECULAR_COLOR_FROM_DIFFUSE,
    VECTOR_REVERSED,
    FVec,
    Vec,
)
from cgtutor.kinds.lighting._generate import (
    frac_dot,
)
from cgtutor.kinds.lighting._scene import (
    ZERO,
    Scene,
    SceneFields,
    _vec3,
    validate_scene,
)

# --------------------------------------------------------------------------------------------
# The key (lighting.phong_terms) and the mistaken evaluator
# --------------------------------------------------------------------------------------------


def _f(v: Sequence[Fraction]) -> list[float]:
    return [float(c) for c in v]


def _eye(sc: Scene) -> Vec:
    """The observer, or (for a diffuse-only exercise without one) a stand-in above the point:
    only the specular term uses it, and it is zero there."""
    if sc.observer is not None:
        return sc.observer
    return _vec3([p + n for p, n in zip(sc.point, sc.normal, strict=True)])


class Terms(Record):
    """The model's terms at the point: ambient, and diffuse and specular per light."""

    ambient: FVec
    diffuse: tuple[FVec, ...]
    specular: tuple[FVec, ...]


@variant_cache(CACHE_SIZE)
def key_terms(sc: Scene) -> Terms:
    """The answer key's terms: :func:`cgtutor.math.lighting.phong_terms` (float64, robust)."""
    t = lighting.phong_terms(
        _f(sc.point),
        _f(sc.normal),
        _f(_eye(sc)),
        [_f(x.position) for x in sc.lights],
        [_f(x.color) for x in sc.lights],
        r_a=_f(sc.r_a),
        r_d=_f(sc.r_d),
        r_s=_f(sc.r_s),
        m=float(sc.shininess),
        ambient_light=_f(sc.ambient_light),
        light_specular=[_f(x.L_s) for x in sc.lights],
        model=sc.model,
        backface=sc.backface,
    )

    def tri(a: Any) -> FVec:
        return (float(a[0]), float(a[1]), float(a[2]))

    return Terms(
        tri(t.ambient),
        tuple(tri(d) for d in t.diffuse),
        tuple(tri(s) for s in t.specular),
    )


def _sub(a: Sequence[float], b: Sequence[float]) -> FVec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _add(a: Sequence[float], b: Sequence[float]) -> FVec:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _scale(k: float, a: Sequence[float]) -> FVec:
    return (k * a[0], k * a[1], k * a[2])


def _dot(a: Sequence[float], b: Sequence[float]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _unit(a: Sequence[float]) -> FVec:
    n = math.hypot(a[0], a[1], a[2])
    if n == 0.0:
        return (0.0, 0.0, 0.0)
    return (a[0] / n, a[1] / n, a[2] / n)


def _power(x: float, m: float) -> float:
    """max(0, x)^m with the condition x > 0 deciding for m = 0 (docs/conventions.md §8)."""
    if x <= 0.0:
        return 0.0
    if m == 0.0:
        return 1.0
    try:
        return x**m
    except OverflowError:
        return math.inf


class _Floats(Record):
    """A scene's inputs as floats, converted once per scene (every mistaken evaluation of a
    scene reads them): the point, the normal, the eye, the reflectances, the ambient light,
    and per light its position, colour and specular colour."""

    point: FVec
    normal: FVec
    eye: FVec
    r_a: FVec
    r_d: FVec
    r_s: FVec
    ambient_light: FVec
    lights: tuple[tuple[FVec, FVec, FVec], ...]


def _f3(v: Sequence[Fraction]) -> FVec:
    return (float(v[0]), float(v[1]), float(v[2]))


@variant_cache(CACHE_SIZE)
def _floats(sc: Scene) -> _Floats:
    return _Floats(
        _f3(sc.point),
        _f3(sc.normal),
        _f3(_eye(sc)),
        _f3(sc.r_a),
        _f3(sc.r_d),
        _f3(sc.r_s),
        _f3(sc.ambient_light),
        tuple((_f3(x.position), _f3(x.color), _f3(x.L_s)) for x in sc.lights),
    )


def mistaken_terms(sc: Scene, mistakes: Iterable[str] = ()) -> Terms:
    """See :func:`_mistaken_terms` (cached on the frozen scene and the set of mistakes)."""
    return _mistaken_terms(sc, frozenset(mistakes))


@variant_cache(CACHE_SIZE)
def _mistaken_terms(sc: Scene, mk: frozenset[str]) -> Terms:
    """The model's terms in plain floats, making the named mistakes (misconception codes).

    Mistakes that change the terms: ``light-not-normalized`` (L = l − x), ``normal-not-
    normalized`` (N = n), ``observer-in-diffuse`` (N·E in the diffuse term), ``vector-
    reversed`` (L from the light to the point), ``no-clamp`` (diffuse N·L not clamped at 0),
    ``color-not-componentwise`` (r·c as a scalar in every channel), ``reflect-plus`` (R =
    2(N·L)N + L), ``blinn-for-phong`` / ``phong-for-blinn`` (the other model),
    ``no-exponent`` (m = 1), ``halfway-not-normalized`` (H = L + E). The back-face
    convention of the scene is kept, decided by the (mistaken) N·L. Without mistakes this is
    the model of docs/conventions.md §1 (the tests hold it against :func:`key_terms`).
    """
    fs = _floats(sc)
    x = fs.point
    n = fs.normal
    N = n if NORMAL_NOT_NORMALIZED in mk else _unit(n)
    eye = fs.eye
    e_dir = eye if EYE_POSITION_AS_DIRECTION in mk else _sub(eye, x)
    if EYE_REVERSED in mk:
        e_dir = _scale(-1.0, e_dir)
    E = e_dir if EYE_NOT_NORMALIZED in mk else _unit(e_dir)
    early = ROUNDED_EARLY in mk

    def cut(c: float) -> float:
        return round(c, EARLY_PLACES) if early else c

    model = sc.model
    if BLINN_FOR_PHONG in mk or PHONG_FOR_BLINN in mk:
        model = SpecularModel.BLINN if model is SpecularModel.PHONG else SpecularModel.PHONG
    m = 1.0 if NO_EXPONENT in mk else float(sc.shininess)

    def color(rf: FVec, cf: FVec) -> FVec:
        if LIGHT_COLOR_IGNORED in mk:
            cf = (1.0, 1.0, 1.0)
        if REFLECTANCE_FORGOTTEN in mk:
            rf = (1.0, 1.0, 1.0)
        if COLOR_NOT_COMPONENTWISE in mk:
            s = _dot(rf, cf)
            return (s, s, s)
        return (rf[0] * cf[0], rf[1] * cf[1], rf[2] * cf[2])

    diffs: list[FVec] = []
    specs: list[FVec] = []
    for position, light_color, light_specular in fs.lights:
        d = position if POSITION_AS_DIRECTION in mk else _sub(position, x)
        if VECTOR_REVERSED in mk:
            d = _scale(-1.0, d)
        L = d if LIGHT_NOT_NORMALIZED in mk else _unit(d)
        n_dot_l = cut(_dot(N, L))
        k_d = cut(_dot(N, E)) if OBSERVER_IN_DIFFUSE in mk else n_dot_l
        if NO_CLAMP not in mk:
            k_d = max(k_d, 0.0)
        diffs.append(_scale(k_d, color(fs.r_d, light_color)))
        if DIFFUSE_COSINE_IN_SPECULAR in mk:
            cosine = n_dot_l
        elif model is SpecularModel.PHONG:
            two = _scale(2.0 * n_dot_l, N)
            R = _add(two, L) if REFLECT_PLUS in mk else _sub(two, L)
            if GLSL_REFLECT_SIGN in mk:
                R = _scale(-1.0, R)  # reflect(L, N) = L − 2(N·L)N = −R
            cosine = cut(_dot(R, E))
        else:
            H = _add(L, E)
            if HALFWAY_NOT_NORMALIZED not in mk:
                H = _unit(H)
            cosine = cut(_dot(N, H))
        s = _power(cosine, m)
        if sc.backface is Backface.OPENGL and n_dot_l <= 0.0:
            s = 0.0
        ks = color(fs.r_s, light_color if SPECULAR_COLOR_FROM_DIFFUSE in mk else light_specular)
        if s == 0.0:
            specs.append((0.0, 0.0, 0.0))
        elif EXPONENT_AS_FACTOR in mk:
            specs.append(_scale(m * cosine, ks))
        elif EXPONENT_ON_COLOR in mk:
            specs.append((_power(ks[0] * cosine, m), _power(ks[1] * cosine, m),
                          _power(ks[2] * cosine, m)))  # fmt: skip
        else:
            specs.append(_scale(s, ks))
    r_amb = fs.r_d if AMBIENT_WITH_DIFFUSE_REFLECTANCE in mk else fs.r_a
    l_a = fs.ambient_light
    amb = (r_amb[0] * l_a[0], r_amb[1] * l_a[1], r_amb[2] * l_a[2])
    if COLOR_NOT_COMPONENTWISE in mk:
        amb = color(r_amb, l_a)
    return Terms(amb, tuple(diffs), tuple(specs))


def facing(sc: Scene) -> list[bool]:
    """N·(l_j − x) > 0 for each light, exactly (Fractions)."""
    out = []
    for light in sc.lights:
        d = [a - b for a, b in zip(light.position, sc.point, strict=True)]
        out.append(sum((a * b for a, b in zip(sc.normal, d, strict=True)), Fraction(0)) > 0)
    return out


def conventions_differ(sc: Scene) -> list[bool]:
    """Per light: whether OpenGL's and the slides' back-face conventions give different
    highlights (:func:`cgtutor.math.lighting.backface_conventions_differ`)."""
    if sc.observer is None:
        return [False] * len(sc.lights)
    res = lighting.backface_conventions_differ(
        _f(sc.point),
        _f(sc.normal),
        _f(sc.observer),
        [_f(x.position) for x in sc.lights],
        model=sc.model,
    )
    return [bool(v) for v in res]


def expected_rgb(values: Sequence[float], tol: Tolerance) -> Expected:
    return Expected(values=tuple(float(v) for v in values), labels=CHANNELS, tolerance=tol)


def _coincide(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    """All components within SEPARATION_FACTOR half-widths (floats suffice for a margin)."""
    for x, y in zip(a, b, strict=True):
        fx, fy = float(x), float(y)
        band = tol.float_band(fy) * SEPARATION_FACTOR
        band += lighting.EPS * 64 * max(abs(fx), abs(fy))
        if abs(fx - fy) > band:
            return False
    return True


def _finite(vals: Sequence[Number]) -> tuple[float, ...] | None:
    """The values as floats, or None when one is not finite or exceeds
    :data:`MAX_MISCONCEPTION_MAGNITUDE`."""
    v = tuple(float(c) for c in vals)
    if not all(math.isfinite(c) and abs(c) <= MAX_MISCONCEPTION_MAGNITUDE for c in v):
        return None
    return v


def separated_misconceptions(
    exp: Expected, candidates: Iterable[tuple[str, Sequence[float]]]
) -> list[Misconception]:
    """The candidates whose answers differ from the key and from every earlier kept one of
    the same code by more than :data:`SEPARATION_FACTOR` tolerance half-widths in some
    component (:func:`~cgtutor.kinds.base.separated_mistakes`); values that are not finite or
    exceed :data:`MAX_MISCONCEPTION_MAGNITUDE` are dropped too."""
    return separated_mistakes(exp, candidates, _coincide, read=_finite)


def _float_round(x: Number, places: int) -> Fraction:
    return Fraction(round(float(x), places))


def more_misconceptions(
    exp: Expected,
    kept: Sequence[Misconception],
    candidates: Iterable[tuple[str, Sequence[float]]],
) -> list[Misconception]:
    """Named mistakes beyond the generators' well-separated ones (issue 21,
    :func:`~cgtutor.kinds.base.more_mistakes`), as floats."""
    return more_mistakes(exp, kept, candidates, read=_finite, rounded=_float_round)


def well_separated(
    exp: Expected, wrong: Sequence[Misconception], nulls: Sequence[Misconception]
) -> bool:
    """For generators: :func:`~cgtutor.kinds.base.well_separated` with
    :data:`SEPARATION_FACTOR` half-widths."""
    return kb_well_separated(exp, wrong, nulls, _coincide)


def scene_vectors(sc: Scene) -> list[Vec]:
    """Every vector of three numbers the statement shows (what an answer could copy)."""
    out: list[Vec] = [sc.point, sc.normal]
    if sc.observer is not None:
        out.append(sc.observer)
    for light in sc.lights:
        out += [light.position, light.color]
        if light.specular_color is not None:
            out.append(light.specular_color)
    out += [v for v in (sc.r_a, sc.r_d, sc.r_s, sc.ambient_light) if v != ZERO]
    return out


def copied_inputs(sc: Scene) -> list[Misconception]:
    """The null answers of a lighting kind besides all zeros: each input vector copied."""
    seen: set[Vec] = set()
    out = []
    for v in scene_vectors(sc):
        if v not in seen and v != ZERO:
            seen.add(v)
            out.append(Misconception(COPIED_INPUT, tuple(v)))
    return out


#: The longest exact form (characters of ``p/q``) of a channel of a generated specular or
#: phong answer: the slides' answers are short (√2/2, 1/4), so are generated ones.
MAX_GENERATED_EXACT = 24


def _runit(v: Sequence[Fraction]) -> tuple[Fraction, ...] | None:
    n = rational_sqrt(frac_dot(v, v))
    if not n:
        return None
    return tuple(c / n for c in v)


def rational_answer(
    sc: Scene, *, specular: bool, ambient: bool, lights: Sequence[int] | None = None
) -> list[Fraction] | None:
    """The exact answer as fractions when every direction has a rational length (the
    diffuse and, with ``specular``, the specular terms of ``lights`` (default: the asked
    lights); with ``ambient``
    the ambient term too), else None. No sympy: generators use it to keep exact answers
    short (:data:`MAX_GENERATED_EXACT`)."""
    N = _runit(sc.normal)
    if N is None:
        return None
    x = sc.point
    E = None
    if specular:
        if sc.observer is None or sc.shininess.denominator != 1:
            return None
        E = _runit([a - b for a, b in zip(sc.observer, x, strict=True)])
        if E is None:
            return None
    m = int(sc.shininess)
    acc = [sc.r_a[c] * sc.ambient_light[c] if ambient else Fraction(0) for c in range(3)]
    for j in sc.asked_lights if lights is None else lights:
        light = sc.lights[j]
        L = _runit([a - b for a, b in zip(light.position, x, strict=True)])
        if L is None:
            return None
        nl = frac_dot(N, L)
        for c in range(3):
            acc[c] += sc.r_d[c] * light.color[c] * max(nl, Fraction(0))
        if not specular or E is None:
            continue
        if sc.model is SpecularModel.PHONG:
            R = [2 * nl * n - lc for n, lc in zip(N, L, strict=True)]
            cos = frac_dot(R, E)
        else:
            H = _runit([a + b for a, b in zip(L, E, strict=True)])
            if H is None:
                return None
            cos = frac_dot(N, H)
        spec = Fraction(0) if cos <= 0 or (sc.backface is Backface.OPENGL and nl <= 0) else cos**m
        for c in range(3):
            acc[c] += sc.r_s[c] * light.L_s[c] * spec
    return acc


def exact_short(values: Sequence[Fraction] | None) -> bool:
    """Every channel's exact form ``p/q`` has at most :data:`MAX_GENERATED_EXACT` characters."""
    return values is not None and all(len(fraction_text(v)) <= MAX_GENERATED_EXACT for v in values)


def cosine_is_one(sc: Scene) -> bool:
    """Some light lies exactly along the normal (N·L = 1): then r_d ⊙ L_d is the answer and
    the normalisation is never exercised."""
    for light in sc.lights:
        d = [a - b for a, b in zip(light.position, sc.point, strict=True)]
        nd = frac_dot(sc.normal, d)
        if nd > 0 and nd * nd == frac_dot(sc.normal, sc.normal) * frac_dot(d, d):
            return True
    return False


def behind(sc: Scene) -> list[bool]:
    """Per light: N·(l − x) < 0, the light is behind the surface."""
    out = []
    for light in sc.lights:
        d = [a - b for a, b in zip(light.position, sc.point, strict=True)]
        out.append(frac_dot(sc.normal, d) < 0)
    return out


def summed(terms: Sequence[FVec], lights: Sequence[int]) -> FVec:
    """Σ of the terms of the given lights (0-based), per channel."""
    acc = [0.0, 0.0, 0.0]
    for j in lights:
        for c in range(3):
            acc[c] += terms[j][c]
    return (acc[0], acc[1], acc[2])


def clamped_to_one(v: Sequence[float]) -> FVec:
    return (min(v[0], 1.0), min(v[1], 1.0), min(v[2], 1.0))


def total(t: Terms, lights: Sequence[int] | None = None) -> FVec:
    """ambient + Σ_j (diffuse_j + specular_j) over the given light indices (0-based)."""
    idx = range(len(t.diffuse)) if lights is None else lights
    acc = list(t.ambient)
    for j in idx:
        for c in range(3):
            acc[c] += t.diffuse[j][c] + t.specular[j][c]
    return (acc[0], acc[1], acc[2])


class SceneKind(Kind):
    """The duties the lighting kinds share: the sheet's table validated by the kind's
    :attr:`FIELDS`; the key from :meth:`_key`; the well-separated named mistakes (the
    generator judges its variants by them) from :meth:`_cands`, and beyond them the mistakes
    of :meth:`_more`, which may coincide with one of them (tests/test_kinds_meta.py)."""

    FIELDS: ClassVar[SceneFields]

    def validate(self, params: Mapping[str, Any], *, exercise: str | None = None) -> dict[str, Any]:
        return validate_scene(params, self.FIELDS, exercise=exercise)

    def _key(self, params: Mapping[str, Any]) -> Expected:
        raise NotImplementedError

    def _cands(self, params: Mapping[str, Any]) -> list[tuple[str, FVec]]:
        raise NotImplementedError

    def _more(self, params: Mapping[str, Any]) -> list[tuple[str, FVec]]:
        raise NotImplementedError

    def compute(self, params: Mapping[str, Any]) -> tuple[Expected, tuple[Misconception, ...]]:
        exp = self._key(params)
        kept = self._mistakes(params)
        more = [*self._cands(params), *self._more(params)]  # the first near the key too
        return exp, (*kept, *more_misconceptions(exp, kept, more))

    def compute_key(self, params: Mapping[str, Any]) -> Expected:
        return self._key(params)

    def _mistakes(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The well-separated named mistakes (the generator judges its variants by them)."""
        return separated_misconceptions(self._key(params), self._cands(params))

    def kept_apart(self, params: Mapping[str, Any]) -> list[Misconception]:
        """The named mistakes kept apart from each other and from the null answers (the
        others may coincide with one of them: tests/test_kinds_meta.py)."""
        return self._mistakes(params)
