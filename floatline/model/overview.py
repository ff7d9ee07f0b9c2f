"""A model's overview without a dynamic run: the lines, their mass, buoyancy and pretension
at the static equilibrium, the forces at the supports, and the lowest natural periods.

What ``floatline check MODEL`` prints after it has validated the file: it builds the model,
finds the static equilibrium (as ``floatline run`` does first) and solves the eigenproblem
about it (:func:`floatline.analysis.eigen.natural_modes`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from floatline.model.run import Output, _static, natural_modes_of


@dataclass(frozen=True)
class LineOverview:
    """One line at the static equilibrium (SI units)."""

    name: str
    kind: str
    section: str
    elements: int
    length: float  # unstretched [m]
    mass: float  # structural mass [kg]
    buoyancy: float  # rho g times the immersed volume at the static equilibrium [N]
    tension_start: float  # effective tension of the first element [N]
    tension_end: float  # of the last element [N]
    tension_max: float  # [N]


@dataclass
class Overview:
    """The overview of a built model."""

    lines: list[LineOverview]
    supports: list[tuple[str, float, float]]  # label, horizontal, vertical force [N]
    periods: list[float]  # lowest natural periods [s]
    static_iterations: int
    timings: dict[str, float] = field(default_factory=dict)  # wall time per stage [s]


def overview(built: Any, n_modes: int = 12) -> Overview:
    """Static equilibrium and natural periods of ``built``, summarised per line."""
    from floatline.analysis import NewtonOptions

    model = built.model
    t0 = time.perf_counter()
    opts = NewtonOptions(max_iterations=model.analysis.static.max_iterations,
                         force_tolerance=model.analysis.static.tolerance)
    static = _static(built, model.analysis.static.load_steps, opts)
    state = static.state
    t1 = time.perf_counter()
    # one evaluation at the equilibrium itself: the hook's immersion is that of this state
    built.system.evaluate(state.copy(), 0.0, 1.0, matrices=False)
    names = ["effective_tension", "immersed_area", "reaction"]
    out = Output(built, names, "f8")
    out.layout()  # sub-element lines and arc lengths
    out.set_static(state)
    v = out.values(state, 0.0, static=True)
    st = built.structure
    rho_g = model.environment.water_density * model.environment.gravity
    dx0 = np.concatenate([s.layout.dx0 for s in out.sets]) if out.sets else np.zeros(0)
    area = v.get("immersed_area", np.zeros(dx0.size))
    sub_line = getattr(out, "sub_line", np.zeros(0, dtype=str))
    section = {ln.name: ln.section for ln in built.beam_lines + built.bar_lines}
    lines = []
    for li in out.lines:
        if li.kind == "beam":
            idx = np.arange(li.elements.start, li.elements.stop)
            length = st.beams.length0[idx]
            mass = float(np.sum(st.beams.section.mass_per_length[idx] * length))
        else:
            idx = np.arange(li.elements.start, li.elements.stop) - out.n_beam
            length = st.bars.length0[idx]
            mass = float(np.sum(st.bars.mass_per_length[idx] * length))
        mine = sub_line == li.name if sub_line.size else np.zeros(0, dtype=bool)
        buoyancy = rho_g * float(np.sum(area[mine] * dx0[mine])) if mine.size else 0.0
        ten = v["effective_tension"][li.elements]
        lines.append(LineOverview(li.name, li.kind, section[li.name], len(idx),
                                  float(np.sum(length)), mass, buoyancy, float(ten[0]),
                                  float(ten[-1]), float(np.max(ten))))
    supports = []
    if "reaction" in v:
        r = v["reaction"]
        for i, p in enumerate(out.supports.points):
            supports.append((p.label, float(np.hypot(r[i, 0], r[i, 1])), float(r[i, 2])))
    eigen = model.analysis.eigen
    modes = natural_modes_of(built, state, eigen.modes if eigen is not None else n_modes)
    t2 = time.perf_counter()
    return Overview(lines, supports, [float(p) for p in modes.period],
                    sum(static.iterations), {"static": t1 - t0, "eigen": t2 - t1})
