"""Exact twins of :mod:`cgtutor.math.lighting`, in sympy: for worked solutions and as test oracles.

Every function takes exact numbers -- ``int``, :class:`fractions.Fraction`,
:class:`decimal.Decimal`, ``float`` (its exact binary value), or a real sympy number such as
``sympy.Rational(1, 3)`` or ``sympy.sqrt(2)`` -- and returns sympy expressions built with
``sympy.Rational`` and ``sympy.sqrt`` (sympy writes ``4/sqrt(52)`` as ``2*sqrt(13)/13`` by
itself). Text is never accepted: sympy's ``sympify`` would ``eval`` it (docs/conventions.md §9).

The formulas and conventions are those of docs/conventions.md §1 and of
:mod:`cgtutor.math.lighting`:
:class:`~cgtutor.math.lighting.Backface` and :class:`~cgtutor.math.lighting.SpecularModel` mean the
same here. No clamping is needed: exact cosines lie in [−1, 1].

This module imports sympy, so it is imported only where a worked solution is built.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from decimal import Decimal
from fractions import Fraction
from typing import Any

import sympy

from cgtutor.errors import DomainError, ZeroVectorError
from cgtutor.math.lighting import Backface, SpecularModel
from cgtutor.records import Record

__all__ = [
    "EXACT_EVAL_DIGITS",
    "ExactLightSteps",
    "ExactPhongTerms",
    "ExactVector",
    "exact_ambient",
    "exact_diffuse",
    "exact_dot",
    "exact_half_vector",
    "exact_normalize",
    "exact_number",
    "exact_phong_terms",
    "exact_reflect",
    "exact_specular",
    "to_float",
    "to_floats",
]

#: A vector of exact sympy numbers.
ExactVector = tuple[sympy.Expr, ...]

#: Significant digits used when an exact value is evaluated to a float (:func:`to_float`);
#: far more than float64's 17, so the float is correctly rounded except in ties closer than
#: 1e-30 relative.
EXACT_EVAL_DIGITS: int = 30

#: Digits of the numerical evaluation that decides an exact sign when sympy cannot tell it
#: from the structure of the expression (a zero is then confirmed with ``Expr.equals``).
SIGN_DIGITS: int = 60

_ZERO = sympy.Integer(0)
_ONE = sympy.Integer(1)


def exact_number(x: Any, name: str = "value") -> sympy.Expr:
    """Convert one exact number to sympy, never via text.

    Parameters
    ----------
    x : int, Fraction, Decimal, float, or a real sympy number
        Floats and Decimals are taken at their exact value (``Fraction(0.1)`` is not 1/10).
    name : str
        Used in the error message.

    Returns
    -------
    sympy.Expr
        A ``sympy.Integer``/``sympy.Rational``, or the given sympy number.

    Raises
    ------
    DomainError
        For text, booleans, non-finite values or anything that is not a real number.

    Examples
    --------
    >>> exact_number(Fraction(1, 3))
    1/3
    >>> exact_number(0.5)
    1/2
    """
    if isinstance(x, str | bytes):
        raise DomainError(
            f"{name} must be a number, not the text {x!r}; parse text with cgtutor.answers first."
        )
    if isinstance(x, bool):
        raise DomainError(f"{name} must be a number, not the truth value {x!r}.")
    if isinstance(x, sympy.Basic):
        if rational_surd(x):  # real and finite by its shape: no assumptions to query
            return x
        if not (x.is_number and x.is_extended_real and x.is_finite):
            raise DomainError(f"{name} must be a finite real number; got {x}.")
        return x
    if isinstance(x, numbers.Integral):
        return sympy.Integer(int(x))
    if isinstance(x, Fraction):
        return sympy.Rational(x.numerator, x.denominator)
    if isinstance(x, Decimal):
        if not x.is_finite():
            raise DomainError(f"{name} must be a finite real number; got {x!r}.")
        f = Fraction(x)
        return sympy.Rational(f.numerator, f.denominator)
    if isinstance(x, numbers.Real):
        value = float(x)
        if not math.isfinite(value):
            raise DomainError(f"{name} must be a finite real number; got {x!r}.")
        f = Fraction(value)
        return sympy.Rational(f.numerator, f.denominator)
    raise DomainError(f"{name} must be a number; got {x!r} of type {type(x).__name__}.")


def rational_surd(e: Any) -> bool:
    """Whether e is a rational, √n or q·√n (q rational, n a whole number): a real, finite
    value whose sign is its coefficient's, and which sympy already writes in its simplest
    form (the radical in the numerator). Decided from the expression's shape alone, without
    sympy's assumptions (the common values of a lighting scene: components of unit vectors,
    cosines)."""
    if getattr(e, "is_Rational", False):
        return True
    if _is_root(e):
        return True
    if not isinstance(e, sympy.Mul) or len(e.args) != 2:
        return False
    a, b = e.args
    return bool(a.is_Rational) and _is_root(b)


def _is_root(a: Any) -> bool:
    return isinstance(a, sympy.Pow) and a.exp == sympy.S.Half and bool(a.base.is_Integer)


def _surd_sign(e: Any) -> int:
    """The sign of a :func:`rational_surd`."""
    if e.is_Rational:
        return (e.p > 0) - (e.p < 0)
    if isinstance(e, sympy.Pow):
        return 1 if e.base.p > 0 else 0  # √n, n > 0 (sympy evaluates √0 to 0)
    return (e.args[0].p > 0) - (e.args[0].p < 0)


def _vec(v: Any, name: str, n: int = 3) -> ExactVector:
    if isinstance(v, str | bytes):
        raise DomainError(f"{name} must be a sequence of {n} numbers, not the text {v!r}.")
    try:
        items = list(v)
    except TypeError:
        raise DomainError(f"{name} must be a sequence of {n} numbers; got {v!r}.") from None
    if len(items) != n:
        raise DomainError(f"{name} must have {n} components; got {len(items)}.")
    return tuple(exact_number(c, f"{name}[{i}]") for i, c in enumerate(items))


def _sign(e: sympy.Expr) -> int:
    """Exact sign (−1, 0, 1) of a real number expression."""
    if rational_surd(e):
        return _surd_sign(e)
    e = sympy.expand(e)
    if e.is_zero:
        return 0
    if e.is_positive:
        return 1
    if e.is_negative:
        return -1
    v = sympy.N(e, SIGN_DIGITS)
    if v != 0 and abs(v) > sympy.Float(10) ** (-(SIGN_DIGITS // 2)) * (1 + abs(v)):
        return 1 if v > 0 else -1
    if e.equals(0):
        return 0
    return 1 if v > 0 else -1


def exact_dot(a: Sequence[Any], b: Sequence[Any]) -> sympy.Expr:
    """Exact dot product Σ a_i b_i (expanded).

    Examples
    --------
    >>> exact_dot((1, 2, 3), (4, 5, 6))
    32
    """
    A, B = _vec(a, "a", len(a)), _vec(b, "b", len(a))
    return sympy.expand(sum((x * y for x, y in zip(A, B, strict=True)), _ZERO))


def exact_normalize(v: Sequence[Any]) -> ExactVector:
    """Exact unit vector v / |v| (twin of :func:`cgtutor.math.lighting.normalize`).

    Raises
    ------
    ZeroVectorError
        For the zero vector.

    Examples
    --------
    >>> exact_normalize((4, 0, 6))
    (2*sqrt(13)/13, 0, 3*sqrt(13)/13)
    """
    V = _vec(v, "The vector", len(v))
    norm2 = sympy.expand(sum((c * c for c in V), _ZERO))
    if _sign(norm2) == 0:
        raise ZeroVectorError("Cannot normalise the zero vector: it has no direction.")
    n = sympy.sqrt(norm2)
    return tuple(sympy.expand(c / n) for c in V)


def exact_reflect(N: Sequence[Any], L: Sequence[Any]) -> ExactVector:
    """Exact R = 2(N·L)N − L for unit vectors N, L (twin of :func:`cgtutor.math.lighting.reflect`).

    Examples
    --------
    >>> exact_reflect((0, 0, 1), (sympy.Rational(3, 5), 0, sympy.Rational(4, 5)))
    (-3/5, 0, 4/5)
    """
    Nv, Lv = _vec(N, "N"), _vec(L, "L")
    c = exact_dot(Nv, Lv)
    return tuple(sympy.expand(2 * c * n - l) for n, l in zip(Nv, Lv, strict=True))


def exact_half_vector(L: Sequence[Any], E: Sequence[Any]) -> ExactVector:
    """Exact H = normalize(L + E); the zero vector (no highlight) where L + E = 0.

    Twin of :func:`cgtutor.math.lighting.half_vector`.

    Examples
    --------
    >>> exact_half_vector((1, 0, 0), (0, 1, 0))
    (sqrt(2)/2, sqrt(2)/2, 0)
    >>> exact_half_vector((0, 0, 1), (0, 0, -1))
    (0, 0, 0)
    """
    S = tuple(sympy.expand(a + b) for a, b in zip(_vec(L, "L"), _vec(E, "E"), strict=True))
    if all(_sign(c) == 0 for c in S):
        return (_ZERO, _ZERO, _ZERO)
    return exact_normalize(S)


def _power(x: sympy.Expr, m: sympy.Expr, positive: bool) -> sympy.Expr:
    """max(0, x)^m with the condition x > 0 winning for m = 0 (as in the float code)."""
    if not positive:
        return _ZERO
    if m == 0:
        return _ONE
    return sympy.Pow(x, m)


def _shininess(m: Any) -> sympy.Expr:
    mm = exact_number(m, "The shininess exponent m")
    if _sign(mm) < 0:
        raise DomainError(f"The shininess exponent m must be >= 0; got {mm}.")
    return mm


def _rgb(v: Any, name: str) -> ExactVector:
    c = _vec(v, name)
    for x in c:
        if _sign(x) < 0:
            raise DomainError(f"{name} must not have negative components; got {x}.")
    return c


def exact_ambient(r_a: Sequence[Any], L_a: Sequence[Any]) -> ExactVector:
    """Exact r_a ⊙ L_a (twin of :func:`cgtutor.math.lighting.ambient`).

    Examples
    --------
    >>> exact_ambient((1, 2, 3), (2, 3, 1))
    (2, 6, 3)
    """
    return tuple(a * b for a, b in zip(_rgb(r_a, "r_a"), _rgb(L_a, "L_a"), strict=True))


class ExactLightSteps(Record):
    """The intermediate values for one light, for a worked solution."""

    #: normalize(light − point).
    L: ExactVector
    #: N·L (exact; the diffuse factor is max(N·L, 0)).
    n_dot_l: sympy.Expr
    #: R = 2(N·L)N − L (Phong) or H = normalize(L + E) (Blinn-Phong; (0, 0, 0) if L = −E).
    R_or_H: ExactVector
    #: R·E (Phong) or N·H (Blinn-Phong).
    spec_cosine: sympy.Expr
    #: spec_j: (cosine)^m where the conditions hold, else 0.
    spec_factor: sympy.Expr
    #: r_d ⊙ L_d,j · max(N·L, 0).
    diffuse: ExactVector
    #: r_s ⊙ L_s,j · spec_j.
    specular: ExactVector
    #: True where OPENGL and SLIDES give different highlights for this light.
    conventions_differ: bool


class ExactPhongTerms(Record):
    """Exact twin of :class:`cgtutor.math.lighting.PhongTerms` for one point."""

    ambient: ExactVector
    #: One RGB triple per light.
    diffuse: tuple[ExactVector, ...]
    specular: tuple[ExactVector, ...]
    total: ExactVector
    #: Per light: the steps of the computation.
    lights: tuple[ExactLightSteps, ...]
    N: ExactVector
    E: ExactVector
    model: SpecularModel
    backface: Backface


def _light_steps(
    N: ExactVector,
    E: ExactVector,
    point: ExactVector,
    light: ExactVector,
    cd: ExactVector,
    cs: ExactVector,
    m: sympy.Expr,
    model: SpecularModel,
    backface: Backface,
) -> ExactLightSteps:
    d = tuple(sympy.expand(a - b) for a, b in zip(light, point, strict=True))
    if all(_sign(c) == 0 for c in d):
        raise ZeroVectorError(
            "The light coincides with the point: the light direction is undefined."
        )
    L = exact_normalize(d)
    n_dot_l = exact_dot(N, L)
    facing = _sign(n_dot_l) > 0
    if model is SpecularModel.PHONG:
        RH = exact_reflect(N, L)
        x = exact_dot(RH, E)
        x_positive = _sign(x) > 0
    else:
        S = tuple(sympy.expand(a + b) for a, b in zip(L, E, strict=True))
        if all(_sign(c) == 0 for c in S):
            RH, x, x_positive = (_ZERO, _ZERO, _ZERO), _ZERO, False
        else:
            RH = exact_normalize(S)
            x = exact_dot(N, RH)
            x_positive = _sign(exact_dot(N, S)) > 0  # same sign, simpler expression
    spec_ok = x_positive and (facing or backface is Backface.SLIDES)
    factor = _power(x, m, spec_ok)
    diffuse = tuple(sympy.expand(c * n_dot_l) if facing else _ZERO for c in cd)
    specular = tuple(c * factor for c in cs)
    return ExactLightSteps(
        L=L,
        n_dot_l=n_dot_l,
        R_or_H=RH,
        spec_cosine=x,
        spec_factor=factor,
        diffuse=diffuse,
        specular=specular,
        conventions_differ=(not facing) and x_positive,
    )


def _eye_dir(eye: ExactVector, point: ExactVector) -> ExactVector:
    v = tuple(sympy.expand(a - b) for a, b in zip(eye, point, strict=True))
    if all(_sign(c) == 0 for c in v):
        raise ZeroVectorError(
            "The eye coincides with the point: the direction to the eye is undefined."
        )
    return exact_normalize(v)


def exact_diffuse(
    point: Sequence[Any],
    normal: Sequence[Any],
    light_pos: Sequence[Any],
    r_d: Sequence[Any],
    L_d: Sequence[Any],
) -> ExactVector:
    """Exact diffuse term r_d ⊙ L_d · max(N·L, 0) from positions (docs/conventions.md §1).

    N = normalize(normal), L = normalize(light_pos − point).

    Examples
    --------
    >>> # slides: N·L = 6/sqrt(52) = 3/sqrt(13)
    >>> exact_diffuse((2, 1, 0), (0, 0, 1), (6, 1, 6), (1, 1, 1), (1, 1, 1))
    (3*sqrt(13)/13, 3*sqrt(13)/13, 3*sqrt(13)/13)
    """
    x, lp = _vec(point, "point"), _vec(light_pos, "light_pos")
    N = exact_normalize(_vec(normal, "normal"))
    cd = tuple(a * b for a, b in zip(_rgb(r_d, "r_d"), _rgb(L_d, "L_d"), strict=True))
    zero3 = (_ZERO, _ZERO, _ZERO)
    steps = _light_steps(
        N, (_ONE, _ZERO, _ZERO), x, lp, cd, zero3, _ONE, SpecularModel.PHONG, Backface.OPENGL
    )
    return steps.diffuse


def exact_specular(
    point: Sequence[Any],
    normal: Sequence[Any],
    light_pos: Sequence[Any],
    eye: Sequence[Any],
    r_s: Sequence[Any],
    L_s: Sequence[Any],
    m: Any,
    *,
    model: SpecularModel = SpecularModel.PHONG,
    backface: Backface = Backface.OPENGL,
) -> ExactVector:
    """Exact specular term r_s ⊙ L_s · spec from positions (docs/conventions.md §1).

    spec = (R·E)^m (Phong) or (N·H)^m (Blinn-Phong) where that cosine is > 0, and under
    :attr:`~cgtutor.math.lighting.Backface.OPENGL` also N·L > 0; else 0. m = 0 gives 1 where the
    conditions hold. The power is kept unexpanded (m may be 1e4).

    Examples
    --------
    >>> exact_specular((0, 0, 0), (0, 0, 1), (3, 0, 4), (-3, 0, 4), (1, 1, 1), (1, 1, 1), 7)
    (1, 1, 1)
    """
    x, lp, e = _vec(point, "point"), _vec(light_pos, "light_pos"), _vec(eye, "eye")
    N = exact_normalize(_vec(normal, "normal"))
    cs = tuple(a * b for a, b in zip(_rgb(r_s, "r_s"), _rgb(L_s, "L_s"), strict=True))
    steps = _light_steps(
        N,
        _eye_dir(e, x),
        x,
        lp,
        (_ZERO, _ZERO, _ZERO),
        cs,
        _shininess(m),
        SpecularModel(model),
        Backface(backface),
    )
    return steps.specular


def exact_phong_terms(
    point: Sequence[Any],
    normal: Sequence[Any],
    eye: Sequence[Any],
    light_positions: Sequence[Sequence[Any]],
    light_colors: Sequence[Sequence[Any]],
    *,
    r_a: Sequence[Any],
    r_d: Sequence[Any],
    r_s: Sequence[Any],
    m: Any,
    ambient_light: Sequence[Any] = (0, 0, 0),
    light_specular: Sequence[Sequence[Any]] | None = None,
    model: SpecularModel = SpecularModel.PHONG,
    backface: Backface = Backface.OPENGL,
) -> ExactPhongTerms:
    """Exact Phong model at one point for n lights (twin of
    :func:`~cgtutor.math.lighting.phong_terms`).

    ``L_Phong = r_a ⊙ L_a + Σ_j (r_d ⊙ L_d,j · max(N·L_j, 0) + r_s ⊙ L_s,j · spec_j)``
    (docs/conventions.md §1), with the steps of every light kept for explanations.

    Parameters
    ----------
    point, normal, eye : 3 exact numbers each
    light_positions, light_colors : sequences of 3-vectors (one per light)
    r_a, r_d, r_s, ambient_light : RGB triples of exact numbers
    m : exact number >= 0
    light_specular : per-light specular colours (default: ``light_colors``)
    model, backface : conventions as in :mod:`cgtutor.math.lighting`

    Examples
    --------
    >>> t = exact_phong_terms((2, 1, 0), (0, 0, 1), (0, 5, 1), [(6, 1, 6)], [(1, 1, 1)],
    ...     r_a=(0, 0, 0), r_d=(Fraction(4, 5), Fraction(3, 5), Fraction(1, 5)),
    ...     r_s=(0, 0, 0), m=1)
    >>> t.lights[0].n_dot_l, t.total
    (3*sqrt(13)/13, (12*sqrt(13)/65, 9*sqrt(13)/65, 3*sqrt(13)/65))
    """
    model, backface = SpecularModel(model), Backface(backface)
    x = _vec(point, "point")
    N = exact_normalize(_vec(normal, "normal"))
    E = _eye_dir(_vec(eye, "eye"), x)
    lights = [_vec(lp, f"light_positions[{j}]") for j, lp in enumerate(light_positions)]
    if not lights:
        raise DomainError("light_positions must name at least one light.")
    Ld = [_rgb(c, f"light_colors[{j}]") for j, c in enumerate(light_colors)]
    Ls = Ld if light_specular is None else [_rgb(c, "light_specular") for c in light_specular]
    if len(Ld) != len(lights) or len(Ls) != len(lights):
        raise DomainError(
            f"Every light needs one colour: {len(lights)} positions, {len(Ld)} colours, "
            f"{len(Ls)} specular colours."
        )
    ra, rd, rs = _rgb(r_a, "r_a"), _rgb(r_d, "r_d"), _rgb(r_s, "r_s")
    amb = tuple(a * b for a, b in zip(ra, _rgb(ambient_light, "ambient_light"), strict=True))
    mm = _shininess(m)
    steps = []
    for lp, ld, ls in zip(lights, Ld, Ls, strict=True):
        cd = tuple(a * b for a, b in zip(rd, ld, strict=True))
        cs = tuple(a * b for a, b in zip(rs, ls, strict=True))
        steps.append(_light_steps(N, E, x, lp, cd, cs, mm, model, backface))
    total = tuple(
        amb[c] + sum((s.diffuse[c] + s.specular[c] for s in steps), _ZERO) for c in range(3)
    )
    return ExactPhongTerms(
        ambient=amb,
        diffuse=tuple(s.diffuse for s in steps),
        specular=tuple(s.specular for s in steps),
        total=total,
        lights=tuple(steps),
        N=N,
        E=E,
        model=model,
        backface=backface,
    )


def to_float(expr: Any) -> float:
    """The float64 nearest an exact value.

    Rationals are rounded exactly (via :class:`fractions.Fraction`); other values are
    evaluated to :data:`EXACT_EVAL_DIGITS` significant digits first (correct rounding except
    in ties closer than about 1e-30 relative). Values below the float range give 0.0.

    Examples
    --------
    >>> to_float(sympy.Rational(1, 3))
    0.3333333333333333
    >>> to_float(3 * sympy.sqrt(13) / 13)
    0.8320502943378437
    """
    e = exact_number(expr, "The value")
    if isinstance(e, sympy.Rational):
        return float(Fraction(int(e.p), int(e.q)))
    return float(sympy.N(e, EXACT_EVAL_DIGITS))


def to_floats(v: Sequence[Any]) -> tuple[float, ...]:
    """:func:`to_float` of every component.

    Examples
    --------
    >>> to_floats(exact_normalize((3, 0, 4)))
    (0.6, 0.0, 0.8)
    """
    return tuple(to_float(c) for c in v)
