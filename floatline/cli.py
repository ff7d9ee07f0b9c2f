"""The ``floatline`` command line (typer).

``floatline run MODEL.yaml -o OUT.nc`` checks the model file, finds the static equilibrium,
runs the dynamic analysis with a progress bar and prints a summary table; ``floatline plot
OUT.nc`` draws time series, envelopes and 3D snapshots (and optionally an animation).
"""

from __future__ import annotations

import functools
import math
import os
import platform
import sys
import time
from collections.abc import Callable, Sequence
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from floatline import __version__
from floatline.constants import DEFAULTS
from floatline.model.notices import quiet_library_logger

quiet_library_logger()

app = typer.Typer(
    name="floatline",
    help="Hydrodynamic loads and time-domain analysis of long floating slender structures.",
    no_args_is_help=True,
    add_completion=False,
    # Help texts hold units in brackets ("[m]"), which rich markup would swallow.
    rich_markup_mode=None,
)

_MAIN_DEPENDENCIES = (
    "numpy",
    "scipy",
    "pydantic",
    "pyyaml",
    "xarray",
    "h5netcdf",
    "matplotlib",
    "typer",
    "rich",
    "dask",
    "distributed",
)

#: Exit codes of ``floatline run`` and ``floatline check``.
EXIT_INVALID_MODEL = 2
EXIT_NOT_CONVERGED = 3
EXIT_INTERNAL_ERROR = 70
#: The results file cannot be created: a folder, no write permission, another run writes it.
EXIT_CANNOT_CREATE = 73
#: Writing the results failed during the run (disk full, file-size limit).
EXIT_IO_ERROR = 74
EXIT_STOPPED = 130
#: Stopped cleanly by SIGTERM (what batch schedulers send), 128 + 15 as the shell reports it.
EXIT_TERMINATED = 143
#: Set to 1 (or use ``floatline --debug``) for the full traceback of an internal error.
DEBUG_ENV = "FLOATLINE_DEBUG"
_debug = {"on": False}


def _issue_tracker() -> str:
    """Where to report an internal error: the package's issue-tracker URL, if it has one."""
    try:
        from importlib.metadata import metadata

        urls = metadata("floatline").get_all("Project-URL") or []
    except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
        urls = []
    for entry in urls:
        label, _, url = entry.partition(",")
        if any(word in label.lower() for word in ("issue", "bug", "tracker")):
            return url.strip()
    return "the floatline issue tracker"


def _debugging() -> bool:
    return _debug["on"] or os.environ.get(DEBUG_ENV, "") not in ("", "0")


def _internal_error(exc: BaseException) -> None:
    """Report an unexpected exception: one line of cause, where to report it, exit 70."""
    err = Console(stderr=True)
    if _debugging():
        err.print_exception()
    where = ""
    tb = exc.__traceback__
    while tb is not None and tb.tb_next is not None:
        tb = tb.tb_next
    if tb is not None:
        where = f" (in {Path(tb.tb_frame.f_code.co_filename).name}:{tb.tb_lineno})"
    cause = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
    err.print(Text("internal error: ", style="red")
              + Text(f"floatline {__version__} stopped on an unexpected "
                     f"{type(exc).__name__}{where}" + (f": {cause}" if cause else "")),
              highlight=False)
    hint = "" if _debugging() else (f" with the output of `floatline --debug ...` (or "
                                    f"{DEBUG_ENV}=1), which shows the full traceback")
    err.print(f"This is a bug in floatline, not in your model file. Please report it at "
              f"{_issue_tracker()}, with the model file and the command{hint}.",
              highlight=False)
    raise typer.Exit(EXIT_INTERNAL_ERROR)


F = TypeVar("F", bound=Callable[..., Any])

#: The command-line library's own usage errors (typer.BadParameter and its kin), whichever
#: click typer uses: click itself, or the copy newer typer releases carry.
_USAGE_ERROR: type[Exception] = next(
    c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException")


def _reported(command: F) -> F:
    """A command whose unexpected exceptions end in :func:`_internal_error`, not a traceback."""

    @functools.wraps(command)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return command(*args, **kwargs)
        except (typer.Exit, typer.Abort, _USAGE_ERROR, KeyboardInterrupt):
            raise
        except MemoryError as exc:
            Console(stderr=True).print(
                "[red]error:[/red] out of memory; `floatline check MODEL.yaml` estimates the "
                "memory of a run", highlight=False)
            raise typer.Exit(EXIT_INTERNAL_ERROR) from exc
        except Exception as exc:  # noqa: BLE001 - the point: no traceback for the user
            _internal_error(exc)

    return wrapper  # type: ignore[return-value]


def _installed_version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def _version_callback(value: bool) -> None:
    if value:
        typer.echo(f"floatline {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    show_version: bool = typer.Option(
        False,
        "--version",
        callback=_version_callback,
        is_eager=True,
        help="Print the version and exit.",
    ),
    debug: bool = typer.Option(
        False, "--debug", help=f"Full traceback of an internal error (or {DEBUG_ENV}=1)."),
) -> None:
    """floatline: strip-theory loads on floating slender structures, in the time domain."""
    _debug["on"] = debug


@app.command()
def info() -> None:
    """Versions of floatline and its main dependencies, and the defaults in force."""
    console = Console()
    versions = Table(title="floatline and its dependencies")
    versions.add_column("package")
    versions.add_column("version")
    versions.add_row("floatline", __version__)
    versions.add_row("python", platform.python_version())
    for name in _MAIN_DEPENDENCIES:
        versions.add_row(name, _installed_version(name))
    console.print(versions)

    defaults = Table(title="defaults in force")
    defaults.add_column("quantity")
    defaults.add_column("value")
    defaults.add_column("unit")
    units = {"gravity": "m/s^2", "water_density": "kg/m^3"}
    for name, value in DEFAULTS.as_dict().items():
        defaults.add_row(name, f"{value:g}", units.get(name, ""))
    console.print(defaults)

    from floatline.fem.engine import NUMBA_AVAILABLE
    from floatline.waves import _kernel

    compute = Table(title="compute")
    compute.add_column("setting")
    compute.add_column("value")
    compute.add_row("compiled kernels (numba)",
                    _installed_version("numba") if _kernel.AVAILABLE else "no: numpy only")
    compute.add_row("FE kernels", "numba" if NUMBA_AVAILABLE else "numpy (FLOATLINE_NUMBA=0?)")
    compute.add_row("wave-kernel threads (FLOATLINE_THREADS)", str(_kernel.THREADS))
    console.print(compute)


def _progress(console: Console, enabled: bool, log: bool = False,
              verbose: bool = False) -> tuple[Any, Any]:
    """Progress hooks: a rich bar on a terminal, else (``log``) a line-oriented log.

    The log prints a line at every tenth of the simulated time, and at least every 30 s of
    wall time: what a batch job's output file can hold.
    """
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from floatline.model.run import Progress as Hooks

    def say(text: str) -> None:
        console.print(text, highlight=False, markup=False)

    def warn(text: str) -> None:
        Console(stderr=True).print(Text("warning: ", style="yellow") + Text(text),
                                   highlight=False)

    info = say if verbose or enabled or log else (lambda text: None)
    if not enabled:
        if not log:
            return None, Hooks(message=info, warning=warn)
        state_log: dict[str, float] = {"t0": 0.0, "total": 1.0, "next": 0.0, "wall": 0.0}

        def start_log(total: float) -> None:
            state_log.update(t0=time.perf_counter(), total=max(total, 1e-12), next=0.0,
                             wall=time.perf_counter())
            say(f"dynamic: 0 / {total:.4g} s")

        def update_log(t: float) -> None:
            now = time.perf_counter()
            total = state_log["total"]
            if t < state_log["next"] and now - state_log["wall"] < 30.0 and t < total:
                return
            state_log["next"] = (math.floor(10.0 * t / total + 1e-9) + 1) * total / 10.0
            state_log["wall"] = now
            wall = max(now - state_log["t0"], 1e-9)
            left = wall * (total - t) / t if t > 0 else math.nan
            say(f"dynamic: t = {t:.4g} / {total:.4g} s ({100 * t / total:.0f} %), "
                f"{t / wall:.3g}x real time, {left:.0f} s left")

        return None, Hooks(start=start_log, update=update_log, message=info, warning=warn)
    bar = Progress(
        TextColumn("[bold]dynamic"),
        BarColumn(),
        TextColumn("t = {task.completed:.1f} / {task.total:.1f} s"),
        TextColumn("{task.fields[rtf]}"),
        TextColumn("left"),
        TimeRemainingColumn(),
        console=console,
        transient=False,
    )
    state: dict[str, Any] = {"task": None, "t0": 0.0, "last": 0.0}

    def start(total: float) -> None:
        bar.start()
        state["task"] = bar.add_task("dynamic", total=total, rtf="")
        state["t0"] = time.perf_counter()

    def update(t: float) -> None:
        now = time.perf_counter()
        if now - state["last"] < 0.1 and t < bar.tasks[0].total:  # type: ignore[operator]
            return
        state["last"] = now
        wall = max(now - state["t0"], 1e-9)
        bar.update(state["task"], completed=t, rtf=f"{t / wall:.3g}x real time")

    def stop() -> None:
        bar.stop()

    hooks = Hooks(start=start, update=update, stop=stop, message=say, warning=warn)
    return bar, hooks


def _check_output(out: Path, err: Console) -> None:
    """Refuse, before anything is computed, a results path that cannot be written."""
    from floatline.results.lock import is_being_written

    problem = None
    if out.is_dir():
        problem = (f"-o {out} is a folder: expected the path of a results file, e.g. "
                   f"{out / 'run.nc'}")
    else:
        parent = out.parent if str(out.parent) else Path(".")
        existing = parent
        while not existing.exists() and existing != existing.parent:
            existing = existing.parent
        if existing.exists() and not existing.is_dir():
            problem = f"-o {out}: {existing} is a file, not a folder"
        elif not os.access(existing, os.W_OK | os.X_OK):
            problem = (f"-o {out}: the folder {existing} is not writable: expected a folder "
                       "you may write in")
        else:
            writer = is_being_written(out)
            if writer is not None:
                problem = (f"-o {out} is being written by {writer}: expected one run per "
                           "results file; choose another -o, or wait for that run to end")
    if problem is not None:
        err.print(Text("error: ", style="red") + Text(problem), highlight=False)
        raise typer.Exit(EXIT_CANNOT_CREATE)


def _build(model: Any, cache_dir: Path | None, err: Console) -> Any:
    """The model built; exit 2 with the problems the build finds (e.g. an RAO file that
    cannot be read, a vessel that is not defined), as for the model file's own."""
    from floatline.model import ModelFileError

    try:
        return model.build(cache_dir)
    except ModelFileError as exc:
        err.print(Text("invalid model file ", style="red") + Text(str(exc)), highlight=False)
        raise typer.Exit(EXIT_INVALID_MODEL) from None


def _load(model_file: Path, err: Console, quiet: bool = False) -> Any:
    """The checked model, its warnings printed; exit 2 with the problems if it is invalid."""
    from floatline.model import ModelFileError, load_model

    try:
        model = load_model(model_file)
    except FileNotFoundError as exc:
        err.print(f"[red]error:[/red] {exc}", highlight=False)
        raise typer.Exit(EXIT_INVALID_MODEL) from None
    except ModelFileError as exc:
        # The message itself holds brackets (units, lists): no markup in it.
        err.print(Text("invalid model file ", style="red") + Text(str(exc)), highlight=False)
        raise typer.Exit(EXIT_INVALID_MODEL) from None
    except OSError as exc:
        err.print(Text("error: ", style="red")
                  + Text(f"cannot read the model file {model_file}: {exc.strerror or exc}"),
                  highlight=False)
        raise typer.Exit(EXIT_INVALID_MODEL) from None
    if not quiet:
        for w in model.warnings:
            err.print(Text("warning: ", style="yellow") + Text(str(w)), highlight=False)
    return model


@app.command()
@_reported
def check(
    model_file: Annotated[Path, typer.Argument(help="The model file (YAML).")],
    validate_only: Annotated[bool, typer.Option(
        "--validate-only", help="Only check the file: build nothing, solve nothing.")] = False,
    cache_dir: Annotated[Path | None, typer.Option(
        "--cache-dir",
        help="Frank table cache (default $FLOATLINE_CACHE or ~/.cache/floatline).")] = None,
) -> None:
    """Check a model file, then summarise it at its static equilibrium, without a dynamic run.

    Every problem and warning of the file, the size and memory of its run; then (unless
    --validate-only) the model is built, its static equilibrium found and its natural modes
    computed: per line the length, mass, buoyancy and pretension; the forces at the
    supports; the lowest natural periods. Exit code 0 for a valid file (warnings included),
    2 for an invalid one, 3 if the static equilibrium is not found.
    """
    from floatline.model.checks import estimate_memory, memory_limit

    err = Console(stderr=True)
    out = Console(width=None if sys.stdout.isatty() else 120)
    model = _load(model_file, err)
    m = model.mesh
    n_el = sum(len(ln.elements) for ln in m.lines)
    n_sub = sum(len(ln.elements) * ln.n_sub for ln in m.lines)
    need, _ = estimate_memory(model.spec, m)
    limit, _ = memory_limit()
    dyn = model.spec.analysis.dynamic
    what = "static only"
    if dyn is not None:
        steps = math.ceil(dyn.duration / dyn.time_step - 1e-9)
        what = f"static and {dyn.duration:g} s dynamic in {steps} steps"
    warned = f", {len(model.warnings)} warning{'s' if len(model.warnings) != 1 else ''}" \
        if model.warnings else ""
    out.print(f"{model_file}: valid{warned}. {model.name!r}: {len(m.lines)} lines, "
              f"{m.n_node} nodes, {n_el} elements, {n_sub} sub-elements; {what}; "
              f"estimated memory {need / 1e9:.2g} GB (limit {limit / 1e9:.3g} GB)",
              highlight=False, markup=False)
    if validate_only:
        return
    _overview(model, out, err, cache_dir)


def _overview(model: Any, out: Console, err: Console, cache_dir: Path | None) -> None:
    """Build, static equilibrium and natural periods, printed as tables."""
    from floatline.analysis import ConvergenceError
    from floatline.fem.engine import kernels_cached
    from floatline.model.checks import explain_convergence
    from floatline.model.overview import overview

    t0 = time.perf_counter()
    if not kernels_cached():
        out.print("compiling the numerical kernels (first run only, about 35 s; numba caches "
                  "them for later runs) ...", highlight=False)
    built = _build(model, cache_dir, err)
    for note in built.notes:
        err.print(Text("warning: ", style="yellow") + Text(str(note)), highlight=False)
    t_build = time.perf_counter() - t0
    try:
        ov = overview(built)
    except ConvergenceError as exc:
        err.print(Text("no static equilibrium: ", style="red")
                  + Text(explain_convergence(str(exc), model.spec)), highlight=False)
        raise typer.Exit(EXIT_NOT_CONVERGED) from None
    table = Table(title=f"{model.name} at its static equilibrium "
                  f"({ov.static_iterations} Newton iterations)")
    for col in ("line", "kind", "section", "elements", "length [m]", "mass [t]",
                "weight [kN]", "buoyancy [kN]", "tension start / end / max [kN]"):
        table.add_column(Text(col),
                         justify="left" if col in ("line", "kind", "section") else "right")
    g = model.spec.environment.gravity
    for ln in ov.lines:
        table.add_row(Text(ln.name), ln.kind, Text(ln.section), str(ln.elements),
                      f"{ln.length:.4g}", f"{ln.mass / 1e3:.4g}", f"{ln.mass * g / 1e3:.4g}",
                      f"{ln.buoyancy / 1e3:.4g}",
                      f"{ln.tension_start / 1e3:.4g} / {ln.tension_end / 1e3:.4g} / "
                      f"{ln.tension_max / 1e3:.4g}")
    out.print(table)
    if ov.supports:
        sup = Table(title="forces on the structure at its supports (static)")
        for col in ("point", "horizontal [kN]", "vertical [kN]"):
            sup.add_column(Text(col), justify="left" if col == "point" else "right")
        for label, h, v in ov.supports:
            sup.add_row(Text(label), f"{h / 1e3:.4g}", f"{v / 1e3:.4g}")
        out.print(sup)
    finite = [p for p in ov.periods if math.isfinite(p)]
    zero = len(ov.periods) - len(finite)
    shown = ", ".join(f"{p:.4g}" for p in finite[:8]) or "none found"
    rigid = (f"; {zero} mode{'s' if zero != 1 else ''} of zero (or negative) stiffness: "
             "motions that nothing holds (rigid-body drift, slack lines)" if zero else "")
    out.print(f"lowest natural periods about the static equilibrium [s]: {shown}{rigid}",
              highlight=False, markup=False)
    total = time.perf_counter() - t0
    out.print(f"checked in {total:.1f} s (build {t_build:.1f} s, static "
              f"{ov.timings['static']:.1f} s, eigen {ov.timings['eigen']:.1f} s)",
              highlight=False, markup=False)


QuietOption = Annotated[bool, typer.Option(
    "--quiet", "-q", help="Only errors and the closing line (warnings are counted).")]
VerboseOption = Annotated[bool, typer.Option(
    "--verbose", "-v", help="Every step of the run: static iterations, eigen periods, notes.")]


def summary_table(title: str, rows: Sequence[tuple[str, ...]]) -> Table:
    """The summary of a run: one row per quantity and line (or support point)."""
    table = Table(title=title)
    for name in ("quantity", "line / point", "min", "max", "unit"):
        table.add_column(name)
    last = None
    for row in rows:
        quantity, where, *rest = row
        if last is not None and where != last:
            table.add_section()
        last = where
        table.add_row(Text(quantity), Text(where), *(Text(c) for c in rest))
    return table


@app.command()
@_reported
def run(
    model_file: Annotated[Path, typer.Argument(help="The model file (YAML).")],
    output: Annotated[Path | None, typer.Option(
        "-o", "--output", help="Results file (netCDF4); default MODEL.nc here.")] = None,
    duration: Annotated[float | None, typer.Option(
        "--duration", help="Override the dynamic duration, in seconds.")] = None,
    cache_dir: Annotated[Path | None, typer.Option(
        "--cache-dir",
        help="Frank table cache (default $FLOATLINE_CACHE or ~/.cache/floatline).")] = None,
    progress: Annotated[bool, typer.Option(
        "--progress/--no-progress",
        help="Progress bar on a terminal, a progress log line by line otherwise.")] = True,
    quiet: QuietOption = False,
    verbose: VerboseOption = False,
) -> None:
    """Check the model, static equilibrium, then the dynamic run; results written as they come.

    Exit codes: 0 done, 2 invalid model file, 3 not converged or in doubt, 73 the results
    file cannot be created, 74 writing it failed (disk full), 130 stopped by Ctrl-C,
    143 stopped by SIGTERM; the file keeps every step written before.
    """
    from floatline.analysis import ConvergenceError
    from floatline.model.checks import explain_convergence
    from floatline.model.run import run_built
    from floatline.results import ResultsFileBusy, ResultsWriteError

    console = Console(stderr=False, width=None if sys.stdout.isatty() else 120)
    err = Console(stderr=True)
    model = _load(model_file, err, quiet=quiet)
    if duration is not None:
        dyn = model.spec.analysis.dynamic
        if dyn is None or not (math.isfinite(duration) and duration >= dyn.time_step):
            err.print(f"[red]error:[/red] --duration {duration}: expected a model with a "
                      "dynamic analysis and a duration of at least one time step")
            raise typer.Exit(EXIT_INVALID_MODEL)
        dyn.duration = duration
    out = output if output is not None else Path(f"{model_file.stem}.nc")
    _check_output(out, err)

    def say(text: str) -> None:
        if not quiet:
            console.print(text, highlight=False, markup=False)

    m = model.mesh
    say(f"{model.name}: {len(m.lines)} lines, {m.n_node} nodes -> {out}")
    from floatline.fem.engine import kernels_cached

    if not kernels_cached():
        say("compiling the numerical kernels (first run only, about 35 s; numba caches them "
            "for later runs) ...")
    built = _build(model, cache_dir, err)
    if verbose:
        for name, w in built.frank_omega.items():
            say(f"Frank table of {name!r} at omega = {w:.4g} rad/s (T = {2 * math.pi / w:.4g} s)")
    if not quiet:
        for note in built.notes:
            err.print(Text("warning: ", style="yellow") + Text(str(note)), highlight=False)
    on_terminal = sys.stdout.isatty()
    bar, hooks = _progress(console, progress and on_terminal and not quiet,
                           log=progress and not on_terminal and not quiet, verbose=verbose)
    if quiet:
        hooks.warning = lambda text: None
    try:
        result = run_built(built, out, model_text=model.text, progress=hooks,
                           model_warnings=[str(w) for w in model.warnings])
    except ConvergenceError as exc:
        if bar is not None:
            bar.stop()
        err.print(Text("the analysis did not converge: ", style="red")
                  + Text(explain_convergence(str(exc), model.spec)), highlight=False)
        err.print(f"the results up to that point are in {out}", highlight=False, markup=False)
        raise typer.Exit(EXIT_NOT_CONVERGED) from None
    except ResultsFileBusy as exc:
        err.print(Text("error: ", style="red") + Text(str(exc)), highlight=False)
        raise typer.Exit(EXIT_CANNOT_CREATE) from None
    except ResultsWriteError as exc:
        if bar is not None:
            bar.stop()
        err.print(Text("error: ", style="red") + Text(str(exc)), highlight=False)
        raise typer.Exit(EXIT_IO_ERROR) from None
    except (PermissionError, IsADirectoryError) as exc:
        err.print(Text("error: ", style="red")
                  + Text(f"cannot write the results file {out}: {exc}"), highlight=False)
        raise typer.Exit(EXIT_CANNOT_CREATE) from None
    if not quiet:
        console.print(summary_table(
            f"{model.name}: extremes over t = 0 ... {result.t_end:.4g} s, each as value @ "
            "time, arc length along its line; motions and rotations from the static "
            "equilibrium",
            result.summary_rows()))
    speed = ""
    if result.dynamic_steps and result.wall_time > 0:
        speed = f", {result.t_end / result.wall_time:.3g}x real time"
    n_warn = len(result.warnings)
    warned = f", {n_warn} warning{'s' if n_warn != 1 else ''}" if n_warn else ""
    console.print(f"{result.steps_written} output steps in {out} "
                  f"({result.wall_time:.1f} s wall in all{speed}{warned})", highlight=False,
                  markup=False)
    if result.stopped:
        by = "SIGTERM" if result.stop_signal == "SIGTERM" else "request"
        console.print(f"stopped on {by} at t = {result.t_end:.4g} s; the file is closed and "
                      f"keeps all {result.steps_written} output steps", highlight=False)
        raise typer.Exit(EXIT_TERMINATED if result.stop_signal == "SIGTERM" else EXIT_STOPPED)


@app.command()
@_reported
def plot(
    results: Annotated[Path, typer.Argument(help="A results file written by `floatline run`.")],
    out_dir: Annotated[Path | None, typer.Option(
        "--out-dir", help="Folder of the PNGs (default: beside the results file).")] = None,
    variables: Annotated[list[str] | None, typer.Option(
        "--var", help="Variable for time series and envelopes (repeatable).")] = None,
    node: Annotated[int | None, typer.Option("--node", help="Node of the time series.")] = None,
    element: Annotated[int | None, typer.Option(
        "--element", help="Element of the time series.")] = None,
    times: Annotated[list[float] | None, typer.Option(
        "--time", help="Time of a 3D snapshot in seconds (repeatable; default: last).")] = None,
    animate: Annotated[bool, typer.Option("--animate", help="Also write an animated GIF.")] = False,
    surface: Annotated[bool, typer.Option(
        "--surface/--no-surface", help="Draw the wave surface.")] = True,
) -> None:
    """Time series, envelopes along the line and 3D snapshots (PNG) of a results file."""
    from floatline.model.snapshot import animation, sea_of, snapshots
    from floatline.results import open_results, plot_command

    console = Console()
    if not results.is_file():
        Console(stderr=True).print(f"[red]error:[/red] results file {results} does not exist")
        raise typer.Exit(EXIT_INVALID_MODEL)
    target = out_dir if out_dir is not None else results.parent
    target.mkdir(parents=True, exist_ok=True)
    selection: dict[str, Any] = {}
    if node is not None:
        selection["node"] = node
    if element is not None:
        selection["element"] = element
    names = list(variables) if variables else None
    written = plot_command(results, target, kinds=("envelopes", "time_series"),
                           variables=names, selection=selection or None)
    with open_results(results) as ds:
        if "position" in ds.data_vars and ds.sizes.get("time", 0) > 0:
            sea = sea_of(ds) if surface else None
            elev = sea.elevation if sea is not None and sea.n_components > 0 else None
            ts = list(times) if times else [float(ds["time"].values[-1])]
            written += snapshots(ds, ts, target, results.stem, elev)
            if animate:
                written.append(animation(ds, target / f"{results.stem}.gif", elev))
    for p in written:
        console.print(str(p), highlight=False)


@app.command()
@_reported
def recover(
    results: Annotated[Path, typer.Argument(
        help="A results file of an interrupted (killed, crashed) run.")],
    output: Annotated[Path | None, typer.Option(
        "-o", "--output", help="Where to write (default: replace the file itself).")] = None,
) -> None:
    """Rewrite an interrupted run's results as a plain netCDF file of its complete steps.

    `floatline plot` and `floatline.results.open_results` read such a file as it is; other
    netCDF readers refuse the HDF5 write flag that a killed writer leaves behind.
    """
    import xarray as xr

    from floatline.results import recover as recover_file

    err = Console(stderr=True)
    if not results.is_file():
        err.print(f"[red]error:[/red] results file {results} does not exist")
        raise typer.Exit(EXIT_INVALID_MODEL)
    from floatline.results import ResultsFileBusy

    try:
        written = recover_file(results, output)
    except ResultsFileBusy as exc:
        err.print(Text("error: ", style="red") + Text(str(exc)), highlight=False)
        raise typer.Exit(EXIT_CANNOT_CREATE) from None
    except (OSError, ValueError) as exc:
        err.print(f"[red]error:[/red] {results} is not a readable results file: {exc}",
                  highlight=False)
        raise typer.Exit(EXIT_INVALID_MODEL) from None
    with xr.open_dataset(written, engine="h5netcdf") as ds:  # plain netCDF now
        steps = int(ds.attrs.get("recovered_steps", ds.sizes.get("time", 0)))
        last = float(ds["time"].values[-1]) if ds.sizes.get("time", 0) else float("nan")
    Console().print(f"{written}: {steps} complete output steps, up to t = {last:.6g} s",
                    highlight=False)


#: Commands that other packages provide: (name, module, function).
_PLUGGED_COMMANDS = (
    ("coefficients", "floatline.hydro2d.cli", "coefficients_command"),
    ("sweep", "floatline.sweep.cli", "sweep_command"),
)


def _register_plugged_commands() -> None:
    """Add ``floatline coefficients`` and ``floatline sweep`` when their modules exist."""
    import importlib

    for name, module, function in _PLUGGED_COMMANDS:
        try:
            mod = importlib.import_module(module)
        except ImportError:
            continue
        command = getattr(mod, function, None)
        if command is not None:
            app.command(name=name)(_reported(command))


_register_plugged_commands()


if __name__ == "__main__":  # pragma: no cover
    app()
