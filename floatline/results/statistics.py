"""Summary statistics of a run over time."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from floatline.results.writer import TIME

STATISTIC = "statistic"
STATISTICS = ("min", "max", "mean", "std")


Stats = tuple[NDArray[np.float64], ...]


def _stats_finite(data: NDArray[np.float64], times: NDArray[np.float64]) -> Stats:
    """Statistics along axis 0 of NaN-free samples (fewer passes than the NaN path)."""
    imin = data.argmin(axis=0)
    imax = data.argmax(axis=0)
    vmin = np.take_along_axis(data, imin[None], axis=0)[0]
    vmax = np.take_along_axis(data, imax[None], axis=0)[0]
    mean = data.mean(axis=0)
    dev = data - mean
    np.square(dev, out=dev)
    std = np.sqrt(dev.mean(axis=0))
    return vmin, vmax, mean, std, times[imin], times[imax]


def _stats_with_nan(data: NDArray[np.float64], times: NDArray[np.float64]) -> Stats:
    """Statistics along axis 0 skipping NaN samples; all-NaN series give NaN."""
    valid = ~np.isnan(data)
    any_valid = valid.any(axis=0)
    count = valid.sum(axis=0)
    imin = np.argmin(np.where(valid, data, np.inf), axis=0)
    imax = np.argmax(np.where(valid, data, -np.inf), axis=0)
    vmin = np.where(any_valid, np.take_along_axis(data, imin[None], axis=0)[0], np.nan)
    vmax = np.where(any_valid, np.take_along_axis(data, imax[None], axis=0)[0], np.nan)
    filled = np.where(valid, data, 0.0)
    mean = np.where(any_valid, filled.sum(axis=0) / np.maximum(count, 1), np.nan)
    dev = np.where(valid, data - mean, 0.0)
    std = np.where(any_valid, np.sqrt((dev**2).sum(axis=0) / np.maximum(count, 1)), np.nan)
    tmin = np.where(any_valid, times[imin], np.nan)
    tmax = np.where(any_valid, times[imax], np.nan)
    return vmin, vmax, mean, std, tmin, tmax


def statistics(
    ds: xr.Dataset,
    variables: Sequence[str] | None = None,
    *,
    time_range: tuple[float | None, float | None] | None = None,
) -> xr.Dataset:
    """Minimum, maximum, mean and standard deviation over time, with the times of the extremes.

    For every time-dependent numeric variable ``v`` of ``ds`` with dimensions ``(time, *rest)``
    the result holds

    - ``v`` with dimensions ``(statistic, *rest)``, ``statistic = ["min", "max", "mean", "std"]``
      and the units of ``v``; ``std`` is the population standard deviation
      ``sqrt(mean((v - mean(v))^2))`` over the ``N`` samples (divisor ``N``);
    - ``v_time_of_min`` and ``v_time_of_max`` with dimensions ``rest``: the time [s] of the
      first sample that reaches the extreme.

    NaN samples (e.g. of a diverged step) are skipped. Variables are processed one at a time, so
    memory is bounded by the largest variable. A sweep concatenates these datasets along a
    ``case`` dimension.

    Parameters
    ----------
    ds : xarray.Dataset
        A run, e.g. from :func:`floatline.results.open_results`.
    variables : sequence of str, optional
        Variables to summarise (default: every numeric variable with a ``time`` dimension).
    time_range : (float or None, float or None), optional
        Only samples with ``t0 <= time <= t1`` [s] (e.g. to skip the start-up transient);
        ``None`` leaves that end open.
    """
    if TIME not in ds.dims:
        raise ValueError(f"ds has dimensions {tuple(ds.dims)}; expected a 'time' dimension")
    if variables is None:
        names = [
            str(n)
            for n, v in ds.data_vars.items()
            if TIME in v.dims and v.dtype.kind in "iuf"
        ]
    else:
        names = list(variables)
        for n in names:
            if n not in ds.data_vars:
                raise ValueError(f"variables: {n!r} is not a data variable of ds")
            if TIME not in ds[n].dims or ds[n].dtype.kind not in "iuf":
                raise ValueError(
                    f"variables: {n!r} has dims {ds[n].dims} and dtype {ds[n].dtype}; "
                    "expected a numeric variable with a 'time' dimension"
                )
    if time_range is not None:
        t0, t1 = time_range
        if t0 is not None and t1 is not None and not t0 <= t1:
            raise ValueError(f"time_range={time_range!r}: expected t0 <= t1")
        ds = ds.sel({TIME: slice(t0, t1)})
    if ds.sizes[TIME] == 0:
        raise ValueError("statistics: no samples in the selected time range")

    times = np.asarray(ds[TIME].values)
    out = xr.Dataset(coords={STATISTIC: list(STATISTICS)})
    for name in names:
        var = ds[name]
        # A shallow copy reads the values without caching them in ``ds``: memory stays
        # bounded by one variable however many are summarised.
        data = np.asarray(var.variable.copy(deep=False).values, dtype="f8")
        axis = var.dims.index(TIME)
        data = np.moveaxis(data, axis, 0)
        rest = tuple(d for d in var.dims if d != TIME)
        if data.size and not np.isnan(data).any():
            vmin, vmax, mean, std, tmin, tmax = _stats_finite(data, times)
        else:
            vmin, vmax, mean, std, tmin, tmax = _stats_with_nan(data, times)
        attrs = dict(var.attrs)
        coords = {d: var.coords[d] for d in rest if d in var.coords}
        out[name] = xr.DataArray(
            np.stack([vmin, vmax, mean, std]), dims=(STATISTIC, *rest), coords=coords,
            attrs=attrs,
        )
        tunits = ds[TIME].attrs.get("units", "s")
        label = attrs.get("long_name", name)
        out[f"{name}_time_of_min"] = xr.DataArray(
            tmin, dims=rest, coords=coords,
            attrs={"units": tunits, "long_name": f"time of the minimum of {label}"},
        )
        out[f"{name}_time_of_max"] = xr.DataArray(
            tmax, dims=rest, coords=coords,
            attrs={"units": tunits, "long_name": f"time of the maximum of {label}"},
        )
    out.attrs.update({k: v for k, v in ds.attrs.items() if k in ("model_name", "model_sha256")})
    out.attrs["time_start"] = float(times[0])
    out.attrs["time_end"] = float(times[-1])
    out.attrs["n_samples"] = int(times.size)
    return out


def summary_rows(stats: xr.Dataset) -> list[dict[str, object]]:
    """One row per variable of a :func:`statistics` result: the overall extremes and where.

    For a terminal table (``floatline`` CLI) or a report. Each row holds ``variable``,
    ``units``, ``min`` / ``max`` (over time and every other dimension), ``time_of_min`` /
    ``time_of_max`` [s] and ``where_min`` / ``where_max``: the position of the extreme as a
    mapping dimension -> label (coordinate value, or index for dimensions without one).
    All-NaN variables give NaN values and empty positions.
    """
    rows: list[dict[str, object]] = []
    for name, var in stats.data_vars.items():
        if STATISTIC not in var.dims:
            continue
        row: dict[str, object] = {"variable": str(name), "units": var.attrs.get("units", "")}
        for kind, pick in (("min", np.nanargmin), ("max", np.nanargmax)):
            values = np.asarray(var.sel({STATISTIC: kind}).values, dtype="f8")
            times = np.asarray(stats[f"{name}_time_of_{kind}"].values, dtype="f8")
            rest = [str(d) for d in var.dims if d != STATISTIC]
            if np.isnan(values).all():
                row[kind], row[f"time_of_{kind}"], row[f"where_{kind}"] = np.nan, np.nan, {}
                continue
            flat = int(pick(values.ravel())) if values.ndim else 0
            index = np.unravel_index(flat, values.shape) if values.ndim else ()
            where: dict[str, object] = {}
            for dim, i in zip(rest, index, strict=True):
                label = var.coords[dim].values[i] if dim in var.coords else i
                where[dim] = label.item() if isinstance(label, np.generic) else label
            row[kind] = float(values[index]) if values.ndim else float(values)
            row[f"time_of_{kind}"] = float(times[index]) if times.ndim else float(times)
            row[f"where_{kind}"] = where
        rows.append(row)
    return rows
