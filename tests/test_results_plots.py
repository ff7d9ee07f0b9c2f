"""Plots: valid PNG files of sane size; clear errors for bad requests (no pixel checks)."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from floatline.results.plots import (
    plot_command,
    plot_envelopes,
    plot_snapshot,
    plot_time_series,
)

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _png_size(path: Path) -> tuple[int, int]:
    """Width and height from the IHDR chunk, which the PNG standard puts first."""
    head = path.read_bytes()[:24]
    assert head[:8] == PNG_SIGNATURE
    assert head[12:16] == b"IHDR"
    return struct.unpack(">II", head[16:24])


def _assert_sane_png(path: Path) -> None:
    width, height = _png_size(path)
    # The figures are 8 in wide at 110 dpi; 300-3000 px catches empty or runaway figures.
    assert 300 <= width <= 3000 and 300 <= height <= 3000, (width, height)
    assert path.stat().st_size > 5_000  # a blank canvas compresses to ~2-3 kB


def _run(n_time: int = 40, n_node: int = 11) -> xr.Dataset:
    t = 0.2 * np.arange(n_time)
    s = np.linspace(0.0, 50.0, n_node)
    x0 = np.stack([s, np.zeros_like(s), np.zeros_like(s)], axis=1)
    heave = 0.5 * np.cos(0.7 * t[:, None] - 0.1 * s[None, :])
    pos = np.broadcast_to(x0, (n_time, n_node, 3)).copy()
    pos[:, :, 2] = heave
    se = 0.5 * (s[1:] + s[:-1])
    tension = 2e3 + 300 * np.sin(0.7 * t[:, None] + 0.05 * se[None, :])
    force = np.random.default_rng(1).normal(size=(n_time, n_node - 1, 5, 3))
    return xr.Dataset(
        {
            "position": (("time", "node", "component"), pos, {"units": "m"}),
            "initial_position": (("node", "component"), x0, {"units": "m"}),
            "effective_tension": (("time", "element"), tension, {"units": "N"}),
            "hydro_force": (("time", "element", "term", "component"), force, {"units": "N"}),
        },
        coords={
            "time": ("time", t, {"units": "s"}),
            "component": ["x", "y", "z"],
            "term": ["froude_krylov", "diffraction", "radiation", "drag", "end_pressure"],
            "arc_length": ("node", s, {"units": "m"}),
        },
    )


def test_time_series_png(tmp_path: Path) -> None:
    ds = _run()
    out = plot_time_series(
        ds, ["position", "effective_tension", "hydro_force"],
        {"node": 5, "element": 3, "component": "z", "term": ["drag", "radiation"]},
        tmp_path / "ts.png",
    )
    _assert_sane_png(out)


def test_envelopes_png_against_arc_length_and_index(tmp_path: Path) -> None:
    ds = _run()
    _assert_sane_png(plot_envelopes(ds, ["position", "effective_tension"], tmp_path / "e.png"))
    _assert_sane_png(
        plot_envelopes(ds, "hydro_force", tmp_path / "f.png",
                       selection={"term": "drag"}, time_range=(1.0, 5.0))
    )


def test_snapshot_png_with_and_without_surface(tmp_path: Path) -> None:
    ds = _run()
    calls = []

    def eta(x: np.ndarray, y: np.ndarray, t: float) -> np.ndarray:
        calls.append((x.shape, t))
        return 0.5 * np.cos(0.7 * t - 0.1 * x)

    _assert_sane_png(plot_snapshot(ds, 3.0, tmp_path / "s1.png"))
    _assert_sane_png(plot_snapshot(ds, 3.05, tmp_path / "s2.png", surface=eta, grid=12))
    # Called once with the 12 x 12 grid flattened, at the nearest output time (3.0 s).
    assert calls == [((144,), pytest.approx(3.0))]


def test_plot_command_writes_the_standard_figures(tmp_path: Path) -> None:
    pytest.importorskip("h5py", reason="h5netcdf needs h5py (pyproject: h5netcdf[h5py])")
    from floatline.results import ResultsWriter

    ds = _run(n_time=15)
    path = tmp_path / "case1.nc"
    with ResultsWriter(
        path,
        coords={"node": 11, "element": 10, "component": ["x", "y", "z"],
                "term": list(ds["term"].values)},
        variables=[("position", ("node", "component"), "m"),
                   ("effective_tension", ("element",), "N"),
                   ("hydro_force", ("element", "term", "component"), "N")],
        static={"initial_position": (("node", "component"), ds["initial_position"].values)},
        aux_coords={"arc_length": ("node", ds["arc_length"].values, {"units": "m"})},
    ) as w:
        for i in range(15):
            w.append(float(ds.time[i]), {k: ds[k].values[i] for k in w.variables})
    paths = plot_command(path)
    assert [p.name for p in paths] == [
        "case1_envelopes.png", "case1_time_series.png", "case1_snapshot.png"
    ]
    for p in paths:
        _assert_sane_png(p)
    only = plot_command(path, tmp_path, kinds=["time_series"], variables=["hydro_force"],
                        selection={"term": "drag"})
    assert [p.name for p in only] == ["case1_time_series.png"]


def test_bad_requests_raise_value_error(tmp_path: Path) -> None:
    ds = _run()
    with pytest.raises(ValueError, match="nothing"):
        plot_time_series(ds, "nothing", None, tmp_path / "x.png")
    with pytest.raises(ValueError, match="lines"):
        plot_time_series(ds, "hydro_force", {"element": 0}, tmp_path / "x.png")
    with pytest.raises(ValueError, match="not a label"):
        plot_time_series(ds, "position", {"component": "w"}, tmp_path / "x.png")
    with pytest.raises(ValueError, match="integer positions"):
        plot_time_series(ds, "position", {"node": 99}, tmp_path / "x.png")
    with pytest.raises(ValueError, match="one elevation per point"):
        plot_snapshot(ds, 1.0, tmp_path / "x.png", surface=lambda x, y, t: 0.0)
    with pytest.raises(ValueError, match="directory"):
        plot_envelopes(ds, "effective_tension", tmp_path / "missing" / "x.png")
    with pytest.raises(ValueError, match="kinds"):
        plot_command(tmp_path / "x.nc", kinds=["movie"])
    assert not (tmp_path / "x.png").exists()
