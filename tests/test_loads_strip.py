"""The strip-theory load model (seed §1–§4) against independent closed forms.

Each reference below is computed in the test from textbook geometry or Airy theory, not from
floatline's own section or wave code.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

from floatline.loads import (
    ConstantAddedMass,
    HydroProperties,
    RadiationCoefficients,
    ValidityMonitor,
    ValidityWarning,
    check_long_wave,
    element_axial_end_force,
    sub_element_loads,
)
from floatline.sections import Circle, Rectangle
from floatline.waves import Current, Sea, jonswap

RHO = 1025.0
G = 9.80665


def _frame_rolled(roll: float, pitch: float = 0.0, heading: float = 0.0) -> np.ndarray:
    """Local frame (rows i1, i2, i3) of a member with heading, then pitch, then roll."""
    ch, sh = math.cos(heading), math.sin(heading)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cr, sr = math.cos(roll), math.sin(roll)
    rz = np.array([[ch, -sh, 0], [sh, ch, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, -sp], [0, 1, 0], [sp, 0, cp]])  # positive pitch lifts end 2
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    columns = rz @ ry @ rx  # columns are i1, i2, i3 in global components
    return columns.T


class _NoRadiation:
    """Zero radiation coefficients, to isolate the other terms."""

    def coefficients(self, z_rel, immersion):  # noqa: ANN001, ANN201
        zero = np.zeros_like(np.asarray(immersion.area, dtype=float))
        return RadiationCoefficients(*(zero,) * 8)


class _ConstantRadiation:
    """Given constant a33, b33, a22, b22 (stand-in for a Frank table at one immersion)."""

    def __init__(self, a22: float, a33: float, b22: float, b33: float) -> None:
        self.values = (a22, a33, b22, b33)

    def coefficients(self, z_rel, immersion):  # noqa: ANN001, ANN201
        ones = np.ones_like(np.asarray(z_rel, dtype=float))
        a22, a33, b22, b33 = self.values
        zero = 0.0 * ones
        return RadiationCoefficients(a22 * ones, a33 * ones, zero, zero,
                                     b22 * ones, b33 * ones, zero, zero)


def _segment_area(radius: float, draft: float) -> float:
    """Area of a circular segment of height ``draft`` (textbook closed form)."""
    return radius**2 * math.acos((radius - draft) / radius) - (radius - draft) * math.sqrt(
        2 * radius * draft - draft**2
    )


def test_floating_circle_at_rest_carries_its_buoyancy_straight_up() -> None:
    radius = 0.4
    props = HydroProperties(Circle(2 * radius), _NoRadiation(), rho=RHO, gravity=G)
    sea = Sea.still_water()
    drafts = np.array([0.1, 0.4, 0.65])  # below, at and above half immersion
    centre = np.column_stack([np.zeros(3), np.zeros(3), radius - drafts])
    frame = np.repeat(np.eye(3)[None], 3, axis=0)
    loads = sub_element_loads(props, centre, frame, np.zeros((3, 3)), sea, 0.0)
    expected = np.array([RHO * G * _segment_area(radius, d) for d in drafts])
    # Closed-form segment area; relative 1e-12 is round-off of the two formulas.
    np.testing.assert_allclose(loads.froude_krylov[:, 2], expected, rtol=1e-12)
    np.testing.assert_allclose(loads.froude_krylov[:, :2], 0.0, atol=1e-9)
    np.testing.assert_allclose(loads.moment, 0.0, atol=1e-9)
    np.testing.assert_allclose(loads.drag, 0.0, atol=1e-12)
    # Water-plane stiffness: rho g times the water-line breadth 2 sqrt(2 R d - d^2).
    b_w = 2 * np.sqrt(2 * radius * drafts - drafts**2)
    np.testing.assert_allclose(loads.water_plane_stiffness, RHO * G * b_w, rtol=1e-12)


def _clip_below(points: np.ndarray, level: float) -> np.ndarray:
    """Sutherland–Hodgman clip of a polygon (m, 2) in (Y, Z) to Z <= level (test-only)."""
    out = []
    m = len(points)
    for i in range(m):
        p, q = points[i], points[(i + 1) % m]
        p_in, q_in = p[1] <= level, q[1] <= level
        if p_in:
            out.append(p)
        if p_in != q_in:
            s = (level - p[1]) / (q[1] - p[1])
            out.append(p + s * (q - p))
    return np.array(out)


def _polygon_area_centroid(poly: np.ndarray) -> tuple[float, np.ndarray]:
    y, z = poly[:, 0], poly[:, 1]
    cross = y * np.roll(z, -1) - np.roll(y, -1) * z
    area = 0.5 * cross.sum()
    cy = ((y + np.roll(y, -1)) * cross).sum() / (6 * area)
    cz = ((z + np.roll(z, -1)) * cross).sum() / (6 * area)
    return area, np.array([cy, cz])


@pytest.mark.parametrize("roll_deg", [5.0, 12.0, 25.0])
def test_rolled_rectangle_gets_the_hydrostatic_righting_moment(roll_deg: float) -> None:
    breadth, height, z_centre = 2.0, 1.0, 0.1
    roll = math.radians(roll_deg)
    props = HydroProperties(Rectangle(breadth, height), _NoRadiation(), rho=RHO, gravity=G)
    frame = _frame_rolled(roll)
    loads = sub_element_loads(
        props, np.array([[0.0, 0.0, z_centre]]), frame[None], np.zeros((1, 3)),
        Sea.still_water(), 0.0,
    )
    # Second method: rotate the corners into the global (Y, Z) plane, clip at Z = 0 and take
    # the moment about the centre of the vertical buoyancy through the clipped centroid.
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [breadth / 2, height / 2]
    rot = np.array([[math.cos(roll), -math.sin(roll)], [math.sin(roll), math.cos(roll)]])
    global_corners = corners @ rot.T + [0.0, z_centre]
    area, centroid = _polygon_area_centroid(_clip_below(global_corners, 0.0))
    righting = RHO * G * area * centroid[0]  # moment about X of a vertical force at Y_B
    # Round-off only: both are exact polygon geometry.
    assert loads.moment[0] == pytest.approx(righting, rel=1e-10)
    # The buoyancy is vertical: local components (T23, T33) rho g A_S.
    f_global = frame.T @ loads.froude_krylov[0]
    np.testing.assert_allclose(f_global, [0, 0, RHO * G * area], rtol=1e-10, atol=1e-6)
    # A restoring moment: the rolled box turns back (moment opposite to the roll).
    assert loads.moment[0] < 0


def test_submerged_inclined_element_buoyancy_adds_up_to_rho_g_a_l_vertical() -> None:
    radius, length = 0.3, 12.0
    section = Circle(2 * radius)
    props = HydroProperties(section, _NoRadiation(), rho=RHO, gravity=G)
    frame = _frame_rolled(roll=0.3, pitch=math.radians(35.0), heading=0.7)
    start = np.array([1.0, -2.0, -20.0])
    end = start + length * frame[0]
    n_sub = 6
    xi = (np.arange(n_sub) + 0.5) / n_sub
    centres = start + xi[:, None] * (end - start)
    frames = np.repeat(frame[None], n_sub, axis=0)
    sea = Sea.still_water()
    loads = sub_element_loads(props, centres, frames, np.zeros((n_sub, 3)), sea, 0.0)
    normal_total = (loads.froude_krylov * (length / n_sub)).sum(axis=0)  # local
    f_x = element_axial_end_force(props, start[None], end[None], frame[None], sea, 0.0)[0]
    total_local = normal_total + np.array([f_x, 0.0, 0.0])
    total_global = frame.T @ total_local
    expected = RHO * G * math.pi * radius**2 * length
    # Archimedes: exact in the model (end pressures at the area centres); round-off only.
    np.testing.assert_allclose(total_global, [0.0, 0.0, expected], rtol=1e-12, atol=1e-6)


def _airy_deep(a: float, omega: float, x: float, z: float, t: float) -> tuple[float, ...]:
    """Deep-water Airy wave travelling along +X: (eta, u, w, du/dt, dw/dt) from theory."""
    k = omega**2 / G
    theta = omega * t - k * x
    decay = math.exp(k * z)
    return (
        a * math.cos(theta),
        a * omega * decay * math.cos(theta),
        -a * omega * decay * math.sin(theta),
        -a * omega**2 * decay * math.sin(theta),
        -a * omega**2 * decay * math.cos(theta),
    )


@pytest.mark.parametrize("t", [0.0, 1.3, 2.9])
def test_submerged_circle_in_airy_wave_full_and_simplified(t: float) -> None:
    radius, depth_c = 0.5, -6.0
    height, period = 1.0, 7.0
    omega = 2 * math.pi / period
    section = Circle(2 * radius)
    area = math.pi * radius**2
    a33, b33, a22, b22 = 1.1 * RHO * area, 35.0, 0.9 * RHO * area, 20.0
    cd = 1.2
    full = HydroProperties(section, _ConstantRadiation(a22, a33, b22, b33),
                           cd_y=cd, cd_z=cd, rho=RHO, gravity=G)
    simple = HydroProperties(section, ConstantAddedMass(0.8, 1.0, rho=RHO),
                             cd_y=cd, cd_z=cd, rho=RHO, gravity=G)
    sea = Sea.regular(height, period, wave_zone="airy", gravity=G, water_density=RHO)
    x = 3.0
    centre = np.array([[x, 0.0, depth_c]])
    _, u, w, du, dw = _airy_deep(height / 2, omega, x, depth_c, t)
    speed = math.hypot(u, w)
    drag_x = 0.5 * RHO * cd * 2 * radius * speed * u
    drag_z = 0.5 * RHO * cd * 2 * radius * speed * w
    buoy = RHO * G * area

    # Member along -Y, so local y is global X (the wave's direction) and i3 is up.
    frame_up = np.array([[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]])
    lf = sub_element_loads(full, centre, frame_up, np.zeros((1, 3)), sea, t)
    ls = sub_element_loads(simple, centre, frame_up, np.zeros((1, 3)), sea, t)
    f_full = lf.froude_krylov[0] + lf.diffraction[0] + lf.drag[0]
    f_simple = ls.froude_krylov[0] + ls.diffraction[0] + ls.drag[0]
    # Airy closed form and Morison's equation; 1e-9 relative covers the dispersion solve.
    tol = dict(rel=1e-9, abs=1e-9 * buoy)
    assert f_full[1] == pytest.approx((RHO * area + a22) * du + b22 * u + drag_x, **tol)
    assert f_full[2] == pytest.approx(buoy + (RHO * area + a33) * dw + b33 * w + drag_z, **tol)
    assert f_simple[1] == pytest.approx((1 + 0.8) * RHO * area * du + drag_x, **tol)
    assert f_simple[2] == pytest.approx(buoy + (1 + 1.0) * RHO * area * dw + drag_z, **tol)
    # Added mass of the simplified model is rho A_S Cm, with no damping.
    assert ls.radiation.a33[0] == pytest.approx(RHO * area)
    assert ls.radiation.b33[0] == 0.0


def test_current_on_half_immersed_circle_gives_half_the_submerged_drag() -> None:
    diameter, speed, cd = 0.8, 1.5, 1.1
    props = HydroProperties(Circle(diameter), _NoRadiation(), cd_y=cd, cd_z=cd,
                            rho=RHO, gravity=G)
    sea = Sea.still_water(current=Current.uniform(speed, direction=math.pi / 2))
    # Member along X; local y = global Y, so the current (toward +Y) is cross-flow.
    loads = sub_element_loads(props, np.zeros((1, 3)), np.eye(3)[None], np.zeros((1, 3)),
                              sea, 0.0)
    expected = 0.5 * RHO * cd * 0.5 * diameter * speed**2  # A_S/A = 1/2 exactly
    assert loads.drag[0, 1] == pytest.approx(expected, rel=1e-12)
    assert loads.drag[0, 2] == pytest.approx(0.0, abs=1e-9)


def test_axial_friction_on_the_wetted_perimeter() -> None:
    diameter, speed, cdx = 0.6, 0.9, 0.02
    props = HydroProperties(Circle(diameter), _NoRadiation(), cd_x=cdx, rho=RHO, gravity=G)
    sea = Sea.still_water(current=Current.uniform(speed, direction=0.0))
    velocity = np.array([[-0.3, 0.0, 0.0]])  # the member moves against the current
    loads = sub_element_loads(props, np.zeros((1, 3)), np.eye(3)[None], velocity, sea, 0.0)
    u_rx = speed + 0.3
    wetted = math.pi * diameter / 2  # half the circumference below the water line
    assert loads.drag[0, 0] == pytest.approx(0.5 * RHO * cdx * wetted * u_rx * abs(u_rx))


def test_drag_tangent_matches_finite_differences() -> None:
    props = HydroProperties(Rectangle(1.2, 0.7), _NoRadiation(), cd_y=1.3, cd_z=2.0, cd_x=0.05,
                            rho=RHO, gravity=G)
    sea = Sea.still_water(current=Current.uniform(0.8, direction=0.4))
    frame = _frame_rolled(0.1, 0.05, 0.2)[None]
    centre = np.array([[0.0, 0.0, -0.1]])
    v0 = np.array([[0.2, -0.1, 0.3]])
    base = sub_element_loads(props, centre, frame, v0, sea, 0.0)
    step = 1e-6
    numeric = np.zeros((3, 3))
    for j in range(3):
        dv_local = np.zeros(3)
        dv_local[j] = step
        dv = (frame[0].T @ dv_local)[None]
        plus = sub_element_loads(props, centre, frame, v0 + dv, sea, 0.0).drag[0]
        minus = sub_element_loads(props, centre, frame, v0 - dv, sea, 0.0).drag[0]
        numeric[:, j] = -(plus - minus) / (2 * step)  # d f / d u_r = - d f / d v
    # Central differences of a smooth function: O(step^2) truncation, 1e-6 relative.
    np.testing.assert_allclose(base.drag_damping[0], numeric, rtol=1e-6, atol=1e-6)


def test_every_term_is_continuous_through_the_surface() -> None:
    """Sweep a section through the surface; jumps shrink with the sweep step (no steps)."""
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0, rho=RHO), cd_y=1.0,
                            cd_z=1.0, cd_x=0.02, rho=RHO, gravity=G)
    sea = Sea.regular(0.6, 5.0, direction=0.3, current=Current.uniform(0.5, 1.0))
    frame = _frame_rolled(0.2, 0.05, 0.6)

    def terms(n: int) -> np.ndarray:
        z = np.linspace(-0.6, 0.6, n)
        centre = np.column_stack([np.full(n, 2.0), np.full(n, 1.0), z])
        loads = sub_element_loads(props, centre, np.repeat(frame[None], n, 0),
                                  np.zeros((n, 3)), sea, 0.7)
        return np.column_stack([loads.froude_krylov, loads.diffraction, loads.drag,
                                loads.moment, loads.radiation.a33])

    coarse, fine = terms(401), terms(801)
    jump_coarse = np.abs(np.diff(coarse, axis=0)).max(axis=0)
    jump_fine = np.abs(np.diff(fine, axis=0)).max(axis=0)
    # A jump would stay the same size when the step halves; a continuous function's largest
    # increment halves (ratio 0.5, or 0.71 for a square-root edge). 0.8 separates the cases.
    active = jump_coarse > 1e-9
    assert np.all(jump_fine[active] <= 0.8 * jump_coarse[active])


def test_inclination_beyond_30_degrees_warns_once_per_element() -> None:
    monitor = ValidityMonitor()
    sea = Sea.still_water()
    frames = np.stack([_frame_rolled(math.radians(40.0)), _frame_rolled(math.radians(10.0))])
    centre = np.zeros((2, 3))
    wet = np.array([True, True])
    with pytest.warns(ValidityWarning, match="element 7"):
        monitor.check_inclination(np.array([7, 8]), frames, centre, wet, sea, 1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert monitor.check_inclination(np.array([7, 8]), frames, centre, wet, sea, 2.0) == []


def test_short_waves_against_the_breadth_warn_with_numbers() -> None:
    k = np.array([2 * math.pi / 4.0])  # a 4 m wave
    with pytest.warns(ValidityWarning, match="4.00 m"):
        assert check_long_wave(1.0, k, np.array([0.5])) == pytest.approx(4.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_long_wave(0.5, k, np.array([0.5]))


def test_bad_pose_is_rejected_with_the_shape_expected() -> None:
    props = HydroProperties(Circle(1.0), _NoRadiation())
    with pytest.raises(ValueError, match=r"frame has shape"):
        sub_element_loads(props, np.zeros((2, 3)), np.zeros((3, 3, 3)), np.zeros((2, 3)),
                          Sea.still_water(), 0.0)
    with pytest.raises(ValueError, match="NaN"):
        sub_element_loads(props, np.full((1, 3), np.nan), np.eye(3)[None], np.zeros((1, 3)),
                          Sea.still_water(), 0.0)
    with pytest.raises(ValueError, match="cd_y"):
        HydroProperties(Circle(1.0), _NoRadiation(), cd_y=-1.0)


def test_full_model_deeply_submerged_circle_uses_the_infinite_fluid_added_mass(tmp_path) -> None:
    """Frank table deep row: a33 → ρπR² (potential flow, unbounded fluid), B → 0."""
    from floatline.hydro2d import ImmersionTable
    from floatline.loads import FrankRadiation

    radius = 0.3
    section = Circle(2 * radius)
    table = ImmersionTable.build(section, 1.2, rho=RHO, g=G, cache_dir=tmp_path)
    props = HydroProperties(section, FrankRadiation(table), cd_y=0.0, cd_z=0.0, rho=RHO,
                            gravity=G)
    sea = Sea.regular(0.4, 2 * math.pi / 1.2, wave_zone="airy", gravity=G, water_density=RHO)
    depth_c = -20 * radius
    loads = sub_element_loads(props, np.array([[0.0, 0.0, depth_c]]), np.eye(3)[None],
                              np.zeros((1, 3)), sea, 0.9)
    infinite = RHO * math.pi * radius**2
    # At depth 20 R the free-surface image changes the added mass by about (R/2d)² = 0.06 %
    # and the table stops at its deepest row (a few radii): 1 % covers both.
    assert loads.radiation.a33[0] == pytest.approx(infinite, rel=0.01)
    assert loads.radiation.a22[0] == pytest.approx(infinite, rel=0.01)
    # Damping decays as e^{-2Kd}; the table's deepest row lies 2.5/K deep, where that is
    # below 1 %: so B33 < 1 % of ρ ω π R².
    assert abs(loads.radiation.b33[0]) < 0.01 * infinite * 1.2
    # And the diffraction force is then (A33) u̇ + B33 u with that coefficient.
    _, _, _, _, dw = _airy_deep(0.2, 1.2, 0.0, depth_c, 0.9)
    rad = loads.radiation
    expected = rad.a33[0] * dw + rad.b33[0] * loads.fluid_velocity[0, 2]
    assert loads.diffraction[0, 2] == pytest.approx(expected, rel=1e-9)


def test_dry_sections_skip_the_wave_sum_without_changing_anything() -> None:
    """Sections clear of the water take the kinematics of their centre from the η already
    computed there: the result equals the sea's own kinematics at every buoyancy centre."""
    from floatline.loads.strip import immersed_points

    sea = Sea.irregular(jonswap(2.0, 8.0), 60, seed=5, current=Current.uniform(0.4, 1.0))
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0))
    x = np.linspace(0.0, 300.0, 400)
    centre = np.column_stack([x, 0.0 * x, 1.2 * np.sin(x / 9.0)])  # dry, wet and awash
    frame = np.broadcast_to(_frame_rolled(0.2, 0.1), (x.size, 3, 3))
    pts = immersed_points(props, centre, frame, sea, 7.0)
    dry = np.asarray(pts.immersion.area) == 0.0
    assert 0 < dry.sum() < x.size
    full = sea.kinematics(pts.buoyancy_centre, 7.0)
    np.testing.assert_array_equal(pts.buoyancy_centre[dry], centre[dry])
    # the same sums at the same points: only the rounding of η at the centre (x, y) may differ
    np.testing.assert_allclose(pts.kinematics.elevation, full.elevation, rtol=0, atol=1e-13)
    for name in ("velocity", "acceleration", "dynamic_pressure"):
        np.testing.assert_array_equal(getattr(pts.kinematics, name), getattr(full, name))


def test_element_length_estimate_is_the_secant_sagitta_of_the_wave() -> None:
    """(k L)²/8 is the small-kL form of the gap a (1 − cos(kL/2)) between a cosine crest
    and its chord of length L, relative to the amplitude a; an element across the waves sees
    no phase change; the warning names the element, the phase change and a length that
    would do."""
    from floatline.loads import check_element_length

    lam, amp = 14.0, 0.7
    k, along = np.array([2.0 * math.pi / lam]), np.array([0.0])
    for length in (0.5, 1.0):
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # below 5 %: silent
            estimate = check_element_length(np.array([[length, 0.0, 0.0]]), k, along,
                                            np.array([amp]))
        # the crest-to-chord gap of a wave of amplitude amp, measured on the curve itself
        x = np.linspace(0.0, length, 2001)
        crest = amp * np.cos(k[0] * (x - length / 2.0))
        gap = float(np.max(crest - crest[0])) / amp
        # next term of the series: (kL)⁴/384 against (kL)²/8, 0.4 % at kL = 0.45
        assert estimate == pytest.approx(gap, rel=0.005)
    across = check_element_length(np.array([[0.0, 3.0, 0.0]]), k, along, np.array([amp]))
    assert across == pytest.approx(0.0, abs=1e-30)
    # waves at 45° to an element along X: the phase changes by k L cos 45°
    oblique = check_element_length(np.array([[1.0, 0.0, 0.0]]), k, np.array([math.pi / 4]),
                                   np.array([amp]))
    assert oblique == pytest.approx((k[0] * math.cos(math.pi / 4)) ** 2 / 8.0, rel=1e-12)
    # two components, the second shorter and at 90° to the first: the phase change along X
    # is the energy-weighted mean Σ a_j² |k_j d·e_j| / Σ a_j²
    k2, b2, a2 = np.array([k[0], 3.0 * k[0]]), np.array([0.0, 0.5]), np.array([amp, 0.3])
    mean = (amp**2 * k[0] + 0.3**2 * 3.0 * k[0] * math.cos(0.5)) / (amp**2 + 0.3**2)
    two = check_element_length(np.array([[1.0, 0.0, 0.0]]), k2, b2, a2)
    assert two == pytest.approx(mean**2 / 8.0, rel=1e-12)
    with pytest.warns(ValidityWarning, match=r"element 1 is 2 m long .* 0\.90 rad.*"
                                              r"10\.1 %.*at most 1\.41 m"):
        check_element_length(np.array([[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]), k, along,
                             np.array([amp]), name="line 'hose'")
