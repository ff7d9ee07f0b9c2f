"""The `hose-200` reference case: a 200 m floating hose in an irregular sea (issue 8).

A 0.5 m hose of 100 beam elements with 4 sub-elements each, JONSWAP Hs 2 m, Tp 8 s with
200 components heading 30° off the hose axis, the full load model (Frank table at the
spectral peak), soft horizontal moorings at both ends. Built here with the Python API so
that the benchmark measures the solver, not the model-file layer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from floatline.coupling import HydroCoupling
from floatline.fem.loads import Gravity
from floatline.fem.properties import BeamSection
from floatline.fem.structure import Structure, chain, line_nodes
from floatline.fem.supports import Supports
from floatline.fem.system import FESystem
from floatline.hydro2d import ImmersionTable
from floatline.hydro2d.memory import RadiationMemory
from floatline.loads import FrankRadiation, HydroProperties, MemoryRadiation
from floatline.sections import Circle
from floatline.waves import Sea, jonswap

RHO = 1025.0
G = 9.80665


@dataclass
class HoseCase:
    system: FESystem
    calm: FESystem
    coupling: HydroCoupling


def hose_case(n_el: int = 100, length: float = 200.0, n_components: int = 200,
              cache_dir: str | None = ".floatline-cache", memory: bool = False) -> HoseCase:
    """The case; ``memory``: radiation with memory (Cummins 1962) instead of the table at
    the spectral peak."""
    diameter = 0.5
    section = Circle(diameter)
    mass = 0.55 * RHO * math.pi * diameter**2 / 4  # floats a little over half immersed
    beam = BeamSection.from_stiffness(mass, 5e6, 2e4, gj=1e4, inertia_x=mass * 0.06)
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    mooring = [2e3, 2e3, 0.0, 1e3, 0.0, 1e3]
    supports = Supports(n_el + 1).spring(0, mooring).spring(n_el, mooring)
    tp = 8.0
    if memory:
        radiation: object = MemoryRadiation(RadiationMemory.build(section, rho=RHO, g=G,
                                                                  cache_dir=cache_dir))
    else:
        table = ImmersionTable.build(section, 2 * math.pi / tp, rho=RHO, g=G,
                                     cache_dir=cache_dir)
        radiation = FrankRadiation(table)
    props = HydroProperties(section, radiation, cd_y=1.0, cd_z=1.0, cd_x=0.02,  # type: ignore[arg-type]
                            rho=RHO, gravity=G)
    types = np.zeros(n_el, dtype=int)
    still = Sea.still_water()
    calm = FESystem(structure, supports, Gravity(G),
                    extra=HydroCoupling(structure, still, [props], beam_section_type=types))
    sea = Sea.irregular(jonswap(2.0, tp), n_components, seed=7, direction=math.radians(30.0),
                        ramp_duration=10.0, gravity=G, water_density=RHO)
    coupling = HydroCoupling(structure, sea, [props], beam_section_type=types)
    system = FESystem(structure, supports, Gravity(G), extra=coupling)
    return HoseCase(system, calm, coupling)
