"""Crash safety: SIGKILL a writing process at random moments; every flushed step must survive.

The child process writes deterministic values (every number of step i is a known function
of i), prints the count of steps that ``flush`` has made durable, and is killed with SIGKILL
at a random moment. The file must then open, hold at least the printed count, and every step
it holds must equal what the child wrote (no garbage, no padding).
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

pytest.importorskip("h5py", reason="h5netcdf needs h5py (pyproject: h5netcdf[h5py])")

from floatline.results import open_results, recover  # noqa: E402

pytestmark = pytest.mark.skipif(sys.platform == "win32", reason="SIGKILL is POSIX")

N_NODE = 31

CHILD = r"""
import sys
import numpy as np
from floatline.results.writer import ResultsWriter

path, flush_every = sys.argv[1], int(sys.argv[2])
n = int(sys.argv[3])
w = ResultsWriter(
    path,
    coords={"node": n, "element": n - 1, "component": ["x", "y", "z"], "term": 5},
    variables=[
        ("position", ("node", "component"), "m"),
        ("effective_tension", ("element",), "N"),
        ("hydro_force", ("element", "term", "component"), "N"),
        ("energy", (), "J"),
    ],
    static={"initial_position": (("node", "component"), np.zeros((n, 3)), {"units": "m"})},
    flush_every=flush_every,
    flush_interval=None,
    overwrite=True,
)
print("ready", flush=True)
i = 0
while True:
    w.append(0.25 * i, {
        "position": np.full((n, 3), float(i)) + np.arange(3),
        "effective_tension": np.full(n - 1, i + 0.5),
        "hydro_force": np.full((n - 1, 5, 3), -float(i)),
        "energy": float(i) ** 2,
    })
    i += 1
    if w.n_written == i:  # everything appended so far is durable
        print(i, flush=True)
"""


def _check_integrity(path: Path, confirmed: int) -> int:
    """Open the file and check every step against the child's formula; return the count."""
    with open_results(path) as ds:
        n = ds.sizes["time"]
        i = np.arange(n, dtype="f8")
        assert n >= confirmed, f"{confirmed} steps were flushed but the file holds {n}"
        np.testing.assert_array_equal(ds["time"].values, 0.25 * i)
        np.testing.assert_array_equal(
            ds["position"].values, i[:, None, None] + np.arange(3.0)[None, None, :]
            + np.zeros((n, N_NODE, 3))
        )
        np.testing.assert_array_equal(
            ds["effective_tension"].values, np.broadcast_to(i[:, None] + 0.5, (n, N_NODE - 1))
        )
        np.testing.assert_array_equal(
            ds["hydro_force"].values, np.broadcast_to(-i[:, None, None, None],
                                                      (n, N_NODE - 1, 5, 3))
        )
        np.testing.assert_array_equal(ds["energy"].values, i**2)
        assert ds["position"].attrs["units"] == "m"
    return n


def _run_and_kill(script: Path, path: Path, flush_every: int, delay: float | None) -> int:
    """Start the child, kill it ``delay`` s after it is ready (None: during start-up)."""
    child = subprocess.Popen(
        [sys.executable, str(script), str(path), str(flush_every), str(N_NODE)],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert child.stdout is not None
    try:
        if delay is None:
            time.sleep(0.3)  # inside the imports or the file set-up
        else:
            assert child.stdout.readline().strip() == "ready"
            time.sleep(delay)
    finally:
        os.kill(child.pid, signal.SIGKILL)
        child.wait(timeout=30)
    printed = [int(tok) for tok in child.stdout.read().split() if tok.isdigit()]
    child.stdout.close()
    return max(printed, default=0)


def test_sigkill_at_random_moments_keeps_every_flushed_step(tmp_path: Path) -> None:
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    rng = random.Random(20261212)  # fixed seed: reproducible kill moments
    # Three kills while writing (flushes of 1 and of 3 steps) and one during start-up; each
    # child start costs ~1 s of imports, so more kills would slow the suite, not add much.
    plans = [(1, rng.uniform(0.05, 0.6)) for _ in range(2)] + [(3, rng.uniform(0.05, 0.6))]
    plans.append((1, None))
    held = []
    for k, (flush_every, delay) in enumerate(plans):
        path = tmp_path / f"run{k}.nc"
        confirmed = _run_and_kill(script, path, flush_every, delay)
        if not path.exists():
            # Only possible for a kill before the file was complete: it is built under a
            # hidden temporary name and renamed when it holds a valid, empty run.
            assert delay is None and confirmed == 0
            held.append(-1)
            continue
        held.append(_check_integrity(path, confirmed))
    assert max(held) > 0, f"no kill happened while steps were being written: {held}"

    # A killed file is refused by a plain HDF5 open (SWMR flag) but recover() makes it plain.
    k = int(np.argmax(held))
    fixed = recover(tmp_path / f"run{k}.nc", tmp_path / "fixed.nc")
    with xr.open_dataset(fixed, engine="h5netcdf") as ds:
        assert ds.sizes["time"] == held[k]
        np.testing.assert_array_equal(ds["energy"].values, np.arange(held[k], dtype="f8") ** 2)


TORN = r"""
import os, signal, sys
import numpy as np
from floatline.results.writer import ResultsWriter

w = ResultsWriter(sys.argv[1], coords={"element": 4},
                  variables=[("a", ("element",), "N"), ("b", ("element",), "m")],
                  flush_every=1, flush_interval=None)
for i in range(3):
    w.append(float(i), {"a": np.full(4, i + 1.0), "b": np.full(4, -i - 1.0)})
# The state of a kill in the middle of a flush: "a" already extended by two rows of new data,
# "b" and time not yet, steps_written still 3.
w._write_rows(w._dsets["a"], 3, np.full((2, 4), 99.0))
w._h5.flush()
os.kill(os.getpid(), signal.SIGKILL)
"""


def test_a_flush_torn_between_variables_is_trimmed(tmp_path: Path) -> None:
    script = tmp_path / "torn.py"
    script.write_text(TORN)
    path = tmp_path / "torn.nc"
    done = subprocess.run([sys.executable, str(script), str(path)], timeout=60)
    assert done.returncode == -signal.SIGKILL
    with open_results(path) as ds:
        assert ds.attrs["file_state"] == "open_or_interrupted"
        assert ds.sizes["time"] == 3
        np.testing.assert_array_equal(ds["time"].values, [0.0, 1.0, 2.0])
        np.testing.assert_array_equal(ds["a"].values[:, 0], [1.0, 2.0, 3.0])
        np.testing.assert_array_equal(ds["b"].values[:, 0], [-1.0, -2.0, -3.0])
    # Repaired in place: a plain netCDF4 file with the three complete steps only.
    assert recover(path) == path
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert ds.sizes["time"] == 3
        np.testing.assert_array_equal(ds["a"].values[:, 0], [1.0, 2.0, 3.0])
        assert ds.attrs["recovered_steps"] == 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["torn.nc", "torn.py"]
