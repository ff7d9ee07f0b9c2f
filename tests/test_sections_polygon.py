"""SymmetricPolygon: convergence to the circle, an independent Sutherland–Hodgman clip,
hand-worked non-convex and rectangular cases, and the validation of the offsets.

Tolerances: where no comment says otherwise, 1e-15 to 1e-13 relative (or absolute on O(1)
numbers) is the round-off of the few dozen double-precision operations on each side; the
expected values are exact closed forms, so nothing larger should be needed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.sections import Circle, Rectangle, Section, SymmetricPolygon


def circle_offsets(n: int, r: float = 1.0) -> np.ndarray:
    theta = np.linspace(-np.pi / 2, np.pi / 2, n)
    pts = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
    pts[[0, -1], 0] = 0.0
    return pts


def sutherland_hodgman(poly: np.ndarray, n: np.ndarray, d: float) -> list[np.ndarray]:
    """Clip a polygon (list of (y, z)) to n·p <= d, one vertex at a time (reference)."""
    out: list[np.ndarray] = []
    m = len(poly)
    for i in range(m):
        a, b = poly[i], poly[(i + 1) % m]
        sa, sb = float(n @ a) - d, float(n @ b) - d
        if sa <= 0:
            out.append(a)
        if (sa < 0 < sb) or (sb < 0 < sa):
            out.append(a + sa / (sa - sb) * (b - a))
    return out


def reference(poly: np.ndarray, n: np.ndarray, d: float) -> dict[str, float]:
    """Area, centroid, wetted outline and chord of the clipped polygon, by plain loops."""
    pts = sutherland_hodgman(poly, n, d)
    if len(pts) < 3:
        return dict(area=0.0, y_b=0.0, z_b=0.0, wet=0.0, chord=0.0)
    area = qy = qz = wet = chord = 0.0
    along = np.array([n[1], -n[0]])
    for i in range(len(pts)):
        a, b = pts[i], pts[(i + 1) % len(pts)]
        cr = a[0] * b[1] - b[0] * a[1]
        area += cr / 2
        qy += (a[0] + b[0]) * cr / 6
        qz += (a[1] + b[1]) * cr / 6
        on_line = abs(n @ a - d) < 1e-12 and abs(n @ b - d) < 1e-12
        if on_line:  # chords run in −v; the bridges of a non-convex clip cancel in pairs
            chord -= (b - a) @ along
        else:
            wet += math.hypot(*(b - a))
    return dict(area=area, y_b=qy / area, z_b=qz / area, wet=wet, chord=chord)


def test_regular_polygon_converges_to_the_circle_at_second_order() -> None:
    circle = Circle(2.0)
    rng = np.random.default_rng(7)
    z = rng.uniform(-0.95, 0.95, 400)
    phi = rng.uniform(-np.pi, np.pi, 400)
    exact = circle.immersion(z, np.sin(phi), np.cos(phi))
    sizes = np.array([16, 32, 64, 128, 256])
    errors = {
        name: [] for name in ("area", "wetted_perimeter", "waterline", "z_b", "roll_stiffness")
    }
    for n in sizes:
        poly = SymmetricPolygon(circle_offsets(n // 2 + 1))  # n vertices in all
        got = poly.immersion(z, np.sin(phi), np.cos(phi))
        for name, errs in errors.items():
            errs.append(np.max(np.abs(getattr(got, name) - getattr(exact, name))))
    # Inscribed polygon: the gap between chord and arc is R(1 − cos(π/n)) ~ π²R/(2n²), so
    # every quantity's worst error over many water lines falls as n⁻² (the roll stiffness
    # of the circle is exactly 0, the polygon's is a small residual); the fitted slope
    # of log error on log n should be −2 (±0.25 for the scatter of where the cuts fall).
    for name, errs in errors.items():
        slope = np.polyfit(np.log(sizes), np.log(errs), 1)[0]
        assert -2.25 < slope < -1.75, (name, slope, errs)
    # The polygon lies inside the circle, so the immersed parts differ by the part of the
    # (circle − polygon) lens area below the water line: never more than the whole of it.
    defect = np.pi - 0.5 * sizes * np.sin(2 * np.pi / sizes)
    assert np.all(np.array(errors["area"]) <= defect * (1 + 1e-12))


def test_full_properties_of_the_inscribed_polygon() -> None:
    n = 64
    poly = SymmetricPolygon(circle_offsets(n // 2 + 1))
    assert poly.area == pytest.approx(0.5 * n * math.sin(2 * math.pi / n), rel=1e-14)
    assert poly.perimeter == pytest.approx(2 * n * math.sin(math.pi / n), rel=1e-14)
    assert poly.breadth == pytest.approx(2.0) and poly.height == pytest.approx(2.0)
    assert poly.centroid[1] == pytest.approx(0.0, abs=1e-15)
    assert poly.vertices.shape == (n, 2)
    assert isinstance(poly, Section)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_agrees_with_an_independent_sutherland_hodgman_clip(seed: int) -> None:
    rng = np.random.default_rng(seed)
    # random star-shaped (hence simple) half outline, generally non-convex, off-centre
    theta = np.sort(rng.uniform(-np.pi / 2, np.pi / 2, 9))
    radius = rng.uniform(0.3, 1.2, theta.size)
    half = np.column_stack([radius * np.cos(theta), radius * np.sin(theta)])
    half = np.vstack([[0.0, -0.8], half, [0.0, 0.9]]) + [0.0, 0.15]
    poly = SymmetricPolygon(half)
    z = rng.uniform(-1.2, 1.2, 40)
    phi = rng.uniform(-np.pi, np.pi, 40)
    got = poly.immersion(z, np.sin(phi), np.cos(phi))
    for k in range(z.size):
        n = np.array([math.sin(phi[k]), math.cos(phi[k])])
        ref = reference(poly.vertices, n, -z[k])
        # 1e-12: both are O(10) floating-point sums of O(1) terms
        assert got.area[k] == pytest.approx(ref["area"], abs=1e-12)
        assert got.wetted_perimeter[k] == pytest.approx(ref["wet"], abs=1e-12)
        assert got.waterline[k] == pytest.approx(ref["chord"], abs=1e-12)
        if ref["area"] > 1e-6:  # the centroid of a sliver is ill-conditioned
            assert got.y_b[k] == pytest.approx(ref["y_b"], abs=1e-9)
            assert got.z_b[k] == pytest.approx(ref["z_b"], abs=1e-9)


def test_non_convex_twin_hull_has_two_chords() -> None:
    # two hulls joined by a deck, a tunnel between them below z = 0
    half = [[0.0, 0.0], [0.5, 0.0], [1.0, -1.0], [1.5, -1.0], [1.5, 1.0], [0.0, 1.0]]
    poly = SymmetricPolygon(half)
    got = poly.immersion(0.5)  # water line z = −0.5
    # each hull: trapezoid with bottom 0.5 (y 1..1.5) and top 0.75 (y 0.75..1.5), depth 0.5
    assert got.area == pytest.approx(2 * 0.5 * (0.5 + 0.75) / 2, rel=1e-14)
    assert got.waterline == pytest.approx(2 * 0.75, rel=1e-14)
    wet_one = 0.5 + 0.5 + math.hypot(0.25, 0.5)  # bottom, outer side, inner slope
    assert got.wetted_perimeter == pytest.approx(2 * wet_one, rel=1e-14)
    # trapezoid centroid above its bottom: d (b + 2a)/(3(a + b)) with b = 0.5, a = 0.75
    zc = -1.0 + 0.5 * (0.5 + 2 * 0.75) / (3 * (0.5 + 0.75))
    assert got.z_b == pytest.approx(zc, rel=1e-13)
    # roll stiffness of two separated water-plane strips: I_w = 2 ∫_{0.75}^{1.5} y² dy
    i_w = 2 * (1.5**3 - 0.75**3) / 3
    assert got.roll_stiffness == pytest.approx(i_w + float(got.area * got.z_b), rel=1e-13)


def test_rectangle_as_polygon_equals_the_closed_form() -> None:
    # two independent methods: edge clipping against the rectangle's column integrals
    rect = Rectangle(1.3, 0.7)
    poly = SymmetricPolygon(rect.half_outline())
    rng = np.random.default_rng(11)
    z = rng.uniform(-0.9, 0.9, 3000)
    phi = rng.uniform(-np.pi, np.pi, 3000)
    c = rng.uniform(0.3, 1.0, 3000)
    a = rect.immersion(z, c * np.sin(phi), c * np.cos(phi))
    b = poly.immersion(z, c * np.sin(phi), c * np.cos(phi))
    for name in ("area", "wetted_perimeter", "waterline", "darea_dzrel", "roll_stiffness"):
        # absolute 1e-13: O(1) quantities from a handful of operations each
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), atol=1e-13, err_msg=name)
    big = a.area > 1e-6  # centroids of slivers are ill-conditioned (quotient of tiny numbers)
    for name in ("y_b", "z_b"):
        np.testing.assert_allclose(getattr(a, name)[big], getattr(b, name)[big], atol=1e-11)


def test_origin_need_not_be_the_centroid() -> None:
    # a square of side 1 whose offsets are measured from a point 0.3 above its bottom
    sq = SymmetricPolygon([[0.0, -0.3], [0.5, -0.3], [0.5, 0.7], [0.0, 0.7]])
    assert sq.centroid[1] == pytest.approx(0.2, rel=1e-14)
    full = sq.immersion(-5.0)
    assert full.z_b == pytest.approx(0.2, rel=1e-14)
    half = sq.immersion(0.0)  # water line through the origin: draft 0.3
    assert half.area == pytest.approx(0.3, rel=1e-14)
    assert half.z_b == pytest.approx(-0.15, rel=1e-14)
    assert half.roll_stiffness == pytest.approx(1 / 12 - 0.3 * 0.15, rel=1e-13)


@pytest.mark.parametrize(
    ("offsets", "match"),
    [
        ([[0, -1], [1, 0]], r"shape \(2, 2\)"),
        ([[0, -1], [1, 0], [0.5, np.nan], [0, 1]], r"half_offsets\[2\].*finite"),
        ([[0.1, -1], [1, 0], [0, 1]], r"half_offsets\[0\].*y = 0"),
        ([[0, -1], [1, 0], [0.2, 1]], r"half_offsets\[2\].*y = 0"),
        ([[0, -1], [1, -0.5], [-0.5, 0], [0, 1]], r"half_offsets\[2\].*y > 0"),
        ([[0, 1], [1, 0], [0, -1]], "keel"),
        ([[0, -1], [1, 0], [1, 0], [0, 1]], "distinct"),
        ([[0, -1], [1, -1], [0.5, 1], [1.2, 0], [0, 1]], "meets edge"),
        ([[0, -1], [1, 0], [0.5, 0], [1.5, 0], [0, 1]], "folds back|meets"),
    ],
)
def test_bad_offsets_are_rejected_with_a_clear_message(offsets: list, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        SymmetricPolygon(np.array(offsets, dtype=float))


def test_half_outline_round_trips() -> None:
    half = circle_offsets(9)
    np.testing.assert_array_equal(SymmetricPolygon(half).half_outline(), half)


def test_vertical_element_is_all_or_nothing_for_every_shape() -> None:
    for section in (Rectangle(1.0, 2.0), SymmetricPolygon(circle_offsets(7))):
        got = section.immersion(np.array([-0.1, 0.0, 0.1]), 0.0, 0.0)
        np.testing.assert_array_equal(got.area, [section.area, 0.0, 0.0])
        np.testing.assert_array_equal(got.darea_dzrel, [0.0, 0.0, 0.0])
        assert np.all(np.isfinite(got.roll_stiffness))


def test_water_line_through_vertices_and_along_faces() -> None:
    # 16-gon with vertices at (±1, 0): the water line z = 0 passes through two vertices
    poly = SymmetricPolygon(circle_offsets(9))
    half = poly.immersion(0.0)
    assert half.area == pytest.approx(poly.area / 2, rel=1e-15)
    assert half.waterline == pytest.approx(2.0, rel=1e-15)
    assert half.wetted_perimeter == pytest.approx(poly.perimeter / 2, rel=1e-15)
    # the rectangle as a polygon on its flat faces, against the closed form's conventions
    rect = Rectangle(1.3, 0.7)
    as_poly = SymmetricPolygon(rect.half_outline())
    for z in (0.35, -0.35):  # bottom, then top, exactly on the water line
        a, b = rect.immersion(z), as_poly.immersion(z)
        for name in ("area", "wetted_perimeter", "waterline", "z_b"):
            assert float(getattr(a, name)) == pytest.approx(float(getattr(b, name)), abs=1e-15)
