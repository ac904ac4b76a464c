"""Tests for cgtutor.math.shading: evaluation counts (docs/conventions.md §2) and coverage (§3).

Expected values are quoted from docs/conventions.md (the Mesa llvmpipe measurements), counted by
hand
(the arithmetic is in the comments), or computed by the brute-force Fraction oracle below,
which tests every pixel centre with exact edge functions and shares no code with the module.
"""

from __future__ import annotations

import doctest
import itertools
from decimal import Decimal
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from cgtutor.errors import DomainError
from cgtutor.math import shading
from cgtutor.math.shading import (
    Coverage,
    Shading,
    SphereSize,
    coverage,
    coverage_float,
    evaluations_per_triangle,
    mesh_evaluations,
    sphere_for_triangles,
    uv_sphere,
)

F = Fraction  # short name for the many exact constants below

# --------------------------------------------------------------------------------------------
# Independent oracle: every pixel centre, exact Fraction edge functions, docs/conventions.md §3 rule
# --------------------------------------------------------------------------------------------


def frac(value) -> F:
    return F(value) if not isinstance(value, str) else F(value.strip())


def ccw(points):
    """Points as Fractions, in counter-clockwise order (polygon given as a convex ring)."""
    P = [(frac(x), frac(y)) for x, y in points]
    n = len(P)
    # shoelace: twice the signed area, positive for counter-clockwise order
    area2 = sum(P[k][0] * P[(k + 1) % n][1] - P[(k + 1) % n][0] * P[k][1] for k in range(n))
    return (P if area2 > 0 else P[::-1]), area2 != 0


def oracle_polygon(points, width, height):
    """Coverage of a convex polygon: centre inside every edge, ties by the top-left rule."""
    P, nondegenerate = ccw(points)
    mask = np.zeros((height, width), dtype=bool)
    if not nondegenerate:
        return mask
    n = len(P)
    for j in range(height):
        for i in range(width):
            cx, cy = F(2 * i + 1, 2), F(2 * j + 1, 2)
            inside = True
            for k in range(n):
                (xa, ya), (xb, yb) = P[k], P[(k + 1) % n]
                dx, dy = xb - xa, yb - ya
                E = dx * (cy - ya) - dy * (cx - xa)
                counts_on_edge = dy < 0 or (dy == 0 and dx > 0)
                if not (E > 0 or (E == 0 and counts_on_edge)):
                    inside = False
                    break
            mask[j, i] = inside
    return mask


def oracle(vertices, width, height):
    return oracle_polygon(vertices, width, height)


def convex_hull(points):
    """Andrew's monotone chain, counter-clockwise, collinear points dropped."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


# --------------------------------------------------------------------------------------------
# Strategies: vertices on the integer, half-integer and 1/256 grids, in varied input types
# --------------------------------------------------------------------------------------------

SMALL = 8  # viewport side used with the oracle


def as_input(value: F, kind: str):
    if kind == "fraction":
        return value
    if kind == "str":
        return str(value)  # "3/256" or "5"
    if kind == "float":
        return float(value)  # exact: dyadic with a small numerator
    if kind == "decimal":
        return Decimal(value.numerator) / Decimal(value.denominator)  # exact for 2^-k
    return int(value) if value.denominator == 1 else value


@st.composite
def grid_points(draw, n, lo=-3, hi=SMALL + 3):
    den = draw(st.sampled_from([1, 2, 256]))
    kind = draw(st.sampled_from(["fraction", "str", "float", "decimal", "int"]))
    pts = []
    for _ in range(n):
        x = F(draw(st.integers(lo * den, hi * den)), den)
        y = F(draw(st.integers(lo * den, hi * den)), den)
        pts.append((x, y))
    return pts, kind


def to_inputs(pts, kind):
    return [(as_input(x, kind), as_input(y, kind)) for x, y in pts]


# --------------------------------------------------------------------------------------------
# docs/conventions.md §3: every Mesa value
# --------------------------------------------------------------------------------------------

MESA_CASES = [
    ([(0, 0), (5, 0), (5, 5)], 5, 5, 15),
    ([(0, 5), (0, 0), (5, 5)], 5, 5, 10),
    ([(0.5, 0.5), (6.5, 0.5), (0.5, 6.5)], 8, 8, 21),
    ([(0.5, 6.5), (6.5, 6.5), (6.5, 0.5)], 8, 8, 15),
    ([(1, 1), (12, 3), (4, 14)], 16, 16, 69),
]


@pytest.mark.parametrize(("tri", "width", "height", "expected"), MESA_CASES)
def test_mesa_values(tri, width, height, expected):
    for func in (coverage, coverage_float):
        result = func(tri, width, height)
        assert result.count == expected
        assert int(result.mask.sum()) == expected
        assert result.mask.shape == (height, width)
    assert np.array_equal(coverage(tri, width, height).mask, oracle(tri, width, height))


def test_mesa_split_square_no_pixel_twice():
    lower = coverage([(0, 0), (5, 0), (5, 5)], 5, 5).mask
    upper = coverage([(0, 5), (0, 0), (5, 5)], 5, 5).mask
    assert not (lower & upper).any()
    assert int((lower | upper).sum()) == 25  # 15 + 10, the whole 5 x 5 square
    assert (lower | upper).all()


def test_mesa_diagonal_owner():
    # (0,0),(5,0),(5,5): pixels with j <= i (the diagonal centres (k+1/2, k+1/2) lie on the
    # edge (5,5)->(0,0), which runs downward: a left edge, so they count): 5+4+3+2+1 = 15.
    mask = coverage([(0, 0), (5, 0), (5, 5)], 5, 5).mask
    j, i = np.indices((5, 5))
    assert np.array_equal(mask, j <= i)


# --------------------------------------------------------------------------------------------
# Hand-checked cases and ties
# --------------------------------------------------------------------------------------------


def test_small_right_triangle_and_partner():
    # (0,0),(2,0),(0,2): centre (1/2,1/2) has x+y = 1 < 2: inside. (3/2,1/2) and (1/2,3/2)
    # lie on x+y = 2, the edge (2,0)->(0,2), which runs upward: excluded. Count 1.
    a = coverage([(0, 0), (2, 0), (0, 2)], 2, 2)
    assert a.count == 1 and a.mask[0, 0]
    # Partner (2,2),(0,2),(2,0) (CCW): (3/2,3/2) strictly inside; the two tie centres lie on
    # (0,2)->(2,0), running downward: included. Count 3; together 4 = the 2 x 2 viewport.
    b = coverage([(2, 2), (0, 2), (2, 0)], 2, 2)
    assert b.count == 3
    assert not (a.mask & b.mask).any() and (a.mask | b.mask).all()


def test_tie_horizontal_and_diagonal_edges_rectangle_split():
    # Rectangle [1/2, 7/2] x [1/2, 5/2]: its bottom (y = 1/2) and left (x = 1/2) edges count,
    # right (x = 7/2) and top (y = 5/2) do not, so centres x in {1/2, 3/2, 5/2},
    # y in {1/2, 3/2}: 6 pixels.
    lower = coverage([("0.5", "0.5"), ("3.5", "0.5"), ("3.5", "2.5")], 5, 4)
    upper = coverage([("0.5", "0.5"), ("3.5", "2.5"), ("0.5", "2.5")], 5, 4)
    # Lower triangle, diagonal (7/2,5/2)->(1/2,1/2) runs downward (counts):
    # row y=1/2: x = 1/2 (on the diagonal), 3/2, 5/2 -> 3; row y=3/2: needs
    # 1/2 + 2/3 (x - 1/2) <= 3/2, x >= 2 -> x = 5/2 -> 1. Total 4, leaving 2 for the upper.
    assert lower.count == 4
    assert upper.count == 2
    assert not (lower.mask & upper.mask).any()
    assert int((lower.mask | upper.mask).sum()) == 6
    assert lower.mask[0, 0] and not upper.mask[0, 0]  # (1/2,1/2) sits on the bottom edge


def test_tie_vertical_edge():
    # Shared vertical edge x = 7/2 from (7/2,0) to (7/2,4). Right triangle (7/2,0),(6,2),(7/2,4)
    # (CCW): the edge runs downward (left edge), so centres on x = 7/2 count.
    # Rows y = 1/2, 3/2, 5/2, 7/2 reach x <= 7/2 + 5/4 * min(y, 4 - y) = 33/8, 43/8, 43/8, 33/8:
    # centres 7/2 | 7/2, 9/2 | 7/2, 9/2 | 7/2 -> 6.
    right = coverage([(F(7, 2), 0), (6, 2), (F(7, 2), 4)], 7, 4)
    # Left triangle (7/2,0),(7/2,4),(1,2): the shared edge runs upward (right edge): excluded.
    # Rows reach x >= 7/2 - 5/4 * min(y, 4 - y) = 23/8, 13/8, 13/8, 23/8: centre 5/2 in the
    # middle rows only -> 2.
    left = coverage([(F(7, 2), 0), (F(7, 2), 4), (1, 2)], 7, 4)
    assert right.count == 6
    assert left.count == 2
    assert right.mask[:, 3].all() and not left.mask[:, 3].any()
    assert not (left.mask & right.mask).any()


def test_fan_with_vertex_on_pixel_centre():
    # Eight triangles around the centre (5/2, 5/2) of pixel (2, 2), ring on the square
    # [1/2, 9/2]^2: the square covers centres 1/2..7/2 in x and y (its right and top edges do
    # not count): 16 pixels, each exactly once, the centre pixel included.
    c = (F(5, 2), F(5, 2))
    h = F(1, 2)
    ring = [(h, h), (5 * h, h), (9 * h, h), (9 * h, 5 * h)]
    ring += [(9 * h, 9 * h), (5 * h, 9 * h), (h, 9 * h), (h, 5 * h)]
    masks = [coverage([c, ring[k], ring[(k + 1) % 8]], 6, 6).mask for k in range(8)]
    total = np.sum(masks, axis=0)
    assert total.max() == 1
    assert int(total.sum()) == 16
    assert total[2, 2] == 1
    assert np.array_equal(total.astype(bool), oracle_polygon(ring, 6, 6))


# --------------------------------------------------------------------------------------------
# Property tests against the oracle
# --------------------------------------------------------------------------------------------


@settings(deadline=None, max_examples=150)
@given(grid_points(3), st.integers(1, SMALL), st.integers(1, SMALL))
def test_exact_matches_oracle(data, width, height):
    pts, kind = data
    tri = to_inputs(pts, kind)
    result = coverage(tri, width, height)
    expected = oracle(pts, width, height)
    assert np.array_equal(result.mask, expected)
    assert result.count == int(expected.sum())


@settings(deadline=None, max_examples=60)
@given(grid_points(3))
def test_winding_and_vertex_order_do_not_matter(data):
    pts, kind = data
    tri = to_inputs(pts, kind)
    masks = [coverage(list(p), SMALL, SMALL).mask for p in itertools.permutations(tri)]
    for mask in masks[1:]:
        assert np.array_equal(mask, masks[0])


@settings(deadline=None, max_examples=100)
@given(grid_points(3))
def test_float_path_agrees_on_grid_vertices(data):
    # Small coordinates on the 1/256 grid: every float64 edge-function product is exact,
    # so the textbook path must agree with the exact one.
    pts, kind = data
    tri = to_inputs(pts, kind)
    assert np.array_equal(coverage_float(tri, SMALL, SMALL).mask, coverage(tri, SMALL, SMALL).mask)


@settings(deadline=None, max_examples=80)
@given(grid_points(7), st.booleans())
def test_fans_count_every_pixel_once(data, around_centre):
    pts, kind = data
    hull = convex_hull(pts)
    assume(len(hull) >= 3)
    if around_centre:
        # Centre near the centroid, rounded to the 1/256 grid; must be strictly inside.
        cx = sum(p[0] for p in hull) / len(hull)
        cy = sum(p[1] for p in hull) / len(hull)
        c = (F(round(cx * 256), 256), F(round(cy * 256), 256))
        n = len(hull)
        strictly_inside = all(
            (hull[(k + 1) % n][0] - hull[k][0]) * (c[1] - hull[k][1])
            - (hull[(k + 1) % n][1] - hull[k][1]) * (c[0] - hull[k][0])
            > 0
            for k in range(n)
        )
        assume(strictly_inside)
        fan = [(c, hull[k], hull[(k + 1) % n]) for k in range(n)]
    else:
        fan = [(hull[0], hull[k], hull[k + 1]) for k in range(1, len(hull) - 1)]
    masks = [coverage(to_inputs(t, kind), SMALL, SMALL).mask for t in fan]
    total = np.sum(masks, axis=0)
    assert total.max() <= 1
    assert np.array_equal(total.astype(bool), oracle_polygon(hull, SMALL, SMALL))


@settings(deadline=None, max_examples=80)
@given(grid_points(4))
def test_convex_quad_split_along_either_diagonal(data):
    pts, kind = data
    q = convex_hull(pts)
    assume(len(q) == 4)
    unions = []
    for a, b, c, d in (q, q[1:] + q[:1]):  # split along a-c
        m1 = coverage(to_inputs([a, b, c], kind), SMALL, SMALL).mask
        m2 = coverage(to_inputs([a, c, d], kind), SMALL, SMALL).mask
        assert not (m1 & m2).any()
        unions.append(m1 | m2)
    assert np.array_equal(unions[0], unions[1])
    assert np.array_equal(unions[0], oracle_polygon(q, SMALL, SMALL))


@settings(deadline=None, max_examples=60)
@given(grid_points(3, lo=0, hi=3))
def test_snap_is_identity_on_the_grid(data):
    pts, kind = data
    tri = to_inputs(pts, kind)
    assert np.array_equal(coverage(tri, 4, 4, snap=256).mask, coverage(tri, 4, 4).mask)


# --------------------------------------------------------------------------------------------
# Exactness: decimals, huge and tiny coordinates, both integer paths
# --------------------------------------------------------------------------------------------


def test_decimal_vertices_exact_where_float_errs():
    # (1.6,0.4),(1.8,1.0),(0.4,1.6) is counter-clockwise (2*area = 24/25). The centre (1/2,3/2)
    # of pixel (0,1) lies exactly on x + y = 2, the edge (0.4,1.6)->(1.6,0.4) that runs
    # downward (left edge): it counts. Other edges there: 0.2*1.1 + 0.6*1.1 = 0.88 > 0 and
    # -1.4*0.5 + 0.6*1.3 = 0.08 > 0. Pixel (1,0), centre (3/2,1/2), is on the same edge and
    # inside the others (0.08, 0.88): counts too. Exact count 2.
    tri = [("1.6", "0.4"), ("1.8", "1.0"), ("0.4", "1.6")]
    P = [(F(x), F(y)) for x, y in tri]
    (xa, ya), (xb, yb) = P[2], P[0]
    assert (xb - xa) * (F(3, 2) - ya) - (yb - ya) * (F(1, 2) - xa) == 0  # exactly on the edge
    exact = coverage(tri, 3, 3)
    assert exact.count == 2
    assert exact.mask[1, 0] and exact.mask[0, 1]
    assert np.array_equal(exact.mask, oracle(tri, 3, 3))
    # Same triangle as Decimals and as Fractions: identical.
    as_decimal = [(Decimal(x), Decimal(y)) for x, y in tri]
    assert np.array_equal(coverage(as_decimal, 3, 3).mask, exact.mask)
    assert np.array_equal(coverage(P, 3, 3).mask, exact.mask)
    # float64: 0.4, 1.6, ... are rounded and the edge function at (1/2,3/2) comes out about
    # -1.2e-16 < 0, so the textbook path loses pixel (0,1).
    flt = coverage_float(tri, 3, 3)
    assert flt.count == 1
    assert not flt.mask[1, 0]


def test_tiny_fraction_decides_the_diagonal():
    # (0,0),(4,4-eps),(0,4), eps = 1e-30 (CCW). On the centre (c,c), c = k+1/2, the edge
    # from (0,0) gives E = 4c - (4-eps)c = eps*c > 0: strictly inside, so the 4 diagonal
    # pixels count: 6 above the diagonal + 4 on it = 10. With eps = 0 the diagonal is a tie
    # on an upward (right) edge: 6. float64 rounds 4 - 1e-30 to 4 and gets 6.
    eps = F(1, 10**30)
    tri = [(0, 0), (4, 4 - eps), (0, 4)]
    assert coverage(tri, 4, 4).count == 10
    assert coverage([(0, 0), ("4", "3." + "9" * 30), (0, 4)], 4, 4).count == 10
    assert coverage([(0, 0), (4, 4), (0, 4)], 4, 4).count == 6
    assert coverage_float(tri, 4, 4).count == 6
    # eps of the other sign puts the diagonal strictly outside: 6.
    assert coverage([(0, 0), (4, 4 + eps), (0, 4)], 4, 4).count == 6


HUGE_CASES = [
    # Covers the whole 8 x 8 viewport: 64.
    [(-1e12, -1e12), (1e12, -1e12), (0, 1e12)],
    # Left edge exactly on x = 1/2 (it runs downward: the column i = 0 counts).
    [(0.5, -1e12), (1e12, -1e12), (0.5, 1e12)],
    # Right edge exactly on x = 5/2 from far away (runs upward: column i = 2 excluded).
    [(2.5, -(10**15)), (F(5, 2), 10**15), (-(10**15), 0)],
    # Edge through centres with slope 1 from 1e12 away, plus a tiny offset vertex.
    [(-(10**12) + F(1, 2), -(10**12) + F(1, 2)), (10**12, 10**12 + F(1, 2)), (-(10**12), 10**12)],
    [(F(1, 10**40), 0), (8, F(1, 3)), (F(7, 3), 8)],
]


@pytest.mark.parametrize("tri", HUGE_CASES)
def test_huge_and_tiny_coordinates_match_oracle(tri):
    result = coverage(tri, 8, 8)
    assert np.array_equal(result.mask, oracle(tri, 8, 8))


def test_huge_cases_by_hand():
    assert coverage(HUGE_CASES[0], 8, 8).count == 64
    assert coverage(HUGE_CASES[1], 8, 8).count == 64  # column 0 on the left edge counts
    # Third: right edge x = 5/2 excluded, so columns 0 and 1 only (the far vertex at x=-1e15
    # puts every other edge far away): 2 columns x 8 rows = 16.
    assert coverage(HUGE_CASES[2], 8, 8).count == 16


@pytest.mark.parametrize(
    "tri",
    [
        MESA_CASES[4][0],
        [("0.1", "0.2"), ("7.3", "1.9"), ("2.6", "7.7")],
        [(F(1, 3), F(1, 7)), (F(22, 3), F(5, 11)), (F(5, 13), F(60, 7))],
        [(0.5, 0.5), (7.5, 3.5), (3.5, 7.5)],
    ],
)
def test_object_path_matches_int64_path(tri, monkeypatch):
    fast = coverage(tri, 8, 8)
    monkeypatch.setattr(shading, "INT64_MAX", 0)  # no bound can pass: exact Python ints
    slow = coverage(tri, 8, 8)
    assert np.array_equal(fast.mask, slow.mask)
    assert fast.count == slow.count
    assert np.array_equal(slow.mask, oracle(tri, 8, 8))


def test_large_viewport_half_square():
    # (0,0),(n,0),(n,n) covers the pixels with j <= i: n(n+1)/2; its partner j > i: n(n-1)/2.
    n = 4096
    lower = coverage([(0, 0), (n, 0), (n, n)], n, n)
    upper = coverage([(0, n), (0, 0), (n, n)], n, n)
    assert lower.count == n * (n + 1) // 2 == 8_390_656
    assert upper.count == n * (n - 1) // 2
    assert int(lower.mask.sum()) == lower.count
    assert not (lower.mask & upper.mask).any()
    assert coverage_float([(0, 0), (n, 0), (n, n)], n, n).count == lower.count


# --------------------------------------------------------------------------------------------
# Snapping
# --------------------------------------------------------------------------------------------


def test_snap_rounds_half_to_even():
    # B.x = 7/2 + 1/512 is 896.5 steps of 1/256: half to even gives 896 (B.x = 7/2),
    # half away from zero would give 897 (B.x = 7/2 + 1/256).
    tri = [(F(1, 2), F(1, 2)), (F(7, 2) + F(1, 512), F(7, 2)), (F(1, 2), F(7, 2))]
    even = [(F(1, 2), F(1, 2)), (F(7, 2), F(7, 2)), (F(1, 2), F(7, 2))]
    away = [(F(1, 2), F(1, 2)), (F(7, 2) + F(1, 256), F(7, 2)), (F(1, 2), F(7, 2))]
    # "even": (3/2,3/2), (5/2,5/2) lie on the upward edge A->B (excluded); centres with
    # x >= 1/2, x < y < 7/2: (1/2,3/2), (1/2,5/2), (3/2,5/2) -> 3.
    # "away": A->B tilts right, the two diagonal centres are strictly inside -> 5.
    assert coverage(even, 5, 5).count == 3
    assert coverage(away, 5, 5).count == 5
    assert np.array_equal(coverage(even, 5, 5).mask, oracle(even, 5, 5))
    assert np.array_equal(coverage(away, 5, 5).mask, oracle(away, 5, 5))
    assert np.array_equal(coverage(tri, 5, 5, snap=256).mask, coverage(even, 5, 5).mask)
    assert coverage(tri, 5, 5).count == 5  # unsnapped: tilted right as well


def test_snap_changes_a_tie():
    # 4 - 1/1024 snaps to 4 on the 1/256 grid: the diagonal becomes a tie (see the tiny
    # fraction test): 10 without snapping, 6 with.
    tri = [(0, 0), (4, 4 - F(1, 1024)), (0, 4)]
    assert coverage(tri, 4, 4).count == 10
    assert coverage(tri, 4, 4, snap=shading.MESA_SUBPIXEL_STEPS).count == 6


# --------------------------------------------------------------------------------------------
# Degenerate, clipped and tiny viewports
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "tri",
    [
        [(0, 0), (1, 1), (2, 2)],
        [(F(1, 2), F(1, 2)), (F(3, 2), F(3, 2)), (F(7, 2), F(7, 2))],  # through centres
        [(1, 1), (1, 1), (3, 0)],
        [(2, 2), (2, 2), (2, 2)],
        [("0.1", "0.2"), ("0.3", "0.6"), ("0.7", "1.4")],  # collinear in decimals
    ],
)
def test_zero_area_covers_nothing(tri):
    result = coverage(tri, 4, 4)
    assert result.count == 0
    assert result.mask.shape == (4, 4) and not result.mask.any()
    if tri[0] != ("0.1", "0.2"):  # float64 cannot see the decimal triangle as degenerate
        assert coverage_float(tri, 4, 4).count == 0


def test_fully_outside():
    assert coverage([(10, 10), (12, 10), (10, 12)], 4, 4).count == 0
    assert coverage([(-5, 0), (-1, 0), (-1, 3)], 4, 4).count == 0
    assert coverage([(0, -3), (4, -3), (2, "0.5")], 4, 4).count == 0  # top tip on y = 1/2
    assert coverage_float([(10, 10), (12, 10), (10, 12)], 4, 4).count == 0


def test_partially_outside():
    # Covers the whole 4 x 4 viewport.
    assert coverage([(-5, -5), (20, -5), (-5, 20)], 4, 4).count == 16
    # (-2,0),(2,0),(-2,4): hypotenuse x + y = 2 runs upward (excluded); inside the viewport
    # only (1/2,1/2) has x + y < 2: count 1.
    assert coverage([(-2, 0), (2, 0), (-2, 4)], 3, 3).count == 1


@settings(deadline=None, max_examples=60)
@given(grid_points(3, lo=-6, hi=12), st.integers(0, 4), st.integers(0, 4))
def test_clipping_equals_cropping(data, shift_x, shift_y):
    # Moving the triangle by whole pixels into a larger viewport and cropping gives the same.
    pts, kind = data
    small = coverage(to_inputs(pts, kind), 6, 6).mask
    moved = [(x + shift_x, y + shift_y) for x, y in pts]
    big = coverage(to_inputs(moved, kind), 6 + shift_x, 6 + shift_y).mask
    assert np.array_equal(big[shift_y:, shift_x:], small)


def test_one_pixel_viewports():
    # (0,0),(1,0),(0,1): the centre (1/2,1/2) lies on the upward edge (1,0)->(0,1): 0.
    # Its partner (1,1),(0,1),(1,0) has that edge running downward: 1.
    assert coverage([(0, 0), (1, 0), (0, 1)], 1, 1).count == 0
    assert coverage([(1, 1), (0, 1), (1, 0)], 1, 1).count == 1
    assert coverage([(-9, -9), (9, -9), (0, 9)], 1, 1).mask.shape == (1, 1)
    assert coverage([(-9, -9), (9, -9), (0, 9)], 1, 1).count == 1
    # Tall and wide strips: (0,0),(1,0),(1,5) in 1 x 5: centres (1/2, j+1/2) are below the
    # edge y = 5x, i.e. j + 1/2 <= 5/2 -> j = 0, 1, 2 (j = 2 on the downward edge): 3.
    tall = coverage([(0, 0), (1, 0), (1, 5)], 1, 5)
    assert tall.mask.shape == (5, 1) and tall.count == 3
    wide = coverage([(0, 0), (5, 0), (0, 1)], 5, 1)
    # centres (i+1/2, 1/2) with x/5 + y < 1 strictly (edge (5,0)->(0,1) runs upward):
    # i + 1/2 < 5/2 -> i = 0, 1 (i = 2 is on the edge): 2.
    assert wide.mask.shape == (1, 5) and wide.count == 2


def test_mask_is_read_only_and_coverage_fields():
    result = coverage([(0, 0), (5, 0), (5, 5)], 5, 5)
    assert isinstance(result, Coverage) and isinstance(result.count, int)
    assert result.mask.dtype == np.bool_
    with pytest.raises(ValueError):
        result.mask[0, 0] = False


def test_mask_row_zero_is_the_bottom_row():
    # A thin triangle along the bottom: only row j = 0 (centre y = 1/2).
    result = coverage([(0, 0), (4, 0), (0, 1)], 4, 3)
    assert result.mask[0].any() and not result.mask[1:].any()


# --------------------------------------------------------------------------------------------
# Invalid input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "tri",
    [
        [(0, 0), (1, 0)],
        [(0, 0), (1, 0), (0, 1), (1, 1)],
        [(0, 0), (1, 0), (0, 1, 2)],
        [(0, 0), (1, 0), (0, float("nan"))],
        [(0, 0), (1, 0), (0, float("inf"))],
        [(0, 0), (1, 0), (0, Decimal("NaN"))],
        [(0, 0), (1, 0), (0, "abc")],
        [(0, 0), (1, 0), (0, "1/0")],
        [(0, 0), (1, 0), (0, "__import__('os')")],
        [(0, 0), (1, 0), (0, "1e999999")],
        [(0, 0), (1, 0), (0, Decimal("1e999999"))],
        [(0, 0), (1, 0), (0, True)],
        [(0, 0), (1, 0), (0, None)],
        [(0, 0), (1, 0), "01"],
        "triangle",
        5,
    ],
)
def test_invalid_vertices(tri):
    for func in (coverage, coverage_float):
        with pytest.raises(DomainError) as err:
            func(tri, 4, 4)
        assert str(err.value).endswith(".")


@pytest.mark.parametrize(("width", "height"), [(0, 4), (4, 0), (-1, 4), (1.5, 4), (True, 4)])
def test_invalid_viewport(width, height):
    with pytest.raises(DomainError):
        coverage([(0, 0), (1, 0), (0, 1)], width, height)
    with pytest.raises(DomainError):
        coverage_float([(0, 0), (1, 0), (0, 1)], width, height)


@pytest.mark.parametrize("snap", [0, -256, 1.5, True])
def test_invalid_snap(snap):
    with pytest.raises(DomainError):
        coverage([(0, 0), (1, 0), (0, 1)], 4, 4, snap=snap)


def test_numpy_inputs():
    tri = np.array([[1, 1], [12, 3], [4, 14]])
    assert coverage(tri, np.int64(16), 16).count == 69
    assert coverage(tri.astype(np.float32), 16, 16).count == 69


def test_float_path_too_large_for_float64():
    with pytest.raises(DomainError):
        coverage_float([(0, 0), (10**400, 0), (0, 1)], 4, 4)


# --------------------------------------------------------------------------------------------
# Evaluation counts and UV spheres (docs/conventions.md §2)
# --------------------------------------------------------------------------------------------


def test_evaluations_per_triangle():
    assert evaluations_per_triangle(Shading.FLAT) == 1
    assert evaluations_per_triangle(Shading.GOURAUD) == 3
    assert evaluations_per_triangle("phong", covered_pixels=69) == 69
    assert evaluations_per_triangle("Gouraud", covered_pixels=5) == 3
    assert evaluations_per_triangle(Shading.PHONG, covered_pixels=0) == 0
    with pytest.raises(DomainError):
        evaluations_per_triangle(Shading.PHONG)
    with pytest.raises(DomainError):
        evaluations_per_triangle("toon")
    with pytest.raises(DomainError):
        evaluations_per_triangle(Shading.PHONG, covered_pixels=-1)
    with pytest.raises(DomainError):
        evaluations_per_triangle(Shading.PHONG, covered_pixels=2.5)


def test_mesh_evaluations():
    # The slides' sphere: s = 16, r = 9: 256 triangles, 16*8 + 2 = 130 vertices.
    assert mesh_evaluations(Shading.FLAT, triangles=256, vertices=130) == 256
    assert mesh_evaluations(Shading.GOURAUD, triangles=256, vertices=130) == 130
    assert mesh_evaluations(Shading.GOURAUD, triangles=256, vertices=130, shared=False) == 768
    assert mesh_evaluations("phong", triangles=256, vertices=130, covered_pixels=9000) == 9000
    assert mesh_evaluations("flat", triangles=0, vertices=0) == 0
    with pytest.raises(DomainError):
        mesh_evaluations(Shading.PHONG, triangles=256, vertices=130)
    with pytest.raises(DomainError):
        mesh_evaluations(Shading.FLAT, triangles=-1, vertices=3)
    with pytest.raises(DomainError):
        mesh_evaluations(Shading.GOURAUD, triangles=2, vertices=7)  # more than 3*2
    with pytest.raises(DomainError):
        mesh_evaluations(Shading.GOURAUD, triangles=2, vertices=2)  # fewer than 3
    with pytest.raises(DomainError):
        mesh_evaluations(Shading.GOURAUD, triangles=0, vertices=3)


def test_uv_sphere():
    # 2*s*(r-1) triangles, s*(r-1)+2 vertices (docs/conventions.md §2).
    assert uv_sphere(16, 9) == SphereSize(16, 9, 256, 130, 768)
    # s = 3, r = 2: a triangular bipyramid: 2*3*1 = 6 triangles, 3 + 2 = 5 vertices.
    assert uv_sphere(3, 2) == SphereSize(3, 2, 6, 5, 18)
    for bad in [(2, 9), (16, 1), (16.0, 9), (16, True)]:
        with pytest.raises(DomainError):
            uv_sphere(*bad)


@pytest.mark.parametrize(
    ("n", "slices", "rings", "vertices"),
    [
        (256, 16, 9, 16 * 8 + 2),
        (1024, 32, 17, 32 * 16 + 2),
        (16384, 128, 65, 128 * 64 + 2),
        (16, 4, 3, 4 * 2 + 2),  # smallest: k = 2
    ],
)
def test_sphere_for_triangles(n, slices, rings, vertices):
    sphere = sphere_for_triangles(n)
    assert (sphere.slices, sphere.rings, sphere.triangles) == (slices, rings, n)
    assert sphere.vertices == vertices
    assert sphere.unshared_vertices == 3 * n


@pytest.mark.parametrize("n", [0, 4, 100 + 1, 255, 257, 512, -256, 256.0])
def test_sphere_for_triangles_rejects(n):
    # 4 = 4*1^2 would need 2 slices; 512 = 4*128 is not four times a square.
    with pytest.raises(DomainError):
        sphere_for_triangles(n)


def test_docstring_examples():
    failures, tried = doctest.testmod(shading)
    assert tried > 0 and failures == 0
