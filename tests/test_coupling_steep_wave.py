"""A floating pipe riding a steep regular wave (H/λ = 1/10): emergence and re-entry.

Checks that the chain stays well behaved where the linear checks do not reach: every term
finite, the time stepping without a storm of step halvings, and the effective tension
continuous in time — judged by halving the time step: a jump would stay the same size,
a continuous history's largest step-to-step change halves.
"""

from __future__ import annotations

import math

import numpy as np

from floatline.analysis.dynamic import solve_dynamic
from floatline.analysis.newton import NewtonOptions
from floatline.analysis.static import solve_static
from floatline.coupling import HydroCoupling
from floatline.fem.beam import section_forces
from floatline.fem.loads import Gravity
from floatline.fem.properties import BeamSection
from floatline.fem.structure import Structure, chain, line_nodes
from floatline.fem.supports import Supports
from floatline.fem.system import FESystem
from floatline.hydro2d import ImmersionTable
from floatline.loads import FrankRadiation, HydroProperties
from floatline.sections import Circle
from floatline.waves import Sea, wave_length

RHO = 1025.0
G = 9.80665


def _run(dt: float, tmp_path) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    diameter, period = 0.5, 2.6
    wavelength = float(wave_length(2 * math.pi / period, math.inf, G))
    height = wavelength / 10
    section = Circle(diameter)
    mass = 0.5 * RHO * math.pi * diameter**2 / 4
    n_el, length = 16, 16.0
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    beam = BeamSection.from_stiffness(mass, 1e7, 2e4, gj=1e4, inertia_x=mass * 0.06)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    mooring = [500.0, 500.0, 0.0, 1e3, 0.0, 1e3]
    supports = Supports(n_el + 1).spring(0, mooring).spring(n_el, mooring)
    table = ImmersionTable.build(section, 2 * math.pi / period, rho=RHO, g=G, cache_dir=tmp_path)
    props = HydroProperties(section, FrankRadiation(table), cd_y=1.0, cd_z=1.0, cd_x=0.02,
                            rho=RHO, gravity=G)
    types = np.zeros(n_el, dtype=int)
    calm = FESystem(structure, supports, Gravity(G), extra=HydroCoupling(
        structure, Sea.still_water(), [props], beam_section_type=types))
    start = solve_static(calm).state
    # Waves at 30° to the pipe, so that it pitches and bends as well as heaving.
    sea = Sea.regular(height, period, direction=math.radians(30.0), ramp_duration=2 * period,
                      gravity=G, water_density=RHO)
    coupling = HydroCoupling(structure, sea, [props], beam_section_type=types)
    system = FESystem(structure, supports, Gravity(G), extra=coupling)
    tension, area = [], []

    def record(state) -> None:  # noqa: ANN001
        tension.append(section_forces(structure.beams, state.beam_kinematics).tension.copy())
        area.append(coupling.hydro_state("beam").area.copy())

    history = solve_dynamic(system, 5 * period, dt, state=start, callback=record,
                            options=NewtonOptions(max_iterations=30))
    return history.time, np.array(tension), np.array(area), len(history.events)


def test_pipe_rides_a_steep_wave_smoothly(tmp_path) -> None:
    section_area = math.pi * 0.25**2
    t1, n1, a1, events1 = _run(0.026, tmp_path)
    t2, n2, a2, events2 = _run(0.013, tmp_path)
    for values in (n1, n2, a1, a2):
        assert np.all(np.isfinite(values))
    # Emergence and re-entry really happen: some sub-elements dry, some wholly submerged.
    assert a1.min() == 0.0 and a1.max() > 0.99 * section_area
    # No storm of step halvings (a few in the steepest moments would be acceptable).
    assert events1 <= 3 and events2 <= 3
    jump1 = np.abs(np.diff(n1[len(n1) // 3:], axis=0)).max()
    jump2 = np.abs(np.diff(n2[len(n2) // 3:], axis=0)).max()
    # Continuous history: the largest change per step halves with the step (0.5); a jump
    # would keep it (1.0). 0.75 separates the two with margin for the curvature term.
    assert jump2 <= 0.75 * jump1, (jump1, jump2)
