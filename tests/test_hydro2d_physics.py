"""Independent physical facts the Frank close-fit coefficients must obey."""

from __future__ import annotations

import numpy as np
import pytest

from floatline.hydro2d import frank_coefficients, solve_radiation
from floatline.hydro2d.irregular import irregular_frequencies

G = 9.81
RHO = 1025.0
R = 1.0
HALF = RHO * np.pi * R**2 / 2  # ρπR²/2, the double-body added mass of the semicircle


def circle(n: int = 80, radius: float = R) -> np.ndarray:
    th = np.linspace(-np.pi / 2, np.pi / 2, n + 1)
    pts = np.column_stack([radius * np.cos(th), radius * np.sin(th)])
    pts[0, 0] = pts[-1, 0] = 0.0
    return pts


def rectangle(breadth: float, height: float) -> np.ndarray:
    b, h = breadth / 2, height / 2
    return np.array([[0.0, -h], [b, -h], [b, h], [0.0, h]])


def omega_of(kr: float, length: float = R) -> float:
    return float(np.sqrt(kr * G / length))


def test_heave_added_mass_tends_to_the_double_body_value_at_high_frequency() -> None:
    # A33(K) = ρπR²/2 (1 − c/(KR) + …): Richardson extrapolation of KR = 20 and 40 in
    # 1/K removes the leading term; the limit must be 1 within 0.5 % (the O(1/K²) rest
    # and the discretisation at 120 segments, where a wave is 16 segments long).
    kr = np.array([20.0, 40.0])
    a = np.array([float(frank_coefficients(circle(120), 0.0, omega_of(k), RHO, G, 120).a33)
                  for k in kr]) / HALF
    limit = 2 * a[1] - a[0]
    assert limit == pytest.approx(1.0, abs=5e-3)
    assert a[0] < a[1] < 1.0  # approached from below


def test_sway_added_mass_tends_to_the_double_body_value_at_low_frequency() -> None:
    # A22 → ρπR²/2 as K → 0 (rigid-wall image); at KR = 1e-3 the K ln K correction is
    # below 0.5 %, so 1 % holds with the discretisation error (~0.1 %).
    c = frank_coefficients(circle(), 0.0, omega_of(1e-3), RHO, G, 80)
    assert float(c.a22) / HALF == pytest.approx(1.0, rel=0.01)
    assert float(c.b22) / (HALF * omega_of(1e-3)) < 1e-4


def test_deeply_submerged_circle_has_infinite_fluid_added_mass_and_no_damping() -> None:
    # Centre 10 R below the surface at KR = 1: wave effects ~ e^{−2Kh} = 2e-9, the image
    # term (R/2h)² = 0.25 %; so A = ρπR² within 1 % in sway and heave and B ≈ 0.
    for z_rel in (-10.0,):
        c = frank_coefficients(circle(), z_rel, omega_of(1.0), RHO, G, 80)
        full = 2 * HALF
        assert float(c.a33) / full == pytest.approx(1.0, rel=0.01)
        assert float(c.a22) / full == pytest.approx(1.0, rel=0.01)
        assert abs(float(c.b33)) / (full * omega_of(1.0)) < 1e-6
        assert abs(float(c.b22)) / (full * omega_of(1.0)) < 1e-6


def _far_field_damping(sol, mode: int) -> float:
    """B from the radiated wave: φ ~ C e^{Kz} e^{iK|y|}, B = ρω|C|² (both sides)."""
    y = 80.0 / sol.k
    phi = sol.potential(np.array([[y, 0.0], [y + 0.25 * np.pi / sol.k, 0.0]]))[mode]
    # the local (non-wave) field has decayed below 1e-4 of the wave at K y = 80
    return sol.rho * sol.omega * float(np.mean(np.abs(phi)) ** 2)


@pytest.mark.parametrize(
    ("outline", "z_rel", "kr"),
    [(circle(), 0.0, 0.3), (circle(), 0.0, 1.5), (circle(), -0.4, 1.0),
     (rectangle(2.0, 2.0), 0.0, 0.8), (rectangle(2.0, 1.0), 0.2, 2.0)],
)
def test_damping_equals_the_radiated_wave_energy(outline, z_rel, kr) -> None:
    # Energy balance: the mean power ½ B U² put in equals the flux ρ g² |A|²/(2ω) of the
    # two radiated wave trains (deep water, c_g = g/2ω). 1 % as the issue asks.
    sol = solve_radiation(outline, z_rel, omega_of(kr), RHO, G, 60)[0]
    c = sol.coefficients
    for mode, b in ((0, c.b22), (1, c.b33), (2, c.b44)):
        scale = max(float(b), 1e-6 * float(c.b33))
        assert _far_field_damping(sol, mode) == pytest.approx(float(b), abs=0.01 * scale)


@pytest.mark.parametrize(
    ("outline", "z_rel"),
    [(rectangle(2.0, 2.0), 0.0), (rectangle(2.0, 1.0), 0.3),
     (np.array([[0, -1.0], [0.8, -0.9], [1.0, 0.0], [0.5, 0.6], [0, 0.7]]), 0.1),
     (rectangle(2.0, 1.0), -1.2)],
)
def test_sway_roll_coupling_is_reciprocal(outline, z_rel) -> None:
    # Green's theorem: A24 = A42 and B24 = B42. The discrete values differ by the
    # discretisation error, which at 80 segments is below 1 % of sqrt(A22 A44).
    for kr in (0.3, 1.2):
        c = frank_coefficients(outline, z_rel, omega_of(kr), RHO, G, 80)
        sa = np.sqrt(float(c.a22) * float(c.a44))
        sb = np.sqrt(abs(float(c.b22) * float(c.b44))) + 1e-9 * sa
        assert abs(float(c.a24) - float(c.a42)) < 0.01 * sa
        assert abs(float(c.b24) - float(c.b42)) < 0.01 * max(sb, 1e-3 * sa)


def test_circle_has_no_roll_added_mass_or_damping_about_its_centre() -> None:
    # Every normal of a circle passes through its centre, so n4 = y n_z − z n_y = 0. The
    # discrete contour (a 400-chord polyline cut at the water line and resampled into 80
    # segments) has normals that miss the centre by O(h²/R); relative to the natural
    # scales ρR³ (A24) and ρR⁴ (A44), and ρωR³, ρωR⁴ for damping, that leaves < 1e-4.
    for z_rel in (0.0, 0.5, -0.6, -3.0):
        for kr in (0.2, 1.0):
            w = omega_of(kr)
            c = frank_coefficients(circle(400), z_rel, w, RHO, G, 80)
            assert abs(float(c.a44)) < 1e-4 * RHO * R**4
            assert abs(float(c.b44)) < 1e-4 * RHO * w * R**4
            assert abs(float(c.a24)) < 1e-4 * RHO * R**3
            assert abs(float(c.b24)) < 1e-4 * RHO * w * R**3


def test_damping_is_non_negative_and_sway_roll_damping_has_rank_one() -> None:
    # Damping is radiated energy: B22, B33, B44 >= 0. In 2D sway and roll both radiate the
    # same antisymmetric pair of waves, with complex amplitudes C2 and C4, so
    # B_ij = ρω Re(C_i C_j*) and B22 B44 = B24 B42 exactly. Discretely within 2 % of
    # B22 B44 (the worst case is the deep draft at KR = 0.1, where B44 is 1e-3 of B22
    # and carries the largest relative discretisation error).
    for z_rel in (0.9, 0.3, 0.0, -0.3, -0.8):
        for kr in (0.1, 0.7, 2.0):
            c = frank_coefficients(rectangle(2.0, 2.0), z_rel, omega_of(kr), RHO, G, 40)
            assert float(c.b22) >= 0.0 and float(c.b33) >= 0.0 and float(c.b44) >= 0.0
            det = float(c.b22 * c.b44 - c.b24 * c.b42)
            assert abs(det) <= 0.02 * float(c.b22 * c.b44) + 1e-12


def test_irregular_frequencies_of_a_rectangle_match_the_interior_eigenvalues() -> None:
    # Interior problem of the plain source method for B x T: K*_n = (nπ/B) coth(nπT/B),
    # odd n symmetric, even n antisymmetric. 40 segments locate them within 0.1 %.
    breadth, draft = 2.0, 1.0
    found = irregular_frequencies(rectangle(breadth, 2 * draft), 0.0, 3.5, n_segments=40,
                                  n_scan=60)
    expected = [(n * np.pi / breadth) / np.tanh(n * np.pi * draft / breadth) for n in (1, 2)]
    assert [f.symmetric for f in found] == [True, False]
    np.testing.assert_allclose([f.k for f in found], expected, rtol=1e-3)


@pytest.mark.parametrize("shape", ["circle", "rectangle"])
def test_curves_are_smooth_through_the_first_irregular_frequency(shape) -> None:
    # Sample A33, B33 at K* and K* ± 1 % (K* located by the detector). Without the lid the
    # value at K* departs from the mean of its neighbours by far more than the curvature
    # of the true curve allows; with the lid the second difference is as small as the
    # smooth curve's (bounded by 0.2 % of the value here).
    outline = circle(40) if shape == "circle" else rectangle(2.0, 2.0)
    first = irregular_frequencies(outline, 0.0, 2.5, n_segments=40, n_scan=50)[0]
    assert first.symmetric
    ks = first.k * np.array([0.99, 1.0, 1.01])
    om = np.sqrt(ks * G)

    def second_difference(remove: bool) -> np.ndarray:
        c = frank_coefficients(outline, 0.0, om, RHO, G, 40, remove_irregular=remove)
        out = []
        for v in (c.a33, c.b33):
            out.append(abs(v[1] - 0.5 * (v[0] + v[2])) / abs(v[1]))
        return np.array(out)

    plain = second_difference(False)
    lid = second_difference(True)
    assert np.all(lid < 2e-3), lid
    assert plain.max() > 10 * lid.max(), (plain, lid)


def test_rectangle_limits_match_published_infinite_fluid_coefficients() -> None:
    # Wendel (1956), as tabulated in DNV-RP-C205 Table A-1: a rectangle 2a x 2b moving
    # along b in unbounded fluid has A = C_A ρπa², C_A = 1.36 (a/b = 2), 1.70 (a/b = 0.5),
    # 1.51 (a/b = 1, Sedov's 4.754 ρa² for the square). Checked here:
    # * a 2:1 rectangle 20 heights below the surface (free surface negligible) in heave
    #   and sway;
    # * the half-immersed B/T = 2 rectangle, whose double body is the square: heave at high
    #   frequency (φ = 0 on the surface, Richardson in 1/K from KB/2 = 20, 40) and sway at
    #   low frequency (rigid-wall image, KB/2 = 1e-3) tend to half the square's value.
    # 1 %: the tabulated values have three digits; 80 segments resolve the corners to ~0.3 %.
    b = rectangle(2.0, 1.0)
    c = frank_coefficients(b, -20.0, np.sqrt(5 * G), RHO, G, 80)
    assert float(c.a33) / (RHO * np.pi * 1.0**2) == pytest.approx(1.36, rel=0.01)
    assert float(c.a22) / (RHO * np.pi * 0.5**2) == pytest.approx(1.70, rel=0.01)
    box = rectangle(2.0, 2.0)
    half_square = 0.5 * 1.51 * RHO * np.pi
    a = [float(frank_coefficients(box, 0.0, np.sqrt(kb * G), RHO, G, 80).a33)
         for kb in (20.0, 40.0)]
    assert 2 * a[1] - a[0] == pytest.approx(half_square, rel=0.01)
    sway = float(frank_coefficients(box, 0.0, np.sqrt(1e-3 * G), RHO, G, 80).a22)
    assert sway == pytest.approx(half_square, rel=0.01)


def test_roll_about_the_section_centre_transfers_like_a_rigid_body() -> None:
    # Rotation θ about the section centre = rotation about the body's centroid C = (0, z_c)
    # plus a sway of −z_c θ. For a doubly symmetric body far below the surface (unbounded
    # fluid) the coupling about C vanishes, so exactly A24 = A42 = −z_c A22 and
    # A44 = A44(C) + z_c² A22. Here a 2 x 1 rectangle hangs 1.5 m below its section centre
    # (z_c = −1.5 m) and the same rectangle centred (A44(C)); 1 % for the discretisation.
    z_c = -1.5
    body = rectangle(2.0, 1.0)
    offset = body + np.array([0.0, z_c])
    w = np.sqrt(5 * G)
    c = frank_coefficients(offset, -30.0, w, RHO, G, 80)
    centred = frank_coefficients(body, -30.0 + z_c, w, RHO, G, 80)
    a22 = float(c.a22)
    assert float(c.a24) == pytest.approx(-z_c * a22, rel=0.01)
    assert float(c.a42) == pytest.approx(-z_c * a22, rel=0.01)
    assert float(c.a44) == pytest.approx(float(centred.a44) + z_c**2 * a22, rel=0.01)
    assert abs(float(centred.a24)) < 1e-3 * a22


def lewis_outline(a1: float, a3: float, scale: float = 1.0, n: int = 400) -> np.ndarray:
    """Half outline of the Lewis double body y + iz = M(ζ + a1/ζ + a3/ζ³), |ζ| = 1."""
    th = np.linspace(0.0, np.pi / 2, n + 1)
    y = scale * ((1 + a1) * np.sin(th) - a3 * np.sin(3 * th))
    z = -scale * ((1 - a1) * np.cos(th) + a3 * np.cos(3 * th))
    lower = np.column_stack([y, z])
    upper = np.column_stack([y[::-1][1:], -z[::-1][1:]])
    return np.vstack([lower, upper])


@pytest.mark.parametrize(("a1", "a3"), [(0.3, 0.0), (0.2, -0.1), (0.1, 0.15), (-0.2, 0.05)])
def test_lewis_sections_match_lewis_closed_form(a1, a3) -> None:
    # Lewis (1929), as in Journée & Massie, Offshore Hydromechanics: the half-immersed Lewis
    # section has the high-frequency heave added mass (ρπ/2) M² ((1 + a1)² + 3 a3²), and its
    # double body twice that in unbounded fluid. Richardson in 1/K from KM = 20 and 40 for
    # the first, 30 M below the surface for the second; 0.5 % (discretisation at 80
    # segments and the O(1/K²) remainder).
    outline = lewis_outline(a1, a3)
    ref = 0.5 * RHO * np.pi * ((1 + a1) ** 2 + 3 * a3**2)
    a = [float(frank_coefficients(outline, 0.0, np.sqrt(k * G), RHO, G, 80).a33)
         for k in (20.0, 40.0)]
    assert 2 * a[1] - a[0] == pytest.approx(ref, rel=5e-3)
    deep = float(frank_coefficients(outline, -30.0, np.sqrt(5 * G), RHO, G, 80).a33)
    assert deep == pytest.approx(2 * ref, rel=5e-3)


def test_tumblehome_immersion_converges() -> None:
    # Circle immersed to 0.8 R above its centre: the fluid wedge at the water line is 37°,
    # where the source density is singular and the segments are graded toward it. The
    # change from N to 2N must shrink at every doubling, and 40 segments must be within
    # 3 % of ρπR² of 160 (the largest change is in A22, which is small here).
    circ = circle(800)
    w = omega_of(1.0)
    vals = []
    for n in (20, 40, 80, 160):
        c = frank_coefficients(circ, -0.8, w, RHO, G, n)
        vals.append([float(c.a22), float(c.b22) / w, float(c.a33), float(c.b33) / w])
    vals = np.array(vals) / (2 * HALF)
    steps = np.abs(np.diff(vals, axis=0)).max(axis=1)
    assert np.all(np.diff(steps) < 0), steps
    assert np.abs(vals[1] - vals[3]).max() < 0.03
