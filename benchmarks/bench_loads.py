"""Benchmark of the strip-theory load model: 10^4 sub-elements in a 200-component sea."""

from __future__ import annotations

import numpy as np

from benchmarks.registry import benchmark
from floatline.loads import ConstantAddedMass, HydroProperties, sub_element_loads
from floatline.sections import Circle
from floatline.waves import Current, Sea, jonswap

N_SUB = 10_000


def _hose_state(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A wavy floating hose along X: centres near the surface, small pitch and roll."""
    rng = np.random.default_rng(1)
    x = np.linspace(0.0, 500.0, n)
    centre = np.column_stack([x, 5.0 * np.sin(x / 40.0), 0.05 * rng.standard_normal(n)])
    pitch = 0.1 * np.sin(x / 25.0)
    roll = 0.2 * np.sin(x / 13.0)
    cp, sp, cr, sr = np.cos(pitch), np.sin(pitch), np.cos(roll), np.sin(roll)
    frame = np.zeros((n, 3, 3))
    frame[:, 0] = np.column_stack([cp, np.zeros(n), sp])
    frame[:, 1] = np.column_stack([-sp * sr, cr, cp * sr])
    frame[:, 2] = np.column_stack([-sp * cr, -sr, cp * cr])
    velocity = 0.3 * rng.standard_normal((n, 3))
    return centre, frame, velocity


@benchmark("loads-10k-sub-200-comp", repeat=9, items=N_SUB, unit="sub-elements",
           note="target < 20 ms per evaluation")
def _loads() -> object:
    sea = Sea.irregular(jonswap(2.0, 8.0), 200, seed=3, current=Current.uniform(0.5, 0.3))
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0), cd_y=1.0, cd_z=1.0,
                            cd_x=0.02)
    centre, frame, velocity = _hose_state(N_SUB)
    return lambda: sub_element_loads(props, centre, frame, velocity, sea, 12.3)
