"""A sweep of 8 short cases of the hose example: two dask workers against one process.

``sweep-8-cases-2-workers``: each timed call runs the 8 cases (the hose example, 40 elements,
Hs 1 or 2 m x 4 headings, 4 s of simulated time) twice, first one after another in this
process (``scheduler="serial"``: the same :func:`floatline.sweep.run_case` per case, no dask),
then on a LocalCluster of two single-threaded worker processes started once in the set-up.
Both include writing each case's results and statistics and the summary. The figures are the
medians over the timed calls (the warm-up call is left out) of both wall times and of their
ratio, the speed-up; on two free cores it should be close to 2. The cluster's start-up time
is reported separately (it is paid once per sweep, not per case).

On a machine shared with other work the wall times say as much about the others as about the
sweep, so the figures also give the cores the cases actually got (the CPU seconds of the
cases' threads, from their records, over the wall time), the CPU seconds per case in both
modes (equal when the workers do the same work) and the 1-minute load average before each
round.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks.registry import benchmark

ROOT = Path(__file__).resolve().parent.parent
HOSE = ROOT / "examples" / "hose.yaml"

SWEEP = f"""\
name: bench
model: {HOSE}
case_name: "hs{{hs}}_dir{{direction_deg}}"
overrides:
  analysis.dynamic.duration: 4.0
grid:
  environment.waves.spectrum.hs: [1.0, 2.0]
  environment.waves.direction_deg: [0, 45, 90, 135]
"""


@benchmark("sweep-8-cases-2-workers", repeat=4, items=8, unit="cases",
           note="speed-up = serial / 2 workers; expect close to 2 on two free cores")
def _sweep_speedup() -> Any:
    from distributed import Client, LocalCluster

    from floatline.sweep import load_sweep, run_sweep
    from floatline.sweep.runner import THREAD_ENV, read_record

    tmp = Path(tempfile.mkdtemp(prefix="bench-sweep-"))
    path = tmp / "bench.yaml"
    path.write_text(SWEEP)
    sweep = load_sweep(path)
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           env=dict(THREAD_ENV), dashboard_address=None, silence_logs=40)
    client = Client(cluster)
    client.wait_for_workers(2)
    startup = time.perf_counter() - t0
    rounds: list[dict[str, float]] = []

    def total(out: Path, key: str) -> float:
        """Sum over the cases of a figure of their records (cpu_time, wall_time) [s]."""
        return sum(float(read_record(p)[key])  # type: ignore[index]
                   for p in (out / "cases").glob("*.json"))

    def run() -> dict[str, Any]:
        load = os.getloadavg()[0]
        t1 = time.perf_counter()
        serial = run_sweep(sweep, scheduler="serial", output_dir=tmp / "serial", force=True)
        t2 = time.perf_counter()
        parallel = run_sweep(sweep, client=client, output_dir=tmp / "dask", force=True)
        t3 = time.perf_counter()
        assert serial.attrs["n_complete"] == parallel.attrs["n_complete"] == 8
        rounds.append({"serial": t2 - t1, "dask": t3 - t2, "load": load,
                       "cpu_serial": total(tmp / "serial", "cpu_time"),
                       "cpu_dask": total(tmp / "dask", "cpu_time"),
                       "busy_dask": total(tmp / "dask", "wall_time")})
        timed = rounds[1:] or rounds  # the first call is the registry's warm-up

        def med(key: str) -> float:
            return statistics.median(r[key] for r in timed)

        return {
            "rounds": len(timed),
            "serial_median_s": med("serial"),
            "two_workers_median_s": med("dask"),
            "speedup_median": statistics.median(r["serial"] / r["dask"] for r in timed),
            "speedups": [round(r["serial"] / r["dask"], 3) for r in timed],
            "serial_s": [round(r["serial"], 2) for r in timed],
            "two_workers_s": [round(r["dask"], 2) for r in timed],
            # cores the cases actually got: their CPU seconds over the wall time
            "cores_serial": [round(r["cpu_serial"] / r["serial"], 2) for r in timed],
            "cores_two_workers": [round(r["cpu_dask"] / r["dask"], 2) for r in timed],
            # cases running at once: the cases' wall times over the sweep's (2 = both busy)
            "concurrency_two_workers": [round(r["busy_dask"] / r["dask"], 2) for r in timed],
            "case_cpu_s_serial_vs_workers": [round(med("cpu_serial") / 8, 3),
                                             round(med("cpu_dask") / 8, 3)],
            "load_average_1min": [round(r["load"], 2) for r in timed],
            "cluster_startup_s": startup,
        }

    return run
