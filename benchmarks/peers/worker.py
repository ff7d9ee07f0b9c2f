"""One half of `vs-moordyn` in a process of its own: ``python -m benchmarks.peers.worker``.

A fresh process per code and case, so that each runs on one core with nothing left over
from the other: the thread counts are set in the environment before numpy, numba or
floatline's wave kernel are imported, and the process is pinned to a single CPU. It writes
a JSON file: CPU times (``time.process_time``) of the repeated runs and the time series that
the agreement figures are computed from.
"""

from __future__ import annotations

import os

SINGLE_THREAD_ENV = {
    "FLOATLINE_THREADS": "1",  # floatline's wave-kernel thread pool
    "NUMBA_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}
os.environ.update(SINGLE_THREAD_ENV)

import argparse  # noqa: E402
import contextlib  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import threading  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from benchmarks.peers.moordyn_case import CASES, Case  # noqa: E402


def pin_one_core() -> int:
    """Pin this process to the first CPU it may run on; return that CPU."""
    cpu = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    return cpu


@contextlib.contextmanager
def quiet_stdout():  # type: ignore[no-untyped-def]
    """Send the C-level stdout (MoorDyn's console messages) to /dev/null meanwhile."""
    sys.stdout.flush()
    saved = os.dup(1)
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    try:
        yield
    finally:
        sys.stdout.flush()
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def floatline_text(case: Case, duration: float, dt: float, output_interval: float) -> str:
    """The floatline model file of ``case`` (the chain layout of
    ``tests/models/pipe_4_slack_chains.yaml``)."""
    p = case.pipe
    lines = [
        f"name: vs-moordyn-{case.key}",
        "environment:",
        f"  depth: {case.depth}",
        f"  gravity: {case.gravity}",
        f"  water_density: {case.rho}",
    ]
    if case.chains is not None:
        lines.append(f"  seabed: {{normal_stiffness: {case.seabed_stiffness}, "
                     f"friction: {case.friction}}}")
    lines += [
        f"  waves: {{type: regular, height: {case.height}, period: {case.period}, "
        f"direction_deg: {case.direction_deg}}}",
        "section_types:",
        "  pipe:",
        f"    structure: {{type: given, mass_per_length: {p.mass_per_length}, ea: {p.ea}, "
        f"ei: {p.ei}, gj: 1.3e6}}",
        "    hydrodynamics:",
        f"      shape: {{type: circle, diameter: {p.diameter}}}",
        "      approach: simplified",
        f"      cd_y: {p.cd}",
        f"      cd_z: {p.cd}",
        f"      cd_x: {p.cd_axial}",
        f"      cm_y: {p.ca}",
        f"      cm_z: {p.ca}",
    ]
    if case.chains is not None:
        c = case.chains
        lines += [
            "  chain:",
            f"    structure: {{type: given, mass_per_length: {c.mass_per_length}, ea: {c.ea}}}",
            "    hydrodynamics:",
            f"      shape: {{type: circle, diameter: {c.diameter}}}",
            "      approach: simplified",
            f"      cd_y: {c.cd}",
            f"      cd_z: {c.cd}",
            f"      cm_y: {c.ca}",
            f"      cm_z: {c.ca}",
        ]
    lines += [
        "lines:",
        "  - name: pipe",
        "    section: pipe",
        f"    geometry: {{type: straight, start: [0, 0, 0], end: [{p.length}, 0, 0]}}",
        f"    elements: {p.segments}",
        "    sub_elements: 2",
    ]
    if case.chains is not None:
        c = case.chains
        lines.append("mooring_lines:")
        for i, (end, (x, y, z)) in enumerate(c.anchors, start=1):
            fair = "pipe.start" if end == "A" else "pipe.end"
            lines.append(f"  - {{name: c{i}, fairlead: {fair}, anchor: [{x}, {y}, {z}], "
                         f"length: {c.length}, section: chain, elements: {c.segments}}}")
    # the roll spring that floatline would add by itself (a straight circular line is free
    # to roll: 1 % of GJ/L), written out so that the run is quiet; MoorDyn lines have no roll
    roll = 0.01 * 1.3e6 / p.length
    lines += ["springs:", f"  - {{node: \"pipe[{p.segments // 2}]\", rx: {roll}}}"]
    if case.chains is None:
        # the spring lines of the MoorDyn model, linearised: k along their length, T/L across,
        # and their pretension pulling the ends apart
        k, kt, t0 = case.spring, case.spring_transverse, case.spring_pretension
        lines += [
            f"  - {{node: pipe.start, ux: {k + kt}, uy: {k + kt}}}",
            f"  - {{node: pipe.end, ux: {k + kt}, uy: {k + kt}}}",
            "attachments:",
            f"  - {{node: pipe.start, force: [{-t0}, 0, 0]}}",
            f"  - {{node: pipe.end, force: [{t0}, 0, 0]}}",
        ]
    lines += [
        "analysis:",
        f"  dynamic: {{duration: {duration}, time_step: {dt}, output_interval: {output_interval}}}",
        "output:",
        "  variables: [position, effective_tension]",
    ]
    return "\n".join(lines) + "\n"


def run_floatline(case: Case, duration: float, dt: float, output_interval: float,
                  repeat: int) -> dict[str, object]:
    import numpy as np

    from floatline.model import loads_model
    from floatline.model.run import Progress, run_built
    from floatline.results import open_results
    from floatline.waves import _kernel

    assert _kernel.THREADS == 1, _kernel.THREADS
    model = loads_model(floatline_text(case, duration, dt, output_interval),
                        f"vs-moordyn-{case.key}.yaml")
    built = model.build()
    marks: dict[str, float] = {}
    prog = Progress(start=lambda total: marks.__setitem__("start", time.process_time()),
                    stop=lambda: marks.__setitem__("stop", time.process_time()))
    with tempfile.TemporaryDirectory(prefix="vs-moordyn-") as tmp:
        path = Path(tmp) / "run.nc"
        # warm-up: numba compilation and caches (a short run of the same model)
        short = loads_model(floatline_text(case, 2 * dt, dt, dt), "warm-up.yaml").build()
        run_built(short, Path(tmp) / "warm.nc", progress=Progress(), handle_sigint=False)
        dyn, static = [], []
        for _ in range(repeat):
            t0 = time.process_time()
            run_built(built, path, progress=prog, handle_sigint=False)
            static.append(marks["start"] - t0)
            dyn.append(marks["stop"] - marks["start"])
        with open_results(path) as ds:
            ds = ds.load()
    pipe_nodes = [int(n) for n in built.mesh.lines[0].nodes]
    pos = ds["position"].values[:, pipe_nodes, :]
    fair: list[list[float]] = []
    if case.chains is not None:
        conn = ds["element_nodes"].values
        ends = {pipe_nodes[0], pipe_nodes[-1]}
        cols = []
        for ln in built.mesh.lines[1:]:
            els = [int(e) for e in np.flatnonzero(np.asarray(ds["element_line"].values) == ln.name)]
            cols.append(next(e for e in els if set(conn[e].tolist()) & ends))
        fair = ds["effective_tension"].values[:, cols].tolist()
    return {
        "code": "floatline", "dt": dt, "step_cpu": dyn, "init_cpu": static,
        "time": ds["time"].values.tolist(), "pipe": pos.tolist(), "fairlead": fair,
        "threads": _kernel.THREADS, "warnings": [str(w) for w in model.warnings] + built.notes,
    }


def run_moordyn(case: Case, duration: float, dt: float, output_interval: float,
                repeat: int) -> dict[str, object]:
    from benchmarks.peers import moordyn_case

    step, init = [], []
    res = None
    threads = 0
    with tempfile.TemporaryDirectory(prefix="vs-moordyn-") as tmp:
        for k in range(repeat):
            with quiet_stdout():
                res = moordyn_case.run(case, Path(tmp) / f"r{k}", dt, duration, output_interval)
            threads = max(threads, len(os.listdir("/proc/self/task")), threading.active_count())
            step.append(res.step_cpu)
            init.append(res.init_cpu)
            if not res.ok:
                break
    assert res is not None
    return {
        "code": "moordyn", "dt": dt, "step_cpu": step, "init_cpu": init, "time": res.time,
        "pipe": res.pipe, "fairlead": res.fairlead, "ok": res.ok, "error": res.error,
        "threads": threads,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("code", choices=["floatline", "moordyn"])
    ap.add_argument("case", choices=sorted(CASES))
    ap.add_argument("--dt", type=float, required=True)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--output-interval", type=float, default=0.2)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--out", type=Path, required=True)
    a = ap.parse_args(argv)
    cpu = pin_one_core()
    fn = run_floatline if a.code == "floatline" else run_moordyn
    rec = fn(CASES[a.case], a.duration, a.dt, a.output_interval, a.repeat)
    rec["cpu"] = cpu
    a.out.write_text(json.dumps(rec))
    return 0


if __name__ == "__main__":
    sys.exit(main())
