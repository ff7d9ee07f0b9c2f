"""Benchmarks of floatline.results: appending steps to the crash-safe netCDF4 writer.

The layout is that of a 101-node, 100-element line with 4 sub-elements per element and 20
time-dependent variables (about 6 300 numbers, 51 kB per step in float64).
"""

from __future__ import annotations

import atexit
import os
import resource
import shutil
import tempfile
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.registry import benchmark

N_NODE = 101
N_ELEM = 100
N_SUB = 4 * N_ELEM
N_STEPS = 10_000
TERMS = ["froude_krylov", "diffraction", "radiation", "drag", "end_pressure"]

COORDS: dict[str, Any] = {
    "node": np.arange(N_NODE),
    "element": np.arange(N_ELEM),
    "sub_element": np.arange(N_SUB),
    "component": ["x", "y", "z"],
    "dof": ["ux", "uy", "uz", "rx", "ry", "rz"],
    "term": TERMS,
    "bending_axis": ["y", "z"],
    "support": 2,
}
VARIABLES = [
    ("position", ("node", "component"), "m"),
    ("velocity", ("node", "component"), "m/s"),
    ("acceleration", ("node", "component"), "m/s2"),
    ("rotation", ("node", "component"), "rad"),
    ("displacement", ("node", "dof"), "m"),
    ("effective_tension", ("element",), "N"),
    ("curvature", ("element",), "1/m"),
    ("bending_moment", ("element", "bending_axis"), "N m"),
    ("shear_force", ("element", "bending_axis"), "N"),
    ("torque", ("element",), "N m"),
    ("axial_strain", ("element",), "1"),
    ("z_rel", ("sub_element",), "m"),
    ("immersed_area", ("sub_element",), "m2"),
    ("wetted_perimeter", ("sub_element",), "m"),
    ("waterline_breadth", ("sub_element",), "m"),
    ("hydro_force", ("element", "term", "component"), "N"),
    ("wave_elevation", ("node",), "m"),
    ("seabed_force", ("node",), "N"),
    ("support_reaction", ("support", "dof"), "N"),
    ("newton_iterations", (), "1"),
]


def _sizes() -> dict[str, int]:
    return {k: (v if isinstance(v, int) else len(v)) for k, v in COORDS.items()}


def _values() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(0)
    sizes = _sizes()
    return {name: rng.normal(size=tuple(sizes[d] for d in dims)) for name, dims, _ in VARIABLES}


def _rss_bytes() -> int:
    """Resident set size now (Linux /proc; 0 elsewhere)."""
    try:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except OSError:
        return 0


def _writer_run(
    n_steps: int, variables: list[Any] | None = None, **kw: Any
) -> tuple[Callable[[], dict[str, float]], Path]:
    from floatline.results import ResultsWriter

    folder = Path(tempfile.mkdtemp(prefix="bench_results_"))
    atexit.register(shutil.rmtree, folder, ignore_errors=True)  # the files are ~0.5 GB
    path = folder / "run.nc"
    values = _values()
    layout = VARIABLES if variables is None else variables

    def write(steps: int = n_steps) -> dict[str, float]:
        rss0 = _rss_bytes()
        t0 = time.perf_counter()
        with ResultsWriter(path, coords=COORDS, variables=layout, overwrite=True, **kw) as w:
            for i in range(steps):
                w.append(0.05 * i, values)
        elapsed = time.perf_counter() - t0
        size = path.stat().st_size
        return {
            "steps_per_s": steps / elapsed,
            "file_MB": size / 1e6,
            "bytes_per_step": size / steps,
            "rss_growth_MB": (_rss_bytes() - rss0) / 1e6,
            "max_rss_MB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3,
        }

    # Untimed: Python-side peak memory of a shorter run (tracemalloc slows the writer down).
    tracemalloc.start()
    write(min(n_steps, 2000))
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    def timed() -> dict[str, float]:
        figures = write()
        figures["tracemalloc_peak_MB_2000_steps"] = peak / 1e6
        return figures

    return timed, path


@benchmark(
    "results_append_default",
    repeat=3,
    items=N_STEPS,
    unit="steps",
    note="10^4 steps, 101 nodes / 100 elements / 20 variables, flush every 1 s",
)
def _append_default() -> Callable[[], dict[str, float]]:
    return _writer_run(N_STEPS)[0]


@benchmark(
    "results_append_flush_every_step",
    repeat=3,
    items=2000,
    unit="steps",
    note="same layout, every step made durable (flush_every=1)",
)
def _append_every_step() -> Callable[[], dict[str, float]]:
    return _writer_run(2000, flush_every=1, flush_interval=None)[0]


@benchmark(
    "results_append_float32",
    repeat=3,
    items=N_STEPS,
    unit="steps",
    note="10^4 steps stored as float32, flush every 1 s",
)
def _append_f4() -> Callable[[], dict[str, float]]:
    return _writer_run(N_STEPS, [(n, d, u, "", "f4") for n, d, u in VARIABLES])[0]


@benchmark(
    "results_open_and_statistics",
    repeat=3,
    items=N_STEPS,
    unit="steps",
    note="open_results + statistics of every variable of a 10^4-step file",
)
def _statistics() -> Callable[[], dict[str, float]]:
    from floatline.results import open_results, statistics

    write, path = _writer_run(N_STEPS)
    write()

    def run() -> dict[str, float]:
        with open_results(path) as ds:
            stats = statistics(ds)
        return {"n_statistics_variables": float(len(stats.data_vars))}

    return run
