"""The summary of a sweep: every case's statistics and parameters along a ``case`` dimension.

For every numeric time-dependent variable ``v`` of the cases' results the summary holds
``v`` with dimensions ``(case, statistic, *rest)`` -- ``statistic = [min, max, mean, std]``
over the time window of the sweep file's ``statistics`` (see
:func:`floatline.results.statistics`: ``std`` is the population standard deviation) -- and
``v_time_of_min``, ``v_time_of_max`` ``(case, *rest)`` [s]. Cases whose meshes differ are
padded with NaN on the larger dimensions; failed cases are NaN throughout.

Per case: the coordinates named by the varied key paths (``environment.waves.spectrum.hs``,
attribute ``key_path``), ``status`` (``complete`` / ``failed``), ``error``, ``notes`` (the
model build's warnings), ``wall_time`` [s] and ``results_file`` (relative to the summary
file).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from floatline.sweep.cases import Sweep
from floatline.sweep.store import load_dataset

__all__ = ["CASE", "build_summary", "case_extremes", "write_summary"]

CASE = "case"


def _parameter_values(values: list[Any]) -> np.ndarray[Any, Any]:
    """A coordinate array of parameter values: numbers stay numbers, the rest become text."""
    if all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=float if any(isinstance(v, float) for v in values)
                        else np.int64)
    return np.array(["" if v is None else json.dumps(v) if isinstance(v, list | dict)
                     else str(v) for v in values], dtype=str)


def build_summary(sweep: Sweep, tasks: list[Any], records: dict[str, dict[str, Any]]
                  ) -> xr.Dataset:
    """The summary Dataset of ``sweep`` from the case records and statistics files.

    Parameters
    ----------
    sweep : Sweep
    tasks : list of CaseTask
        As :func:`floatline.sweep.runner.tasks_of` gives them (where the files are).
    records : dict
        Case name -> status record.
    """
    names = [c.name for c in sweep.cases]
    parts: list[xr.Dataset] = []
    done: list[str] = []
    for task in tasks:
        rec = records.get(task.name) or {}
        if rec.get("status") != "complete" or not task.stats_path.is_file():
            continue
        stats = load_dataset(task.stats_path)
        stats.attrs = {}
        parts.append(stats)
        done.append(task.name)
    if parts:
        summary = xr.concat(parts, dim=xr.Variable(CASE, done), join="outer",
                            data_vars="all", coords="different", compat="equals",
                            combine_attrs="drop", fill_value=np.nan)
        summary = summary.reindex({CASE: names}, fill_value=np.nan)
    else:
        summary = xr.Dataset(coords={CASE: names})
    summary = summary.assign_coords({CASE: names})
    for key in sweep.keys:
        summary.coords[key] = xr.Variable(
            CASE, _parameter_values([c.parameters[key] for c in sweep.cases]),
            {"key_path": key, "long_name": f"model-file value of {key}"})
    recs = [records.get(n) or {} for n in names]
    summary["status"] = xr.Variable(CASE, np.array([r.get("status", "missing") for r in recs],
                                                   dtype=str))
    summary["error"] = xr.Variable(CASE, np.array([r.get("error", "") for r in recs], dtype=str))
    summary["notes"] = xr.Variable(
        CASE, np.array(["\n".join(r.get("notes") or []) for r in recs], dtype=str),
        {"long_name": "warnings of the case's model and run (e.g. long-wave validity), "
                    "one per line"})
    summary["wall_time"] = xr.Variable(
        CASE, np.array([float(r.get("wall_time", np.nan)) for r in recs]),
        {"units": "s", "long_name": "wall-clock time of the case's run"})
    summary["results_file"] = xr.Variable(
        CASE, np.array([f"cases/{t.results_path.name}" for t in tasks], dtype=str),
        {"long_name": "results file of the case, relative to the summary file"})
    st = sweep.spec.statistics
    summary.attrs.update({
        "title": "floatline sweep summary",
        "sweep_name": sweep.name,
        "sweep_description": sweep.spec.description,
        "sweep_file": sweep.source,
        "model_file": str(sweep.model_path),
        "model_sha256": _sha(sweep.model_path),
        "varied_keys": json.dumps(sweep.keys),
        "fixed_overrides": json.dumps(sweep.fixed, default=str),
        "statistics_time_range": json.dumps(st.time_range),
        "n_cases": len(names),
        "n_complete": sum(r.get("status") == "complete" for r in recs),
        "n_failed": sum(r.get("status") == "failed" for r in recs),
    })
    return summary


def _sha(path: Path) -> str:
    from hashlib import sha256

    return sha256(path.read_bytes()).hexdigest()


def write_summary(summary: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write the summary as netCDF4 (replacing ``path`` atomically)."""
    target = Path(path)
    tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}")
    try:
        summary.to_netcdf(tmp, engine="h5netcdf")
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return target


def case_extremes(summary: xr.Dataset, variable: str) -> tuple[np.ndarray[Any, Any],
                                                               np.ndarray[Any, Any]]:
    """Per case, the smallest minimum and the largest maximum of ``variable`` over all its
    other dimensions (NaN for failed cases)."""
    if variable not in summary.data_vars:
        raise ValueError(f"variable={variable!r} is not in the summary: expected one of "
                         f"{sorted(str(v) for v in summary.data_vars)}")
    var = summary[variable]
    rest = [d for d in var.dims if d not in (CASE, "statistic")]
    lo = var.sel(statistic="min").min(dim=rest, skipna=True)
    hi = var.sel(statistic="max").max(dim=rest, skipna=True)
    return np.asarray(lo.values), np.asarray(hi.values)
