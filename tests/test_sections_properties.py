"""Property tests (hypothesis) that every section shape must satisfy.

Checks: bounds, monotonicity and continuity of A_S(Z_rel) through the dry and submerged
limits, dA_S/dZ_rel and the roll stiffness against central finite differences of A_S and
of the buoyancy moment, the dry and wet parts adding up to the whole, roll invariance of
the circle, and the scaling with pitch.
"""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from floatline.sections import Circle, Rectangle, SymmetricPolygon, buoyancy_moment
from floatline.sections.base import Section

SETTINGS = settings(max_examples=60, deadline=None)


@st.composite
def star_polygons(draw: st.DrawFn) -> SymmetricPolygon:
    """Half outlines star-shaped about a point (so simple), generally non-convex."""
    k = draw(st.integers(1, 9))
    angles = sorted(draw(st.lists(st.floats(-1.45, 1.45), min_size=k, max_size=k, unique=True)))
    if len(angles) > 1 and min(np.diff(angles)) < 1e-3:
        angles = list(np.linspace(-1.4, 1.4, k))
    radii = draw(st.lists(st.floats(0.2, 1.5), min_size=k + 2, max_size=k + 2))
    shift = draw(st.floats(-0.3, 0.3))
    half = [[0.0, -radii[0]]]
    half += [[r * math.cos(a), r * math.sin(a)] for r, a in zip(radii[1:], angles, strict=False)]
    half += [[0.0, radii[-1]]]
    return SymmetricPolygon(np.array(half) + [0.0, shift])


shapes = st.one_of(
    st.floats(0.05, 20.0).map(Circle),
    st.tuples(st.floats(0.05, 20.0), st.floats(0.05, 20.0)).map(lambda bh: Rectangle(*bh)),
    star_polygons(),
)


def extent(section: Section) -> float:
    pts = section.half_outline()
    return float(np.max(np.hypot(pts[:, 0], pts[:, 1])))


def corners(section: Section) -> np.ndarray:
    """Vertices of the full outline where A_S(d) may have a kink (none for a circle)."""
    if isinstance(section, Circle):
        return np.zeros((0, 2))
    half = section.half_outline()
    return np.vstack([half, half[1:-1] * [-1.0, 1.0]])


def poses(seed: int, n: int, size: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Random (z_rel, t23, t33): any roll, pitch up to acos(0.1), water line anywhere."""
    rng = np.random.default_rng(seed)
    phi = rng.uniform(-np.pi, np.pi, n)
    c = rng.uniform(0.1, 1.0, n)
    z = rng.uniform(-1.3, 1.3, n) * size * c
    return z, c * np.sin(phi), c * np.cos(phi)


def far_from_corners(section: Section, z, t23, t33, margin) -> np.ndarray:
    """Poses whose water line stays further than ``margin`` from every vertex (and, for a
    circle, further than 2 % of the radius from tangency, where b_w ~ sqrt(distance) has
    unbounded derivatives that spoil finite differences)."""
    c = np.hypot(t23, t33)
    d = -z / c
    if isinstance(section, Circle):
        return np.abs(np.abs(d) - section.radius) > 2e-2 * section.radius
    pts = corners(section)
    u = (t23[:, None] * pts[:, 0] + t33[:, None] * pts[:, 1]) / c[:, None]
    return np.all(np.abs(u - d[:, None]) > margin, axis=1)


@SETTINGS
@given(shapes, st.integers(0, 2**31))
def test_bounds(section: Section, seed: int) -> None:
    size = extent(section)
    got = section.immersion(*poses(seed, 500, size))
    tol = 1e-12  # relative round-off allowance on sums of O(10) terms
    assert np.all(got.area >= 0.0) and np.all(got.area <= section.area)
    assert np.all(got.wetted_perimeter >= 0.0)
    assert np.all(got.wetted_perimeter <= section.perimeter * (1 + tol))
    assert np.all(got.waterline >= 0.0) and np.all(got.waterline <= 2 * size * (1 + tol))
    assert np.all(got.darea_dzrel <= 0.0)
    # the buoyancy centre lies inside the section's bounding disc
    assert np.all(np.hypot(got.y_b, got.z_b) <= size * (1 + 1e-9))


@SETTINGS
@given(shapes, st.floats(-math.pi, math.pi), st.floats(0.1, 1.0))
def test_area_is_monotone_and_continuous_through_both_limits(
    section: Section, phi: float, c: float
) -> None:
    size = extent(section)
    z = np.linspace(-1.2, 1.2, 2001) * size * c
    got = section.immersion(z, c * math.sin(phi), c * math.cos(phi))
    a = got.area
    assert a[0] == section.area and a[-1] == 0.0  # submerged and dry ends, exactly
    # monotone: A_S never increases as the section rises (round-off allowance 1e-13 A)
    assert np.all(np.diff(a) <= 1e-13 * section.area)
    # continuous: no step larger than the largest possible chord times the step in d
    dz = z[1] - z[0]
    assert np.all(np.abs(np.diff(a)) <= 2 * size * dz / c * (1 + 1e-9))
    # the derivative integrates back to the change of area from submerged to dry. The
    # trapezoid rule on 2001 points errs by O(dz^1.5) at a circle's tangency (< 1e-3 A),
    # and by up to dz·(jump)/2 <= dz·size/c where a flat face meets the water line and
    # b_w jumps (two such faces at most for these shapes at one roll angle).
    integral = float(np.sum(0.5 * (got.darea_dzrel[1:] + got.darea_dzrel[:-1])) * dz)
    jumps = 0.0 if isinstance(section, Circle) else 2.0 * size * dz / c
    assert abs(integral + section.area) <= 1e-3 * section.area + jumps


@SETTINGS
@given(shapes, st.integers(0, 2**31))
def test_darea_dzrel_matches_central_differences(section: Section, seed: int) -> None:
    size = extent(section)
    z, t23, t33 = poses(seed, 300, size)
    h = 1e-6 * size
    ok = far_from_corners(section, z, t23, t33, margin=4 * h / 0.1)
    fd = (section.immersion(z + h, t23, t33).area - section.immersion(z - h, t23, t33).area) / (
        2 * h
    )
    got = section.immersion(z, t23, t33).darea_dzrel
    # A_S is piecewise quadratic in Z_rel for polygons (FD exact but for round-off
    # ~ 1e-16 A/h = 1e-10 size) and smooth away from tangency for circles: truncation
    # (h/c)^2 b_w''/6 with b_w'' <= sqrt(size/2)(0.02 size/2)^-1.5 stays below 1e-8 size/c
    # for c >= 0.1; 1e-7 size/c covers both.
    c = np.hypot(t23, t33)
    assert np.all(np.abs(fd - got)[ok] <= (1e-7 * size / c)[ok])


@SETTINGS
@given(shapes, st.integers(0, 2**31))
def test_roll_stiffness_matches_central_differences_of_the_moment(
    section: Section, seed: int
) -> None:
    size = extent(section)
    z, t23, t33 = poses(seed, 300, size)
    h = 1e-5

    def moment(theta: float) -> np.ndarray:
        # roll about the local x-axis by θ: i2' = cosθ i2 + sinθ i3, i3' = −sinθ i2 + cosθ i3
        a23 = math.cos(theta) * t23 + math.sin(theta) * t33
        a33 = -math.sin(theta) * t23 + math.cos(theta) * t33
        return buoyancy_moment(section.immersion(z, a23, a33), a23, a33)

    fd = -(moment(h) - moment(-h)) / (2 * h)
    got = section.immersion(z, t23, t33).roll_stiffness
    # vertex heights move at most |P|·h per roll step: keep the kinks out of the stencil
    ok = far_from_corners(section, z, t23, t33, margin=20 * size * h / 0.1)
    # truncation h²·M'''/6 ~ 1e-10·size³·(size/margin-scale) and round-off
    # 1e-16·size³/h = 1e-11 size³: 1e-6·size³ is a loose but meaningful bound (K ~ size³)
    assert np.all(np.abs(fd - got)[ok] <= 1e-6 * size**3)


@SETTINGS
@given(shapes, st.integers(0, 2**31))
def test_dry_and_wet_parts_add_up_to_the_whole(section: Section, seed: int) -> None:
    size = extent(section)
    z, t23, t33 = poses(seed, 400, size)
    wet = section.immersion(z, t23, t33)
    dry = section.immersion(-z, -t23, -t33)  # the complementary half-plane
    tol_a = 1e-12 * section.area  # round-off of O(10)-term sums
    assert np.all(np.abs(wet.area + dry.area - section.area) <= tol_a)
    pts = section.half_outline()
    if isinstance(section, Circle):
        z_c = 0.0
    else:
        z_c = section.centroid[1]  # type: ignore[attr-defined]
    qy = wet.area * wet.y_b + dry.area * dry.y_b
    qz = wet.area * wet.z_b + dry.area * dry.z_b
    assert np.all(np.abs(qy) <= tol_a * size)
    assert np.all(np.abs(qz - section.area * z_c) <= tol_a * size)
    # both sides see the same water-line chord
    assert np.all(np.abs(wet.waterline - dry.waterline) <= 1e-12 * size)
    generic = far_from_corners(section, z, t23, t33, margin=1e-9 * size)
    total = wet.wetted_perimeter + dry.wetted_perimeter
    assert np.all(np.abs(total - section.perimeter)[generic] <= 1e-12 * section.perimeter)
    assert pts.shape[1] == 2


@SETTINGS
@given(st.floats(0.05, 20.0), st.floats(-1.2, 1.2), st.floats(-math.pi, math.pi))
def test_circle_is_invariant_under_roll(diameter: float, frac: float, phi: float) -> None:
    circle = Circle(diameter)
    z = frac * circle.radius
    up = circle.immersion(z)
    rolled = circle.immersion(z, math.sin(phi), math.cos(phi))
    # sin²φ + cos²φ = 1 only to an ulp or two, so d = −Z_rel/c moves by ~1e-16 R; L_W
    # and b_w respond with slope ~2/sin α (α the half-angle), hence their tolerance.
    r = circle.radius
    sin_a = max(float(up.waterline) / (2 * r), 1e-6)
    assert abs(float(rolled.area) - float(up.area)) <= 1e-14 * r * r
    for name in ("wetted_perimeter", "waterline", "darea_dzrel"):
        a, b = float(getattr(rolled, name)), float(getattr(up, name))
        assert abs(a - b) <= 1e-14 * r * (1 + 1 / sin_a), name
    r_b = math.hypot(float(rolled.y_b), float(rolled.z_b))
    # near the keel the centroid is a quotient of two small segment integrals, each good
    # to ~eps/α² relatively (α the half-angle, >= 0.1 outside the series range): 1e-13 R
    assert abs(r_b - abs(float(up.z_b))) <= 1e-13 * circle.radius
    # the buoyancy acts through the centre: no moment, no roll stiffness
    m = buoyancy_moment(rolled, math.sin(phi), math.cos(phi))
    assert abs(float(m)) <= 1e-15 * circle.radius**3
    assert float(rolled.roll_stiffness) == 0.0


@SETTINGS
@given(shapes, st.floats(-1.2, 1.2), st.floats(-math.pi, math.pi), st.floats(0.1, 1.0))
def test_pitch_only_rescales_the_water_line_distance(
    section: Section, frac: float, phi: float, c: float
) -> None:
    size = extent(section)
    z = frac * size * c
    pitched = section.immersion(z, c * math.sin(phi), c * math.cos(phi))
    level = section.immersion(z / c, math.sin(phi), math.cos(phi))
    # d = −Z_rel/c is the same in both; only the derivative w.r.t. Z_rel and the moment
    # arm of the normal buoyancy component carry c. Tolerances: round-off of z/c·c.
    # z/c·c differs from z by an ulp, so d moves by ~1e-16 size; A_S responds with slope
    # b_w, but near a circle's tangency L_W and b_w respond with slope ~2 size/b_w.
    sens = 1.0 + size / max(float(level.waterline), 1e-6 * size)
    assert np.allclose(pitched.area, level.area, rtol=1e-12, atol=1e-12 * size**2)
    for name in ("wetted_perimeter", "waterline"):
        assert np.allclose(
            getattr(pitched, name), getattr(level, name), rtol=1e-12, atol=1e-13 * size * sens
        )
    assert np.allclose(
        pitched.darea_dzrel, level.darea_dzrel / c, rtol=1e-12, atol=1e-12 * size * sens / c
    )
    assert np.allclose(
        pitched.roll_stiffness, c * level.roll_stiffness, rtol=1e-10, atol=1e-11 * size**3
    )


@SETTINGS
@given(shapes, st.floats(-math.pi, math.pi), st.floats(0.1, 1.0), st.floats(1.0001, 50.0))
def test_exact_dry_and_submerged_limits(
    section: Section, phi: float, c: float, beyond: float
) -> None:
    size = extent(section)
    t23, t33 = c * math.sin(phi), c * math.cos(phi)
    dry = section.immersion(beyond * size * c, t23, t33)
    for name in ("area", "wetted_perimeter", "y_b", "z_b", "waterline", "darea_dzrel"):
        assert float(getattr(dry, name)) == 0.0, name
    assert float(dry.roll_stiffness) == 0.0
    wet = section.immersion(-beyond * size * c, t23, t33)
    z_c = 0.0 if isinstance(section, Circle) else section.centroid[1]  # type: ignore[attr-defined]
    assert float(wet.area) == section.area
    assert float(wet.wetted_perimeter) == section.perimeter
    assert float(wet.waterline) == 0.0 and float(wet.darea_dzrel) == 0.0
    # r_B is the centroid; the circle's comes out of its formula as ±0 (or ~1e-16 R)
    assert abs(float(wet.y_b)) <= 1e-15 * size
    assert abs(float(wet.z_b) - z_c) <= 1e-15 * size
