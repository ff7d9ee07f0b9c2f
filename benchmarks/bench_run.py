"""Whole runs of the hose example: memory over a long storm, and the real-time factor.

The issue's target: a 3-hour storm of the hose example peaks under 500 MB. Each run goes in
a fresh subprocess (``python -m benchmarks.bench_run DURATION``) so that its peak resident
set size (``ru_maxrss``) is the run's alone; the resident set is also sampled at every
tenth of the simulated time, which shows whether memory grows with the duration.

``run-hose-storm-3h`` takes hours of wall time at the solver speed of this session; the
10-minute variant measures the same quantities quickly.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks.registry import benchmark

ROOT = Path(__file__).resolve().parent.parent
HOSE = ROOT / "examples" / "hose.yaml"


def _rss_mb() -> float:
    with open("/proc/self/statm") as fh:
        pages = int(fh.read().split()[1])
    return pages * os.sysconf("SC_PAGE_SIZE") / 2**20


def _child(duration: float, out: str) -> dict[str, Any]:
    """Run the hose example for ``duration`` [s]; return memory and speed figures."""
    import resource

    from floatline.model import load_model
    from floatline.model.run import Progress, run_built

    model = load_model(HOSE)
    dyn = model.spec.analysis.dynamic
    assert dyn is not None
    dyn.duration = duration
    built = model.build()
    samples: list[tuple[float, float]] = []
    next_t = [0.0]

    def update(t: float) -> None:
        if t >= next_t[0]:
            samples.append((t, _rss_mb()))
            next_t[0] += duration / 10.0

    t0 = time.perf_counter()
    result = run_built(built, out, model_text=model.text, progress=Progress(update=update),
                       handle_sigint=False)
    wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return {
        "simulated_s": result.t_end,
        "wall_s": wall,
        "real_time_factor": result.t_end / wall,
        "output_steps": result.steps_written,
        "peak_rss_mb": peak,
        "rss_mb_at_t": samples,
        "file_mb": Path(out).stat().st_size / 2**20,
    }


def _run(duration: float) -> dict[str, Any]:
    with tempfile.TemporaryDirectory(prefix="floatline-bench-") as tmp:
        out = str(Path(tmp) / "storm.nc")
        proc = subprocess.run(
            [sys.executable, "-m", "benchmarks.bench_run", str(duration), out],
            cwd=ROOT, capture_output=True, text=True, check=False,
        )
        if proc.returncode != 0:
            raise RuntimeError(f"benchmark run failed:\n{proc.stderr[-4000:]}")
        return dict(json.loads(proc.stdout.strip().splitlines()[-1]))


def _setup(duration: float) -> Any:
    calls = [0]

    def fn() -> dict[str, Any]:
        calls[0] += 1
        # the registry's warm-up call: a short run (imports, numba caches), not the storm
        return _run(5.0 if calls[0] == 1 else duration)

    return fn


@benchmark("run-hose-storm-10min", repeat=1, items=600.0, unit="simulated s",
           note="peak RSS and RSS vs simulated time (should be flat)")
def _storm_10min() -> Any:
    return _setup(600.0)


@benchmark("run-hose-storm-3h", repeat=1, items=10800.0, unit="simulated s",
           note="target: peak RSS < 500 MB for the 3-hour storm")
def _storm_3h() -> Any:
    return _setup(10800.0)


if __name__ == "__main__":
    print(json.dumps(_child(float(sys.argv[1]), sys.argv[2])))
