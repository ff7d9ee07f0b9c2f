"""ResultsWriter / open_results / recover: layout, durability at each flush, bounded memory."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

pytest.importorskip("h5py", reason="h5netcdf needs h5py (pyproject: h5netcdf[h5py])")

from floatline.results import ResultsWriter, VariableSpec, open_results, recover  # noqa: E402

N_NODE = 5
COMPONENTS = ["x", "y", "z"]
TERMS = ["froude_krylov", "diffraction", "radiation", "drag", "end_pressure"]


def _writer(path: Path, **kw: object) -> ResultsWriter:
    x0 = np.stack([np.linspace(0.0, 40.0, N_NODE), np.zeros(N_NODE), np.zeros(N_NODE)], axis=1)
    defaults: dict[str, object] = dict(
        coords={
            "node": np.arange(N_NODE),
            "element": N_NODE - 1,
            "component": COMPONENTS,
            "term": TERMS,
            "end": 2,
        },
        variables=[
            VariableSpec("position", ("node", "component"), "m", "node position"),
            VariableSpec("effective_tension", ("element",), "N", "effective tension"),
            ("hydro_force", ("element", "term", "component"), "N"),
            {"name": "energy", "dims": (), "units": "J", "dtype": "f4"},
        ],
        static={
            "initial_position": (("node", "component"), x0, {"units": "m"}),
            "connectivity": (("element", "end"), np.c_[np.arange(4), np.arange(1, 5)]),
            "section": (("element",), ["pipe", "pipe", "float", "pipe"]),
        },
        aux_coords={"arc_length": (("node",), np.linspace(0.0, 40.0, N_NODE), {"units": "m"})},
        model_name="demo hose",
        model_text="name: demo hose\nnodes: 5\n",
        settings={"dt": 0.05, "solver": {"scheme": "hht", "alpha": -0.05, "line_search": True}},
        flush_interval=None,
    )
    defaults.update(kw)
    return ResultsWriter(path, **defaults)  # type: ignore[arg-type]


def _step(i: int) -> dict[str, np.ndarray]:
    """Deterministic values of step i, so a reader can check every number independently."""
    return {
        "position": np.full((N_NODE, 3), float(i)) + np.arange(3),
        "effective_tension": 1000.0 * i + np.arange(N_NODE - 1),
        "hydro_force": np.full((N_NODE - 1, 5, 3), -float(i)),
        "energy": np.float32(0.5 * i),
    }


def test_finished_file_is_plain_netcdf_with_named_dims_units_and_attrs(tmp_path: Path) -> None:
    path = tmp_path / "run.nc"
    with _writer(path, flush_every=3) as w:
        for i in range(7):
            w.append(0.1 * i, _step(i))
    # A plain xarray open, without floatline: the finished file must be ordinary netCDF4.
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        assert dict(ds.sizes) == {
            "time": 7, "node": 5, "element": 4, "component": 3, "term": 5, "end": 2
        }
        assert ds["position"].dims == ("time", "node", "component")
        assert ds["hydro_force"].dims == ("time", "element", "term", "component")
        assert list(ds["component"].values) == COMPONENTS
        assert list(ds["term"].values) == TERMS
        assert "arc_length" in ds.coords and ds["arc_length"].attrs["units"] == "m"
        assert ds["time"].attrs["units"] == "s"
        assert ds["position"].attrs["units"] == "m"
        assert ds["effective_tension"].attrs["units"] == "N"
        assert ds["effective_tension"].attrs["long_name"] == "effective tension"
        assert ds["energy"].dtype == np.float32
        np.testing.assert_array_equal(ds["time"].values, 0.1 * np.arange(7))
        for i in range(7):
            for name, expected in _step(i).items():
                np.testing.assert_array_equal(ds[name].isel(time=i).values, expected)
        assert list(ds["section"].values) == ["pipe", "pipe", "float", "pipe"]
        np.testing.assert_array_equal(ds["connectivity"].values[:, 1], np.arange(1, 5))
        assert int(ds["steps_written"].values) == 7
        text = "name: demo hose\nnodes: 5\n"
        assert ds.attrs["model_text"] == text
        assert ds.attrs["model_sha256"] == hashlib.sha256(text.encode()).hexdigest()
        assert json.loads(ds.attrs["settings_json"])["solver"]["alpha"] == -0.05
        assert ds.attrs["setting.solver.scheme"] == "hht"
        assert ds.attrs["model_name"] == "demo hose"
    with open_results(path) as ds:
        assert ds.attrs["file_state"] == "complete"
        assert ds.attrs["steps_written"] == 7
        assert "steps_written" not in ds.variables


def test_flush_policy_every_n_steps_and_full_buffer(tmp_path: Path) -> None:
    with _writer(tmp_path / "a.nc", flush_every=3) as w:
        counts = []
        for i in range(7):
            w.append(float(i), _step(i))
            counts.append(w.n_written)
        assert counts == [0, 0, 3, 3, 3, 6, 6]
        assert w.n_steps == 7
    # A buffer of 2 steps' worth of bytes forces a flush every 2 steps.
    step_bytes = 8 * (15 + 4 + 60) + 4 + 8
    with _writer(tmp_path / "b.nc", buffer_bytes=2 * step_bytes + 1) as w:
        for i in range(5):
            w.append(float(i), _step(i))
        assert w.n_written == 4


def test_flush_interval_flushes_on_wall_time(tmp_path: Path) -> None:
    with _writer(tmp_path / "c.nc", flush_interval=0.02) as w:
        w.append(0.0, _step(0))
        time.sleep(0.03)  # longer than the interval, so the next append flushes
        w.append(1.0, _step(1))
        assert w.n_written == 2


_READER = r"""
import sys
import numpy as np
from floatline.results import open_results
for line in sys.stdin:
    with open_results(line.strip()) as ds:
        n = ds.sizes["time"]
        ok = bool(np.array_equal(ds["effective_tension"].values[:, 0], 1000.0 * np.arange(n)))
        print(n, ds.attrs["file_state"], ok, flush=True)
"""


def test_another_process_reads_every_flushed_step_while_the_run_goes_on(tmp_path: Path) -> None:
    path = tmp_path / "live.nc"
    reader = subprocess.Popen(
        [sys.executable, "-c", _READER], stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    assert reader.stdin is not None and reader.stdout is not None
    try:
        with _writer(path, flush_every=1) as w:
            for i in range(3):
                w.append(float(i), _step(i))
                reader.stdin.write(f"{path}\n")
                reader.stdin.flush()
                answer = reader.stdout.readline().split()
                assert answer == [str(i + 1), "open_or_interrupted", "True"]
        reader.stdin.write(f"{path}\n")
        reader.stdin.flush()
        assert reader.stdout.readline().split() == ["3", "complete", "True"]
    finally:
        reader.stdin.close()
        reader.wait(timeout=30)
        reader.stdout.close()


def test_memory_does_not_grow_with_the_number_of_steps(tmp_path: Path) -> None:
    values = _step(1)
    with _writer(tmp_path / "m.nc", flush_every=10) as w:
        for i in range(50):
            w.append(float(i), values)
        tracemalloc.start()
        base, _ = tracemalloc.get_traced_memory()
        for i in range(50, 1050):
            w.append(float(i), values)
        now, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    # 1000 steps hold ~0.7 MB of data; kept in memory they would show up here. 64 kB allows
    # for interpreter noise (small objects, freelists) and nothing that scales with steps.
    assert now - base < 64 * 1024
    assert peak - base < 64 * 1024


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda v: v.pop("energy"), "missing variables"),
        (lambda v: v.update(extra=1.0), "undeclared"),
        (lambda v: v.update(position=np.zeros((4, 3))), "shape"),
    ],
)
def test_append_rejects_bad_values(tmp_path: Path, change, match: str) -> None:  # type: ignore[no-untyped-def]
    with _writer(tmp_path / "v.nc") as w:
        values = _step(0)
        change(values)
        with pytest.raises(ValueError, match=match):
            w.append(0.0, values)


def test_append_rejects_non_increasing_time_and_writes_after_close(tmp_path: Path) -> None:
    w = _writer(tmp_path / "t.nc")
    w.append(1.0, _step(0))
    with pytest.raises(ValueError, match="t=1.0"):
        w.append(1.0, _step(1))
    with pytest.raises(ValueError, match="t=nan"):
        w.append(float("nan"), _step(1))
    w.close()
    w.close()  # idempotent
    with pytest.raises(ValueError, match="closed"):
        w.append(2.0, _step(1))


@pytest.mark.parametrize(
    ("kw", "match"),
    [
        ({"coords": {"time": 3}}, "reserved"),
        ({"variables": [("a", ("nowhere",), "m")]}, "nowhere"),
        ({"variables": [("node", (), "m")]}, "used twice"),
        ({"variables": [("s", (), "1", "", "U8")]}, "dtype"),
        ({"static": {"x": (("node",), np.zeros(3))}}, "shape"),
        ({"flush_every": 0}, "flush_every"),
        ({"flush_interval": -1.0}, "flush_interval"),
        ({"variables": []}, "at least one"),
    ],
)
def test_constructor_rejects_bad_layout(tmp_path: Path, kw: dict, match: str) -> None:  # type: ignore[type-arg]
    with pytest.raises(ValueError, match=match):
        _writer(tmp_path / "bad.nc", **kw)
    assert not (tmp_path / "bad.nc").exists()


def test_existing_file_needs_overwrite(tmp_path: Path) -> None:
    path = tmp_path / "o.nc"
    _writer(path).close()
    with pytest.raises(FileExistsError):
        _writer(path)
    with _writer(path, overwrite=True) as w:
        w.append(0.0, _step(4))
    with open_results(path) as ds:
        assert ds.sizes["time"] == 1
    # No temporary file is left beside the results.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o.nc"]


def test_recover_writes_a_plain_trimmed_copy(tmp_path: Path) -> None:
    path = tmp_path / "r.nc"
    with _writer(path, flush_every=2) as w:
        for i in range(4):
            w.append(float(i), _step(i))
    out = recover(path, tmp_path / "r2.nc")
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds.sizes["time"] == 4
        assert "steps_written" not in ds.variables
        np.testing.assert_array_equal(ds["hydro_force"].values[:, 0, 0, 0], -np.arange(4.0))
        assert ds["position"].attrs["units"] == "m"
    with open_results(out) as ds:  # a plain file opens (and closes) through it too
        assert ds.sizes["time"] == 4


def test_open_results_in_the_writers_own_process_sees_the_flushed_steps(tmp_path: Path) -> None:
    path = tmp_path / "same.nc"
    with _writer(path, flush_every=2) as w:
        for i in range(3):
            w.append(float(i), _step(i))
        with open_results(path) as ds:
            assert ds.attrs["file_state"] == "open_or_interrupted"
            assert ds.sizes["time"] == 2  # the third step is still in the buffer
            np.testing.assert_array_equal(ds["energy"].values, [0.0, 0.5])


def test_stale_set_up_temporaries_of_dead_writers_are_removed(tmp_path: Path) -> None:
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    stale = tmp_path / f".s.nc.partial-{int(dead.stdout)}"
    stale.write_bytes(b"half a file")
    _writer(tmp_path / "s.nc").close()
    assert not stale.exists()


def test_fsync_option_writes_the_same_file(tmp_path: Path) -> None:
    with _writer(tmp_path / "f.nc", flush_every=1, fsync=True) as w:
        for i in range(2):
            w.append(float(i), _step(i))
    with open_results(tmp_path / "f.nc") as ds:
        np.testing.assert_array_equal(ds["energy"].values, [0.0, 0.5])



def test_recover_command_reports_the_steps_and_refuses_what_is_not_there(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from floatline.cli import app

    path = tmp_path / "r.nc"
    with _writer(path, flush_every=1) as w:
        for i in range(3):
            w.append(0.5 * i, _step(i))
    runner = CliRunner()
    result = runner.invoke(app, ["recover", str(path), "-o", str(tmp_path / "plain.nc")])
    assert result.exit_code == 0, result.output
    assert "3 complete output steps, up to t = 1 s" in " ".join(result.output.split())
    with xr.open_dataset(tmp_path / "plain.nc", engine="h5netcdf") as ds:
        assert ds.sizes["time"] == 3
    missing = runner.invoke(app, ["recover", str(tmp_path / "nope.nc")])
    assert missing.exit_code == 2
    (tmp_path / "junk.nc").write_text("not a results file")
    junk = runner.invoke(app, ["recover", str(tmp_path / "junk.nc")])
    assert junk.exit_code == 2
    assert "not a readable results file" in junk.output


_HOLDER = r"""
import sys, time
import h5py
h5 = h5py.File(sys.argv[1], "r")  # a plain reader: HDF5 locks the file against writers
print("open", flush=True)
time.sleep(float(sys.argv[2]))
h5.close()
"""


def test_attributes_after_the_run_wait_for_a_reader_holding_the_file(tmp_path: Path) -> None:
    """A process that has the finished file open (a plot, a script) when the run adds its
    quality attributes makes HDF5 refuse the reopening for writing ("unable to lock file");
    the run waits for it instead of stopping on an internal error, and names the file if it
    waits too long."""
    from floatline.results import writer as writer_module

    path = tmp_path / "held.nc"
    with _writer(path) as w:
        w.append(0.0, _step(0))
    holder = subprocess.Popen([sys.executable, "-c", _HOLDER, str(path), "1.0"],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "open"
        t0 = time.monotonic()
        writer_module.update_attributes(path, {"quality_halvings": 0})
        assert time.monotonic() - t0 > 0.2  # it did wait for the reader
    finally:
        holder.wait(timeout=30)
        holder.stdout.close()
    with open_results(path) as ds:
        assert int(ds.attrs["quality_halvings"]) == 0
    holder = subprocess.Popen([sys.executable, "-c", _HOLDER, str(path), "3.0"],
                              stdout=subprocess.PIPE, text=True)
    try:
        assert holder.stdout is not None and holder.stdout.readline().strip() == "open"
        with pytest.raises(OSError, match="held open by another process"):
            writer_module._reopened(lambda: __import__("h5py").File(path, "r+"), path, wait=0.3)
    finally:
        holder.wait(timeout=30)
        holder.stdout.close()
