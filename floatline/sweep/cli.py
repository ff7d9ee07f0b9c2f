"""``floatline sweep SWEEP.yaml``: the body of the command (registered in :mod:`floatline.cli`).

The sweep file and every case are checked first (exit code 2 with every problem listed);
then the cases not done yet run on dask.distributed -- a LocalCluster on this machine, or the
cluster at ``--scheduler`` -- with a progress bar over the cases, and a table of the cases
is printed at the end. Exit code 3 when a case failed (its error is in the table and in its
record), 4 when another sweep is writing the same output folder, 130 after Ctrl-C; running
the command again runs the failed and the missing cases only.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Annotated

import typer
from rich.console import Console
from rich.table import Table

#: Exit codes of ``floatline sweep``.
EXIT_INVALID_SWEEP = 2
EXIT_CASES_FAILED = 3
EXIT_IN_USE = 4
EXIT_INTERRUPTED = 130

MAX_ROWS = 40


def _show(value: object) -> str:
    """A parameter value for the table; None (the base model's default) as '-'."""
    return "-" if value is None else str(value)


def sweep_command(
    sweep_file: Annotated[Path, typer.Argument(help="The sweep file (YAML).")],
    scheduler: Annotated[str | None, typer.Option(
        "--scheduler", help="Address of a running dask scheduler (tcp://host:8786); "
        "'serial' runs the cases here one after another. Default: a LocalCluster with one "
        "worker process per core.")] = None,
    workers: Annotated[int | None, typer.Option(
        "--workers", min=1, help="Worker processes of the LocalCluster (default: cores).")
    ] = None,
    output_dir: Annotated[Path | None, typer.Option(
        "-o", "--output-dir", help="Folder of the case files and the summary "
        "(default: the sweep file's output_dir).")] = None,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed/--skip-failed", help="Run the cases that failed before again.")] = True,
    force: Annotated[bool, typer.Option(
        "--force", help="Run every case again, also the complete ones.")] = False,
    cache_dir: Annotated[Path | None, typer.Option(
        "--cache-dir",
        help="Frank table cache (default $FLOATLINE_CACHE or ~/.cache/floatline).")] = None,
    dry_run: Annotated[bool, typer.Option(
        "--dry-run", help="Check the sweep and list its cases; run nothing.")] = False,
    progress: Annotated[bool, typer.Option(
        "--progress/--no-progress", help="Progress bar over the cases.")] = True,
) -> None:
    """Run the cases of a sweep file on dask.distributed and write their summary."""
    from floatline.model import ModelFileError
    from floatline.sweep.cases import load_sweep
    from floatline.sweep.runner import run_sweep, tasks_of
    from floatline.sweep.schema import SweepFileError

    console = Console()
    err = Console(stderr=True)
    try:
        sweep = load_sweep(sweep_file)
    except FileNotFoundError as exc:
        err.print(f"[red]error:[/red] {exc}", highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_INVALID_SWEEP) from None
    except SweepFileError as exc:
        err.print("[red]invalid sweep[/red]", highlight=False)
        err.print(str(exc), highlight=False, markup=False, soft_wrap=True)
        raise typer.Exit(EXIT_INVALID_SWEEP) from None
    except ModelFileError as exc:
        err.print("[red]invalid base model[/red]", highlight=False)
        err.print(str(exc), highlight=False, markup=False, soft_wrap=True)
        raise typer.Exit(EXIT_INVALID_SWEEP) from None
    out = output_dir if output_dir is not None else sweep.output_dir
    where = scheduler or f"LocalCluster ({workers or 'one worker per core'})"
    console.print(f"[bold]{sweep.name}[/bold]: {len(sweep.cases)} cases of "
                  f"{sweep.model_path.name}, varying {', '.join(sweep.keys) or 'nothing'} "
                  f"-> {out}", highlight=False, soft_wrap=True)
    if dry_run:
        from floatline.sweep.runner import case_state

        table = Table(title=f"{sweep.name}: cases")
        table.add_column("case")
        for key in sweep.keys:
            table.add_column(key.split(".")[-1])
        table.add_column("state")
        tasks = tasks_of(sweep, output_dir=out)
        for case, task in zip(sweep.cases, tasks, strict=True):
            state, _ = case_state(task)
            table.add_row(case.name, *(_show(case.parameters[k]) for k in sweep.keys), state)
        console.print(table)
        return
    console.print(f"running on {where}" if scheduler != "serial"
                  else "running the cases one after another in this process", highlight=False)
    try:
        summary = run_sweep(sweep, scheduler=scheduler, n_workers=workers, output_dir=out,
                            cache_dir=cache_dir, retry_failed=retry_failed, force=force,
                            progress=progress and sys.stdout.isatty())
    except KeyboardInterrupt:
        err.print("interrupted: the complete cases are kept; run the command again to go on",
                  highlight=False)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    except RuntimeError as exc:  # the output folder is in use by another sweep
        err.print(f"[red]error:[/red] {exc}", highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_IN_USE) from None
    table = Table(title=f"{sweep.name}: {summary.attrs['n_complete']} of "
                  f"{summary.attrs['n_cases']} cases complete")
    table.add_column("case")
    for key in sweep.keys:
        table.add_column(key.split(".")[-1])
    table.add_column("status")
    table.add_column("wall (s)")
    tension = "effective_tension" in summary.data_vars
    if tension:
        from floatline.sweep.summary import case_extremes

        t_lo, t_hi = case_extremes(summary, "effective_tension")
        table.add_column("tension min (kN)")
        table.add_column("tension max (kN)")
    n = summary.sizes["case"]
    for i in range(min(n, MAX_ROWS)):
        case = sweep.cases[i]
        status = str(summary["status"].values[i])
        wall = float(summary["wall_time"].values[i])
        row = [case.name, *(_show(case.parameters[k]) for k in sweep.keys), status,
               f"{wall:.1f}" if math.isfinite(wall) else ""]
        if tension:
            row += [f"{t_lo[i] * 1e-3:.4g}", f"{t_hi[i] * 1e-3:.4g}"]
        table.add_row(*row)
    console.print(table)
    if n > MAX_ROWS:
        console.print(f"... and {n - MAX_ROWS} more cases", highlight=False)
    console.print(f"{summary.attrs['cases_run']} cases run, {summary.attrs['cases_skipped']} "
                  f"already done; summary in {Path(out) / 'summary.nc'}", highlight=False,
                  soft_wrap=True)
    notes: dict[str, list[str]] = {}
    for name, text in zip(summary["case"].values, summary["notes"].values, strict=True):
        for note in str(text).splitlines():
            notes.setdefault(note, []).append(str(name))
    for note, names in notes.items():
        which = "every case" if len(names) == n else ", ".join(names[:5]) + (
            f" and {len(names) - 5} more" if len(names) > 5 else "")
        err.print(f"[yellow]warning[/yellow] ({which}): {note}", highlight=False,
                  soft_wrap=True)
    if summary.attrs["n_failed"]:
        failed = [(str(c), str(e)) for c, s, e in zip(summary["case"].values,
                                                       summary["status"].values,
                                                       summary["error"].values, strict=True)
                  if s == "failed"]
        for name, error in failed[:MAX_ROWS]:
            first = error.splitlines()[0] if error else ""
            err.print(f"failed {name}: {first[:300]}", highlight=False, markup=False,
                      soft_wrap=True)
        err.print(f"[red]{len(failed)} cases failed[/red]; their errors and tracebacks are in "
                  f"{Path(out) / 'cases'}/<case>.json (run again to retry them)",
                  highlight=False, soft_wrap=True)
        raise typer.Exit(EXIT_CASES_FAILED)
