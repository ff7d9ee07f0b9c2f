"""Radiation with memory (Cummins 1962) in the time domain, against independent references.

* Regular waves at periods on both sides of the heave and roll resonances: the steady state
  of a long uniform line with memory against the linear frequency-domain solution with the
  direct Frank A(ω), B(ω) at that frequency (the reference of
  tests/test_coupling_frequency_domain.py), for the half-immersed circle and the B/T = 2 box.
  One memory serves every frequency; a one-frequency table would need one per period.
* The free heave decay of the half-immersed circle against Cummins' equation solved here by
  direct convolution, with the retardation function from Ursell's (1949) damping (the
  multipole solution written separately in tests/test_hydro2d_ursell.py) and the exact
  A∞ = ρπR²/2: nothing of it comes from the Frank solver or the fit.
"""

from __future__ import annotations

import math
import os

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
from floatline.hydro2d.memory import RadiationMemory
from floatline.loads import HydroProperties, MemoryRadiation
from floatline.sections import Circle, Rectangle
from floatline.waves import Sea
from tests.test_coupling_frequency_domain import RHO, G, _frequency_domain, _harmonic
from tests.test_hydro2d_ursell import ursell

R = 0.25


@pytest.fixture(scope="module")
def memories(tmp_path_factory: pytest.TempPathFactory) -> dict[str, RadiationMemory]:
    cache = tmp_path_factory.mktemp("memory-cache")
    return {kind: RadiationMemory.build(section, rho=RHO, g=G, cache_dir=cache)
            for kind, section in (("circle", Circle(2 * R)), ("box", Rectangle(2.0, 1.0)))}


def _section(kind: str) -> tuple[object, float, float]:
    if kind == "circle":
        mass = RHO * math.pi * R**2 / 2  # half immersed
        return Circle(2 * R), mass, mass * R**2
    mass = RHO * 2.0 * 0.5  # draft 0.5: the centre on the water line
    return Rectangle(2.0, 1.0), mass, mass * (2.0**2 + 1.0**2) / 12


#: A sway spring on every section [N/m per m]. With memory a slow sway is all but undamped
#: (B22 ∝ ω³ as ω → 0, where a one-frequency model damps it with B22 of the wave
#: frequency): a free line wanders sideways by millimetres under the mean wave force, and
#: the wave's phase at it moves with it (k Δy = 0.014 rad for 5 mm at T = 1.2 s). The
#: spring holds it (sway period about 20 s for the circle, 60 s for the box) and is in the
#: frequency-domain reference too.
SWAY_SPRING = 20.0


def _line(kind: str, memory: RadiationMemory, sea: Sea) -> tuple[FESystem, object, int]:
    """The uniform line of tests/test_coupling_frequency_domain.py with memory and the sway
    springs, its static equilibrium in still water and its mid node."""
    section, mass, inertia_x = _section(kind)
    n_el, length = 32, 16.0
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    soft = [1e-3, 1e-3, 0.0, 0.0, 0.0, 1e-3]
    gj = 20.0
    if kind == "circle":
        soft[3], gj = 1e6, 1e6
    beam = BeamSection.from_stiffness(mass, 1e8, 20.0, gj=gj, inertia_x=inertia_x)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    supports = Supports(n_el + 1).spring(0, soft).spring(n_el, soft)
    spacing = length / n_el
    for k in range(n_el + 1):
        share = 0.5 if k in (0, n_el) else 1.0
        supports = supports.spring(k, [0.0, SWAY_SPRING * spacing * share, 0, 0, 0, 0])
    props = HydroProperties(section, MemoryRadiation(memory), cd_y=0.0, cd_z=0.0, rho=RHO,
                            gravity=G)
    types = np.zeros(n_el, dtype=int)
    calm = FESystem(structure, supports, Gravity(G),
                    extra=HydroCoupling(structure, Sea.still_water(), [props],
                                        beam_section_type=types))
    start = solve_static(calm).state
    coupling = HydroCoupling(structure, sea, [props], beam_section_type=types)
    system = FESystem(structure, supports, Gravity(G), extra=coupling, rayleigh=(0.0, 0.5))
    return system, start, n_el // 2


def _own_frequency_modes(kind: str) -> np.ndarray:
    """Free modes of the frequency-domain system with each mode's coefficients taken at its
    own frequency (fixed point on direct Frank solves): what the memory's modes are to first
    order in their damping."""
    section, mass, inertia_x = _section(kind)

    def modes_at(omega: float) -> list[complex]:
        _, lam = _frequency_domain(section, kind, mass, inertia_x, omega, math.pi / 2, 0.0,
                                   SWAY_SPRING)
        return sorted((m for m in lam if m.imag > 1e-6), key=lambda m: m.imag)

    def nearest(omega: float) -> complex:
        return min(modes_at(omega), key=lambda m: abs(m.imag - omega))

    out = []
    for start in modes_at(2.0):
        omega = start.imag
        for _ in range(50):
            new = nearest(omega).imag
            if abs(new - omega) < 1e-7 * omega:
                break
            omega = new
        lam = nearest(omega)
        out += [lam, np.conj(lam)]
    return np.array(out)


#: Periods off the resonances (circle heave 1.1 s; box heave 1.9 s, roll 2.5 s), where a
#: 5 mm wave's response stays linear: at the box's roll resonance it rolls 9°, and at 2 s the
#: one-frequency model at its own table frequency is 1.2-2.3 % off the same reference, as
#: much as the memory.
CASES = [("circle", 1.2), ("circle", 2.0), ("circle", 4.0),
         ("box", 1.6), ("box", 3.0), ("box", 6.0)]


@pytest.mark.parametrize(("kind", "period"), CASES)
def test_steady_state_with_memory_matches_the_frequency_domain(memories, kind: str,
                                                               period: float) -> None:
    # Beam waves of 5 mm amplitude (linear), 64 steps per period (the trapezoidal memory and
    # the integrator within 0.1 % of their converged phase), 24 periods with the last 8
    # fitted with the free modes at their own frequency (the heave's has died away by then,
    # ζ ≈ 0.16; the sway on its springs and the box's roll have not). 1 % on the complex
    # amplitude: the steady response of the one-frequency model at its own table frequency
    # is within 0.3-0.4 % of the same reference at this step.
    omega, amplitude = 2 * math.pi / period, 0.005
    sea = Sea.regular(2 * amplitude, period, direction=math.pi / 2, ramp_duration=3 * period,
                      gravity=G, water_density=RHO)
    system, start, node = _line(kind, memories[kind], sea)
    steps = int(os.environ.get("FLOATLINE_TEST_STEPS", "64"))
    history = solve_dynamic(system, 24 * period, period / steps, state=start,
                            output_every=steps // 32)
    assert not history.events
    window = history.time >= 16 * period
    t = history.time[window]
    section, mass, inertia_x = _section(kind)
    expected, _ = _frequency_domain(section, kind, mass, inertia_x, omega, math.pi / 2,
                                    amplitude, SWAY_SPRING)
    modes = _own_frequency_modes(kind)
    rot = history.rotation[window, node]
    measured = np.array([
        _harmonic(t, history.position[window, node, 1] - start.position[node, 1], omega, modes),
        _harmonic(t, history.position[window, node, 2] - start.position[node, 2], omega, modes),
        _harmonic(t, np.arctan2(rot[:, 2, 1], rot[:, 1, 1]), omega, modes),
    ])
    names = ("sway", "heave") if kind == "circle" else ("sway", "heave", "roll")
    for index, name in enumerate(names):
        error = abs(measured[index] - expected[index]) / abs(expected[index])
        print(f"{kind} T = {period:g} s {name}: |X| {abs(measured[index]):.5g} vs "
              f"{abs(expected[index]):.5g}, complex error {error:.2%}")
        assert error < 0.01, (name, measured[index], expected[index])


def _ursell_retardation(tau: np.ndarray) -> np.ndarray:
    """K33(τ) = (2/π) ∫_0^∞ B33(ω) cos ωτ dω [kg/(m s²)] of the half-immersed circle from
    Ursell's damping, trapezoidal on ω²R/g ≤ 16 (B33 there is 2e-5 of its peak and falls
    like ω⁻⁷)."""
    omega = np.linspace(0.0, math.sqrt(16.0 * G / R), 1601)
    half = RHO * math.pi * R**2 / 2
    b = np.array([0.0] + [ursell(w * w * R / G, "heave")[1] * half * w for w in omega[1:]])
    weights = np.full(omega.size, omega[1] - omega[0])
    weights[[0, -1]] *= 0.5
    return (2.0 / math.pi) * (np.cos(np.outer(tau, omega)) * b) @ weights


def _cummins_decay(x0: float, duration: float, h: float) -> tuple[np.ndarray, np.ndarray]:
    """x(t) of (m + A∞) ẍ + ∫_0^t K(τ) ẋ(t − τ) dτ + ρ g 2R x = 0 from rest at x0: the
    trapezoidal rule in time and in the convolution (implicit in the new velocity)."""
    mass = RHO * math.pi * R**2 / 2 + RHO * math.pi * R**2 / 2  # m + A∞, A∞ = ρπR²/2
    spring = RHO * G * 2 * R
    n = int(round(duration / h))
    kernel = _ursell_retardation(h * np.arange(n + 1))
    x, v, a = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1)
    x[0] = x0
    a[0] = -spring * x0 / mass
    for i in range(n):
        j = i + 1
        # ∫_0^t K(τ) v(t − τ) dτ = h Σ' K_m v_{j−m}: the m = 0 term (weight ½) holds v_j
        past = h * (kernel[1:j] @ v[j - 1:0:-1] + 0.5 * kernel[j] * v[0])
        # v_j = v_i + h/2 (a_i + a_j), x_j = x_i + h/2 (v_i + v_j) = x_i + h v_i + h²/4 (a_i + a_j),
        # M a_j = −past − ½hK0 v_j − C x_j
        c0 = 0.5 * h * kernel[0]
        lhs = mass + 0.5 * h * c0 + 0.25 * h * h * spring
        rhs = (-past - c0 * (v[i] + 0.5 * h * a[i])
               - spring * (x[i] + h * v[i] + 0.25 * h * h * a[i]))
        a[j] = rhs / lhs
        v[j] = v[i] + 0.5 * h * (a[i] + a[j])
        x[j] = x[i] + 0.5 * h * (v[i] + v[j])
    return h * np.arange(n + 1), x


def _extrema(t: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Times and values of the local extrema, refined by a parabola through three samples."""
    i = np.flatnonzero(np.diff(np.sign(np.diff(x))) != 0) + 1
    y0, y1, y2 = x[i - 1], x[i], x[i + 1]
    den = y0 - 2 * y1 + y2
    shift = 0.5 * (y0 - y2) / den
    dt = t[1] - t[0]
    return t[i] + shift * dt, y1 - 0.25 * (y0 - y2) * shift


def _period_and_damping(t: np.ndarray, x: np.ndarray, cycles: int) -> tuple[float, float]:
    """Mean period (twice the mean time between extrema) and damping ratio from the
    logarithmic decrement of successive extrema, over the first ``cycles`` cycles."""
    te, xe = _extrema(t, x)
    te, xe = te[:2 * cycles + 1], xe[:2 * cycles + 1]
    period = 2.0 * float(np.mean(np.diff(te)))
    delta = 2.0 * float(np.mean(np.log(np.abs(xe[:-1] / xe[1:]))))
    return period, delta / math.sqrt(4 * math.pi**2 + delta**2)


def test_free_heave_decay_matches_cummins_from_ursell(memories) -> None:
    # Released 2.5 mm (R/100) above its equilibrium: linear to 1e-4. Period within 1 % and
    # damping ratio within 2 % over five cycles. The memory's own errors: Frank against
    # Ursell 0.1-0.9 % in B33, the fit 0.2 % of peak, 64 steps per natural period.
    system, start, node = _line("circle", memories["circle"], Sea.still_water())
    released = start.copy()
    x0 = R / 100
    released.position[:, 2] += x0
    xi_n = 0.798  # ω_n²R/g, test_hydro2d_natural: only for the step and the duration
    t_n = 2 * math.pi / math.sqrt(xi_n * G / R)
    history = solve_dynamic(system, 6 * t_n, t_n / 64, state=released)
    z = history.position[:, node, 2] - start.position[node, 2]
    period, zeta = _period_and_damping(history.time, z, cycles=5)
    t_ref, x_ref = _cummins_decay(x0, 6 * t_n, t_n / 400)
    period_ref, zeta_ref = _period_and_damping(t_ref, x_ref, cycles=5)
    print(f"decay: T {period:.5f} vs {period_ref:.5f} s, zeta {zeta:.5f} vs {zeta_ref:.5f}")
    assert period == pytest.approx(period_ref, rel=0.01)
    assert zeta == pytest.approx(zeta_ref, rel=0.02)
