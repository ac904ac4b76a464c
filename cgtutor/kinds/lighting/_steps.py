"""The lighting kinds' tutor steps (``Kind.steps``, ``practice --steps``): the slides' chain
N, E, L_j, N·L_j, the terms, the sum, each from the student's own earlier values
(follow-through) and from the right ones, exact where the values are.
"""

from __future__ import annotations

import decimal
import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from cgtutor.answers import Tolerance
from cgtutor.kinds.base import (
    Expected,
    Given,
    Misconception,
    Number,
    TutorStep,
    keep_distinct,
    variant_cache,
)
from cgtutor.math import lighting
from cgtutor.math.lighting import Backface, SpecularModel
from cgtutor.math.rational import rational_sqrt

if TYPE_CHECKING:  # pragma: no cover
    pass
from cgtutor.kinds.lighting._codes import (
    ALL_LIGHTS_SUMMED,
    AMBIENT_ONLY,
    AMBIENT_PER_LIGHT,
    BLINN_FOR_PHONG,
    CACHE_SIZE,
    CHANNELS,
    CLAMPED_TO_ONE,
    COLOR_NOT_COMPONENTWISE,
    EARLY_PLACES,
    EYE_POSITION_AS_DIRECTION,
    GLSL_REFLECT_SIGN,
    HALFWAY_NOT_NORMALIZED,
    LIGHT_COLOR_IGNORED,
    LIGHT_NOT_NORMALIZED,
    MAX_MISCONCEPTION_MAGNITUDE,
    MISSING_AMBIENT,
    MISSING_SPECULAR,
    NO_CLAMP,
    NO_EXPONENT,
    NORMAL_NOT_NORMALIZED,
    OBSERVER_IN_DIFFUSE,
    ONLY_FIRST_LIGHT,
    PHONG_FOR_BLINN,
    POSITION_AS_DIRECTION,
    REFLECT_PLUS,
    REFLECTANCE_FORGOTTEN,
    ROUNDED_EARLY,
    SEPARATION_FACTOR,
    VECTOR_REVERSED,
    WRONG_LIGHT,
    Vec,
)
from cgtutor.kinds.lighting._generate import (
    frac_dot,
)
from cgtutor.kinds.lighting._scene import (
    Scene,
    scene_of,
)

# --------------------------------------------------------------------------------------------
# Tutor steps (Kind.steps, practice --steps): the slides' chain, with follow-through
# --------------------------------------------------------------------------------------------

#: Significant digits of the irrational values of a step chain (square roots, fractional
#: powers): far beyond float64's 17, so each step's float is correctly rounded except in ties
#: closer than about 1e-40 relative. No sympy: this is the checking path.
STEP_DIGITS = 60
_SCTX = decimal.Context(prec=STEP_DIGITS, Emax=10**6, Emin=-(10**6), traps=[])
#: A sum of decimals at most this share of its largest addend is an exact cancellation (0):
#: the addends carry STEP_DIGITS digits, so a true sum this small is a zero (a grazing light,
#: a light exactly opposite the eye) that rounding left a residue of.
_CANCEL = decimal.Decimal(10) ** -(STEP_DIGITS - 15)
#: Exact powers whose result would exceed this many bits are taken in decimals instead.
MAX_STEP_BITS = 4096
#: A value computed from a student's earlier values beyond this magnitude is not expected
#: (the right value is, for that component): no follow-through from absurd numbers, and
#: every expected value can be written out (at most 60 digits).
MAX_STEP_MAGNITUDE = Fraction(10) ** 12

#: A value of a step chain: exact (Fraction), or a STEP_DIGITS-digit decimal where irrational.
X = Fraction | decimal.Decimal
XVec = tuple[X, ...]


def _xd(a: X) -> decimal.Decimal:
    if isinstance(a, decimal.Decimal):
        return a
    return _SCTX.divide(decimal.Decimal(a.numerator), decimal.Decimal(a.denominator))


def x_sum(terms: Iterable[X]) -> X:
    """Σ terms: exact when every term is; an exact cancellation of decimals gives 0."""
    ts = list(terms)
    if all(isinstance(t, Fraction) for t in ts):
        return sum(ts, Fraction(0))
    s = decimal.Decimal(0)
    big = decimal.Decimal(0)
    for t in ts:
        d = _xd(t)
        s = _SCTX.add(s, d)
        big = max(big, d.copy_abs())
    if s.is_zero() or s.copy_abs() <= _SCTX.multiply(big, _CANCEL):
        return Fraction(0)
    return s


def x_neg(a: X) -> X:
    return a.copy_negate() if isinstance(a, decimal.Decimal) else -a


def x_mul(a: X, b: X) -> X:
    if a == 0 or b == 0:
        return Fraction(0)
    if isinstance(a, Fraction) and isinstance(b, Fraction):
        return a * b
    return _SCTX.multiply(_xd(a), _xd(b))


def x_div(a: X, b: X) -> X:
    """a / b (b ≠ 0)."""
    if a == 0:
        return Fraction(0)
    if isinstance(a, Fraction) and isinstance(b, Fraction):
        return a / b
    return _SCTX.divide(_xd(a), _xd(b))


def x_sqrt(q: X) -> X:
    """√q (q ≥ 0): exact where q is the square of a fraction."""
    if isinstance(q, Fraction):
        r = rational_sqrt(q)
        if r is not None:
            return r
    return _SCTX.sqrt(_xd(q))


def x_pow(a: X, m: Fraction) -> X:
    """a^m for a > 0 (exact for a whole m and an exact a of moderate size)."""
    if m == 0:
        return Fraction(1)
    if m.denominator == 1:
        k = int(m)
        if isinstance(a, Fraction):
            bits = (a.numerator.bit_length() + a.denominator.bit_length()) * abs(k)
            if bits <= MAX_STEP_BITS:
                return a**k
        return _SCTX.power(_xd(a), k)
    return _SCTX.power(_xd(a), _xd(m))


def x_round(a: X, places: int) -> Fraction:
    return round(Fraction(a), places)


def x_out(a: X) -> Number | None:
    """The value a step shows: the Fraction where exact, else the correctly rounded float;
    None beyond :data:`MAX_STEP_MAGNITUDE` (or not finite)."""
    if isinstance(a, Fraction):
        return a if abs(a) <= MAX_STEP_MAGNITUDE else None
    if not a.is_finite() or a.copy_abs() > MAX_STEP_MAGNITUDE:
        return None
    return float(a)


def xv(v: Sequence[Fraction | int]) -> XVec:
    return tuple(Fraction(c) for c in v)


def xv_dot(a: Sequence[X], b: Sequence[X]) -> X:
    return x_sum(x_mul(p, q) for p, q in zip(a, b, strict=True))


def xv_add(a: Sequence[X], b: Sequence[X]) -> XVec:
    return tuple(x_sum((p, q)) for p, q in zip(a, b, strict=True))


def xv_sub(a: Sequence[X], b: Sequence[X]) -> XVec:
    return tuple(x_sum((p, x_neg(q))) for p, q in zip(a, b, strict=True))


def xv_scale(k: X, a: Sequence[X]) -> XVec:
    return tuple(x_mul(k, c) for c in a)


def xv_unit(a: Sequence[X]) -> XVec:
    """a/|a| (the zero vector stays zero, as in :func:`_unit`)."""
    n2 = xv_dot(a, a)
    if n2 == 0:
        return tuple(Fraction(0) for _ in a)
    n = x_sqrt(n2)
    return tuple(x_div(c, n) for c in a)


def _clamp0(c: X) -> X:
    return c if c > 0 else Fraction(0)


def _clamp1(v: Sequence[X]) -> XVec:
    return tuple(c if c < 1 else Fraction(1) for c in v)


_ONES: Vec = (Fraction(1), Fraction(1), Fraction(1))


def _weighted(r: Vec, c: Vec, k: X, mistake: str | None = None) -> XVec:
    """r ⊙ c · k, or what the named mistake makes of it (the colour of a term)."""
    rf: Sequence[Fraction] = _ONES if mistake == REFLECTANCE_FORGOTTEN else r
    cf: Sequence[Fraction] = _ONES if mistake == LIGHT_COLOR_IGNORED else c
    if mistake == COLOR_NOT_COMPONENTWISE:
        s = x_mul(frac_dot(rf, cf), k)
        return (s, s, s)
    return tuple(x_mul(a * b, k) for a, b in zip(rf, cf, strict=True))


def _reflected(N: Sequence[X], L: Sequence[X], nl: X, *, plus: bool = False) -> XVec:
    """R = 2(N·L)N − L (``plus``: the wrong sign, 2(N·L)N + L)."""
    two = xv_scale(x_mul(Fraction(2), nl), N)
    return xv_add(two, L) if plus else xv_sub(two, L)


def _spec_factor(sc: Scene, cos: X, nl: X, m: Fraction) -> X:
    """max(cos, 0)^m, and 0 for a light behind the surface under the OpenGL convention."""
    if sc.backface is Backface.OPENGL and not nl > 0:
        return Fraction(0)
    if not cos > 0:
        return Fraction(0)
    return x_pow(cos, m)


def _vsum(vs: Sequence[Sequence[X]]) -> XVec:
    return tuple(x_sum(v[c] for v in vs) for c in range(3))


def _right_light(sc: Scene, i: int) -> tuple[XVec, XVec]:
    """The right diffuse and specular terms of light i (0-based), for the mistakes that use
    another light's term."""
    x, light = xv(sc.point), sc.lights[i]
    N = xv_unit(xv(sc.normal))
    L = xv_unit(xv_sub(xv(light.position), x))
    nl = xv_dot(N, L)
    diff = _weighted(sc.r_d, light.color, _clamp0(nl))
    if sc.observer is None:
        return diff, (Fraction(0),) * 3
    E = xv_unit(xv_sub(xv(sc.observer), x))
    if sc.model is SpecularModel.PHONG:
        cos = xv_dot(_reflected(N, L, nl), E)
    else:
        cos = xv_dot(N, xv_unit(xv_add(L, E)))
    return diff, _weighted(sc.r_s, light.L_s, _spec_factor(sc, cos, nl, sc.shininess))


def _near(a: Sequence[Number], b: Sequence[Number], tol: Tolerance) -> bool:
    """Every component within SEPARATION_FACTOR half-widths (as :func:`_coincide`; floats
    decide where they decide for sure, exact fractions near the edge and for huge values)."""
    slack = lighting.EPS * 64
    for x, y in zip(a, b, strict=True):
        try:
            fx, fy = float(x), float(y)
        except OverflowError:
            fx = fy = math.inf
        if math.isfinite(fx) and math.isfinite(fy):
            if tol.kind == "places":
                band = 0.5 * 10.0 ** -int(tol.value)
            else:
                band = float(tol.band(Fraction(y)))
            lim = band * SEPARATION_FACTOR + slack * max(abs(fx), abs(fy))
            d = abs(fx - fy)
            if d > lim * (1 + 1e-9) + 1e-300:
                return False
            if d < lim * (1 - 1e-9):
                continue
        ex, ey = Fraction(x), Fraction(y)
        band_x = tol.band(ey) * SEPARATION_FACTOR + Fraction(slack) * max(abs(ex), abs(ey))
        if abs(ex - ey) > band_x:
            return False
    return True


def _xyz(name: str) -> tuple[str, str, str]:
    return (f"{name} (x)", f"{name} (y)", f"{name} (z)")


Values = Mapping[str, XVec]
Mistakes = Callable[[Values], Iterable[tuple[str, Sequence[X]]]]


class _Chain:
    """Builds the steps in order. Each value is computed twice: from the right earlier values
    (the step's key) and from the student's own (``given``, where there; else what the
    student's earlier values give: follow-through). The mistakes are computed from the
    student's values, like ``expected``."""

    def __init__(self, sc: Scene, given: Given | None, codes: frozenset[str]) -> None:
        self.sc = sc
        self.given = given or {}
        self.codes = codes
        self.right: dict[str, XVec] = {}
        self.mine: dict[str, XVec] = {}
        self.hidden: set[str] = set()
        self.steps: list[TutorStep] = []

    def add(
        self,
        name: str,
        title_de: str,
        title_en: str,
        labels: Sequence[str],
        value: Callable[[Values], XVec],
        *,
        after: Sequence[str] = (),
        mistakes: Mistakes | None = None,
        hidden: bool = False,
        final: Expected | None = None,
    ) -> None:
        right = value(self.right)
        self.right[name] = right
        if hidden:  # used by later steps, not asked (a normal of length 1, say)
            self.mine[name] = right
            self.hidden.add(name)
            return
        mine = value(self.mine)
        key = tuple(_shown(c) for c in right)
        if final is not None:
            key = final.values
        if mine == right:
            values = key
        else:
            values = tuple(
                k if v is None else v for v, k in zip((x_out(c) for c in mine), key, strict=True)
            )
        g = self.given.get(name)
        if g is not None and len(g) == len(right):
            self.mine[name] = tuple(Fraction(c) for c in g)
        else:
            self.mine[name] = mine
        tol = self.sc.tolerance
        exp = Expected(values=tuple(values), labels=tuple(labels), tolerance=tol)
        wrong = self._keep(exp, key, mistakes(self.mine) if mistakes is not None else ())
        self.steps.append(
            TutorStep(
                name=name,
                title_de=title_de,
                title_en=title_en,
                expected=exp,
                key=tuple(key),
                mistakes=wrong,
                after=tuple(a for a in after if a in self.right and a not in self.hidden),
            )
        )

    def _keep(
        self,
        exp: Expected,
        key: Sequence[Number],
        cands: Iterable[tuple[str, Sequence[X]]],
    ) -> tuple[Misconception, ...]:
        """The mistakes grading can tell apart: a code of the kind, finite and of sensible
        size, clearly apart from the key, from the expected value and from all zeros."""
        tol = exp.tolerance
        zero = tuple(Fraction(0) for _ in key)
        kept: list[Misconception] = []
        for code, vals in cands:
            if code not in self.codes:
                continue
            out = [x_out(c) for c in vals]
            v = tuple(c for c in out if c is not None)
            if len(v) != len(out) or any(abs(float(c)) > MAX_MISCONCEPTION_MAGNITUDE for c in v):
                continue
            if _near(v, key, tol) or _near(v, exp.values, tol) or _near(v, zero, tol):
                continue
            if any(k.code == code and _near(v, k.values, tol) for k in kept):
                continue
            kept.append(Misconception(code, v))
        return tuple(keep_distinct(exp, kept))


def _shown(c: X) -> Number:
    """A key value (always of sheet size: the inputs are bounded)."""
    v = x_out(c)
    return v if v is not None else float(_xd(c))


def steps_of(
    kind: Any,
    params: Mapping[str, Any],
    given: Given | None,
    *,
    diffuse: bool,
    specular: bool,
    ambient: bool,
) -> tuple[TutorStep, ...]:
    """:func:`tutor_steps` of a lighting kind, memoised on the parameters' and the given
    values' canonical text (checking a step asks for every step again)."""
    try:
        pkey = json.dumps(params, sort_keys=True)
    except (TypeError, ValueError):
        pkey = None
    gkey = tuple(sorted((k, tuple(Fraction(c) for c in v)) for k, v in (given or {}).items()))
    if pkey is None:
        return tutor_steps(scene_of(params), kind.expected(params), given, kind.messages,
                           diffuse=diffuse, specular=specular, ambient=ambient)  # fmt: skip
    return _steps_memo(kind, pkey, gkey, diffuse, specular, ambient)


@variant_cache(CACHE_SIZE)
def _steps_memo(
    kind: Any, pkey: str, gkey: tuple[tuple[str, tuple[Fraction, ...]], ...],
    diffuse: bool, specular: bool, ambient: bool,
) -> tuple[TutorStep, ...]:  # fmt: skip
    params = json.loads(pkey)
    return tutor_steps(
        scene_of(params), kind.expected(params), dict(gkey), kind.messages,
        diffuse=diffuse, specular=specular, ambient=ambient,
    )  # fmt: skip


def tutor_steps(
    sc: Scene,
    exp: Expected,
    given: Given | None,
    codes: Iterable[str],
    *,
    diffuse: bool,
    specular: bool,
    ambient: bool,
) -> tuple[TutorStep, ...]:
    """The steps of a lighting exercise, as the slides compute them: N (when n is not of
    length 1), E (where the highlight is asked), per asked light L_j, N·L_j, the diffuse
    term, R_j or H_j, the specular cosine and term; then the ambient term and the sum where
    the kind has them. The last step is the whole answer ``exp``."""
    ch = _Chain(sc, given, frozenset(codes))
    x, n = xv(sc.point), xv(sc.normal)
    lights = list(range(len(sc.lights))) if ambient else sc.asked_lights
    ch.add(
        "N", "Normierte Normale N = n/|n|", "Unit normal N = n/|n|", _xyz("N"),
        lambda v: xv_unit(n),
        hidden=frac_dot(sc.normal, sc.normal) == 1,
        mistakes=lambda v: [(NORMAL_NOT_NORMALIZED, n)],
    )  # fmt: skip
    has_eye = sc.observer is not None
    if has_eye:
        assert sc.observer is not None
        eye = xv(sc.observer)
        ch.add(
            "E", "Richtung zum Beobachter E = (e − x)/|e − x|",
            "Direction to the observer E = (e − x)/|e − x|", _xyz("E"),
            lambda v: xv_unit(xv_sub(eye, x)),
            hidden=not specular,
            mistakes=lambda v: [(EYE_POSITION_AS_DIRECTION, xv_unit(eye))],
        )  # fmt: skip
    diffs: list[str] = []
    specs: list[str] = []
    for i in lights:
        terms = _light_steps(
            ch, sc, exp, i, diffuse=diffuse, specular=specular,
            last_diff=not specular and not ambient and len(lights) == 1,
        )  # fmt: skip
        if diffuse:
            diffs.append(terms[0])
        if specular:
            specs.append(terms[-1])
    if ambient:
        amb_codes = (COLOR_NOT_COMPONENTWISE, LIGHT_COLOR_IGNORED, REFLECTANCE_FORGOTTEN)
        ch.add(
            "amb", "Ambienter Anteil r_a ⊙ L_a", "Ambient term r_a ⊙ L_a", CHANNELS,
            lambda v: _weighted(sc.r_a, sc.ambient_light, Fraction(1)),
            mistakes=lambda v: [
                (mk, _weighted(sc.r_a, sc.ambient_light, Fraction(1), mk)) for mk in amb_codes
            ],
        )  # fmt: skip

        def total_value(v: Values) -> XVec:
            return _vsum([v["amb"], *(v[a] for a in diffs), *(v[b] for b in specs)])

        def total_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
            amb = v["amb"]
            lit = [*(v[a] for a in diffs), *(v[b] for b in specs)]
            k = Fraction(len(lights))
            return [
                (AMBIENT_PER_LIGHT, _vsum([xv_scale(k, amb), *lit])),
                (MISSING_AMBIENT, _vsum(lit)),
                (MISSING_SPECULAR, _vsum([amb, *(v[a] for a in diffs)])),
                (ONLY_FIRST_LIGHT, _vsum([amb, v[diffs[0]], v[specs[0]]])),
                (CLAMPED_TO_ONE, _clamp1(total_value(v))),
                (AMBIENT_ONLY, amb),
            ]

        ch.add(
            "total",
            "Gesamtfarbe L_Phong = L_amb + Σ_j (L_diff,j + L_spec,j)",
            "Total colour L_Phong = L_amb + Σ_j (L_diff,j + L_spec,j)",
            CHANNELS, total_value, after=("amb", *diffs, *specs),
            mistakes=total_mistakes, final=exp,
        )  # fmt: skip
    elif diffuse and len(lights) > 1:

        def sum_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
            return [
                (ONLY_FIRST_LIGHT, v[diffs[0]]),
                (CLAMPED_TO_ONE, _clamp1(_vsum([v[a] for a in diffs]))),
            ]

        ch.add(
            "sum", "Summe über die Lichtquellen: Σ_j L_diff,j",
            "Sum over the lights: Σ_j L_diff,j", CHANNELS,
            lambda v: _vsum([v[a] for a in diffs]),
            after=tuple(diffs), mistakes=sum_mistakes, final=exp,
        )  # fmt: skip
    return tuple(ch.steps)


def _light_steps(
    ch: _Chain, sc: Scene, exp: Expected, i: int, *, diffuse: bool, specular: bool, last_diff: bool
) -> list[str]:
    """Add light i's steps (0-based) to the chain: L, N·L, the diffuse term, R or H, the
    specular cosine and term. Returns the names of its terms (diffuse, specular)."""
    x, n = xv(sc.point), xv(sc.normal)
    many = len(sc.lights) > 1
    m = sc.shininess
    names: list[str] = []
    j = i + 1
    t = str(j) if many else ""
    d = f"_{j}" if many else ""
    tagc = f",{j}" if many else ""
    sp_j = f" {j}" if many else ""
    of_de = f" von Lichtquelle {j}" if many else ""
    of_en = f" of light {j}" if many else ""
    light = sc.lights[i]
    pos = xv(light.position)
    Ln, NLn = f"L{t}", f"NL{t}"
    ch.add(
        Ln,
        f"Richtung zur Lichtquelle{sp_j}: L{d} = (l{d} − x)/|l{d} − x|",
        f"Direction to the light{sp_j}: L{d} = (l{d} − x)/|l{d} − x|",
        _xyz(f"L{d}"),
        lambda v: xv_unit(xv_sub(pos, x)),
        mistakes=lambda v: [
            (LIGHT_NOT_NORMALIZED, xv_sub(pos, x)),
            (VECTOR_REVERSED, xv_unit(xv_sub(x, pos))),
            (POSITION_AS_DIRECTION, xv_unit(pos)),
        ],
    )

    def nl_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
        out: list[tuple[str, Sequence[X]]] = [(NORMAL_NOT_NORMALIZED, (xv_dot(n, v[Ln]),))]
        if diffuse and not specular and "E" in v:  # only the diffuse term uses N·L
            out.append((OBSERVER_IN_DIFFUSE, (xv_dot(v["N"], v["E"]),)))
        return out

    ch.add(
        NLn, f"Kosinus N·L{d}", f"Cosine N·L{d}", (f"N·L{d}",),
        lambda v: (xv_dot(v["N"], v[Ln]),),
        after=("N", Ln), mistakes=nl_mistakes,
    )  # fmt: skip
    if diffuse:
        Dn = f"diff{t}"
        last = exp if last_diff else None

        def diff_value(v: Values) -> XVec:
            return _weighted(sc.r_d, light.color, _clamp0(v[NLn][0]))

        def diff_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
            nl = v[NLn][0]
            c = _clamp0(nl)
            out: list[tuple[str, Sequence[X]]] = [
                (NO_CLAMP, _weighted(sc.r_d, light.color, nl)),
                *(
                    (mk, _weighted(sc.r_d, light.color, c, mk))
                    for mk in (LIGHT_COLOR_IGNORED, REFLECTANCE_FORGOTTEN,
                               COLOR_NOT_COMPONENTWISE)
                ),  # fmt: skip
                (ROUNDED_EARLY,
                 _weighted(sc.r_d, light.color, _clamp0(x_round(nl, EARLY_PLACES)))),
            ]  # fmt: skip
            if specular and "E" in v:  # the full model: the observer in the diffuse term
                ne = _clamp0(xv_dot(v["N"], v["E"]))
                out.append((OBSERVER_IN_DIFFUSE, _weighted(sc.r_d, light.color, ne)))
            if last is not None:
                out += _last_mistakes(sc, diff_value(v), i, 0)
            return out

        ch.add(
            Dn,
            f"Diffuser Anteil{of_de}: r_d ⊙ L_d{tagc} · max(N·L{d}, 0)",
            f"Diffuse term{of_en}: r_d ⊙ L_d{tagc} · max(N·L{d}, 0)",
            CHANNELS, diff_value, after=(NLn,), mistakes=diff_mistakes, final=last,
        )  # fmt: skip
        names.append(Dn)
    if not specular:
        return names
    Cn: str | None
    if sc.model is SpecularModel.PHONG:
        Rn, Cn = f"R{t}", f"RE{t}"
        ch.add(
            Rn,
            f"Ideal reflektierte Lichtrichtung R{d} = 2(N·L{d})N − L{d}",
            f"Reflected vector R{d} = 2(N·L{d})N − L{d}",
            _xyz(f"R{d}"),
            lambda v: _reflected(v["N"], v[Ln], v[NLn][0]),
            after=("N", Ln, NLn),
            mistakes=lambda v: [
                (REFLECT_PLUS, _reflected(v["N"], v[Ln], v[NLn][0], plus=True)),
                (
                    GLSL_REFLECT_SIGN,
                    tuple(x_neg(c) for c in _reflected(v["N"], v[Ln], v[NLn][0])),
                ),
            ],  # fmt: skip
        )
        ch.add(
            Cn, f"Kosinus des Glanzwinkels R{d}·E", f"Specular cosine R{d}·E", (f"R{d}·E",),
            lambda v: (xv_dot(v[Rn], v["E"]),),
            after=(Rn, "E"),
            mistakes=lambda v: [
                (BLINN_FOR_PHONG, (xv_dot(v["N"], xv_unit(xv_add(v[Ln], v["E"]))),)),
            ],
        )  # fmt: skip
    elif any(c != 0 for c in xv_add(ch.right[Ln], ch.right["E"])):
        Hn, Cn = f"H{t}", f"NH{t}"
        ch.add(
            Hn,
            f"Halbrichtung H{d} = (L{d} + E)/|L{d} + E|",
            f"Half vector H{d} = (L{d} + E)/|L{d} + E|",
            _xyz(f"H{d}"),
            lambda v: xv_unit(xv_add(v[Ln], v["E"])),
            after=(Ln, "E"),
            mistakes=lambda v: [
                (HALFWAY_NOT_NORMALIZED, xv_add(v[Ln], v["E"])),
                (PHONG_FOR_BLINN, _reflected(v["N"], v[Ln], v[NLn][0])),
            ],
        )
        ch.add(
            Cn, f"Kosinus N·H{d}", f"Specular cosine N·H{d}", (f"N·H{d}",),
            lambda v: (xv_dot(v["N"], v[Hn]),),
            after=("N", Hn),
            mistakes=lambda v: [
                (PHONG_FOR_BLINN, (xv_dot(_reflected(v["N"], v[Ln], v[NLn][0]), v["E"]),)),
            ],
        )  # fmt: skip
    else:  # L + E = 0: no half vector, no highlight (docs/conventions.md §1)
        Cn = None
    Sn = f"spec{t}"
    last = exp if not diffuse else None
    cos_name = f"R{d}·E" if sc.model is SpecularModel.PHONG else f"N·H{d}"

    def cos_of(v: Values) -> X:
        return v[Cn][0] if Cn is not None else Fraction(0)

    def spec_value(v: Values) -> XVec:
        return _weighted(sc.r_s, light.L_s, _spec_factor(sc, cos_of(v), v[NLn][0], m))

    def spec_mistakes(v: Values) -> list[tuple[str, Sequence[X]]]:
        cos, nl = cos_of(v), v[NLn][0]
        f = _spec_factor(sc, cos, nl, m)
        out: list[tuple[str, Sequence[X]]] = [
            (NO_EXPONENT, _weighted(sc.r_s, light.L_s, _spec_factor(sc, cos, nl, Fraction(1)))),
            *(
                (mk, _weighted(sc.r_s, light.L_s, f, mk))
                for mk in (LIGHT_COLOR_IGNORED, REFLECTANCE_FORGOTTEN, COLOR_NOT_COMPONENTWISE)
            ),
            (ROUNDED_EARLY, _weighted(
                sc.r_s, light.L_s, _spec_factor(sc, x_round(cos, EARLY_PLACES), nl, m))),
        ]  # fmt: skip
        if last is not None:
            out += _last_mistakes(sc, spec_value(v), i, 1)
        return out

    ch.add(
        Sn,
        f"Spekularer Anteil{of_de}: r_s ⊙ L_s{tagc} · max({cos_name}, 0)^m",
        f"Specular term{of_en}: r_s ⊙ L_s{tagc} · max({cos_name}, 0)^m",
        CHANNELS, spec_value,
        after=(Cn, NLn) if Cn is not None else (NLn,),
        mistakes=spec_mistakes, final=last,
    )  # fmt: skip
    names.append(Sn)
    return names


def _last_mistakes(sc: Scene, mine: XVec, i: int, which: int) -> list[tuple[str, Sequence[X]]]:
    """The mistakes of the whole answer when it is one light's term (``which``: 0 diffuse,
    1 specular): clamped to 1; another light's term; all lights summed."""
    out: list[tuple[str, Sequence[X]]] = [(CLAMPED_TO_ONE, _clamp1(mine))]
    if len(sc.lights) > 1:
        others = [_right_light(sc, k)[which] for k in range(len(sc.lights)) if k != i]
        out.append((ALL_LIGHTS_SUMMED, _vsum([mine, *others])))
        out += [(WRONG_LIGHT, o) for o in others]
    return out
