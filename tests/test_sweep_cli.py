"""`floatline sweep`: invalid sweeps exit 2 with every problem, a run writes the case files
and the summary, exit 3 when a case failed, a second run runs nothing, `--dry-run` lists the
cases and their state. The cases run with `--scheduler serial` here (the dask path is
tested in test_sweep_run.py); each is the tiny test pipe for 0.4 s of simulated time.
"""

from __future__ import annotations

from pathlib import Path

import pytest
import xarray as xr
import yaml
from typer.testing import CliRunner

from floatline.cli import app
from floatline.sweep import load_sweep

ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "tests" / "models" / "tiny_pipe.yaml"
runner = CliRunner()


def test_invalid_sweep_exits_2_listing_every_problem(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text(f"model: {TINY}\ngrid:\n  environment.waves.height: [0.5, -1]\n"
                    "  lines.0.elemnts: [4]\n")
    result = runner.invoke(app, ["sweep", str(path)])
    assert result.exit_code == 2, result.output
    assert "2 problems in the sweep" in result.output
    assert "environment.waves.height = -1" in result.output
    assert "did you mean 'elements'" in result.output
    result = runner.invoke(app, ["sweep", str(tmp_path / "none.yaml")])
    assert result.exit_code == 2 and "does not exist" in result.output


def test_sweep_command_runs_resumes_and_lists(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(f"model: {TINY}\ncase_name: 'h{{height}}'\n"
                    "table:\n  - {environment.waves.height: 0.5}\n"
                    "  - {environment.waves.height: 1.0, analysis.static.max_iterations: 1}\n")
    args = ["sweep", str(path), "--scheduler", "serial", "--no-progress"]
    result = runner.invoke(app, args)
    assert result.exit_code == 3, result.output  # h1.0 cannot find its static equilibrium
    assert "1 of 2 cases complete" in result.output and "ConvergenceError" in result.output
    out = tmp_path / "s"
    with xr.open_dataset(out / "summary.nc", engine="h5netcdf") as s:
        assert list(s["status"].values) == ["complete", "failed"]
        assert list(s["environment.waves.height"].values) == [0.5, 1.0]
    case = yaml.safe_load((out / "cases" / "h0.5.yaml").read_text())
    assert case["environment"]["waves"]["height"] == 0.5
    result = runner.invoke(app, [*args, "--skip-failed"])
    assert result.exit_code == 3 and "0 cases run, 2 already done" in result.output
    result = runner.invoke(app, ["sweep", str(path), "--dry-run"])
    assert result.exit_code == 0, result.output
    assert "complete" in result.output and "failed" in result.output


@pytest.mark.parametrize("name", ["sweep_hose_sea_states.yml"])
def test_example_sweep_is_valid(name: str) -> None:
    sweep = load_sweep(ROOT / "examples" / name)
    assert len(sweep.cases) == 27 and len(set(c.name for c in sweep.cases)) == 27


def test_client_killed_mid_sweep_then_resumed(tmp_path: Path) -> None:
    """SIGKILL of `floatline sweep` (here the process that runs the cases too) while a case
    runs: a re-run keeps the complete case and runs the one in progress and the rest."""
    import os
    import signal
    import subprocess
    import sys
    import time

    from floatline.sweep import run_sweep
    from floatline.sweep.runner import read_record
    from floatline.sweep.store import results_complete

    path = tmp_path / "k.yaml"
    path.write_text(f"model: {TINY}\ncase_name: 'h{{height}}'\n"
                    "overrides: {analysis.dynamic.duration: 3.0}\n"
                    "grid: {environment.waves.height: [0.3, 0.4, 0.5]}\n")
    cases = tmp_path / "k" / "cases"
    proc = subprocess.Popen([sys.executable, "-m", "floatline", "sweep", str(path),
                             "--scheduler", "serial", "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and proc.poll() is None:
            first, second = (read_record(cases / f"h{h}.json") for h in (0.3, 0.4))
            if first and first["status"] == "complete" and second and \
                    second["status"] == "running" and (cases / "h0.4.nc").is_file():
                # its results file has just been created: the run (static equilibrium, then
                # 30 time steps, about a second) is in progress
                os.kill(proc.pid, signal.SIGKILL)
                break
            time.sleep(0.02)
    finally:
        proc.wait(30)
    assert proc.returncode == -signal.SIGKILL, "the sweep ended before it could be killed"
    rec = read_record(cases / "h0.4.json")
    assert rec is not None and rec["status"] == "running"
    first = read_record(cases / "h0.3.json")
    assert first is not None
    assert not results_complete(cases / "h0.4.nc", rec["model_sha256"])  # killed writer
    stamp = (cases / "h0.3.nc").stat().st_mtime_ns
    summary = run_sweep(path, scheduler="serial")
    assert summary.attrs["cases_run"] == 2 and summary.attrs["cases_skipped"] == 1
    assert (cases / "h0.3.nc").stat().st_mtime_ns == stamp
    assert list(summary["status"].values) == ["complete"] * 3
