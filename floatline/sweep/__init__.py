"""Sweeps: many variations of one model, run as tasks on dask.distributed.

Public API
----------
- :func:`load_sweep`, :func:`loads_sweep` -- read a sweep file and check every case (as a model
  file) before anything runs; :class:`Sweep`, :class:`Case`, :func:`apply_override`.
- :func:`run_sweep` -- run the cases not done yet (a LocalCluster by default, any scheduler
  address, or ``"serial"``) and return the summary :class:`xarray.Dataset` with a ``case``
  dimension; :func:`run_case` is the task of one case.
- :class:`SweepFile`, :class:`SweepFileError` -- the schema, and what an invalid sweep (or
  case) raises.
- :func:`sweep_command` -- the body of ``floatline sweep`` (:mod:`floatline.sweep.cli`).

The names are imported on first use, so that ``floatline --help`` does not import xarray and
pydantic. The sweep file and the output folder are explained in ``docs/sweep.md``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from floatline.sweep.cases import Case, Sweep, apply_override, load_sweep, loads_sweep
    from floatline.sweep.cli import sweep_command
    from floatline.sweep.runner import run_case, run_sweep
    from floatline.sweep.schema import SweepFile, SweepFileError

_WHERE = {
    "Case": "cases",
    "Sweep": "cases",
    "apply_override": "cases",
    "load_sweep": "cases",
    "loads_sweep": "cases",
    "run_case": "runner",
    "run_sweep": "runner",
    "SweepFile": "schema",
    "SweepFileError": "schema",
    "sweep_command": "cli",
}

__all__ = [
    "Case",
    "Sweep",
    "SweepFile",
    "SweepFileError",
    "apply_override",
    "load_sweep",
    "loads_sweep",
    "run_case",
    "run_sweep",
    "sweep_command",
]


def __getattr__(name: str) -> Any:
    module = _WHERE.get(name)
    if module is None:
        raise AttributeError(f"module 'floatline.sweep' has no attribute {name!r}")
    return getattr(importlib.import_module(f"floatline.sweep.{module}"), name)
