"""Circle: against the textbook circular-segment formulas, written here in terms of the
draft t (keel to water line) and the central angle, not the code's half-angle form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.sections import Circle, Immersion, Section

R = 0.75
CIRCLE = Circle(2 * R)


def segment_reference(t: float, r: float) -> dict[str, float]:
    """Circular segment of height t cut from a circle of radius r (e.g. any handbook).

    Central angle θ = 2 acos((r − t)/r); area r²(θ − sin θ)/2; arc rθ; chord 2r sin(θ/2);
    centroid 4 r sin³(θ/2) / (3(θ − sin θ)) from the centre, on the side of the segment.
    """
    theta = 2.0 * math.acos((r - t) / r)
    area = 0.5 * r * r * (theta - math.sin(theta))
    return {
        "area": area,
        "arc": r * theta,
        "chord": 2.0 * r * math.sin(0.5 * theta),
        "centroid": 4.0 * r * math.sin(0.5 * theta) ** 3 / (3.0 * (theta - math.sin(theta))),
    }


@pytest.mark.parametrize("draft", [0.01, 0.2, 0.5, 0.75, 1.1, 1.4, 1.49])
def test_upright_segment_matches_handbook_formulas(draft: float) -> None:
    z_rel = R - draft  # centre height above the water
    got = CIRCLE.immersion(z_rel)
    if draft <= R:
        ref = segment_reference(draft, R)
        area, arc, centroid = ref["area"], ref["arc"], -ref["centroid"]
    else:  # the dry part is the segment; the wet part is its complement
        ref = segment_reference(2 * R - draft, R)
        area = math.pi * R * R - ref["area"]
        arc = 2 * math.pi * R - ref["arc"]
        # first moments of wet + dry parts add up to that of the whole circle, i.e. zero
        centroid = ref["area"] * ref["centroid"] / area
        centroid = -centroid
    # Tolerances: both sides are closed forms in double precision; a few ulps of R and of
    # the area, magnified by the conditioning of acos near the keel, stay below 1e-12.
    assert got.area == pytest.approx(area, rel=1e-12)
    assert got.wetted_perimeter == pytest.approx(arc, rel=1e-12)
    assert got.waterline == pytest.approx(ref["chord"], rel=1e-12)
    assert got.z_b == pytest.approx(centroid, rel=1e-11)
    assert got.y_b == 0.0
    assert got.darea_dzrel == pytest.approx(-ref["chord"], rel=1e-12)
    assert got.roll_stiffness == 0.0


def test_half_immersed_circle_classic_values() -> None:
    got = CIRCLE.immersion(0.0)
    # half disc: area πR²/2, centroid 4R/(3π) below the centre, chord 2R, arc πR
    assert got.area == pytest.approx(0.5 * math.pi * R * R, rel=1e-15)
    assert got.z_b == pytest.approx(-4 * R / (3 * math.pi), rel=1e-14)
    assert got.waterline == pytest.approx(2 * R, rel=1e-15)
    assert got.wetted_perimeter == pytest.approx(math.pi * R, rel=1e-15)


def test_limits_dry_submerged_and_tangent() -> None:
    z = np.array([10.0, R, -R, -10.0, np.inf, -np.inf])
    got = CIRCLE.immersion(z)
    # wholly dry (including tangent at the keel): everything exactly zero
    for name in ("area", "wetted_perimeter", "y_b", "z_b", "waterline", "darea_dzrel"):
        assert np.all(getattr(got, name)[[0, 1, 4]] == 0.0), name
    # wholly submerged (including tangent at the top): full area, whole perimeter,
    # centroid at the centre, zero chord
    for k in (2, 3, 5):
        assert got.area[k] == pytest.approx(CIRCLE.area, rel=1e-15)
        assert got.wetted_perimeter[k] == pytest.approx(CIRCLE.perimeter, rel=1e-15)
        assert abs(got.z_b[k]) < 1e-15 * R
        assert got.waterline[k] == 0.0


def test_tangent_limit_is_approached_continuously() -> None:
    # Near the keel A_S ~ (4/3)·sqrt(2R)·t^{3/2} and b_w ~ 2·sqrt(2Rt) (leading terms of
    # the segment formulas for t << R); both go to zero with no jump.
    t = np.array([1e-8, 1e-6, 1e-4])
    got = CIRCLE.immersion(R - t)
    lead_a = 4.0 / 3.0 * np.sqrt(2 * R) * t**1.5
    lead_b = 2.0 * np.sqrt(2 * R * t)
    # relative size of the next term is O(t/R) < 2e-4; the inputs' own rounding
    # (R − t is exact to ~1e-16 R) gives relative errors up to 1e-16 R / t = 1e-8.
    np.testing.assert_allclose(got.area, lead_a, rtol=3e-4)
    np.testing.assert_allclose(got.waterline, lead_b, rtol=3e-4)
    # a thin segment is a parabolic one: centroid 3t/5 above the keel (2/5 below the chord)
    np.testing.assert_allclose(got.z_b, -R + 0.6 * t, rtol=1e-6)


def test_pitch_scales_the_distance_to_the_water_line() -> None:
    # With pitch angle β, (T23, T33) = cos β (sin φ, cos φ) and the water line lies at
    # distance Z_rel/cos β from the centre in the section plane.
    cos_b, phi, z_rel = 0.6, 0.4, 0.2
    tilted = CIRCLE.immersion(z_rel, cos_b * math.sin(phi), cos_b * math.cos(phi))
    level = CIRCLE.immersion(z_rel / cos_b)
    assert tilted.area == pytest.approx(float(level.area), rel=1e-14)
    assert tilted.waterline == pytest.approx(float(level.waterline), rel=1e-14)
    # dA_S/dZ_rel = (dA_S/dd)·(dd/dZ_rel) with d = −Z_rel/cos β
    assert tilted.darea_dzrel == pytest.approx(float(level.darea_dzrel) / cos_b, rel=1e-14)


def test_centroid_lies_below_the_centre_along_the_local_vertical() -> None:
    phi = np.linspace(-np.pi, np.pi, 13)
    got = CIRCLE.immersion(0.3, np.sin(phi), np.cos(phi))
    up = CIRCLE.immersion(0.3)
    # The immersed segment is the upright one turned by φ, so r_B = z_B(upright)·(sin φ, cos φ).
    np.testing.assert_allclose(got.y_b, float(up.z_b) * np.sin(phi), atol=1e-15)
    np.testing.assert_allclose(got.z_b, float(up.z_b) * np.cos(phi), atol=1e-15)


def test_properties_and_outline() -> None:
    assert isinstance(CIRCLE, Section)
    assert CIRCLE.area == pytest.approx(math.pi * R * R)
    assert CIRCLE.breadth == CIRCLE.height == 2 * R
    assert CIRCLE.perimeter == pytest.approx(2 * math.pi * R)
    pts = CIRCLE.half_outline(33)
    assert pts.shape == (33, 2)
    assert pts[0].tolist() == [0.0, -R] and pts[-1].tolist() == [0.0, R]
    np.testing.assert_allclose(np.hypot(pts[:, 0], pts[:, 1]), R, rtol=1e-15)
    assert np.all(pts[:, 0] >= 0.0)


def test_result_shape_follows_broadcasting() -> None:
    got = CIRCLE.immersion(np.zeros((3, 1)), np.zeros(4), 1.0)
    assert isinstance(got, Immersion)
    for name in Immersion.__dataclass_fields__:
        assert getattr(got, name).shape == (3, 4), name
    assert CIRCLE.immersion(0.1).area.shape == ()


@pytest.mark.parametrize("diameter", [0.0, -1.0, float("nan"), float("inf")])
def test_bad_diameter_is_rejected(diameter: float) -> None:
    with pytest.raises(ValueError, match="diameter"):
        Circle(diameter)


def test_nan_pose_is_rejected_with_name_and_index() -> None:
    with pytest.raises(ValueError, match=r"z_rel\[2\] = nan"):
        CIRCLE.immersion([0.0, 0.1, np.nan])
    with pytest.raises(ValueError, match=r"t33\[0\]"):
        CIRCLE.immersion([0.0, 0.1], 0.0, [np.inf, 1.0])
    with pytest.raises(ValueError, match="broadcast"):
        CIRCLE.immersion(np.zeros(3), np.zeros(2))


def test_vertical_element_is_all_or_nothing() -> None:
    got = CIRCLE.immersion(np.array([-0.1, 0.0, 0.1]), 0.0, 0.0)
    np.testing.assert_array_equal(got.area, [CIRCLE.area, 0.0, 0.0])
    np.testing.assert_array_equal(got.darea_dzrel, [0.0, 0.0, 0.0])
    assert np.all(np.isfinite(got.z_b))


def test_size_one_inputs_still_broadcast_like_numpy() -> None:
    for args in (
        (np.zeros((1, 1)), np.zeros(3)),
        (0.0, [0.1]),
        (np.zeros(4), 0.0, np.ones((2, 1))),
    ):
        expected = np.broadcast_shapes(*(np.shape(a) for a in args))
        assert CIRCLE.immersion(*args).area.shape == expected
