"""`hose-200`: real-time factor of the full chain on a 200 m floating hose (issue 8).

100 beam elements with 4 sub-elements each, JONSWAP Hs 2 m, Tp 8 s with 200 components,
Δt = 0.1 s, 600 s simulated (``FLOATLINE_HOSE_DURATION`` shortens it for a quick look).
Reports the real-time factor, the Newton iterations per step and where the time goes
(wall time in the hydrodynamic hook, in the wave kinematics and in the rest).
"""

from __future__ import annotations

import os
import time

import numpy as np

from benchmarks.hose_model import hose_case
from benchmarks.registry import benchmark
from floatline.analysis.dynamic import TimeScheme, solve_dynamic
from floatline.analysis.static import solve_static

DURATION = float(os.environ.get("FLOATLINE_HOSE_DURATION", "600"))
DT = 0.1


def _timed(obj: object, name: str, bucket: dict[str, float]) -> None:
    """Wrap ``obj.name`` to add its wall time to ``bucket[name]``."""
    inner = getattr(obj, name)

    def wrapper(*args: object, **kwargs: object) -> object:
        t0 = time.perf_counter()
        try:
            return inner(*args, **kwargs)
        finally:
            bucket[name] = bucket.get(name, 0.0) + time.perf_counter() - t0

    setattr(obj, name, wrapper)


@benchmark("hose-200", repeat=1, items=DURATION, unit="simulated s", warmup=False,
           note="target >= 100x real time on one core")
def _hose() -> object:
    return _hose_run(memory=False)


@benchmark("hose-200-memory", repeat=1, items=DURATION, unit="simulated s", warmup=False,
           note="radiation with memory; compare with hose-200 (target: at most 30 % slower)")
def _hose_memory() -> object:
    return _hose_run(memory=True)


def _hose_run(memory: bool) -> object:
    case = hose_case(memory=memory)
    start = solve_static(case.calm).state
    # Warm the compiled kernels and caches with a few steps before timing.
    solve_dynamic(case.system, 5 * DT, DT, state=start, scheme=TimeScheme.hht(-0.05))
    bucket: dict[str, float] = {}
    _timed(case.coupling, "evaluate", bucket)
    # the hook's compiled call sums the waves itself and counts the points it sums
    plan = case.coupling._plans.get("beam")

    def run() -> dict[str, float]:
        bucket.clear()
        counts0 = plan.reuse.counts.copy() if plan is not None else np.zeros(4)
        t0 = time.perf_counter()
        c0 = time.process_time()
        # HHT-α as the model files default to: plain Newmark lets unresolved torsion modes
        # of the 3D beams grow (this case diverged at t = 350 s with it).
        history = solve_dynamic(case.system, DURATION, DT, state=start, output_every=50,
                                scheme=TimeScheme.hht(-0.05))
        cpu = time.process_time() - c0
        wall = time.perf_counter() - t0
        steps = DURATION / DT
        hook = bucket.get("evaluate", 0.0)
        counts = (plan.reuse.counts - counts0) if plan is not None else np.zeros(4)
        out = {
            "real_time_factor": DURATION / wall,
            "real_time_factor_cpu": DURATION / cpu,
            "wall_s": wall,
            "newton_iterations_per_step": float(np.mean(history.iterations)),
            "step_halvings": float(len(history.events)),
            "share_hydro_hook": hook / wall,
            "share_structure_and_solver": (wall - hook) / wall,
        }
        if counts.any():  # kinematics points summed and reused per step
            out["kinematics_points_summed_per_step"] = float(counts[3] / steps)
            out["kinematics_points_reused_per_step"] = float(counts[2] / steps)
        return out

    return run
