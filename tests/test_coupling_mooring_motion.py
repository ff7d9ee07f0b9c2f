"""A submerged mooring line pulled by a moving vessel (forced motion at the fairlead).

Slow surge of the fairlead (period 240 s) keeps the line quasi-static, so at every instant
the tension at the fairlead must be that of Irvine's elastic catenary of the buoyancy-reduced
weight through the instantaneous fairlead position. This exercises prescribed motion, bars
with the hydrodynamic hook (buoyancy, end pressures, added mass, drag) and the time stepping
together.
"""

from __future__ import annotations

import math

import numpy as np

from floatline.analysis.dynamic import TimeScheme, solve_dynamic
from floatline.analysis.static import solve_static
from floatline.coupling import HydroCoupling
from floatline.fem.loads import Gravity
from floatline.fem.structure import Structure, chain
from floatline.fem.supports import HarmonicMotion, Supports
from floatline.fem.system import FESystem
from floatline.loads import ConstantAddedMass, HydroProperties
from floatline.sections import Circle
from floatline.waves import Sea
from tests.closed_forms import elastic_catenary

RHO = 1025.0
G = 9.80665


#: The line: depth, diameter, mass, EA, length, span, rise, bars, surge amplitude and period.
LINE = dict(depth=100.0, diameter=0.1, mass=30.0, ea=4e7, length=140.0, span=100.0, rise=60.0,
            n_el=40, amplitude=6.0, period=240.0)


def surge_case() -> tuple[FESystem, object, float]:
    """The line in static equilibrium with its fairlead under forced surge; also returns
    the wet weight per length [N/m] (used by docs/validation/make_figures.py too)."""
    p = LINE
    n_el = int(p["n_el"])
    w_wet = (p["mass"] - RHO * math.pi * p["diameter"] ** 2 / 4) * G
    s = np.linspace(0.0, 1.0, n_el + 1)
    # A sagging guess a little longer than the line, so that the start is in tension.
    guess = np.column_stack([p["span"] * s, np.zeros_like(s),
                             p["rise"] * s - 40.0 * np.sin(np.pi * s) - p["depth"]])
    structure = Structure.build(
        guess, bar_connectivity=chain(n_el + 1), bar_ea=p["ea"], bar_mass_per_length=p["mass"],
        bar_unstretched_length=np.full(n_el, p["length"] / n_el),
    )
    amplitude, period = p["amplitude"], p["period"]
    # x = A (1 − cos ωt): the vessel starts from rest, so no start-up transient in the line.
    surge = HarmonicMotion(amplitude=[-amplitude, 0, 0, 0, 0, 0], omega=2 * math.pi / period,
                           offset=[amplitude, 0, 0, 0, 0, 0])
    supports = Supports(n_el + 1).fix(0, "translations").prescribe(n_el, surge, "translations")
    props = HydroProperties(Circle(p["diameter"]), ConstantAddedMass(1.0, 1.0, rho=RHO),
                            cd_y=0.2, cd_z=0.2, rho=RHO, gravity=G)
    sea = Sea.still_water(depth=p["depth"])
    coupling = HydroCoupling(structure, sea, [props], bar_section_type=np.zeros(n_el, dtype=int),
                             bar_n_sub=2)
    system = FESystem(structure, supports, Gravity(G), extra=coupling)
    return system, solve_static(system, n_steps=5).state, w_wet


def fairlead_reference(t: float, w_wet: float) -> float:
    """Tension at the last bar's mid-point of the static catenary at the fairlead's
    position at time ``t`` [N]."""
    p = LINE
    x_top = p["span"] + p["amplitude"] * (1 - math.cos(2 * math.pi * t / p["period"]))
    h, v0, _ = elastic_catenary(x_top, p["rise"], p["length"], w_wet, p["ea"])
    return math.hypot(h, v0 + w_wet * p["length"] * (1 - 0.5 / p["n_el"]))


def test_fairlead_tension_follows_the_catenary_under_slow_forced_surge() -> None:
    system, start, w_wet = surge_case()
    period = LINE["period"]

    tension: list[float] = []
    times: list[float] = []

    def record(state) -> None:  # noqa: ANN001
        tension.append(float(state.bar_kinematics.tension[-1]))
        times.append(state.time)

    # HHT-α: the plain trapezoidal rule lets the stiff axial modes of a taut line grow
    # under the geometric nonlinearity at this step (seen while writing the test).
    solve_dynamic(system, period / 2, 2.0, state=start, callback=record,
                  scheme=TimeScheme.hht(-0.1))
    times_arr = np.array(times)
    for t_check in (period / 8, period / 4, 3 * period / 8):
        i = int(np.argmin(np.abs(times_arr - t_check)))
        expected = fairlead_reference(float(times_arr[i]), w_wet)
        # Quasi-static to 0.5 %: drag at 0.16 m/s (0.1 % of the wet weight) and inertia at
        # period 240 s (0.07 %) are small; the catenary itself is met to 0.05 % (static test).
        assert abs(tension[i] / expected - 1) < 0.005, (times_arr[i], tension[i], expected)
