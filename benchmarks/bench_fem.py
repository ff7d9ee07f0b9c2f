"""Finite elements: one Newton iteration (element tangent, assembly, factorisation, solve).

Issue 7 targets: report ms per iteration for 100 and 1,000 co-rotated beam elements; a
100-element hose at dt = 0.1 s for 6000 steps should run >= 100x real time, i.e. a time
step of a few iterations well under 1 ms... ~1 ms per iteration for 100 elements.
The banded LU (the default on a line) is compared with scipy's splu on the same matrix.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from benchmarks.registry import benchmark
from floatline.analysis import NewtonOptions, TimeScheme, solve_dynamic
from floatline.fem import (
    BeamSection,
    FESystem,
    Gravity,
    HarmonicMotion,
    Structure,
    Supports,
    chain,
    exp_so3,
    line_nodes,
)


def _hose(n: int, solver: str = "auto") -> FESystem:
    """A 200 m hose (pipe section) clamped at one end, with gravity: n beam elements."""
    x = line_nodes([0, 0, 0], [200.0, 0, 0], n)
    sec = BeamSection.pipe(0.5, 0.02, 1200.0, 5e8, content_density=1025.0)
    st = Structure.build(x, chain(n + 1), sec)
    return FESystem(st, Supports(n + 1).fix(0), gravity=Gravity(), solver=solver)  # type: ignore[arg-type]


def _iteration(n: int, solver: str = "auto") -> Any:
    system = _hose(n, solver)
    state = system.initial_state()
    rng = np.random.default_rng(0)
    state.position += rng.normal(size=state.position.shape) * 0.01
    state.rotation = exp_so3(rng.normal(size=(n + 1, 3)) * 0.01)
    asm = system.assembler

    def run() -> dict[str, float]:
        ev = system.evaluate(state, 0.0, 1.0, matrices=True, dynamic=True)
        parts = ev.mass + ev.stiffness
        scales = [400.0] * len(ev.mass) + [1.0] * len(ev.stiffness)
        fac = asm.factorize(asm.assemble(parts, scales))
        fac.solve(ev.residual * system.free_float)
        return {"band": float(asm.band), "banded": float(asm.kind == "banded")}

    return run


@benchmark(
    "fem_newton_iteration_100",
    repeat=30,
    items=100,
    unit="elements",
    note="evaluate + assemble + factorise + solve, 100 beams (target ~1 ms)",
)
def newton_100():
    return _iteration(100)


@benchmark(
    "fem_newton_iteration_1000",
    repeat=10,
    items=1000,
    unit="elements",
    note="evaluate + assemble + factorise + solve, 1,000 beams",
)
def newton_1000():
    return _iteration(1000)


@benchmark(
    "fem_newton_iteration_1000_splu",
    repeat=10,
    items=1000,
    unit="elements",
    note="same as fem_newton_iteration_1000 with scipy splu instead of the banded LU",
)
def newton_1000_splu():
    return _iteration(1000, "sparse")


@benchmark(
    "fem_hose_100_dynamic_200_steps",
    repeat=3,
    items=200,
    unit="steps",
    note="100-element hose, dt = 0.1 s, HHT -0.05, modified Newton, end heave 1 m, 20 s",
)
def hose_dynamic():
    n = 100
    x = line_nodes([0, 0, 0], [200.0, 0, 0], n)
    sec = BeamSection.pipe(0.5, 0.02, 1200.0, 5e8, content_density=1025.0)
    st = Structure.build(x, chain(n + 1), sec)
    motion = HarmonicMotion(
        amplitude=[0, 0, 1.0, 0, 0, 0], omega=2 * np.pi / 8.0, phase=[0, 0, -np.pi / 2, 0, 0, 0]
    )
    sup = Supports(n + 1).fix(0).prescribe(n, motion, dofs="translations")
    system = FESystem(st, sup, rayleigh=(0.0, 0.01))

    def run() -> dict[str, float]:
        hist = solve_dynamic(
            system,
            t_end=20.0,
            dt=0.1,
            scheme=TimeScheme(-0.05),
            output_every=1000,
            options=NewtonOptions(modified=True),
        )
        return {"mean_iterations": float(np.mean(hist.iterations)), "halvings": len(hist.events)}

    return run
