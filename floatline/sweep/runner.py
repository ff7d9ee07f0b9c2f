"""Running the cases of a sweep on dask.distributed (or one after another in this process).

Each case is one task: :func:`run_case` takes the case's model text and writes, in the case
folder ``<output_dir>/cases``,

- ``<case>.nc``: its results file (crash-safe, as :func:`floatline.model.run.run_built` writes);
- ``<case>.stats.h5``: its statistics (:func:`floatline.results.statistics`, stored by
  :func:`floatline.sweep.store.save_dataset`);
- ``<case>.json``: its status record -- ``running`` when it starts (with the worker's host and
  pid), ``complete`` or ``failed`` (with the error and traceback) at the end, the model's
  SHA-256, wall time and number of steps. The record is replaced atomically and written last,
  so ``complete`` means that both files before it are whole.

A case counts as done on a re-run when its record says ``complete`` for the same model text
(SHA-256) and its results file opens as complete with that same SHA-256. Everything else is
run again: missing, ``running`` (the worker or the client died), changed, and -- unless
``retry_failed=False`` -- ``failed``. Because every worker writes its own record, a crash of
the client or of any worker loses only the cases in progress.

A worker that dies mid-case (killed, out of memory) is replaced by its nanny, and the
scheduler gives its task to another worker (up to ``distributed.scheduler.allowed-failures``
times, default 3, before the case is recorded as failed with ``KilledWorker``). ``retries``
re-runs a task whose function raised -- :func:`run_case` itself records the errors of the
analysis (non-convergence, bad input) as a failed case and does not raise, so ``retries``
covers only errors outside the analysis (e.g. a full disk while writing the record).
"""

from __future__ import annotations

import json
import logging
import os
import socket
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime
from hashlib import sha256
from pathlib import Path
from typing import Any

import xarray as xr

from floatline.results.writer import pid_alive
from floatline.sweep.cases import Case, Sweep
from floatline.sweep.store import results_complete, save_dataset

__all__ = ["THREAD_ENV", "CaseTask", "case_state", "run_case", "run_sweep"]

#: Environment of the workers of the LocalCluster that :func:`run_sweep` starts: one thread
#: per process for the wave kernels, numba and the BLAS, so that n workers use n cores and do
#: not oversubscribe.
THREAD_ENV = {
    "FLOATLINE_THREADS": "1",
    "NUMBA_NUM_THREADS": "1",
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
}

COMPLETE = "complete"
FAILED = "failed"
RUNNING = "running"
TODO = "todo"


@dataclass(frozen=True)
class CaseTask:
    """Everything a worker needs to run one case (plain data: pickles small).

    Attributes
    ----------
    name : str
        Case name (file stem).
    text : str
        The case's model file (YAML).
    model_dir : str
        Folder that relative file names in the model are read from.
    case_dir : str
        Folder of the case's files.
    cache_dir : str or None
        Frank table cache.
    variables : tuple of str or None
        Variables of the statistics (None: all).
    time_range : (float or None, float or None) or None
        Time window of the statistics [s].
    """

    name: str
    text: str
    model_dir: str
    case_dir: str
    cache_dir: str | None = None
    variables: tuple[str, ...] | None = None
    time_range: tuple[float | None, float | None] | None = None

    @property
    def sha256(self) -> str:
        return sha256(self.text.encode()).hexdigest()

    @property
    def statistics_key(self) -> str:
        """What the statistics depend on besides the results (a change recomputes them)."""
        return json.dumps({"variables": self.variables, "time_range": self.time_range})

    def path(self, suffix: str) -> Path:
        return Path(self.case_dir) / f"{self.name}{suffix}"

    @property
    def results_path(self) -> Path:
        return self.path(".nc")

    @property
    def stats_path(self) -> Path:
        return self.path(".stats.h5")

    @property
    def record_path(self) -> Path:
        return self.path(".json")


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def _write_json(path: Path, record: dict[str, Any]) -> None:
    """Replace ``path`` atomically with ``record`` (a kill leaves the old or the new one)."""
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(json.dumps(record, indent=1, default=str), encoding="utf-8")
    os.replace(tmp, path)


def read_record(path: Path) -> dict[str, Any] | None:
    """A case's status record, None if missing or unreadable."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def _write_statistics(task: CaseTask) -> None:
    from floatline.results import open_results, statistics

    with open_results(task.results_path) as ds:
        if ds.attrs.get("file_state") != "complete":
            raise RuntimeError(f"results file {task.results_path} is not complete "
                               f"(file_state {ds.attrs.get('file_state')!r})")
        stats = statistics(ds, list(task.variables) if task.variables else None,
                           time_range=task.time_range).load()
    stats.attrs["case"] = task.name
    save_dataset(stats, task.stats_path)


def run_case(task: CaseTask) -> dict[str, Any]:
    """Run one case: results file, statistics file, status record. A task on a worker.

    The analysis's errors (an invalid model, a static or dynamic step that does not
    converge, ...) are caught and recorded (``status: failed``, ``error``, ``traceback``);
    the other cases go on.

    Returns
    -------
    dict
        The status record (also written to ``<case>.json``).
    """
    from floatline.model import loads_model
    from floatline.model.run import run_built

    Path(task.case_dir).mkdir(parents=True, exist_ok=True)
    record: dict[str, Any] = {
        "case": task.name, "status": RUNNING, "model_sha256": task.sha256,
        "statistics_key": task.statistics_key, "results": task.results_path.name,
        "statistics": task.stats_path.name, "host": socket.gethostname(), "pid": os.getpid(),
        "started": _now(),
    }
    _write_json(task.record_path, record)
    t0 = time.perf_counter()
    c0 = time.thread_time()
    try:
        model = loads_model(task.text, f"{task.name}.yaml", task.model_dir)
        built = model.build(task.cache_dir)
        record["notes"] = [str(n) for n in getattr(built, "notes", [])]
        from floatline.model.run import Progress

        # the run's warnings (once each) join the build's in the record: the sweep prints
        # each once, with the cases it came from
        result = run_built(built, task.results_path, model_text=task.text, overwrite=True,
                           handle_sigint=False, progress=Progress(warning=lambda text: None),
                           model_warnings=[str(w) for w in model.warnings])
        record["notes"] = list(result.warnings)
        _write_statistics(task)
        record.update(status=COMPLETE, steps_written=result.steps_written,
                      t_end=result.t_end, dynamic_steps=result.dynamic_steps)
    except Exception as exc:  # the case failed; the sweep goes on
        record.update(status=FAILED, error=f"{type(exc).__name__}: {exc}",
                      traceback=traceback.format_exc())
    record.update(wall_time=time.perf_counter() - t0, cpu_time=time.thread_time() - c0,
                  finished=_now())
    _write_json(task.record_path, record)
    return record


def case_state(task: CaseTask) -> tuple[str, dict[str, Any] | None]:
    """Whether a case is done: (``complete`` | ``stale_statistics`` | ``failed`` | ``todo``,
    its record).

    ``complete`` needs the record to say so for this model text, and the results file to be
    complete (closed normally) with the same model SHA-256. ``stale_statistics``: the run is
    complete but its statistics were made with other settings. ``failed``: the record is a
    failure of this same model text.
    """
    rec = read_record(task.record_path)
    if rec is None or rec.get("model_sha256") != task.sha256:
        return TODO, rec
    status = rec.get("status")
    if status == FAILED:
        return FAILED, rec
    if status != COMPLETE or not task.results_path.is_file():
        return TODO, rec
    if not results_complete(task.results_path, task.sha256):
        return TODO, rec
    if rec.get("statistics_key") != task.statistics_key or not task.stats_path.is_file():
        return "stale_statistics", rec
    return COMPLETE, rec


def tasks_of(sweep: Sweep, *, output_dir: str | os.PathLike[str] | None = None,
             cache_dir: str | os.PathLike[str] | None = None) -> list[CaseTask]:
    """The :class:`CaseTask` of every case of ``sweep``."""
    out = Path(output_dir) if output_dir is not None else sweep.output_dir
    case_dir = str((out / "cases").resolve())
    st = sweep.spec.statistics
    variables = tuple(st.variables) if st.variables else None
    return [CaseTask(c.name, c.text, str(sweep.model_dir.resolve()), case_dir,
                     str(cache_dir) if cache_dir is not None else None, variables,
                     st.time_range) for c in sweep.cases]


class _Bar:
    """A rich progress bar over cases (or a user callback, or nothing)."""

    def __init__(self, progress: bool | Callable[[dict[str, Any]], None], total: int,
                 skipped: int) -> None:
        self.callback = progress if callable(progress) else None
        self.bar: Any = None
        self.failed = 0
        if progress is True:
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self.bar = Progress(TextColumn("[bold]cases"), BarColumn(), MofNCompleteColumn(),
                                TextColumn("{task.fields[failed]}"), TimeElapsedColumn(),
                                TextColumn("left"), TimeRemainingColumn())
            self.bar.start()
            self.task = self.bar.add_task("cases", total=total, failed="")
        self.skipped = skipped

    def advance(self, record: dict[str, Any]) -> None:
        if record.get("status") != COMPLETE:
            self.failed += 1
        if self.bar is not None:
            self.bar.update(self.task, advance=1,
                            failed=f"{self.failed} failed" if self.failed else "")
        if self.callback is not None:
            self.callback(record)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.stop()


def _failed_record(task: CaseTask, exc: BaseException) -> dict[str, Any]:
    """The record of a case whose task itself failed (e.g. its workers kept dying)."""
    record = read_record(task.record_path) or {}
    record.update(case=task.name, status=FAILED, model_sha256=task.sha256,
                  statistics_key=task.statistics_key, results=task.results_path.name,
                  statistics=task.stats_path.name, error=f"{type(exc).__name__}: {exc}",
                  finished=_now())
    record.setdefault("wall_time", float("nan"))
    _write_json(task.record_path, record)
    return record


def _run_dask(todo: list[CaseTask], client: Any, retries: int, bar: _Bar
              ) -> dict[str, dict[str, Any]]:
    from distributed import as_completed

    futures = {}
    for task in todo:
        fut = client.submit(run_case, task, key=f"floatline-case-{task.name}-{os.urandom(4).hex()}",
                            pure=False, retries=retries)
        futures[fut] = task
    records: dict[str, dict[str, Any]] = {}
    try:
        for fut in as_completed(futures):
            task = futures[fut]
            try:
                record = fut.result()
            except Exception as exc:  # the task could not run (e.g. KilledWorker)
                record = _failed_record(task, exc)
            records[task.name] = record
            bar.advance(record)
    except BaseException:
        client.cancel(list(futures))
        raise
    return records


def run_sweep(
    sweep: Sweep | str | os.PathLike[str],
    *,
    scheduler: str | None = None,
    client: Any = None,
    n_workers: int | None = None,
    output_dir: str | os.PathLike[str] | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    retry_failed: bool = True,
    force: bool = False,
    retries: int = 1,
    progress: bool | Callable[[dict[str, Any]], None] = False,
    cluster_kwargs: dict[str, Any] | None = None,
) -> xr.Dataset:
    """Run every case of a sweep that is not done yet; return the summary Dataset.

    Parameters
    ----------
    sweep : Sweep or path
        A :class:`~floatline.sweep.Sweep` or a sweep file (checked completely first).
    scheduler : str, optional
        Address of a running dask scheduler (``tcp://host:8786``) to use its workers; the
        output folder must be on a file system they share. ``"serial"`` runs the cases one
        after another in this process, without dask. Default: a LocalCluster on this machine
        (one single-threaded worker process per core).
    client : distributed.Client, optional
        Use this client (its cluster is not closed afterwards).
    n_workers : int, optional
        Workers of the LocalCluster (default: the number of cores).
    output_dir : path, optional
        Instead of the sweep file's ``output_dir``.
    cache_dir : path, optional
        Frank table cache (default ``$FLOATLINE_CACHE`` or ``~/.cache/floatline``).
    retry_failed : bool
        Run the cases that failed before again (default); False keeps their failure.
    force : bool
        Run every case again, done or not.
    retries : int
        Re-runs of a task whose function raised (see the module notes) [-].
    progress : bool or callable
        True draws a rich progress bar over the cases; a callable is called with each
        finished case's record.
    cluster_kwargs : dict, optional
        Further arguments of the LocalCluster.

    Returns
    -------
    xarray.Dataset
        The summary (:func:`floatline.sweep.summary.build_summary`), also written to
        ``<output_dir>/summary.nc``. Its attributes ``cases_run`` and ``cases_skipped``
        count what this call did.
    """
    from floatline.sweep.cases import load_sweep
    from floatline.sweep.summary import build_summary, write_summary

    if not isinstance(sweep, Sweep):
        sweep = load_sweep(sweep)
    if n_workers is not None and (not isinstance(n_workers, int) or n_workers < 1):
        raise ValueError(f"n_workers={n_workers!r}: expected a positive int")
    if not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries={retries!r}: expected an int >= 0")
    out = Path(output_dir) if output_dir is not None else sweep.output_dir
    tasks = tasks_of(sweep, output_dir=out, cache_dir=cache_dir)
    Path(tasks[0].case_dir).mkdir(parents=True, exist_ok=True)
    lock = _lock(out)
    try:
        records: dict[str, dict[str, Any]] = {}
        todo: list[CaseTask] = []
        for task, case in zip(tasks, sweep.cases, strict=True):
            _write_case_file(task, case)
            state, rec = (TODO, None) if force else case_state(task)
            if state == COMPLETE or (state == FAILED and not retry_failed):
                assert rec is not None
                records[task.name] = rec
            elif state == "stale_statistics":
                assert rec is not None
                _write_statistics(task)
                rec["statistics_key"] = task.statistics_key
                _write_json(task.record_path, rec)
                records[task.name] = rec
            else:
                todo.append(task)
        skipped = len(tasks) - len(todo)
        bar = _Bar(progress, len(todo), skipped)
        try:
            if todo and scheduler == "serial":
                for task in todo:
                    rec = run_case(task)
                    records[task.name] = rec
                    bar.advance(rec)
            elif todo:
                own_client = client is None
                cluster = None
                if own_client:
                    client, cluster = _connect(scheduler, n_workers, cluster_kwargs)
                try:
                    records.update(_run_dask(todo, client, retries, bar))
                finally:
                    if own_client:
                        client.close()
                        if cluster is not None:
                            cluster.close()
        finally:
            bar.close()
        summary = build_summary(sweep, tasks, records)
        summary.attrs["cases_run"] = len(todo)
        summary.attrs["cases_skipped"] = skipped
        write_summary(summary, out / "summary.nc")
        return summary
    finally:
        lock.unlink(missing_ok=True)


def _lock(out: Path) -> Path:
    """Take ``<out>/.lock`` for this process; refuse while a live process holds it.

    Two sweeps writing the same folder would run the same cases twice and overwrite each
    other's files. A lock left by a killed process (its pid is gone) is taken over.
    """
    path = out / ".lock"
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY)
        except FileExistsError:
            try:
                holder = json.loads(path.read_text(encoding="utf-8"))
            except (OSError, ValueError):
                holder = {}
            pid = holder.get("pid")
            same_host = holder.get("host") == socket.gethostname()
            if isinstance(pid, int) and same_host and not pid_alive(pid):
                path.unlink(missing_ok=True)
                continue
            raise RuntimeError(
                f"output folder {out} is in use by another sweep (process {pid} on "
                f"{holder.get('host')}, lock file {path}); expected one sweep per folder "
                "(delete the lock file if that process is gone)") from None
        with os.fdopen(fd, "w") as fh:
            json.dump({"pid": os.getpid(), "host": socket.gethostname(), "since": _now()}, fh)
        return path
    raise RuntimeError(f"could not take the lock {path}")


def _write_case_file(task: CaseTask, case: Case) -> None:
    """The case's model file beside its results (to read, or to run one case again)."""
    path = task.path(".yaml")
    if not path.is_file() or path.read_text(encoding="utf-8") != case.text:
        _write_text(path, case.text)


def _write_text(path: Path, text: str) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    tmp.write_text(text, encoding="utf-8")
    os.replace(tmp, path)


def _connect(scheduler: str | None, n_workers: int | None,
             cluster_kwargs: dict[str, Any] | None) -> tuple[Any, Any]:
    """A client of the scheduler at ``scheduler``, or of a new LocalCluster."""
    from distributed import Client, LocalCluster

    if scheduler is not None:
        return Client(scheduler), None
    kwargs: dict[str, Any] = {
        "n_workers": n_workers or os.cpu_count() or 1,
        "threads_per_worker": 1,
        "processes": True,
        "env": dict(THREAD_ENV),
        "dashboard_address": None,
        "silence_logs": logging.ERROR,
    }
    kwargs.update(cluster_kwargs or {})
    cluster = LocalCluster(**kwargs)
    return Client(cluster), cluster
