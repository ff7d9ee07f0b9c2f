"""PNG figures of a run: time series, envelopes along the line, 3D snapshots.

Every function draws on its own :class:`matplotlib.figure.Figure` with the Agg canvas (no
pyplot state, no display needed, safe in worker processes) and returns the written path.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from numpy.typing import NDArray

from floatline.results.writer import TIME

#: Dimensions along the structure, in order of preference for an envelope's abscissa.
ALONG_DIMS = ("node", "element", "sub_element")
#: At most this many lines (or bands) in one panel.
MAX_LINES = 12

Surface = Callable[[NDArray[np.float64], NDArray[np.float64], float], Any]


def _names(variables: str | Sequence[str], ds: xr.Dataset) -> list[str]:
    names = [variables] if isinstance(variables, str) else list(variables)
    if not names:
        raise ValueError("variables: expected at least one variable name")
    for n in names:
        if n not in ds.data_vars:
            raise ValueError(f"variables: {n!r} is not a data variable; have {list(ds.data_vars)}")
        if TIME not in ds[n].dims:
            raise ValueError(f"variables: {n!r} has dims {ds[n].dims}; expected a 'time' dimension")
    return names


def _select(da: xr.DataArray, selection: Mapping[str, Any] | None) -> xr.DataArray:
    """Label-based selection on indexed dimensions, positional on the others."""
    for dim, value in (selection or {}).items():
        if dim not in da.dims:
            continue
        if dim in da.indexes:
            try:
                da = da.sel({dim: value})
            except KeyError as exc:
                raise ValueError(
                    f"selection[{dim!r}]={value!r} is not a label of {dim!r}: "
                    f"{da.indexes[dim].tolist()[:10]}"
                ) from exc
        else:
            size = da.sizes[dim]
            idx = np.atleast_1d(np.asarray(value))
            if idx.dtype.kind not in "iu" or (idx < -size).any() or (idx >= size).any():
                raise ValueError(
                    f"selection[{dim!r}]={value!r}: expected integer positions in [0, {size})"
                )
            da = da.isel({dim: value})
    return da


def _combos(da: xr.DataArray, keep: Sequence[str]) -> list[dict[str, int]]:
    rest = [str(d) for d in da.dims if d not in keep]
    ranges = [range(da.sizes[d]) for d in rest]
    return [dict(zip(rest, c, strict=True)) for c in itertools.product(*ranges)]


def _label(da: xr.DataArray, combo: Mapping[str, int]) -> str:
    parts = []
    for dim, i in combo.items():
        if dim in da.coords:
            parts.append(f"{dim}={da.coords[dim].values[i]}")
        else:
            parts.append(f"{dim}={i}")
    return ", ".join(parts)


def _selection_title(
    full: xr.DataArray, da: xr.DataArray, selection: Mapping[str, Any] | None
) -> str:
    """Describe the selected points: the selection itself and scalar coordinates it left."""
    parts = [f"{k}={v}" for k, v in (selection or {}).items() if k in full.dims]
    for name, coord in da.coords.items():
        if coord.ndim == 0 and name != TIME and name not in (selection or {}):
            value = coord.values.item()
            parts.append(f"{name}={value:.6g}" if isinstance(value, float) else f"{name}={value}")
    return ", ".join(parts)


def _ylabel(da: xr.DataArray, name: str) -> str:
    units = da.attrs.get("units")
    return f"{name} [{units}]" if units else name


def _save(fig: Figure, path: str | os.PathLike[str], dpi: int) -> Path:
    out = Path(path)
    if not out.parent.is_dir():
        raise ValueError(f"path={str(path)!r}: directory {out.parent} does not exist")
    FigureCanvasAgg(fig)
    fig.savefig(out, dpi=dpi, format="png")
    return out


def plot_time_series(
    ds: xr.Dataset,
    variables: str | Sequence[str],
    selection: Mapping[str, Any] | None,
    path: str | os.PathLike[str],
    *,
    dpi: int = 110,
) -> Path:
    """Plot variables against time, one panel per variable.

    Parameters
    ----------
    ds : xarray.Dataset
        A run.
    variables : str or sequence of str
        Time-dependent variables to plot.
    selection : mapping, optional
        Points to plot, e.g. ``{"node": 50, "component": "z"}``: labels on dimensions that have
        a coordinate index, integer positions on the others; a list selects several. Every
        combination of the dimensions left over is drawn as its own line (at most 12).
    path : str or Path
        The PNG to write.
    """
    names = _names(variables, ds)
    fig = Figure(figsize=(8.0, 1.0 + 2.2 * len(names)), layout="constrained")
    axes = fig.subplots(len(names), 1, sharex=True, squeeze=False)[:, 0]
    for ax, name in zip(axes, names, strict=True):
        da = _select(ds[name], selection)
        combos = _combos(da, (TIME,))
        if len(combos) > MAX_LINES:
            raise ValueError(
                f"variable {name!r}: {len(combos)} lines over dims "
                f"{[d for d in da.dims if d != TIME]}; select points with `selection` "
                f"(at most {MAX_LINES} lines)"
            )
        t = np.asarray(da[TIME].values)
        for combo in combos:
            y = np.asarray(da.isel(combo).values) if combo else np.asarray(da.values)
            ax.plot(t, y, lw=1.0, label=_label(da, combo) or None)
        ax.set_ylabel(_ylabel(da, name))
        ax.grid(True, lw=0.3)
        if len(combos) > 1 or (combos and combos[0]):
            ax.legend(fontsize=7, loc="best")
        title = _selection_title(ds[name], da, selection)
        if title:
            ax.set_title(title, fontsize=8)
    axes[-1].set_xlabel(_ylabel(ds[TIME], TIME))
    return _save(fig, path, dpi)


def _along(da: xr.DataArray, ds: xr.Dataset) -> tuple[str, NDArray[Any], str]:
    """The dimension along the structure and its abscissa (arc length if available)."""
    dims = [d for d in ALONG_DIMS if d in da.dims]
    if not dims:
        others = [str(d) for d in da.dims if d != TIME]
        if len(others) != 1:
            raise ValueError(
                f"variable {da.name!r} has dims {da.dims}: expected one of {ALONG_DIMS} "
                "for an envelope"
            )
        dims = others
    dim = dims[0]
    for cname, coord in ds.coords.items():
        if "arc_length" in str(cname) and coord.dims == (dim,):
            units = coord.attrs.get("units", "m")
            return dim, np.asarray(coord.values), f"{cname} [{units}]"
    if dim in ds.indexes and ds.indexes[dim].dtype.kind in "iuf":
        return dim, np.asarray(ds.indexes[dim].values), f"{dim}"
    return dim, np.arange(da.sizes[dim]), f"{dim} index"


def plot_envelopes(
    ds: xr.Dataset,
    variables: str | Sequence[str],
    path: str | os.PathLike[str],
    *,
    selection: Mapping[str, Any] | None = None,
    time_range: tuple[float | None, float | None] | None = None,
    dpi: int = 110,
) -> Path:
    """Plot the minimum, maximum and mean over time along the line, one panel per variable.

    The abscissa is an ``arc_length``-named coordinate on the variable's ``node`` /
    ``element`` / ``sub_element`` dimension if the dataset has one, else that dimension's
    coordinate values or index. Dimensions left over after ``selection`` (e.g. ``component``)
    give one band each (at most 12).

    Parameters
    ----------
    ds : xarray.Dataset
        A run.
    variables : str or sequence of str
        Time-dependent variables along the structure.
    path : str or Path
        The PNG to write.
    selection : mapping, optional
        As in :func:`plot_time_series`.
    time_range : (float or None, float or None), optional
        Only samples with ``t0 <= time <= t1`` [s]; ``None`` leaves that end open.
    """
    names = _names(variables, ds)
    if time_range is not None:
        ds = ds.sel({TIME: slice(*time_range)})
    if ds.sizes[TIME] == 0:
        raise ValueError("plot_envelopes: no samples in the selected time range")
    fig = Figure(figsize=(8.0, 1.0 + 2.4 * len(names)), layout="constrained")
    axes = fig.subplots(len(names), 1, squeeze=False)[:, 0]
    for ax, name in zip(axes, names, strict=True):
        da = _select(ds[name], selection)
        dim, x, xlabel = _along(da, ds)
        combos = _combos(da, (TIME, dim))
        if len(combos) > MAX_LINES:
            raise ValueError(
                f"variable {name!r}: {len(combos)} bands; select with `selection` "
                f"(at most {MAX_LINES})"
            )
        for k, combo in enumerate(combos):
            sub = da.isel(combo) if combo else da
            vals = np.moveaxis(np.asarray(sub.transpose(TIME, dim).values, dtype="f8"), 0, -1)
            color = f"C{k % 10}"
            lo, hi, mean = np.nanmin(vals, -1), np.nanmax(vals, -1), np.nanmean(vals, -1)
            ax.fill_between(x, lo, hi, color=color, alpha=0.25, lw=0)
            label = _label(da, combo)
            ax.plot(x, mean, color=color, lw=1.2, label=f"mean {label}".strip())
            ax.plot(x, lo, color=color, lw=0.6, ls="--")
            ax.plot(x, hi, color=color, lw=0.6, ls="--")
        ax.set_ylabel(_ylabel(da, name))
        ax.set_xlabel(xlabel)
        ax.grid(True, lw=0.3)
        ax.legend(fontsize=7, loc="best", title="band: min-max", title_fontsize=7)
    t = ds[TIME].values
    fig.suptitle(f"envelopes over t = {t[0]:.6g} ... {t[-1]:.6g} s", fontsize=9)
    return _save(fig, path, dpi)


def plot_snapshot(
    ds: xr.Dataset,
    time: float,
    path: str | os.PathLike[str],
    surface: Surface | None = None,
    *,
    variable: str = "position",
    grid: int = 40,
    dpi: int = 110,
) -> Path:
    """Draw the structure at one time in 3D, optionally with the wave surface.

    Parameters
    ----------
    ds : xarray.Dataset
        A run with ``variable`` of dims ``(time, node, component)``, ``component`` = x, y, z.
        If ``initial_position`` ``(node, component)`` is present it is drawn dashed.
    time : float
        The time [s]; the nearest output step is drawn.
    path : str or Path
        The PNG to write.
    surface : callable, optional
        Wave elevation ``eta(x, y, t)`` [m]: called with 1-D arrays ``x``, ``y`` [m] of the
        grid points and the time [s], returns the elevations of those points (any shape with
        the same number of values), e.g. ``sea.elevation``. Drawn on a ``grid`` x ``grid``
        mesh over the structure's plan extent.
    variable : str
        Name of the node-position variable.
    grid : int
        Points per side of the surface mesh.
    """
    if variable not in ds.data_vars:
        raise ValueError(f"variable={variable!r} is not a data variable of ds")
    da = ds[variable]
    if da.dims[0] != TIME or len(da.dims) != 3 or da.shape[2] != 3:
        raise ValueError(
            f"{variable!r} has dims {da.dims} and shape {da.shape}; expected (time, node, 3)"
        )
    if not np.isfinite(time):
        raise ValueError(f"time={time!r}: expected a finite time")
    if grid < 2:
        raise ValueError(f"grid={grid!r}: expected >= 2")
    snap = da.sel({TIME: time}, method="nearest")
    t_snap = float(snap[TIME].values)
    xyz = np.asarray(snap.values, dtype="f8")

    fig = Figure(figsize=(8.0, 6.0), layout="constrained")
    ax: Any = fig.add_subplot(projection="3d")
    pts = [xyz]
    if "initial_position" in ds.variables and ds["initial_position"].shape == xyz.shape:
        x0 = np.asarray(ds["initial_position"].values, dtype="f8")
        ax.plot(x0[:, 0], x0[:, 1], x0[:, 2], color="0.6", ls="--", lw=1.0, label="initial")
        pts.append(x0)
    ax.plot(xyz[:, 0], xyz[:, 1], xyz[:, 2], color="C3", lw=2.0, marker="o", ms=2.5,
            label=f"t = {t_snap:.6g} s")
    allp = np.concatenate(pts)
    lo, hi = np.nanmin(allp, axis=0), np.nanmax(allp, axis=0)
    span = max(float(np.max(hi[:2] - lo[:2])), 1e-9)
    if surface is not None:
        pad = 0.1 * span
        gx = np.linspace(lo[0] - pad, hi[0] + pad, grid)
        gy = np.linspace(lo[1] - pad, hi[1] + pad, grid)
        xx, yy = np.meshgrid(gx, gy)
        eta = np.asarray(surface(xx.ravel(), yy.ravel(), t_snap), dtype="f8")
        if eta.size != xx.size:
            raise ValueError(
                f"surface returned {eta.size} values for {xx.size} grid points; expected one "
                "elevation per point"
            )
        eta = eta.reshape(xx.shape)
        ax.plot_surface(xx, yy, eta, cmap="Blues_r", alpha=0.45, lw=0, antialiased=True)
        lo[2] = min(lo[2], float(np.nanmin(eta)))
        hi[2] = max(hi[2], float(np.nanmax(eta)))
    # Plan dimensions to scale; the vertical is exaggerated so that motions stay visible.
    pad = 0.1 * span
    ax.set_xlim(lo[0] - pad, hi[0] + pad)
    ax.set_ylim(lo[1] - pad, hi[1] + pad)
    dx, dy = hi[0] - lo[0] + 2 * pad, hi[1] - lo[1] + 2 * pad
    ax.set_box_aspect((1.0, float(np.clip(dy / dx, 0.15, 1.0)), 0.4))
    ax.yaxis.set_major_locator(MaxNLocator(4))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(f"{variable} at t = {t_snap:.6g} s (vertical scale exaggerated)", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    return _save(fig, path, dpi)


def _default_selection(da: xr.DataArray) -> dict[str, int]:
    """Middle of every dimension along the structure."""
    return {d: da.sizes[d] // 2 for d in ALONG_DIMS if d in da.dims}


def plot_command(
    path: str | os.PathLike[str],
    out_dir: str | os.PathLike[str] | None = None,
    *,
    kinds: Sequence[str] = ("envelopes", "time_series", "snapshot"),
    variables: Sequence[str] | None = None,
    selection: Mapping[str, Any] | None = None,
    time: float | None = None,
    time_range: tuple[float | None, float | None] | None = None,
    surface: Surface | None = None,
) -> list[Path]:
    """Make the standard figures of a results file (entry point for ``floatline plot``).

    Writes ``<stem>_envelopes.png``, ``<stem>_time_series.png`` and ``<stem>_snapshot.png``
    (those of ``kinds``) into ``out_dir`` (default: beside the file) and returns their paths.

    Parameters
    ----------
    path : str or Path
        A results file (finished or interrupted).
    out_dir : str or Path, optional
        Directory of the PNGs.
    kinds : sequence of str
        Any of ``"envelopes"``, ``"time_series"``, ``"snapshot"``.
    variables : sequence of str, optional
        Variables for the envelope and time-series figures. Default: every time-dependent
        variable that fits in a panel (at most 12 lines after ``selection``); variables with
        no dimension along the structure are left out of the envelopes.
    selection : mapping, optional
        As in :func:`plot_time_series`. For time series, dimensions along the structure
        that it does not mention default to their middle index.
    time : float, optional
        Time of the snapshot [s] (default: the last step).
    time_range : (float or None, float or None), optional
        Time window of the envelopes [s]; ``None`` leaves that end open.
    surface : callable, optional
        Wave elevation for the snapshot, as in :func:`plot_snapshot`.
    """
    from floatline.results.reader import open_results

    known = {"envelopes", "time_series", "snapshot"}
    bad = [k for k in kinds if k not in known]
    if bad:
        raise ValueError(f"kinds: unknown {bad}; expected some of {sorted(known)}")
    src = Path(path)
    out = Path(out_dir) if out_dir is not None else src.parent
    if not out.is_dir():
        raise ValueError(f"out_dir={str(out)!r} is not a directory")
    written: list[Path] = []
    with open_results(src) as ds:
        if ds.sizes.get(TIME, 0) == 0:
            raise ValueError(f"{src}: the file holds no output step")
        if (
            "position" in ds.data_vars
            and "initial_position" in ds.data_vars
            and "displacement" not in ds.data_vars
            and ds["initial_position"].dims == ds["position"].dims[1:]
        ):
            # Positions are dominated by the layout; their change is what a reader looks for.
            ds["displacement"] = ds["position"] - ds["initial_position"]
            ds["displacement"].attrs = {
                "units": ds["position"].attrs.get("units", "m"),
                "long_name": "position - initial_position",
            }
        candidates = list(variables) if variables else [
            str(n)
            for n, v in ds.data_vars.items()
            if TIME in v.dims and v.dtype.kind in "iuf" and n != "position"
        ]

        def lines(name: str, keep: tuple[str, ...], sel: Mapping[str, Any]) -> int:
            da = _select(ds[name], sel)
            return len(_combos(da, keep))

        if "envelopes" in kinds:
            env = []
            for n in candidates:
                dims = [d for d in ALONG_DIMS if d in ds[n].dims]
                if dims and lines(n, (TIME, dims[0]), selection or {}) <= MAX_LINES:
                    env.append(n)
            if env:
                written.append(
                    plot_envelopes(ds, env, out / f"{src.stem}_envelopes.png",
                                   selection=selection, time_range=time_range)
                )
        if "time_series" in kinds:
            ts = []
            merged: dict[str, Any] = {}
            for n in candidates:
                sel = {**_default_selection(ds[n]), **(selection or {})}
                if lines(n, (TIME,), sel) <= MAX_LINES:
                    ts.append(n)
                    merged.update({k: v for k, v in sel.items() if k not in merged})
            if ts:
                written.append(
                    plot_time_series(ds, ts, merged, out / f"{src.stem}_time_series.png")
                )
        if "snapshot" in kinds and "position" in ds.data_vars:
            t = float(ds[TIME].values[-1]) if time is None else float(time)
            written.append(plot_snapshot(ds, t, out / f"{src.stem}_snapshot.png", surface))
    return written
