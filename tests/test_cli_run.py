"""`floatline run` and `floatline plot`: same dataset as the API, crash safety, clean stop."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from floatline.cli import app
from floatline.model import load_model
from floatline.results import open_results

MODELS = Path(__file__).resolve().parent / "models"
TINY = MODELS / "tiny_pipe.yaml"
runner = CliRunner()


def _strip(ds: xr.Dataset) -> xr.Dataset:
    ds = ds.load().copy()
    for key in ("created", "file_state"):
        ds.attrs.pop(key, None)
    return ds


def test_cli_and_api_give_identical_datasets(tmp_path: Path) -> None:
    out = tmp_path / "cli.nc"
    result = runner.invoke(app, ["run", str(TINY), "-o", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert "extremes" in result.output and "effective tension" in result.output
    api = load_model(TINY).run()
    with open_results(out) as cli:
        xr.testing.assert_identical(_strip(cli), _strip(api))
    # named dimensions and units
    assert api["position"].dims == ("time", "node", "component")
    assert api["effective_tension"].attrs["units"] == "N"
    assert api["hydro_force"].dims == ("time", "element", "term", "component")
    assert api.sizes["time"] == 5  # static state + 4 steps of 0.1 s


def test_invalid_model_exits_with_the_problems(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(TINY.read_text().replace("depth: 50", "depth: -50"))
    result = runner.invoke(app, ["run", str(bad), "-o", str(tmp_path / "x.nc")])
    assert result.exit_code == 2
    assert "environment.depth (line 4)" in result.output
    assert not (tmp_path / "x.nc").exists()  # rejected before any computation


def test_plot_writes_pngs(tmp_path: Path) -> None:
    out = tmp_path / "r.nc"
    assert runner.invoke(app, ["run", str(TINY), "-o", str(out), "--no-progress"]).exit_code == 0
    result = runner.invoke(app, ["plot", str(out), "--time", "0", "--time", "0.4",
                                 "--var", "effective_tension", "--var", "z_rel"])
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert "r_envelopes.png" in names and "r_time_series.png" in names
    assert "r_snapshot_t0.png" in names and "r_snapshot_t0.4.png" in names


def _long_model(tmp_path: Path) -> Path:
    text = TINY.read_text().replace("duration: 0.4", "duration: 600.0")
    path = tmp_path / "long.yaml"
    path.write_text(text)
    return path


def _start(model: Path, out: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "floatline", "run", str(model), "-o", str(out), "--no-progress"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, env={**os.environ},
    )


def _wait_for_steps(out: Path, proc: subprocess.Popen[bytes], n: int, timeout: float) -> int:
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        assert proc.poll() is None, proc.stderr.read().decode() if proc.stderr else ""
        if out.exists():
            try:
                with open_results(out) as ds:
                    k = int(ds.attrs["steps_written"])
                if k >= n:
                    return k
            except OSError:
                pass
        time.sleep(0.05)
    raise AssertionError(f"fewer than {n} steps in {out} after {timeout} s")


def test_sigkill_leaves_a_readable_file_with_the_steps_so_far(tmp_path: Path) -> None:
    out = tmp_path / "killed.nc"
    proc = _start(_long_model(tmp_path), out)
    try:
        seen = _wait_for_steps(out, proc, 4, timeout=60.0)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=10)
    finally:
        if proc.poll() is None:
            proc.kill()
    with open_results(out) as ds:
        assert ds.attrs["file_state"] == "open_or_interrupted"
        n = ds.sizes["time"]
        assert n >= seen
        t = ds["time"].values
        # every step written so far, in order: the static state, then every 0.1 s
        assert np.allclose(t, 0.1 * np.arange(n), atol=1e-9)
        assert np.all(np.isfinite(ds["position"].values))


def test_sigint_stops_cleanly_at_the_end_of_a_step(tmp_path: Path) -> None:
    out = tmp_path / "stopped.nc"
    proc = _start(_long_model(tmp_path), out)
    try:
        _wait_for_steps(out, proc, 3, timeout=60.0)
        proc.send_signal(signal.SIGINT)
        stdout, _ = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130
    assert b"stopped on request" in stdout
    with open_results(out) as ds:
        assert ds.attrs["file_state"] == "complete"  # closed normally
        n = ds.sizes["time"]
        assert np.allclose(ds["time"].values, 0.1 * np.arange(n), atol=1e-9)
        assert ds["time"].values[-1] < 600.0


@pytest.mark.parametrize(("name", "module"), [("coefficients", "floatline.hydro2d.cli"),
                                             ("sweep", "floatline.sweep.cli")])
def test_plugged_commands_are_registered_when_their_module_exists(name: str, module: str
                                                                  ) -> None:
    import importlib.util

    result = runner.invoke(app, ["--help"])
    has = importlib.util.find_spec(module) is not None
    assert (f" {name} " in result.output) == has
    assert "run" in result.output and "plot" in result.output


@pytest.mark.parametrize("args", [["--version"], ["info"]])
def test_the_old_commands_still_work(args: list[str]) -> None:
    assert runner.invoke(app, args).exit_code == 0
