"""Rectangle: upright box formulas and rolled cases worked out by hand (trapezoid, triangle).

Tolerances: where no comment says otherwise, 1e-15 to 1e-13 relative (or absolute on O(1)
numbers) is the round-off of the few dozen double-precision operations on each side; the
expected values are exact closed forms, so nothing larger should be needed.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.sections import Rectangle, Section, buoyancy_moment

B, H = 2.0, 1.0
BOX = Rectangle(B, H)


@pytest.mark.parametrize("draft", [0.05, 0.3, 0.5, 0.8, 0.99])
def test_upright_box_and_its_metacentric_stiffness(draft: float) -> None:
    got = BOX.immersion(H / 2 - draft)
    # Tolerances 1e-14: sums of a few products of O(1) numbers.
    assert got.area == pytest.approx(B * draft, rel=1e-14)
    assert got.wetted_perimeter == pytest.approx(B + 2 * draft, rel=1e-14)
    assert got.z_b == pytest.approx(-H / 2 + draft / 2, rel=1e-14)
    assert got.y_b == pytest.approx(0.0, abs=1e-15)
    assert got.waterline == pytest.approx(B, rel=1e-14)
    assert got.darea_dzrel == pytest.approx(-B, rel=1e-14)
    # Textbook box: KB = t/2, BM = I/V = B²/(12 t); with the reference point G at the
    # centre (KG = H/2) the restoring moment per radian is rho g V·GM.
    gm = draft / 2 + B**2 / (12 * draft) - H / 2
    assert got.roll_stiffness == pytest.approx(B * draft * gm, rel=1e-13)


def test_tall_box_centred_at_the_water_line_is_unstable() -> None:
    tall = Rectangle(0.5, 2.0)
    got = tall.immersion(0.0)
    # GM = 0.5 + 0.25/12 − 1 < 0: K < 0 means the buoyancy moment drives the roll further
    assert got.roll_stiffness == pytest.approx(0.5 * (0.5 + 0.25 / 12 - 1.0), rel=1e-13)
    assert got.roll_stiffness < 0


def test_rolled_about_the_centre_on_the_water_line_trapezoid() -> None:
    theta = 0.2
    got = BOX.immersion(0.0, math.sin(theta), math.cos(theta))
    tan = math.tan(theta)
    # In section coordinates the water line is z = −y tanθ, crossing y = ±1 at z = ∓tanθ
    # (inside ±H/2): the wet part is the trapezoid −H/2 <= z < −y tanθ.
    area = B * H / 2
    q_y = -tan * 2.0 / 3.0  # ∫_{-1}^{1} y (−y tanθ + 1/2) dy
    q_z = 0.5 * (tan**2 * 2.0 / 3.0 - 0.25 * 2.0)  # ∫ ((y tanθ)² − 1/4)/2 dy
    assert got.area == pytest.approx(area, rel=1e-14)
    assert got.y_b == pytest.approx(q_y / area, rel=1e-13)
    assert got.z_b == pytest.approx(q_z / area, rel=1e-13)
    assert got.waterline == pytest.approx(B / math.cos(theta), rel=1e-14)
    # bottom + two sides wet to depths 1/2 ± tanθ
    assert got.wetted_perimeter == pytest.approx(B + H, rel=1e-14)
    # chord symmetric about the centre's foot point, half-length 1/cosθ
    i_w = 2.0 / 3.0 / math.cos(theta) ** 3
    k = i_w + math.sin(theta) * q_y + math.cos(theta) * q_z
    assert got.roll_stiffness == pytest.approx(k, rel=1e-13)


def test_rolled_30_degrees_corner_triangle() -> None:
    theta = math.pi / 6
    ny, nz = math.sin(theta), math.cos(theta)
    d = -0.5  # water line n·p = d, below the corner (−1, 1/2)
    got = BOX.immersion(-d, ny, nz)
    # lowest corner (−1, −1/2); the line meets the bottom and the left side
    corner = np.array([-1.0, -0.5])
    u_c = ny * corner[0] + nz * corner[1]
    leg_y = (d - u_c) / ny  # along the bottom
    leg_z = (d - u_c) / nz  # up the left side
    assert leg_y < B and leg_z < H  # really the triangle case
    p1 = corner + [leg_y, 0.0]
    p2 = corner + [0.0, leg_z]
    centroid = (corner + p1 + p2) / 3
    assert got.area == pytest.approx(0.5 * leg_y * leg_z, rel=1e-14)
    assert got.y_b == pytest.approx(centroid[0], rel=1e-13)
    assert got.z_b == pytest.approx(centroid[1], rel=1e-13)
    assert got.waterline == pytest.approx(math.hypot(leg_y, leg_z), rel=1e-14)
    assert got.wetted_perimeter == pytest.approx(leg_y + leg_z, rel=1e-14)
    # ∫ v² dl along the hypotenuse, v measured from the foot d·n of the perpendicular
    # from the centre, by Simpson's rule (exact for the quadratic v²)
    foot = d * np.array([ny, nz])
    along = np.array([nz, -ny])
    v1, v2 = (p1 - foot) @ along, (p2 - foot) @ along
    vm = 0.5 * (v1 + v2)
    i_w = abs(v2 - v1) / 6 * (v1**2 + 4 * vm**2 + v2**2)
    k = i_w + got.area * (ny * centroid[0] + nz * centroid[1])
    assert got.roll_stiffness == pytest.approx(float(k), rel=1e-12)


def test_roll_by_quarter_turn_swaps_breadth_and_height() -> None:
    # rolled by +90°: i2 points up, so the box presents its height as breadth
    z = np.linspace(-1.2, 1.2, 25)
    turned = BOX.immersion(z, 1.0, 0.0)
    other = Rectangle(H, B).immersion(z)
    np.testing.assert_allclose(turned.area, other.area, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(turned.y_b, other.z_b, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(turned.roll_stiffness, other.roll_stiffness, atol=1e-14)


def test_limits_and_flat_faces_on_the_water_line() -> None:
    got = BOX.immersion(np.array([0.5, 5.0, -0.5, -5.0]))
    # bottom on the water line: nothing below it -> all zero (the open half-plane)
    for name in ("area", "wetted_perimeter", "y_b", "z_b", "waterline", "roll_stiffness"):
        assert getattr(got, name)[0] == 0.0 and getattr(got, name)[1] == 0.0, name
    # top on the water line: all area, the top face itself is not below the water, and
    # b_w is the one-sided value for the section rising (the top face, B)
    assert got.area[2] == BOX.area
    assert got.wetted_perimeter[2] == pytest.approx(BOX.perimeter - B, rel=1e-15)
    assert got.waterline[2] == B
    # wholly submerged
    assert got.area[3] == BOX.area and got.wetted_perimeter[3] == BOX.perimeter
    assert got.waterline[3] == 0.0 and got.z_b[3] == 0.0


def test_properties_and_errors() -> None:
    assert isinstance(BOX, Section)
    assert (BOX.area, BOX.breadth, BOX.height, BOX.perimeter) == (2.0, 2.0, 1.0, 6.0)
    np.testing.assert_array_equal(BOX.half_outline(), [[0, -0.5], [1, -0.5], [1, 0.5], [0, 0.5]])
    for args, name in (
        ((0.0, 1.0), "breadth"),
        ((1.0, -2.0), "height"),
        ((float("nan"), 1.0), "breadth"),
    ):
        with pytest.raises(ValueError, match=name):
            Rectangle(*args)


def test_buoyancy_moment_of_a_stable_box_opposes_the_roll() -> None:
    # a wide box floating at half draft: rolling it by +θ must give a moment M_x < 0
    # (about +i1), and for small θ M_x ≈ −K θ (per unit rho g)
    theta = 1e-3
    imm0 = BOX.immersion(0.0)
    t23, t33 = math.sin(theta), math.cos(theta)
    m = float(buoyancy_moment(BOX.immersion(0.0, t23, t33), t23, t33))
    assert m < 0.0
    # linearisation error O(θ²) relative: 1e-5 leaves room
    assert m == pytest.approx(-float(imm0.roll_stiffness) * theta, rel=1e-5)
