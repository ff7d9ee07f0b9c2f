"""Sweeps on a LocalCluster of two worker processes: the summary against single runs of the
same cases, a failed case that does not stop the others, a worker killed mid-sweep, and
re-runs that recompute nothing (or only what is missing).

The reference of the summary is each case run on its own in this process: the model file
edited with plain ``yaml`` and dictionary indexing (not the sweep's override code), run with
:meth:`floatline.model.Model.run` and summarised with :func:`floatline.results.statistics`.
The cases are the tiny test pipe for 2 s of simulated time (20 steps), so that the whole
module runs in well under a minute on two shared cores.
"""

from __future__ import annotations

import json
import os
import signal
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import xarray as xr
import yaml

from floatline.model import loads_model
from floatline.results import open_results, statistics
from floatline.sweep import load_sweep, run_sweep
from floatline.sweep.runner import THREAD_ENV, read_record, tasks_of

distributed = pytest.importorskip("distributed")

ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "tests" / "models" / "tiny_pipe.yaml"
DURATION = 2.0
ROWS = [  # (wave height [m], direction [deg], static Newton iterations or None)
    (0.5, 0, None),
    (1.0, 90, None),
    (1.0, 0, None),
    (0.5, 0, 1),  # one Newton iteration per load step: the static analysis cannot converge
]

SWEEP = f"""\
name: tiny-waves
model: {TINY}
case_name: "h{{height}}_d{{direction_deg}}_{{index}}"
overrides:
  analysis.dynamic.duration: {DURATION}
table:
""" + "".join(
    f"  - {{environment.waves.height: {h}, environment.waves.direction_deg: {d}"
    + (f", analysis.static.max_iterations: {n}" if n is not None else "") + "}\n"
    for h, d, n in ROWS
)


@pytest.fixture(scope="module")
def client() -> Any:
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       env=dict(THREAD_ENV), dashboard_address=None,
                                       silence_logs=40)
    c = distributed.Client(cluster)
    yield c
    c.close()
    cluster.close()


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("sweep") / "tiny.yaml"
    path.write_text(SWEEP)
    return path


@pytest.fixture(scope="module")
def first(client: Any, sweep_file: Path) -> tuple[xr.Dataset, Path]:
    """The sweep run once on the cluster: (summary, output folder)."""
    records: list[dict[str, Any]] = []
    summary = run_sweep(sweep_file, client=client, progress=records.append)
    assert len(records) == len(ROWS)  # the progress callback saw every case finish
    return summary, sweep_file.parent / "tiny"


def _single_run_statistics(height: float, direction: float) -> xr.Dataset:
    data = yaml.safe_load(TINY.read_text())
    data["environment"]["waves"]["height"] = height
    data["environment"]["waves"]["direction_deg"] = direction
    data["analysis"]["dynamic"]["duration"] = DURATION
    ds = loads_model(yaml.safe_dump(data), "single.yaml", TINY.parent).run()
    return statistics(ds)


def _tolerance(reference: np.ndarray) -> float:
    """Allowed difference between a sweep's case and the same case run in another process.

    The same code and inputs are not bit-for-bit the same run in another process: numpy's
    vectorised loops sum in an order that depends on the arrays' memory alignment. Each time
    step's Newton iteration then stops at another point below its tolerance, |r| <= 1e-6
    F_ref, with F_ref about the pipe's buoyancy (1025 * 9.81 * 0.196 m^2 * 40 m = 79 kN):
    up to 0.08 N, which is 5e-4 of the pipe's tensions (about 160 N). Measured differences
    were at most 4e-5 of the range (effective tension) and 6e-7 (everything else), so 2e-4
    of the variable's range (plus 1e-12 for exact zeros) bounds them and still tells apart
    any wrong wave height or direction (changes of order 1).
    """
    finite = reference[np.isfinite(reference)]
    return 2e-4 * float(np.max(np.abs(finite))) + 1e-12 if finite.size else 0.0


def test_summary_matches_single_runs(first: tuple[xr.Dataset, Path]) -> None:
    summary, out = first
    assert summary.sizes["case"] == len(ROWS)
    assert list(summary["status"].values) == ["complete"] * 3 + ["failed"]
    np.testing.assert_array_equal(summary["environment.waves.height"].values,
                                  [h for h, _, _ in ROWS])
    # cases 0 and 1 (a head-sea and a beam-sea case) run again alone, here
    for i in (0, 1):
        h, d, _ = ROWS[i]
        ref = _single_run_statistics(h, d)
        got = summary.isel(case=i)
        assert set(ref.data_vars) <= set(summary.data_vars)
        for name in ref.data_vars:
            if "statistic" not in ref[name].dims:
                continue  # times of the extremes: a near-tie may pick another sample
            r = np.asarray(ref[name].values, dtype=float)
            g = np.asarray(got[name].values, dtype=float)
            np.testing.assert_allclose(g, r, rtol=0, atol=_tolerance(r), err_msg=f"{i}, {name}")
    # the model text in each results file holds the case's values (read with plain yaml)
    for i, (h, d, _) in enumerate(ROWS[:3]):
        rfile = out / str(summary["results_file"].values[i])
        with open_results(rfile) as ds:
            data = yaml.safe_load(ds.attrs["model_text"])
            assert ds.attrs["file_state"] == "complete"
        assert data["environment"]["waves"]["height"] == h
        assert data["environment"]["waves"]["direction_deg"] == d
        assert data["analysis"]["dynamic"]["duration"] == DURATION
    # the summary file on disk is the returned summary
    with xr.open_dataset(out / "summary.nc", engine="h5netcdf") as disk:
        xr.testing.assert_identical(disk.load().drop_attrs(), summary.drop_attrs())


def test_failed_case_records_its_error(first: tuple[xr.Dataset, Path]) -> None:
    summary, out = first
    assert summary.attrs["n_failed"] == 1 and summary.attrs["n_complete"] == 3
    assert "ConvergenceError" in str(summary["error"].values[3])
    assert np.isnan(summary["effective_tension"].values[3]).all()
    rec = read_record(out / "cases" / f"{summary['case'].values[3]}.json")
    assert rec is not None and rec["status"] == "failed"
    assert "static equilibrium did not converge" in rec["error"] and rec["traceback"]


def test_rerun_recomputes_nothing_then_only_what_is_missing(
    client: Any, sweep_file: Path, first: tuple[xr.Dataset, Path]
) -> None:
    summary0, out = first
    cases = out / "cases"
    stamps = {p.name: p.stat().st_mtime_ns for p in cases.glob("*.nc")}
    again = run_sweep(sweep_file, client=client, retry_failed=False)
    assert again.attrs["cases_run"] == 0 and again.attrs["cases_skipped"] == len(ROWS)
    assert {p.name: p.stat().st_mtime_ns for p in cases.glob("*.nc")} == stamps
    xr.testing.assert_identical(again.drop_attrs(), summary0.drop_attrs())

    # as if the client had crashed: one case without a record, one left 'running'
    names = [str(n) for n in summary0["case"].values]
    (cases / f"{names[0]}.json").unlink()
    rec = read_record(cases / f"{names[1]}.json")
    assert rec is not None
    rec["status"] = "running"
    (cases / f"{names[1]}.json").write_text(json.dumps(rec))
    # through the scheduler's address this time, as `floatline sweep --scheduler ADDRESS` does
    third = run_sweep(sweep_file, scheduler=client.scheduler.address, retry_failed=False)
    assert third.attrs["cases_run"] == 2
    after = {p.name: p.stat().st_mtime_ns for p in cases.glob("*.nc")}
    changed = sorted(k for k in stamps if after[k] != stamps[k])
    assert changed == sorted([f"{names[0]}.nc", f"{names[1]}.nc"])
    assert list(third["status"].values) == ["complete"] * 3 + ["failed"]


def test_worker_killed_mid_sweep(client: Any, sweep_file: Path,
                                 first: tuple[xr.Dataset, Path], tmp_path: Path) -> None:
    summary0, _ = first
    sweep = load_sweep(sweep_file)
    out = tmp_path / "killed"
    pids = set(client.run(os.getpid).values())
    assert len(pids) == 2
    result: dict[str, Any] = {}

    def go() -> None:
        try:
            result["summary"] = run_sweep(sweep, client=client, output_dir=out)
        except BaseException as exc:  # pragma: no cover - reported below
            result["error"] = exc

    thread = threading.Thread(target=go)
    thread.start()
    killed: tuple[str, int] | None = None
    deadline = time.monotonic() + 60.0
    while killed is None and thread.is_alive() and time.monotonic() < deadline:
        for task in tasks_of(sweep, output_dir=out):
            rec = read_record(task.record_path)
            if rec and rec.get("status") == "running" and rec.get("pid") in pids:
                os.kill(int(rec["pid"]), signal.SIGKILL)
                killed = (task.name, int(rec["pid"]))
                break
        time.sleep(0.02)
    thread.join(120.0)
    assert not thread.is_alive()
    assert "error" not in result, result.get("error")
    assert killed is not None, "no case was seen running"
    summary = result["summary"]
    # every case ran to its end; the killed one again, in another process
    assert list(summary["status"].values) == list(summary0["status"].values)
    rec = read_record(out / "cases" / f"{killed[0]}.json")
    assert rec is not None and rec["pid"] != killed[1]
    # and the sweep's figures equal those of the undisturbed sweep (same cases, same code)
    for name in ("effective_tension", "position", "z_rel", "bending_moment"):
        ref = np.asarray(summary0[name].values)
        np.testing.assert_allclose(summary[name].values, ref, rtol=0, atol=_tolerance(ref),
                                   err_msg=name)  # tolerance: see _tolerance


def test_different_meshes_padded_and_new_statistics_without_runs(tmp_path: Path) -> None:
    """A grid over the number of elements: the summary's element dimension is the largest
    mesh's, the smaller case NaN beyond its elements and equal to its own single run (same
    process, so bit-for-bit) within them. Then a new statistics window: no case runs again,
    and the summary holds what `statistics` gives for that window from the results file."""
    path = tmp_path / "m.yaml"
    text = f"model: {TINY}\ncase_name: 'n{{elements}}'\ngrid: {{lines.0.elements: [4, 8]}}\n"
    path.write_text(text)
    summary = run_sweep(path, scheduler="serial")
    assert summary.sizes["element"] == 8 and summary.sizes["node"] == 9
    data = yaml.safe_load(TINY.read_text())
    data["lines"][0]["elements"] = 4
    ref = statistics(loads_model(yaml.safe_dump(data), "n4.yaml", TINY.parent).run())
    got = summary["effective_tension"].sel(case="n4")
    np.testing.assert_array_equal(got.isel(element=slice(0, 4)).values,
                                  ref["effective_tension"].values)
    assert np.isnan(got.isel(element=slice(4, None)).values).all()
    assert np.isfinite(summary["effective_tension"].sel(case="n8").values).all()

    results = tmp_path / "m" / "cases" / "n8.nc"
    stamp = results.stat().st_mtime_ns
    path.write_text(text + "statistics: {time_range: [0.2, null], variables: [z_rel]}\n")
    summary = run_sweep(path, scheduler="serial")
    assert summary.attrs["cases_run"] == 0 and results.stat().st_mtime_ns == stamp
    assert "z_rel" in summary and "effective_tension" not in summary
    with open_results(results) as ds:
        window = statistics(ds, ["z_rel"], time_range=(0.2, None))
    np.testing.assert_array_equal(summary["z_rel"].sel(case="n8").values, window["z_rel"].values)
