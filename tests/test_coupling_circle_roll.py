"""A circular pipe in beam waves does not roll about its own axis.

No term of the load model gives a circle a moment about its centre: the incident, diffracted
and radiated pressures and Morison form drag all pass through it (zero to round-off,
``test_loads_surface.py``), and a circle's loads are evaluated in the frame of its axis
whatever its twist. What remains is of second order: the co-rotated beam's coupling of
bending in two planes with twist, and the Euler-angle readout of a node rotation that also
bends, both of the order of a product of two rotations of the line, each at most the wave
slope |∇η|. The bound checked is therefore max |roll| ≤ max |∇η|² over the record (before
the wave-surface cut the same pipe rolled ±40°).
"""

from __future__ import annotations

import math
import warnings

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
from floatline.hydro2d import ImmersionTable
from floatline.loads import FrankRadiation, HydroProperties, ValidityMonitor
from floatline.loads.limits import ValidityWarning
from floatline.sections import Circle
from floatline.waves import Sea, jonswap

RHO, G = 1025.0, 9.80665


@pytest.mark.parametrize("kind", ["regular", "irregular"])
def test_a_floating_pipe_in_beam_waves_rolls_less_than_the_slope_squared(kind: str, tmp_path
                                                                          ) -> None:
    section = Circle(0.5)
    n_el, length = 50, 100.0
    mass = 0.5 * RHO * section.area  # half immersed
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    beam = BeamSection.from_stiffness(mass, 1e8, 2e5, gj=1e5, inertia_x=mass * 0.25**2)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    end = [1e4, 1e4, 0.0, 1e3, 0.0, 0.0]  # moorings in the plane, a weak roll restraint
    supports = Supports(n_el + 1).spring(0, end).spring(n_el, end)
    table = ImmersionTable.build(section, 2 * math.pi / 6.0, rho=RHO, g=G, cache_dir=tmp_path)
    props = HydroProperties(section, FrankRadiation(table), cd_y=1.0, cd_z=1.0, cd_x=0.02,
                            rho=RHO, gravity=G)
    types = np.zeros(n_el, dtype=int)
    calm = FESystem(structure, supports, Gravity(G), extra=HydroCoupling(
        structure, Sea.still_water(), [props], beam_section_type=types))
    start = solve_static(calm).state
    common = dict(direction=math.pi / 2, ramp_duration=12.0, gravity=G, water_density=RHO)
    if kind == "regular":
        sea = Sea.regular(1.0, 6.0, **common)
    else:
        sea = Sea.irregular(jonswap(1.0, 6.0), 60, seed=3, **common)
    coupling = HydroCoupling(structure, sea, [props], beam_section_type=types)
    history = solve_dynamic(FESystem(structure, supports, Gravity(G), extra=coupling), 61.5,
                            0.1, state=start)
    assert not history.events
    rot = history.rotation
    roll = np.arctan2(rot[..., 2, 1], rot[..., 1, 1])
    slope = 0.0
    for t in history.time:
        _, gx, gy = sea.elevation_slope(nodes[:, 0], nodes[:, 1], t)
        slope = max(slope, float(np.max(np.hypot(gx, gy))))
    assert slope > 0.03  # the waves are there
    assert np.max(np.abs(roll)) <= slope**2, (np.degrees(np.max(np.abs(roll))), slope)
    # The roll limit of the Frank coefficients is not applied to circles: a limit below the
    # slope would flag every wet sub-element of a level circle otherwise (the surface rolls
    # under it); the pipe's pitch relative to the surface stays far below it.
    t_end = float(history.time[-1])  # 10.25 periods of the regular wave: its largest slope
    _, gx, gy = sea.elevation_slope(nodes[:, 0], nodes[:, 1], t_end)
    limit = 0.5 * math.degrees(float(np.max(np.hypot(gx, gy))))
    assert limit > 0.5
    monitor = ValidityMonitor(max_inclination_deg=limit)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ValidityWarning)
        for state_time in (history.time[-1],):
            coupling.evaluate(history.state, float(state_time))
            assert coupling.check_validity(history.state, float(state_time), monitor) == []
    # control: the same check with the roll limit applied to every section does flag them
    es = coupling.sets[0]
    _, sub_frame = coupling._frames(es, history.state)
    centre, _ = coupling._sub_points(es, history.state)
    wet = coupling.last["beam"].area > 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ValidityWarning)
        flagged = ValidityMonitor(max_inclination_deg=limit).check_inclination(
            es.layout.element, sub_frame, centre, wet, sea, float(history.time[-1]))
    assert flagged
