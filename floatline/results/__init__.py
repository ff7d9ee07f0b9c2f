"""Results of time-domain runs: crash-safe netCDF4 writing, reading, statistics and plots.

Public API
----------
- :class:`ResultsWriter`, :class:`VariableSpec` -- write a run step by step (``writer``).
- :class:`ResultsFileBusy`, :class:`ResultsWriteError` -- a second writer of a file, a
  failed write (disk full); both say what the file keeps.
- :func:`open_results`, :func:`recover` -- read finished, running or interrupted runs
  (``reader``, imported lazily: xarray takes half a second to import).
- :func:`statistics` -- min / max / mean / std over time and the times of the extremes;
  :func:`summary_rows` -- the overall extremes per variable, for a table (lazily too).
- :func:`plot_time_series`, :func:`plot_envelopes`, :func:`plot_snapshot`,
  :func:`plot_command` -- PNG figures (``plots``, imported lazily: matplotlib is heavy).

The file layout that the solver writes is documented in ``docs/results.md``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from floatline.results.lock import ResultsFileBusy
from floatline.results.writer import ResultsWriteError, ResultsWriter, VariableSpec

_PLOTS = ("plot_time_series", "plot_envelopes", "plot_snapshot", "plot_command")
#: Imported on first use: they need xarray, which takes half a second to import, and a run
#: only writes.
_LAZY = {"open_results": "reader", "recover": "reader", "statistics": "statistics",
         "summary_rows": "statistics"}

if TYPE_CHECKING:
    from floatline.results.reader import open_results, recover
    from floatline.results.statistics import statistics, summary_rows

__all__ = [
    "ResultsFileBusy",
    "ResultsWriteError",
    "ResultsWriter",
    "VariableSpec",
    "open_results",
    "recover",
    "statistics",
    "summary_rows",
    *_PLOTS,
]


def __getattr__(name: str) -> Any:
    if name in _PLOTS:
        from floatline.results import plots

        return getattr(plots, name)
    if name in _LAZY:
        import importlib

        module = importlib.import_module(f"floatline.results.{_LAZY[name]}")
        # importing the submodule set it as an attribute of this package (``statistics``
        # shares its name with its function): the functions take those names back
        for attr, where in _LAZY.items():
            if where == _LAZY[name]:
                globals()[attr] = getattr(module, attr)
        return globals()[name]
    raise AttributeError(f"module 'floatline.results' has no attribute {name!r}")
