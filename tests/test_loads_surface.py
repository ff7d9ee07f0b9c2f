"""Sections feel the wave through the local surface: loads against independent values.

* Froude–Krylov force and moment on a fixed box and a fixed circle, half immersed, in
  regular beam waves, against the exact linear pressure integral over the mean wetted
  contour, −∮ p n dl with p = ρ g a e^{kz} cos(ωt − ky), by midpoint quadrature written here
  (not the sections' geometry). The model is nonlinear in a; its linear part is the odd part
  (f(a) − f(−a))/2, which cancels the O(a²) terms.
* A circle's pressure moment about its centre is zero, in any wave, pose and immersion.
* The long-wave diffraction moment is A42 u̇_y + B42 u_y with a direct Frank solve.
* A pitched member reads the Frank table at its section-plane immersion.
* Without end pressures the axial buoyancy is kept: a submerged inclined member gets ρ g V
  vertical (Archimedes).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.hydro2d import ImmersionTable, frank_coefficients
from floatline.loads import ConstantAddedMass, FrankRadiation, HydroProperties
from floatline.loads.strip import immersed_points, sub_element_loads
from floatline.sections import Circle, Rectangle, SymmetricPolygon
from floatline.waves import Sea, jonswap

RHO, G = 1025.0, 9.80665


def _wetted_contour(section, n: int = 4000):
    """Midpoints, outward normals and lengths of the mean wetted contour (z <= 0) of a
    section centred on the still water line."""
    if isinstance(section, Circle):
        r = section.radius
        theta = -math.pi + (np.arange(n) + 0.5) * math.pi / n
        pts = np.column_stack([r * np.cos(theta), r * np.sin(theta)])
        return pts, pts / r, np.full(n, r * math.pi / n)
    b, draft = section.breadth, section.height / 2
    m = n // 4
    z = -draft + (np.arange(m) + 0.5) * draft / m
    y = -b / 2 + (np.arange(2 * m) + 0.5) * b / (2 * m)
    pts = np.vstack([np.column_stack([np.full(m, b / 2), z]),
                     np.column_stack([y, np.full(2 * m, -draft)]),
                     np.column_stack([np.full(m, -b / 2), z])])
    normals = np.vstack([np.tile([1.0, 0.0], (m, 1)), np.tile([0.0, -1.0], (2 * m, 1)),
                         np.tile([-1.0, 0.0], (m, 1))])
    dl = np.concatenate([np.full(m, draft / m), np.full(2 * m, b / (2 * m)),
                         np.full(m, draft / m)])
    return pts, normals, dl


def _exact_linear(section, amplitude: float, omega: float, t: float) -> np.ndarray:
    """(F_y, F_z, M_x) of the linear dynamic pressure on the mean wetted contour."""
    k = omega**2 / G
    pts, normals, dl = _wetted_contour(section)
    p = RHO * G * amplitude * np.exp(k * pts[:, 1]) * np.cos(omega * t - k * pts[:, 0])
    force = -(p[:, None] * normals * dl[:, None]).sum(axis=0)
    moment = -(p * (pts[:, 0] * normals[:, 1] - pts[:, 1] * normals[:, 0]) * dl).sum()
    return np.array([force[0], force[1], moment])


def _model_linear(section, amplitude: float, omega: float, t: float) -> np.ndarray:
    """Odd part in the amplitude of the model's (f_y^FK, f_z^FK, M^FK) on the fixed section."""
    props = HydroProperties(section, ConstantAddedMass(0.0, 0.0, RHO), cd_y=0.0, cd_z=0.0,
                            rho=RHO, gravity=G)
    out = []
    for phase in (0.0, math.pi):  # +a and −a
        sea = Sea.regular(2 * amplitude, 2 * math.pi / omega, direction=math.pi / 2,
                          phase=phase, gravity=G, water_density=RHO)
        loads = sub_element_loads(props, np.zeros((1, 3)), np.eye(3)[None], np.zeros((1, 3)),
                                  sea, t)
        out.append([loads.froude_krylov[0, 1], loads.froude_krylov[0, 2],
                    loads.froude_krylov_moment[0]])
    plus, minus = np.array(out)
    return 0.5 * (plus - minus)


def _box_moment_coefficient(section: Rectangle, k: float) -> float:
    """First-order relative error of the long-wave moment on an upright box, in k.

    The model applies a pressure of uniform gradient (G at the buoyancy centre), so its
    moment is ρ g s e^{k z_B} K_0, K_0 = I_w + A z_B. Expanding the exact linear moment
    ρ g s [I_w − k ∫y² e^{kz} dA + ∫z e^{kz} dA] to first order in k gives
    K_0 + k (∫z² dA − ∫y² dA): the horizontal pressure gradient decays with depth across the
    section, which one gradient cannot follow. The relative difference is
    k |∫z² − ∫y² − z_B K_0| / K_0.
    """
    b, draft = section.breadth, section.height / 2
    area, z_b = b * draft, -draft / 2
    k_0 = b**3 / 12 + area * z_b
    izz, iyy = b * draft**3 / 3, b**3 * draft / 12
    return k * abs(izz - iyy - z_b * k_0) / k_0


@pytest.mark.parametrize("period", [3.0, 4.0, 6.0, 10.0, 20.0])
@pytest.mark.parametrize("shape", ["box", "circle"])
def test_froude_krylov_against_the_exact_linear_pressure_integral(shape: str, period: float
                                                                  ) -> None:
    section = Rectangle(2.0, 1.0) if shape == "box" else Circle(1.0)
    omega = 2 * math.pi / period
    k = omega**2 / G
    kb = k * section.breadth
    amplitude = 0.01
    scale_f = RHO * G * amplitude * section.breadth  # the heave force of a level cut
    for wt in (0.0, math.pi / 4, math.pi / 2, 2.0):
        t = wt / omega
        model = _model_linear(section, amplitude, omega, t)
        exact = _exact_linear(section, amplitude, omega, t)
        # Forces: the model takes the kinematics at one point, the exact pressure varies as
        # e^{kz} cos(ky) across the section: a second-order difference in k b (measured
        # 0.045 (kb)² of ρ g a b on both shapes); 0.06 (kb)² + 2e-4 bounds it.
        np.testing.assert_allclose(model[:2], exact[:2], rtol=0,
                                   atol=(0.06 * kb**2 + 2e-4) * scale_f)
        if shape == "circle":
            # pressure on a circle passes through its centre: zero for both, to round-off
            assert abs(model[2]) < 1e-12 * scale_f * section.breadth
            assert abs(exact[2]) < 1e-9 * scale_f * section.breadth
        else:
            slope_moment = RHO * G * k * amplitude * (2.0**3 / 12 + 1.0 * -0.25)
            err = abs(model[2] - exact[2])
            # 1.3 × the first-order coefficient covers the higher orders up to kb = 0.9
            bound = 1.3 * _box_moment_coefficient(section, k) * slope_moment
            assert err <= bound + 1e-3 * slope_moment, (wt, model[2], exact[2], bound)
    # the long-wave limit: within 0.5 % at T = 20 s (kb = 0.02)
    if period == 20.0 and shape == "box":
        t = (math.pi / 2) / omega  # the largest slope
        model = _model_linear(section, amplitude, omega, t)
        exact = _exact_linear(section, amplitude, omega, t)
        assert model[2] == pytest.approx(exact[2], rel=5e-3)
        assert model[2] > 0.0  # rolls the box toward the rising surface, with the slope


def _random_frames(rng: np.random.Generator, n: int) -> np.ndarray:
    """Frames (rows i1, i2, i3) of random orientation up to 40° of pitch and any roll."""
    pitch = rng.uniform(-0.7, 0.7, n)
    heading = rng.uniform(0, 2 * math.pi, n)
    roll = rng.uniform(-math.pi, math.pi, n)
    frames = np.empty((n, 3, 3))
    for i in range(n):
        e1 = np.array([math.cos(pitch[i]) * math.cos(heading[i]),
                       math.cos(pitch[i]) * math.sin(heading[i]), math.sin(pitch[i])])
        up = np.array([0.0, 0.0, 1.0])
        e3 = up - e1 * e1[2]
        e3 /= np.linalg.norm(e3)
        e2 = np.cross(e3, e1)
        c, s = math.cos(roll[i]), math.sin(roll[i])
        frames[i] = [e1, c * e2 + s * e3, -s * e2 + c * e3]
    return frames


def test_a_circle_has_no_pressure_moment_about_its_centre_in_any_wave_or_pose(tmp_path
                                                                              ) -> None:
    rng = np.random.default_rng(3)
    n = 400
    section = Circle(0.6)
    table = ImmersionTable.build(section, 1.2, rho=RHO, g=G, n_immersions=21,
                                 cache_dir=tmp_path)
    sea = Sea.irregular(jonswap(3.0, 7.0), 40, seed=11, gravity=G, water_density=RHO)
    centre = np.column_stack([rng.uniform(-50, 50, n), rng.uniform(-50, 50, n),
                              rng.uniform(-2.0, 2.0, n)])  # dry, awash and submerged
    frames = _random_frames(rng, n)
    velocity = rng.normal(0.0, 1.0, (n, 3))
    for radiation in (FrankRadiation(table), ConstantAddedMass(1.0, 1.0, RHO)):
        props = HydroProperties(section, radiation, cd_y=1.2, cd_z=1.2, cd_x=0.02, rho=RHO,
                                gravity=G)
        for t in (0.0, 3.3, 17.9):
            loads = sub_element_loads(props, centre, frames, velocity, sea, t)
            scale = RHO * G * section.area * section.radius
            wet = loads.immersion.area > 0
            assert 0 < wet.sum() < n
            assert np.max(np.abs(loads.moment)) < 1e-12 * scale
            assert np.max(np.abs(loads.froude_krylov_moment)) < 1e-12 * scale
            rad = loads.radiation
            for name in ("a44", "a24", "b44", "b24"):
                assert np.all(getattr(rad, name) == 0.0)


def test_buoyancy_moment_in_still_water_is_the_hydrostatic_one() -> None:
    """In still water the pressure moment is that of the buoyancy ρ g A_S I3 through r_B."""
    rng = np.random.default_rng(5)
    n = 200
    section = SymmetricPolygon([[0.0, -0.6], [0.8, -0.4], [1.0, 0.3], [0.0, 0.5]])
    props = HydroProperties(section, ConstantAddedMass(0.0, 0.0, RHO), rho=RHO, gravity=G)
    centre = np.column_stack([np.zeros(n), np.zeros(n), rng.uniform(-0.7, 0.7, n)])
    frames = _random_frames(rng, n)
    loads = sub_element_loads(props, centre, frames, np.zeros((n, 3)),
                              Sea.still_water(gravity=G, water_density=RHO), 0.0)
    imm = loads.immersion
    expected = RHO * G * imm.area * (imm.y_b * frames[:, 2, 2] - imm.z_b * frames[:, 1, 2])
    np.testing.assert_allclose(loads.froude_krylov_moment, expected, rtol=1e-10,
                               atol=1e-10 * RHO * G)


def test_long_wave_diffraction_moment_is_a42_u_dot_plus_b42_u(tmp_path) -> None:
    """The diffraction moment about the centre with the coefficients of a direct Frank solve
    at the immersion, and kinematics of deep-water Airy waves at the buoyancy centre."""
    section = Rectangle(2.0, 1.0)
    omega = 2 * math.pi / 3.0
    table = ImmersionTable.build(section, omega, rho=RHO, g=G, cache_dir=tmp_path)
    props = HydroProperties(section, FrankRadiation(table), cd_y=0, cd_z=0, rho=RHO, gravity=G)
    a, k = 0.01, omega**2 / G
    t = (math.pi / 2) / omega
    sea = Sea.regular(2 * a, 3.0, direction=math.pi / 2, gravity=G, water_density=RHO)
    loads = sub_element_loads(props, np.zeros((1, 3)), np.eye(3)[None], np.zeros((1, 3)), sea,
                              t)
    z_rel = float(loads.z_rel[0])
    direct = frank_coefficients(section, z_rel, omega, rho=RHO, g=G)
    y_b, z_b = loads.immersion.y_b[0], loads.immersion.z_b[0]
    theta = omega * t - k * y_b
    u_y = a * omega * math.exp(k * z_b) * math.cos(theta)
    du_y = -a * omega**2 * math.exp(k * z_b) * math.sin(theta)
    expected = float(direct.a42) * du_y + float(direct.b42) * u_y
    # the table interpolates between immersion rows (its A42 at Z_rel = 0 is 1.1 % off the
    # direct solve for this box, measured): 2 %
    assert loads.diffraction_moment[0] == pytest.approx(expected, rel=0.02)
    # and it opposes r_B × f^S for a B/T = 4 box (the theory document's form)
    f_s = loads.diffraction[0]
    assert np.sign(loads.diffraction_moment[0]) != np.sign(y_b * f_s[2] - z_b * f_s[1])


def test_a_pitched_member_reads_the_table_at_its_section_plane_immersion(tmp_path) -> None:
    """The 2D coefficients of a section pitched by 25° at Z_rel are those of the upright
    section with the same immersed area, found here by bisection on the closed form."""
    section = Circle(0.5)
    omega = 2.5
    table = ImmersionTable.build(section, omega, rho=RHO, g=G, cache_dir=tmp_path)
    props = HydroProperties(section, FrankRadiation(table), rho=RHO, gravity=G)
    pitch = math.radians(25.0)
    frame = np.array([[math.cos(pitch), 0.0, math.sin(pitch)], [0.0, 1.0, 0.0],
                      [-math.sin(pitch), 0.0, math.cos(pitch)]])
    z_rel = 0.15
    loads = sub_element_loads(props, np.array([[0.0, 0.0, z_rel]]), frame[None],
                              np.zeros((1, 3)), Sea.still_water(gravity=G, water_density=RHO),
                              0.0)
    target = float(loads.immersion.area[0])
    r = section.radius
    lo, hi = -r, r
    for _ in range(60):  # upright segment area decreases with the height of the centre
        mid = 0.5 * (lo + hi)
        alpha = math.acos(mid / r)
        area = r * r * (alpha - math.sin(alpha) * math.cos(alpha))
        lo, hi = (mid, hi) if area > target else (lo, mid)
    upright = frank_coefficients(section, 0.5 * (lo + hi), omega, rho=RHO, g=G)
    assert loads.radiation.a33[0] == pytest.approx(float(upright.a33), rel=0.01)
    level = frank_coefficients(section, z_rel, omega, rho=RHO, g=G)
    assert abs(float(level.a33) / float(upright.a33) - 1) > 0.03  # the lookup matters here


def test_without_end_pressures_a_submerged_inclined_member_keeps_its_axial_buoyancy() -> None:
    section = Rectangle(0.4, 0.3)
    props = HydroProperties(section, ConstantAddedMass(1.0, 1.0, RHO), cd_y=0, cd_z=0,
                            rho=RHO, gravity=G)
    pitch = math.radians(35.0)
    frame = np.array([[math.cos(pitch), 0.0, math.sin(pitch)], [0.0, 1.0, 0.0],
                      [-math.sin(pitch), 0.0, math.cos(pitch)]])
    loads = sub_element_loads(props, np.array([[0.0, 0.0, -5.0]]), frame[None],
                              np.zeros((1, 3)), Sea.still_water(gravity=G, water_density=RHO),
                              0.0, axial_froude_krylov=True)
    total = frame.T @ loads.froude_krylov[0]
    np.testing.assert_allclose(total, [0.0, 0.0, RHO * G * section.area], rtol=1e-12,
                               atol=1e-9)


def test_the_cut_follows_the_surface_slope() -> None:
    """A box lying level in the tangent plane of a long wave, rolled with the slope, is cut
    level with itself: its buoyancy centre lies on its own centre line."""
    section = Rectangle(4.0, 2.0)
    props = HydroProperties(section, ConstantAddedMass(0.0, 0.0, RHO), rho=RHO, gravity=G)
    sea = Sea.regular(2.0, 40.0, direction=math.pi / 2, gravity=G, water_density=RHO)
    t = 7.3
    eta, _, gy = sea.elevation_slope(np.array([0.0]), np.array([0.0]), t)
    roll = math.atan(gy[0])
    c, s = math.cos(roll), math.sin(roll)
    frame = np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])
    pts = immersed_points(props, np.array([[0.0, 0.0, eta[0]]]), frame[None], sea, t)
    assert abs(pts.immersion.y_b[0]) < 1e-12
    assert pts.immersion.area[0] == pytest.approx(0.5 * section.area, rel=1e-12)


def test_the_theory_document_moment_is_kept_as_an_option() -> None:
    """``moments="buoyancy_centre"``: f_θx = r_B × (f^FK + f^S + f^D). With the tilted cut it
    has the right sign on a fixed box in a 3 s wave, but misses the chord term: 41 % above
    the exact linear pressure moment where the default is 19 % above it."""
    section = Rectangle(2.0, 1.0)
    kwargs = dict(cd_y=0.0, cd_z=0.0, rho=RHO, gravity=G)
    seed = HydroProperties(section, ConstantAddedMass(0.0, 0.0, RHO), moments="buoyancy_centre",
                           **kwargs)
    omega = 2 * math.pi / 3.0
    t = (math.pi / 2) / omega
    sea = Sea.regular(0.02, 3.0, direction=math.pi / 2, gravity=G, water_density=RHO)
    loads = sub_element_loads(seed, np.zeros((1, 3)), np.eye(3)[None], np.zeros((1, 3)), sea, t)
    f = loads.excitation[0]
    imm = loads.immersion
    assert loads.moment[0] == pytest.approx(imm.y_b[0] * f[2] - imm.z_b[0] * f[1], rel=1e-12)
    exact = _exact_linear(section, 0.01, omega, t)[2]
    default = _model_linear(section, 0.01, omega, t)[2]
    assert abs(loads.moment[0] - exact) > 1.5 * abs(default - exact)
    with pytest.raises(ValueError, match="moments = 'centre'"):
        HydroProperties(section, ConstantAddedMass(0.0, 0.0, RHO), moments="centre")
