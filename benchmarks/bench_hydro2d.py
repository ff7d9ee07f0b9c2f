"""2D added mass and damping: building Frank close-fit tables over immersion.

Target: one table of 64 immersions x 1 frequency (the default grid) with 40 segments in under 1 s.
"""

from __future__ import annotations

import numpy as np

from benchmarks.registry import benchmark
from floatline.hydro2d import ImmersionTable
from floatline.sections import Circle, Rectangle

N_IMMERSIONS = 64


@benchmark(
    "hydro2d_table_circle_64x1",
    repeat=5,
    items=N_IMMERSIONS,
    unit="immersions",
    note="target < 1 s: 64 immersions x 1 frequency, 40 segments, lid on",
)
def table_circle():
    section = Circle(0.8)
    omega = float(np.sqrt(9.80665 * 1.0 / 0.4))  # ω²R/g = 1

    def run() -> None:
        ImmersionTable.build(section, omega, n_segments=40, n_immersions=N_IMMERSIONS)

    return run


@benchmark(
    "hydro2d_table_rectangle_64x1",
    repeat=5,
    items=N_IMMERSIONS,
    unit="immersions",
    note="target < 1 s: B/T = 2 pontoon, 64 immersions x 1 frequency, 40 segments",
)
def table_rectangle():
    section = Rectangle(2.0, 1.0)
    omega = 2.0

    def run() -> None:
        ImmersionTable.build(section, omega, n_segments=40, n_immersions=N_IMMERSIONS)

    return run


@benchmark(
    "hydro2d_table_lookup_10k",
    repeat=7,
    items=10_000,
    unit="lookups",
    note="table(z_rel) for 10,000 sub-elements (one Newton iteration)",
)
def lookup():
    table = ImmersionTable.build(Circle(0.8), 5.0, n_segments=24, n_immersions=41)
    z = np.random.default_rng(3).uniform(-1.0, 0.6, 10_000)

    def run() -> None:
        table(z)

    return run
