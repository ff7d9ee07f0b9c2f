"""The data-loss cases of a results file: each keeps every step written and says so.

- two writers of one file: the second is refused (its own process and another), the first
  goes on and its file holds every one of its steps;
- ``recover`` on the file of a live run: refused, the run goes on and keeps every step;
- SIGTERM: a clean stop like Ctrl-C (exit 143), the file closed normally with every step;
- disk full, made with a file-size limit (``RLIMIT_FSIZE``) in a subprocess: one message
  with the number of steps kept, no traceback, and the file holds exactly those steps;
- a sweep re-run with its path typed differently recomputes nothing.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from floatline.cli import EXIT_CANNOT_CREATE, EXIT_IO_ERROR, EXIT_TERMINATED, app
from floatline.results import ResultsFileBusy, ResultsWriter, open_results, recover

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="flock, SIGTERM, rlimits are POSIX")

MODELS = Path(__file__).resolve().parent / "models"
TINY = MODELS / "tiny_pipe.yaml"
runner = CliRunner()

#: A child that writes step i = 0, 1, ... (position = i everywhere) until it reads a line on
#: stdin, then closes the file; it prints the flushed count after every flush.
WRITER = r"""
import sys, threading
import numpy as np
from floatline.results.writer import ResultsWriter

w = ResultsWriter(sys.argv[1], coords={"node": 5, "component": ["x", "y", "z"]},
                  variables=[("position", ("node", "component"), "m")],
                  flush_every=1, flush_interval=None, overwrite=True)
done = threading.Event()
threading.Thread(target=lambda: (sys.stdin.readline(), done.set()), daemon=True).start()
i = 0
while not done.is_set() or i < 20:
    w.append(0.5 * i, {"position": np.full((5, 3), float(i))})
    i += 1
    print(w.n_written, flush=True)
w.close()
print("closed", w.n_written, flush=True)
"""


def _flat(text: str) -> str:
    """The text with its line wrapping undone."""
    return " ".join(text.split())


def _writer_child(path: Path) -> subprocess.Popen[str]:
    proc = subprocess.Popen([sys.executable, "-c", WRITER, str(path)], stdin=subprocess.PIPE,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None
    for _ in range(5):  # a few steps flushed: the file exists and its lock is held
        proc.stdout.readline()
    return proc


def _finish_child(proc: subprocess.Popen[str]) -> int:
    out, err = proc.communicate("stop\n", timeout=60)
    assert proc.returncode == 0, err
    last = out.strip().splitlines()[-1]
    assert last.startswith("closed"), out[-500:]
    return int(last.split()[1])


def _assert_steps(path: Path, n: int) -> None:
    """The file holds exactly the child's ``n`` steps, each with its own values."""
    with open_results(path) as ds:
        assert ds.attrs["file_state"] == "complete"
        assert ds.sizes["time"] == n, f"the writer wrote {n} steps, the file holds " \
                                      f"{ds.sizes['time']}"
        i = np.arange(n, dtype=float)
        np.testing.assert_array_equal(ds["time"].values, 0.5 * i)
        np.testing.assert_array_equal(ds["position"].values[:, 0, 0], i)


def test_a_second_writer_is_refused_and_the_first_keeps_every_step(tmp_path: Path) -> None:
    path = tmp_path / "same.nc"
    proc = _writer_child(path)
    try:
        with pytest.raises(ResultsFileBusy, match=rf"being written by process {proc.pid}"):
            ResultsWriter(path, coords={"node": 2}, variables=[("a", ("node",), "m")],
                          overwrite=True)
        # the command line refuses it before it builds anything
        result = runner.invoke(app, ["run", str(TINY), "-o", str(path), "--no-progress"])
        assert result.exit_code == EXIT_CANNOT_CREATE, result.output
        assert "is being written by process" in _flat(result.output)
    finally:
        n = _finish_child(proc)
    assert n >= 20
    _assert_steps(path, n)


def test_two_writers_in_one_process(tmp_path: Path) -> None:
    path = tmp_path / "one.nc"
    spec = {"coords": {"node": 2}, "variables": [("a", ("node",), "m")]}
    with ResultsWriter(path, **spec, flush_every=1) as first:
        first.append(0.0, {"a": np.zeros(2)})
        with pytest.raises(ResultsFileBusy):
            ResultsWriter(path, **spec, overwrite=True)
        first.append(1.0, {"a": np.ones(2)})
    with open_results(path) as ds:
        assert ds.sizes["time"] == 2
    # once the first is closed, a new run may replace the file
    with ResultsWriter(path, **spec, overwrite=True) as again:
        again.append(0.0, {"a": np.zeros(2)})


def test_recover_refuses_a_live_file_and_the_run_keeps_every_step(tmp_path: Path) -> None:
    path = tmp_path / "live.nc"
    proc = _writer_child(path)
    try:
        with pytest.raises(ResultsFileBusy, match="recover works on the file of a run that "
                                                  "has ended"):
            recover(path)
        result = runner.invoke(app, ["recover", str(path)])
        assert result.exit_code != 0
        assert "being written by process" in _flat(result.output)
        with open_results(path) as ds:
            assert ds.attrs["being_written"] == 1
    finally:
        n = _finish_child(proc)
    _assert_steps(path, n)
    with open_results(path) as ds:
        assert ds.attrs["being_written"] == 0


def _long_model(tmp_path: Path) -> Path:
    path = tmp_path / "long.yaml"
    path.write_text(TINY.read_text().replace("duration: 0.4", "duration: 600.0"))
    return path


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


def test_sigterm_stops_cleanly_and_keeps_every_step(tmp_path: Path) -> None:
    out = tmp_path / "term.nc"
    proc = subprocess.Popen(
        [sys.executable, "-m", "floatline", "run", str(_long_model(tmp_path)), "-o", str(out),
         "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        seen = _wait_for_steps(out, proc, 5, timeout=90.0)
        proc.send_signal(signal.SIGTERM)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == EXIT_TERMINATED, stderr.decode()
    text = stdout.decode()
    said = re.search(r"(\d+) output steps in", text)
    assert said and "stopped on SIGTERM" in text, text
    with open_results(out) as ds:
        assert ds.attrs["file_state"] == "complete"  # closed normally, no recover needed
        n = ds.sizes["time"]
        assert n == int(said.group(1)) >= seen
        np.testing.assert_allclose(ds["time"].values, 0.1 * np.arange(n), atol=1e-9)
        assert ds.attrs["stopped_by"] == "SIGTERM"


#: Warm the compiled kernels' cache (no limit), then run under a file-size limit.
FULL_DISK = r"""
import resource, sys
from floatline.cli import app
model, warm, out, limit = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
try:
    app(["run", model, "-o", warm, "--no-progress", "--duration", "0.2", "-q"])
except SystemExit:
    pass
resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
app(["run", model, "-o", out, "--no-progress", "-q"])
"""


def test_disk_full_one_message_and_every_step_kept(tmp_path: Path) -> None:
    out = tmp_path / "full.nc"
    proc = subprocess.run(
        [sys.executable, "-c", FULL_DISK, str(_long_model(tmp_path)), str(tmp_path / "w.nc"),
         str(out), str(1_200_000)], capture_output=True, text=True, timeout=300)
    assert proc.returncode == EXIT_IO_ERROR, (proc.returncode, proc.stderr[-2000:])
    assert "Traceback" not in proc.stderr, proc.stderr[-2000:]
    said = re.search(r"it keeps (\d+) complete output steps, up to t = ([0-9.e+-]+) s",
                     " ".join(proc.stderr.split()))
    assert said, proc.stderr
    assert "File too large" in proc.stderr
    n = int(said.group(1))
    assert n > 10
    with open_results(out) as ds:
        assert ds.sizes["time"] == n, f"the message says {n} steps, the file holds " \
                                      f"{ds.sizes['time']}"
        np.testing.assert_allclose(ds["time"].values, 0.1 * np.arange(n), atol=1e-9)
        assert float(ds["time"].values[-1]) == pytest.approx(float(said.group(2)), rel=1e-5)
        assert np.all(np.isfinite(ds["position"].values))
    assert not list(tmp_path.glob(".full.nc.lock")), "the lock file was left behind"


def test_output_folder_or_read_only_folder_is_one_message(tmp_path: Path) -> None:
    result = runner.invoke(app, ["run", str(TINY), "-o", str(tmp_path), "--no-progress"])
    assert result.exit_code == EXIT_CANNOT_CREATE
    assert "is a folder" in _flat(result.output) and "Traceback" not in result.output
    if os.geteuid() == 0:
        return  # root writes anywhere: a read-only folder cannot be made here
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        result = runner.invoke(app, ["run", str(TINY), "-o", str(ro / "x.nc"), "--no-progress"])
    finally:
        ro.chmod(0o700)
    assert result.exit_code == EXIT_CANNOT_CREATE
    assert "not writable" in _flat(result.output)


def test_sweep_identity_does_not_depend_on_how_its_path_is_typed(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from floatline.sweep import load_sweep, run_sweep
    from floatline.sweep.runner import tasks_of

    (tmp_path / "s.yml").write_text(
        f"name: spell\nmodel: {TINY}\noverrides:\n  analysis.dynamic.duration: 0.2\n"
        "grid:\n  environment.waves.height: [0.5]\n")
    monkeypatch.chdir(tmp_path)
    spellings = ["s.yml", "./s.yml", str(tmp_path / "s.yml"), f"../{tmp_path.name}/s.yml"]
    shas = {sp: [t.sha256 for t in tasks_of(load_sweep(sp))] for sp in spellings}
    assert len({tuple(v) for v in shas.values()}) == 1, shas
    first = run_sweep("s.yml", scheduler="serial")
    assert first.attrs["cases_run"] == 1
    stamps = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "s" / "cases").glob("*.nc")}
    for sp in spellings[1:]:
        again = run_sweep(sp, scheduler="serial")
        assert again.attrs["cases_run"] == 0 and again.attrs["cases_skipped"] == 1, sp
    assert {p.name: p.stat().st_mtime_ns
            for p in (tmp_path / "s" / "cases").glob("*.nc")} == stamps
