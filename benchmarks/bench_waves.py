"""Wave kinematics throughput: 1,000 moving points × 200 components (η, u, ∂u/∂t, p_dyn).

The timed call evaluates five poses (each a new set of points, a new time); ``items`` counts
the point-components of all five.
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np

from benchmarks.registry import benchmark
from floatline.waves import Sea, jonswap

N_POINTS = 1_000
N_COMPONENTS = 200
ITEMS = N_POINTS * N_COMPONENTS
CALLS = 5


def _moving_points(n_sets: int = 8) -> list[np.ndarray]:
    """Sub-element centres of a floating hose along X, a new pose per call (riding the waves)."""
    rng = np.random.default_rng(5)
    x = np.linspace(0.0, 400.0, N_POINTS)
    sets = []
    for i in range(n_sets):
        z = 0.6 * np.sin(x / 30.0 + i) + 0.05 * rng.standard_normal(N_POINTS)  # in the wave zone
        y = 3.0 * np.sin(x / 50.0 + 0.3 * i)
        sets.append(np.column_stack([x, y, z]))
    return sets


def _case(depth: float, wave_zone: str, engine: str = "auto") -> object:
    sea = Sea.irregular(jonswap(3.0, 9.0), N_COMPONENTS, seed=11, spreading=None, depth=depth,
                        wave_zone=wave_zone, engine=engine)
    poses = itertools.cycle(_moving_points())
    times = itertools.count(0.0, 0.1)

    def run() -> dict[str, float]:
        # CPU time beside wall time: on a shared machine it is the steadier figure.
        c0 = time.process_time()
        for _ in range(CALLS):
            sea.kinematics(next(poses), next(times))
        cpu = (time.process_time() - c0) / CALLS
        return {"CPU-time throughput [M point-components/s]": ITEMS / cpu / 1e6}

    return run


@benchmark("waves-kinematics-deep-wheeler", repeat=15, items=CALLS * ITEMS,
           unit="point-components",
           note="engine auto (numba if installed); target >= 2e7 point-components/s")
def _deep() -> object:
    return _case(math.inf, "wheeler")


@benchmark("waves-kinematics-finite-wheeler", repeat=15, items=CALLS * ITEMS,
           unit="point-components", note="h = 50 m; target >= 2e7 point-components/s")
def _finite() -> object:
    return _case(50.0, "wheeler")


@benchmark("waves-kinematics-finite-extrapolated", repeat=15, items=CALLS * ITEMS,
           unit="point-components", note="h = 50 m, linear extrapolation above Z = 0")
def _finite_extrapolated() -> object:
    return _case(50.0, "extrapolated")


@benchmark("waves-kinematics-finite-wheeler-numpy", repeat=15, items=CALLS * ITEMS,
           unit="point-components", note="h = 50 m, the numpy reference path (no numba)")
def _finite_numpy() -> object:
    return _case(50.0, "wheeler", engine="numpy")
