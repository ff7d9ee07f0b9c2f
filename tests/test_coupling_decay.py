"""Free heave decay of a floating pipe: the whole chain against the damped oscillator.

Sections, the Frank table, loads, elements and Newmark together must give the heave
natural period 2π √((m + a33)/(ρ g b_w)) and the decay of a linear oscillator with damping
B33, both at that frequency (a single-DOF closed form; a33, B33 from a direct Frank solve).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import curve_fit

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
from floatline.sections import Circle
from floatline.waves import Sea

RHO = 1025.0
G = 9.80665


def _natural_frequency(section: Circle, mass: float, b_w: float) -> tuple[float, float, float]:
    """Fixed point ω = √(ρ g b_w / (m + a33(ω))) with a33 from Frank at half immersion."""
    omega = math.sqrt(RHO * G * b_w / (2 * mass))
    for _ in range(30):
        c = frank_coefficients(section, 0.0, omega, rho=RHO, g=G)
        new = math.sqrt(RHO * G * b_w / (mass + float(c.a33)))
        if abs(new - omega) < 1e-12:
            break
        omega = new
    c = frank_coefficients(section, 0.0, omega, rho=RHO, g=G)
    return omega, float(c.a33), float(c.b33)


def test_heave_free_decay_period_and_damping_of_a_floating_pipe(tmp_path) -> None:
    diameter = 0.5
    radius = diameter / 2
    section = Circle(diameter)
    mass = RHO * math.pi * radius**2 / 2  # floats half immersed: b_w = D
    omega_n, a33, b33 = _natural_frequency(section, mass, diameter)
    period_ref = 2 * math.pi * math.sqrt((mass + a33) / (RHO * G * diameter))
    zeta_ref = b33 / (2 * (mass + a33) * omega_n)

    table = ImmersionTable.build(section, omega_n, rho=RHO, g=G, cache_dir=tmp_path)
    n_el, length = 10, 20.0
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    beam = BeamSection.from_stiffness(mass, 1e8, 1e6, gj=1e6, inertia_x=1.0)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    soft = [10.0, 10.0, 0.0, 10.0, 0.0, 10.0]
    supports = Supports(n_el + 1).spring(0, soft).spring(n_el, soft)
    props = HydroProperties(section, FrankRadiation(table), cd_y=0.0, cd_z=0.0, rho=RHO,
                            gravity=G)
    coupling = HydroCoupling(structure, Sea.still_water(), [props],
                             beam_section_type=np.zeros(n_el, dtype=int), beam_n_sub=4)
    system = FESystem(structure, supports, Gravity(G), extra=coupling)
    start = solve_static(system).state
    lift = 0.004 * diameter  # small: the oscillator is linear to O(lift/R) = 0.8 %
    start.position[:, 2] += lift

    dt = period_ref / 80
    history = solve_dynamic(system, 5 * period_ref, dt, state=start)
    t = history.time
    z = history.position[:, n_el // 2, 2] - (start.position[n_el // 2, 2] - lift)

    def damped(tt, amp, zeta, omega, phase):
        return amp * np.exp(-zeta * omega * tt) * np.cos(omega * math.sqrt(1 - zeta**2) * tt
                                                          + phase)

    (amp, zeta, omega, _), _ = curve_fit(damped, t, z, p0=[lift, zeta_ref, omega_n, 0.0])
    period = 2 * math.pi / omega
    # The tolerances: 1 % on the period, 5 % on the decay. Newmark's period error
    # (ω Δt)²/12 is 0.05 % at 80 steps a period; the rest is the O(lift/R) nonlinearity.
    print(f"period {period:.5f} vs {period_ref:.5f}; zeta {zeta:.5f} vs {zeta_ref:.5f}")
    assert abs(period / period_ref - 1) < 0.01, (period, period_ref)
    assert abs(zeta / zeta_ref - 1) < 0.05, (zeta, zeta_ref)
    assert len(history.events) == 0  # no step halving
