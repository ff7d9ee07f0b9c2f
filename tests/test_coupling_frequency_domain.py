"""Small regular waves: the time-domain response against a linear frequency-domain solution.

The reference is computed here, independently of the time-domain chain: for a long uniform
section at its static equilibrium, per unit length, with the 2D coefficients A(ω), B(ω) of a
direct Frank solve at the still-water immersion, hydrostatic stiffness from closed forms
(ρ g b_w in heave; ρ g (b³/12 + A_S z_B) in roll for a wall-sided box) and the long-wave
excitation of the seed evaluated with deep-water Airy kinematics at the buoyancy centre:

    [−ω² (M + A) + iω B + C] X = F,
    F_y = (ρ A_S + A22) iω u_y + B22 u_y,
    F_z = ρ g b_w a + (ρ A_S + A33) iω u_z + B33 u_z,
    M_x = −ρ K_0 iω u_y + A42 iω u_y + B42 u_y,

with u_y = a ω e^{k z_B} sin β, u_z = i a ω e^{k z_B} (complex amplitudes, e^{iωt}) and
K_0 = b³/12 + A_S z_B the still-water roll stiffness per ρ g (zero for a circle). The roll
excitation is the linearisation, worked out by hand, of the load model's moment: the
section cut by the tangent of the surface (slope s) and the incident pressure of uniform
gradient −ρ G, G = g I3 + u̇, on its wetted outline. To first order the cut moves the
buoyancy centre by y_B = s I_w/A_S, so ρ A_S (r_B × G) = ρ g s I_w − ρ A_S z_B u̇_y, and the
chord term −ρ G_t I_w with G_t = u̇_y + g s removes ρ g s I_w again, leaving −ρ K_0 u̇_y: in
long waves, where u̇_y → −g s, the moment ρ g K_0 s that rolls the section with the slope.
The structure's bending and torsion stiffness are made negligible against the hydrostatics,
so every section responds as the 2D model says, with the local wave phase e^{−i k x cos β}.
Two numerical devices keep the comparison clean, neither of which changes the steady
response being compared:

* stiffness-proportional Rayleigh damping of the *structure* (a1 K_struct) absorbs the short
  flexural waves that a nearly limp line radiates from its free ends; it does no work on a
  uniform motion and adds a1 EI k_x⁴ ω < 1e-3 of the inertia force to the oblique-sea shape;
* the fit of the last periods includes the free modes of the frequency-domain system
  (lightly damped roll decays over minutes), so the start-up transient does not leak into
  the steady amplitude.

Elements are 0.5 m: the seed places sub-elements on the secant of the deformed element, which
misses the bow of the element by (k_x L)²/8 of the motion — 2.6 % with 1 m elements in the
oblique sea here, 0.7 % with 0.5 m (measured while writing this test).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.analysis.dynamic import solve_dynamic
from floatline.analysis.static import solve_static
from floatline.coupling import HydroCoupling
from floatline.fem.loads import Gravity
from floatline.fem.properties import BeamSection
from floatline.fem.structure import Structure, chain, line_nodes
from floatline.fem.supports import Supports
from floatline.fem.system import FESystem
from floatline.hydro2d import ImmersionTable, frank_coefficients
from floatline.loads import FrankRadiation, HydroProperties
from floatline.sections import Circle, Rectangle
from floatline.waves import Sea

RHO = 1025.0
G = 9.80665


def _frequency_domain(section, kind: str, mass: float, inertia_x: float, omega: float,
                      beta: float, amplitude: float, sway_stiffness: float = 0.0
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Complex (sway, heave, roll) amplitudes per the module docstring, and the free modes'
    eigenvalues λ (e^{λt}) of the same system; ``sway_stiffness`` [N/m per m] a spring on
    the sway of every section."""
    k = omega**2 / G
    if kind == "circle":
        radius = section.breadth / 2
        area_s, b_w, z_b = math.pi * radius**2 / 2, 2 * radius, -4 * radius / (3 * math.pi)
        c44 = 0.0
    else:
        b, draft = section.breadth, section.height / 2
        area_s, b_w, z_b = b * draft, b, -draft / 2
        c44 = RHO * G * (b**3 / 12 + area_s * z_b)
    c = frank_coefficients(section, 0.0, omega, rho=RHO, g=G)
    added = np.array([[c.a22, 0, c.a24], [0, c.a33, 0], [c.a24, 0, c.a44]], dtype=float)
    damping = np.array([[c.b22, 0, c.b24], [0, c.b33, 0], [c.b24, 0, c.b44]], dtype=float)
    structural = np.diag([mass, mass, inertia_x])
    stiffness = np.diag([sway_stiffness, RHO * G * b_w, c44])
    u_y = amplitude * omega * math.exp(k * z_b) * math.sin(beta)
    u_z = 1j * amplitude * omega * math.exp(k * z_b)
    f_y = (RHO * area_s + c.a22) * 1j * omega * u_y + c.b22 * u_y
    f_z = RHO * G * b_w * amplitude + (RHO * area_s + c.a33) * 1j * omega * u_z + c.b33 * u_z
    k_0 = c44 / (RHO * G)
    m_x = (-RHO * k_0 + c.a24) * 1j * omega * u_y + c.b24 * u_y
    force = np.array([f_y, f_z, m_x])
    impedance = -(omega**2) * (structural + added) + 1j * omega * damping + stiffness
    dofs = slice(0, 2) if kind == "circle" else slice(0, 3)  # a circle's roll is not excited
    mass_total = (structural + added)[dofs, dofs]
    n = mass_total.shape[0]
    state_matrix = np.block([
        [np.zeros((n, n)), np.eye(n)],
        [-np.linalg.solve(mass_total, stiffness[dofs, dofs]),
         -np.linalg.solve(mass_total, damping[dofs, dofs])],
    ])
    eigenvalues = np.linalg.eigvals(state_matrix)
    response = np.full(3, np.nan, dtype=complex)
    response[dofs] = np.linalg.solve(impedance[dofs, dofs], force[dofs])
    return response, eigenvalues


def _harmonic(t: np.ndarray, y: np.ndarray, omega: float,
              modes: np.ndarray | None = None) -> complex:
    """Complex amplitude X of y ≈ Re(X e^{iωt}) + slow drift + free modes (least squares).

    ``modes`` are eigenvalues λ = −σ ± iω_d of the free system; each oscillating one adds
    e^{−σ(t−t0)} cos ω_d t and e^{−σ(t−t0)} sin ω_d t to the basis.
    """
    columns = [np.ones_like(t), t - t[0], (t - t[0]) ** 2, np.cos(omega * t), np.sin(omega * t)]
    for lam in modes if modes is not None else []:
        if lam.imag > 1e-6:
            envelope = np.exp(lam.real * (t - t[0]))
            columns += [envelope * np.cos(lam.imag * t), envelope * np.sin(lam.imag * t)]
    coef = np.linalg.lstsq(np.column_stack(columns), y, rcond=None)[0]
    return complex(coef[3], -coef[4])


CASES = {
    "pipe-beam": ("circle", 2.5, 90.0),
    "pipe-oblique": ("circle", 2.5, 45.0),
    "pontoon-beam": ("box", 3.0, 90.0),
    "pontoon-oblique": ("box", 3.0, 45.0),
}


def run_case(kind: str, period: float, beta_deg: float, amplitude: float, cache_dir
             ) -> tuple[np.ndarray, np.ndarray, object]:
    """Time-domain (sway, heave, roll) complex amplitudes at mid-line and the frequency-domain
    ones with the local wave phase, and the dynamic history."""
    omega, beta = 2 * math.pi / period, math.radians(beta_deg)
    if kind == "circle":
        section = Circle(0.5)
        mass = RHO * math.pi * 0.25**2 / 2  # half immersed
        inertia_x = mass * 0.25**2
    else:
        section = Rectangle(2.0, 1.0)
        mass = RHO * 2.0 * 0.5  # draft 0.5: the centre on the water line
        inertia_x = mass * (2.0**2 + 1.0**2) / 12
    n_el, length = 32, 16.0
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    # Bending and torsion negligible against the hydrostatics at the wave lengths here
    # (EI k⁴ / ρ g b_w < 1e-4), so each section follows its own 2D motion.
    soft = [1e-3, 1e-3, 0.0, 0.0, 0.0, 1e-3]  # just enough to hold the static solution
    gj = 20.0
    if kind == "circle":  # a circle has no roll stiffness of its own: hold its roll
        soft[3], gj = 1e6, 1e6
    beam = BeamSection.from_stiffness(mass, 1e8, 20.0, gj=gj, inertia_x=inertia_x)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    supports = Supports(n_el + 1).spring(0, soft).spring(n_el, soft)
    table = ImmersionTable.build(section, omega, rho=RHO, g=G, cache_dir=cache_dir)
    props = HydroProperties(section, FrankRadiation(table), cd_y=0.0, cd_z=0.0, rho=RHO,
                            gravity=G)
    still = Sea.still_water()
    calm = FESystem(structure, supports, Gravity(G), extra=HydroCoupling(
        structure, still, [props], beam_section_type=np.zeros(n_el, dtype=int)))
    start = solve_static(calm).state

    sea = Sea.regular(2 * amplitude, period, direction=beta, ramp_duration=3 * period,
                      gravity=G, water_density=RHO)
    coupling = HydroCoupling(structure, sea, [props], beam_section_type=np.zeros(n_el, dtype=int))
    system = FESystem(structure, supports, Gravity(G), extra=coupling, rayleigh=(0.0, 0.5))
    # a step of at most a third of a second resolves the roll and heave free periods (2-3 s)
    n_per_period = max(32, math.ceil(period / 0.3))
    history = solve_dynamic(system, 12 * period, period / n_per_period, state=start)

    window = history.time >= 4 * period  # the last 8 periods, after the ramp
    t = history.time[window]
    node = n_el // 2
    x = nodes[node, 0]
    phase = np.exp(-1j * (omega**2 / G) * x * math.cos(beta))
    response, modes = _frequency_domain(section, kind, mass, inertia_x, omega, beta, amplitude)
    expected = response * phase
    rot = history.rotation[window, node]
    measured = np.array([
        _harmonic(t, history.position[window, node, 1] - start.position[node, 1], omega, modes),
        _harmonic(t, history.position[window, node, 2] - start.position[node, 2], omega, modes),
        _harmonic(t, np.arctan2(rot[:, 2, 1], rot[:, 1, 1]), omega, modes),
    ])
    return measured, expected, history


def _check(case: str, kind: str, measured: np.ndarray, expected: np.ndarray) -> None:
    checked = ["sway", "heave"] if kind == "circle" else ["sway", "heave", "roll"]
    for index, name in enumerate(("sway", "heave", "roll")):
        if name not in checked:
            continue
        error = abs(measured[index] - expected[index]) / abs(expected[index])
        print(f"{case} {name}: |X| {abs(measured[index]):.4g} vs {abs(expected[index]):.4g},"
              f" complex error {error:.2%}")
        # 3 % on the complex amplitude (magnitude and phase together).
        assert error < 0.03, (name, measured[index], expected[index])


@pytest.mark.parametrize("case", sorted(CASES))
def test_small_wave_response_matches_the_linear_frequency_domain_model(case, tmp_path) -> None:
    kind, period, beta_deg = CASES[case]
    measured, expected, history = run_case(kind, period, beta_deg, 0.005, tmp_path)
    _check(case, kind, measured, expected)
    assert not history.events  # no step halving


@pytest.mark.parametrize("period", [5.0, 8.0, 12.0, 20.0])
def test_pontoon_roll_heave_sway_raos_from_3_to_20_s(period: float, tmp_path) -> None:
    """The box's RAOs across the periods of a sea, beam waves (3 s is in CASES)."""
    measured, expected, history = run_case("box", period, 90.0, 0.01, tmp_path)
    _check(f"pontoon {period:g} s", "box", measured, expected)
    assert not history.events


def test_pontoon_rolls_with_the_wave_slope_in_long_waves(tmp_path) -> None:
    """Any floating body follows the surface in waves long against it: roll → ∂η/∂y, in phase
    (beam sea: the same phase all along the line).

    At T = 40 s the box's roll resonance (2.2 s) amplifies the static roll by
    1/(1 − (2.2/40)²) − 1 = 0.3 %, so 1 % and 1° bound the difference from the slope.
    """
    period, amplitude = 40.0, 0.5
    measured, _, history = run_case("box", period, 90.0, amplitude, tmp_path)
    k = (2 * math.pi / period) ** 2 / G
    slope = -1j * k * amplitude  # ∂η/∂y of a cos(ωt − ky) at y = 0, as Re(X e^{iωt})
    roll = measured[2]
    assert abs(roll) / abs(slope) == pytest.approx(1.0, abs=0.01)
    assert abs(math.degrees(np.angle(roll / slope))) < 1.0
    assert not history.events
