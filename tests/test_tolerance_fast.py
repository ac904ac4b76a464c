"""The fast paths of the number core, held against the rules written out with Fractions:
Tolerance.accepts lets floats decide far from the band's edge (it must agree with the exact
comparison everywhere, on values chosen near the edge, whole and past the float range),
parse_tokens reads short whole numbers itself, format_number rounds with integers."""

from __future__ import annotations

from fractions import Fraction

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cgtutor.answers import Tolerance

TOLERANCES = [Tolerance.places(p) for p in range(0, 6)] + [
    Tolerance.absolute(Fraction(1, 100)),
    Tolerance.absolute(0),
    Tolerance.relative(Fraction(1, 1000)),
]


def exact_accepts(tol: Tolerance, g: Fraction, e: Fraction, inexact: bool) -> bool:
    """The rule written out with Fractions only: |g − e| ≤ band, plus 2⁻⁴⁵ of the
    magnitudes when a float took part (docs/usage.md, tolerances)."""
    band = tol.band(e)
    if inexact:
        band += Fraction(1, 2**45) * max(abs(e), abs(g))
    return abs(g - e) <= band


@given(
    st.sampled_from(TOLERANCES),
    st.fractions(min_value=-1000, max_value=1000, max_denominator=10**6),
    st.integers(-3, 3),
    st.fractions(min_value=-2, max_value=2, max_denominator=1000),
)
def test_fast_decision_agrees_with_exact_near_the_edge(tol, e, sign, wiggle):
    # g sits at e ± band, moved by a tiny wiggle: the hard region for a float shortcut
    g = e + sign * tol.band(e) + wiggle * Fraction(1, 10**12)
    assert tol.accepts(g, e) == exact_accepts(tol, g, e, inexact=False)
    gf, ef = float(g), float(e)
    assert tol.accepts(gf, ef) == exact_accepts(tol, Fraction(gf), Fraction(ef), inexact=True)


@given(
    st.sampled_from(TOLERANCES),
    st.integers(-(10**400), 10**400),
    st.integers(-3, 3),
)
def test_whole_and_huge_numbers_agree_with_exact(tol, e, sign):
    # ints and Fractions past the float range (the float shortcut must step aside there)
    g = Fraction(e) + sign * tol.band(Fraction(e))
    assert tol.accepts(g, e) == exact_accepts(tol, g, Fraction(e), inexact=False)
    assert tol.accepts(int(g), e) == exact_accepts(tol, Fraction(int(g)), Fraction(e), False)
    tiny = Fraction(1, 10**350)
    assert tol.accepts(g + tiny, Fraction(e)) == exact_accepts(tol, g + tiny, Fraction(e), False)


@given(st.integers(-(10**9) + 1, 10**9 - 1), st.sampled_from(["", "+", "0"]))
def test_whole_tokens_read_as_the_grammar_reads_them(n, prefix):
    from cgtutor.answers import parse_answer
    from cgtutor.answers.tokens import parse_tokens

    tok = (prefix + str(n)) if n >= 0 else str(n)
    (got,) = parse_tokens(tok, lambda w: None).values
    (want,) = parse_answer(tok, decimal_comma=False, expected_count=1).values
    assert (got.value, got.exact) == (want.value, want.exact)


@given(
    st.fractions(max_denominator=10**9) | st.integers(-(10**30), 10**30).map(Fraction),
    st.integers(0, 12),
    st.sampled_from(["de", "en"]),
)
def test_format_number_rounds_half_away_from_zero(x, places, lang):
    # the rule written out with Fractions: |x|·10^p, rounded half up, the sign in front
    from cgtutor.answers import format_number

    scaled = abs(x) * 10**places
    n = int(scaled) + (scaled - int(scaled) >= Fraction(1, 2))
    digits = str(n).rjust(places + 1, "0")
    body = digits if places == 0 else f"{digits[:-places]}.{digits[-places:]}"
    want = ("-" if x < 0 and n else "") + (body.replace(".", ",") if lang == "de" else body)
    assert format_number(x, places, lang) == want


_EXACT_NUMBERS = st.one_of(
    st.integers(-(10**30), 10**30),
    st.fractions(max_denominator=10**12),
    st.floats(allow_nan=False, allow_infinity=False, width=64),
)


@given(st.integers(1, 4).flatmap(lambda n: st.tuples(*[st.lists(_EXACT_NUMBERS, min_size=n,
       max_size=n)] * 2)))  # fmt: skip
def test_dot_sums_on_integers_as_fractions_do(ab):
    # cgtutor.math.interpolation.dot reduces once at the end; the value is the exact sum
    from cgtutor.math.interpolation import dot

    a, b = ab
    want = sum((Fraction(x) * Fraction(y) for x, y in zip(a, b)), Fraction(0))
    got = dot(a, b)
    assert type(got) is Fraction and got == want


_MODEST_NUMBERS = st.one_of(
    st.integers(-(10**30), 10**30),
    st.fractions(max_denominator=10**12),
    st.floats(-1e12, 1e12, allow_nan=False),  # a float sum that overflows is nan either way
)


@given(
    st.lists(st.fractions(max_denominator=1000), min_size=3, max_size=3),
    st.lists(st.lists(_MODEST_NUMBERS, min_size=3, max_size=3), min_size=3, max_size=3),
)
def test_combine_is_the_exact_weighted_sum(w, vs):
    from cgtutor.math.interpolation import combine

    want = tuple(sum((wk * Fraction(v[i]) if not isinstance(v[i], float) else wk * v[i]
                      for wk, v in zip(w, vs)), Fraction(0)) for i in range(3))  # fmt: skip
    assert combine(w, vs) == want


@given(st.integers(-(10**20), 10**20), st.integers(0, 70), st.integers(0, 70),
       st.sampled_from([1, 1, 3, 7, 9]))  # fmt: skip
def test_exact_text_takes_the_places_the_denominator_needs(n, a, b, other):
    # format_number(x, None) writes a terminating fraction in full: the fewest places p with
    # x·10^p whole (max of the powers of 2 and 5 in the denominator), past MAX_DIGITS refused
    from cgtutor.answers import format_number, is_terminating
    from cgtutor.answers.limits import MAX_DIGITS
    from cgtutor.errors import DomainError

    x = Fraction(n, 2**a * 5**b * other)
    q = x.denominator
    while q % 2 == 0:
        q //= 2
    while q % 5 == 0:
        q //= 5
    assert is_terminating(x) == (q == 1)
    try:
        text = format_number(x, None, "en")
    except DomainError:
        text = None
    if q != 1:
        assert text == f"{x.numerator}/{x.denominator}" or text is None
        return
    p = next(p for p in range(200) if (x * 10**p).denominator == 1)
    if p > MAX_DIGITS or abs(x) * 10**p >= 10**MAX_DIGITS:
        assert text is None
        return
    assert text is not None and Fraction(text) == x
    assert len(text.split(".")[1]) == p if p else "." not in text


@given(st.lists(st.fractions(max_denominator=10**6), min_size=5, max_size=5))
def test_affine_uv_is_the_fraction_formula(v):
    # texture_mapping._affine (every pixel of every sampled picture) on integers
    from cgtutor.kinds.texturing.texture_mapping import _affine

    a, b, t, x, y = v
    got = _affine(a, b, t, x, y)
    assert type(got) is Fraction and got == a + x * (b - a) + y * (t - a)


@given(
    st.lists(st.fractions(max_denominator=1000), min_size=4, max_size=4),
    st.integers(-3, 4), st.integers(-3, 4), st.fractions(0, 1, max_denominator=64),
    st.fractions(0, 1, max_denominator=64),
)  # fmt: skip
def test_blend_exact_is_the_fraction_formula(texels, i0, j0, a, b):
    # filtering.blend_exact sums on integers; with the border for indices off the grid
    from cgtutor.math.filtering import blend_exact
    from cgtutor.math.texture import BORDER

    grid = [texels[:2], texels[2:]]
    border = Fraction(3, 7)
    i0 = BORDER if i0 < 0 else i0 % 2
    j0 = BORDER if j0 < 0 else j0 % 2
    i1, j1 = 1, 0

    def t(i, j):
        return border if BORDER in (i, j) else grid[j][i]

    want = (1 - a) * (1 - b) * t(i0, j0) + a * (1 - b) * t(i1, j0) + (1 - a) * b * t(
        i0, j1) + a * b * t(i1, j1)  # fmt: skip
    got = blend_exact(grid, i0, i1, j0, j1, a, b, border)
    assert type(got) is Fraction and got == want


@given(
    st.sampled_from(TOLERANCES),
    st.integers(-50, 50),
    st.sampled_from([0, 1, -1, Fraction(1, 10**9), Fraction(1, 3)]),
    st.booleans(),
)
def test_an_answer_scalar_is_judged_as_its_exact_value(tol, e, delta, as_int):
    # a parsed answer (Scalar with its exact value) against a whole key: the shortcut for an
    # exact tolerance of 0 and the float decision agree with the rule
    from cgtutor.answers.values import Scalar

    g = Fraction(e) + delta
    key = e if as_int else Fraction(e)
    s = Scalar(float(g), g)
    assert tol.accepts(s, key) == exact_accepts(tol, g, Fraction(e), inexact=False)
    inexact = Scalar(float(g), None)  # no exact value (an irrational expression)
    assert tol.accepts(inexact, key) == exact_accepts(tol, Fraction(float(g)), Fraction(e), True)


@given(
    st.sampled_from(
        [*TOLERANCES, Tolerance.significant(3), Tolerance.relative("0.05"), Tolerance.places(12)]
    ),
    st.floats(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300),
)
def test_float_band_is_the_exact_band_as_a_float(tol, x):
    """The generators' float margin (``float_band``) is bit for bit the exact band's float:
    a generator that used it would otherwise draw other variants from the same seeds."""
    assert tol.float_band(x) == float(tol.band(Fraction(x)))


@given(
    st.fractions(max_denominator=10**6) | st.integers(-(10**400), 10**400).map(Fraction),
    st.sampled_from([Fraction(1, 10), Fraction(-1, 10), Fraction(0), Fraction(1, 2)]),
    st.integers(-3, 3),
    st.sampled_from([1, 10**-12, 10**-300, 10**-400, 10**300, 10**400]),
)
def test_a_slip_near_the_key_is_the_fraction_rule(k, edge, wiggle, scale):
    """``a_slip``'s "within a tenth of the key" lets floats decide only far from the edge: it
    agrees with the rule in Fractions at the edge itself, a hair either side of it, and for
    values beyond the floats or below their smallest."""
    from cgtutor.kinds.base import SLIP, _near

    k = k * Fraction(scale)
    g = k + edge * abs(k) + wiggle * abs(k) * Fraction(1, 10**15)
    rule = (k.denominator == 1 == g.denominator and abs(g - k) <= 1) or abs(g - k) <= SLIP * abs(k)
    assert _near(g, k) == rule


_VEC3 = st.lists(_EXACT_NUMBERS, min_size=3, max_size=3)


@given(_VEC3, _VEC3, _EXACT_NUMBERS, _EXACT_NUMBERS, st.sampled_from([-1, 1]))
def test_exact_vector_products_are_the_fraction_formulas(a, b, hu, hv, sign):
    """The bump map's exact vectors, reduced once on integers, are the formulas written with
    Fractions: the dot and cross products and Blinn's N ± (h_u·T + h_v·B)."""
    from cgtutor.math.maps import cross_exact, dot_exact, perturbed_direction

    fa, fb = [Fraction(x) for x in a], [Fraction(x) for x in b]
    dot = sum((x * y for x, y in zip(fa, fb)), Fraction(0))
    cross = (fa[1] * fb[2] - fa[2] * fb[1], fa[2] * fb[0] - fa[0] * fb[2],
             fa[0] * fb[1] - fa[1] * fb[0])  # fmt: skip
    got = dot_exact(a, b), cross_exact(a, b)
    assert got == (dot, cross) and all(type(c) is Fraction for c in (got[0], *got[1]))
    want = tuple(n + sign * (Fraction(hu) * t + Fraction(hv) * u)
                 for n, t, u in zip(cross, fa, fb))  # fmt: skip
    assert perturbed_direction(a, b, hu, hv, sign) == want


_POINT = st.tuples(st.fractions(max_denominator=10**6) | st.integers(-(10**9), 10**9),
                   st.fractions(max_denominator=10**6) | st.integers(-(10**9), 10**9))  # fmt: skip


@given(_POINT, _POINT, _POINT, _POINT, st.booleans())
def test_barycentric_exact_is_the_fraction_formula(a, b, c, x, flat):
    """The exact barycentric coordinates, on integers after one common denominator, are the
    edge-function formula in Fractions, and a triangle of zero area is refused either way."""
    from cgtutor.errors import DegenerateTriangleError
    from cgtutor.math.texture import barycentric_exact, texcoord_at

    if flat:  # c on the line through a and b
        c = (2 * Fraction(b[0]) - Fraction(a[0]), 2 * Fraction(b[1]) - Fraction(a[1]))
    (ax, ay), (bx, by), (cx, cy), (px, py) = (tuple(map(Fraction, p)) for p in (a, b, c, x))
    area = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    if area == 0:
        with pytest.raises(DegenerateTriangleError):
            barycentric_exact(a, b, c, x)
        return
    want = (((cx - bx) * (py - by) - (cy - by) * (px - bx)) / area,
            ((px - ax) * (cy - ay) - (py - ay) * (cx - ax)) / area,
            ((bx - ax) * (py - ay) - (by - ay) * (px - ax)) / area)  # fmt: skip
    assert barycentric_exact(a, b, c, x) == want
    uv = ((0, 1), (Fraction(1, 3), 2), (5, Fraction(-7, 2)))
    got = texcoord_at(a, b, c, *uv, x).uv
    assert got == tuple(sum((w * Fraction(q[i]) for w, q in zip(want, uv)), Fraction(0))
                        for i in range(2))  # fmt: skip


_GRID = st.fractions(min_value=-3, max_value=40, max_denominator=6) | st.integers(-3, 40)


@given(st.tuples(_GRID, _GRID), st.tuples(_GRID, _GRID), st.integers(1, 40), st.integers(1, 40),
       st.booleans())  # fmt: skip
def test_edge_centres_on_integers_are_the_fraction_formula(a, b, width, height, through):
    """shading-count's pixel centres on an edge, found on integers after one common
    denominator, are the centres where the edge's column, written with Fractions, is whole."""
    import math

    from cgtutor.kinds.shading.shading_count import _edge_centres

    half = Fraction(1, 2)
    a = (Fraction(a[0]), Fraction(a[1]))
    b = (Fraction(b[0]), Fraction(b[1]))
    if through:  # an edge through two pixel centres, so that some centres lie on it
        a = (math.floor(a[0]) + half, math.floor(a[1]) + half)
        b = (math.floor(b[0]) + half, math.floor(b[1]) + 3 * half)
    want = set()
    for j in range(height):
        for i in range(width):
            cx, cy = i + half, j + half
            on_line = (b[0] - a[0]) * (cy - a[1]) == (b[1] - a[1]) * (cx - a[0])
            between = min(a[0], b[0]) <= cx <= max(a[0], b[0]) and min(a[1], b[1]) <= cy <= max(
                a[1], b[1]
            )
            if on_line and between and a != b:
                want.add((i, j))
    if a == b:
        return  # not an edge (the caller's triangles have three distinct corners)
    assert _edge_centres(a, b, width, height) == want
