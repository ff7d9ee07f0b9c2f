"""Sweeps: many variations of one model, run as tasks on dask.distributed.

Public API
----------
- :func:`load_sweep`, :func:`loads_sweep` -- read a sweep file and check every case (as a model
  file) before anything runs; :class:`Sweep`, :class:`Case`.
- :func:`run_sweep` -- run the cases not done yet (a LocalCluster by default, any scheduler
  address, or ``"serial"``) and return the summary :class:`xarray.Dataset` with a ``case``
  dimension.
- :class:`SweepFileError` -- what an invalid sweep (or case) raises.
- :func:`sweep_command` -- the body of ``floatline sweep`` (:mod:`floatline.sweep.cli`).

The sweep file and the layout of the output folder are explained in ``docs/sweep.md``.
"""

from __future__ import annotations

from typing import Any

from floatline.sweep.cases import Case, Sweep, apply_override, load_sweep, loads_sweep
from floatline.sweep.runner import run_case, run_sweep
from floatline.sweep.schema import SweepFile, SweepFileError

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
    if name == "sweep_command":  # typer is only needed by the command line
        from floatline.sweep.cli import sweep_command

        return sweep_command
    raise AttributeError(f"module 'floatline.sweep' has no attribute {name!r}")
