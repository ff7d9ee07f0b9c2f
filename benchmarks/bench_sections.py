"""Throughput of the immersed-section geometry (``floatline.sections``) for 10^5 poses.

Targets (issue 3): circle >= 1e7 poses/s, 16-vertex polygon >= 1e6 poses/s. The poses are
random: any roll, pitch up to 60°, water line anywhere from below the keel to above the
top, so dry, partly and wholly immersed sections are mixed as in a real sea state.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from benchmarks.registry import benchmark
from floatline.sections import Circle, Rectangle, Section, SymmetricPolygon

N_POSES = 100_000


def _poses(size: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    roll = rng.uniform(-0.6, 0.6, N_POSES)
    cos_pitch = rng.uniform(0.5, 1.0, N_POSES)
    z_rel = rng.uniform(-1.2, 1.2, N_POSES) * size
    return z_rel, cos_pitch * np.sin(roll), cos_pitch * np.cos(roll)


def _circle_offsets(n_half: int) -> np.ndarray:
    theta = np.linspace(-0.5 * np.pi, 0.5 * np.pi, n_half)
    pts = np.column_stack([np.cos(theta), np.sin(theta)])
    pts[[0, -1], 0] = 0.0
    return pts


def _case(section: Section, size: float) -> Callable[[], dict[str, float]]:
    """Time one evaluation of 10^5 poses; also report the throughput in thread CPU time.

    On the shared 2-core machine other jobs often hold the CPU, and the wall-clock median
    then measures the queue; the CPU-time figure is what one core does with the work.
    """
    z, t23, t33 = _poses(size)

    def run() -> dict[str, float]:
        t0 = time.thread_time()
        section.immersion(z, t23, t33)
        cpu = time.thread_time() - t0
        return {"M poses/s per CPU-second": N_POSES / max(cpu, 1e-9) / 1e6}

    return run


@benchmark(
    "sections.circle",
    items=N_POSES,
    unit="poses",
    note="target >= 1e7 poses/s",
)
def _circle() -> Callable[[], dict[str, float]]:
    return _case(Circle(2.0), 1.0)


@benchmark("sections.rectangle", items=N_POSES, unit="poses", note="closed form, any roll")
def _rectangle() -> Callable[[], dict[str, float]]:
    return _case(Rectangle(2.0, 1.0), 1.1)


@benchmark(
    "sections.polygon_16_vertices",
    items=N_POSES,
    unit="poses",
    note="16-vertex outline (9 half-offsets); target >= 1e6 poses/s",
)
def _polygon16() -> Callable[[], dict[str, float]]:
    return _case(SymmetricPolygon(_circle_offsets(9)), 1.0)


@benchmark(
    "sections.polygon_16_half_offsets",
    items=N_POSES,
    unit="poses",
    note="16 half-offsets = 30-vertex outline",
)
def _polygon30() -> Callable[[], dict[str, float]]:
    return _case(SymmetricPolygon(_circle_offsets(16)), 1.0)
