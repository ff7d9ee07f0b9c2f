"""Open results files of finished, running and interrupted runs."""

from __future__ import annotations

import os
from pathlib import Path

import xarray as xr

from floatline.results.lock import ResultsFileBusy, WriterLock, is_being_written
from floatline.results.writer import OPEN_PATHS, STEPS_WRITTEN, TIME

#: Values of the ``file_state`` attribute that :func:`open_results` sets.
COMPLETE = "complete"
OPEN_OR_INTERRUPTED = "open_or_interrupted"


def _open_swmr(path: Path) -> tuple[xr.Dataset, int | None]:
    """Open a file that is (or was, until killed) open for SWMR writing.

    The count ``steps_written`` is read *before* any dataset's shape. The writer raises the
    count only after every dataset has been extended and flushed, so every shape read later
    covers at least that many rows, even while the writer goes on.
    """
    import h5netcdf
    import h5py

    h5 = h5py.File(path, "r", swmr=True)
    try:
        n = int(h5[STEPS_WRITTEN][()]) if STEPS_WRITTEN in h5 else None
        nc = h5netcdf.File(h5, "r")
        ds = xr.open_dataset(xr.backends.H5NetCDFStore(nc))
    except BaseException:
        h5.close()
        raise
    if n is not None:
        # Defensive: never trust a count larger than the shortest time-dependent variable.
        lengths = [
            h5[name].shape[0]
            for name, var in ds.variables.items()
            if var.dims[:1] == (TIME,) and name in h5
        ]
        n = min([n, *lengths])

    def close() -> None:
        nc.close()
        h5.close()

    ds.set_close(close)
    return ds, n


def open_results(path: str | os.PathLike[str]) -> xr.Dataset:
    """Open a results file as an :class:`xarray.Dataset` holding exactly the complete steps.

    Works for a file that was closed normally, for one whose writer is still running, and for
    one whose writer was killed. The variables are read lazily; close the dataset (or use it as
    a context manager) when done.

    Parameters
    ----------
    path : str or Path
        The results file.

    Returns
    -------
    xarray.Dataset
        Every variable trimmed along ``time`` to the ``steps_written`` count of the file. The
        count moves to the attribute ``steps_written``; the attribute ``file_state`` is
        ``"complete"`` for a normally closed file and ``"open_or_interrupted"`` for a file whose
        writer is still running or was killed; the attribute ``being_written`` is 1 while a
        live process writes it (its lock is held), 0 otherwise.
    """
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"results file {path} does not exist")
    n: int | None = None
    try:
        ds = xr.open_dataset(path, engine="h5netcdf")
        state = OPEN_OR_INTERRUPTED if str(path.resolve()) in OPEN_PATHS else COMPLETE
    except OSError as plain_error:
        # A file open for SWMR writing (or left so by a killed writer) is refused by a plain
        # open: "already open for write", or "truncated file" while the writer has reserved
        # space it has not filled yet. A SWMR reader is let in.
        try:
            ds, n = _open_swmr(path)
        except OSError:
            raise plain_error from None
        state = OPEN_OR_INTERRUPTED
    raw = ds
    if STEPS_WRITTEN in ds.variables:
        if n is None:
            n = int(ds[STEPS_WRITTEN].values)
        ds = ds.drop_vars(STEPS_WRITTEN)
        if TIME in ds.dims and ds.sizes[TIME] != n:
            ds = ds.isel({TIME: slice(0, n)})
        ds.attrs[STEPS_WRITTEN] = n
    ds.attrs["file_state"] = state
    live = str(path.resolve()) in OPEN_PATHS or is_being_written(path) is not None
    ds.attrs["being_written"] = int(live)
    # Derived datasets do not always inherit the closer; closing ``ds`` must close the file.
    # (Not on ``raw`` itself, a recovered file say: its closer would then call itself.)
    if ds is not raw:
        ds.set_close(raw.close)
    return ds


def recover(
    path: str | os.PathLike[str], out: str | os.PathLike[str] | None = None
) -> Path:
    """Rewrite a (possibly interrupted) results file as a plain, trimmed netCDF4 file.

    The complete steps are copied to a temporary file that then replaces ``out`` atomically,
    so a kill during ``recover`` loses nothing.

    Parameters
    ----------
    path : str or Path
        The results file to read.
    out : str or Path, optional
        Where to write; default: replace ``path`` itself.

    Returns
    -------
    Path
        The written file, readable by ``xarray.open_dataset(out, engine="h5netcdf")``.
    """
    src = Path(path)
    dst = Path(out) if out is not None else src
    writer = is_being_written(src)
    if writer is not None or str(src.resolve()) in OPEN_PATHS:
        raise ResultsFileBusy(
            f"results file {src} is being written by {writer or 'this process'}: recover "
            "works on the file of a run that has ended (killed or crashed); wait for the run "
            "to end, or stop it (Ctrl-C, or kill -TERM) and it closes the file itself")
    lock = WriterLock(dst) if dst.resolve() != src.resolve() else WriterLock(src)
    try:
        return _recover(src, dst)
    finally:
        lock.release()


def _recover(src: Path, dst: Path) -> Path:
    tmp = dst.with_name(f".{dst.name}.recover-{os.getpid()}")
    with open_results(src) as ds:
        ds = ds.copy()
        ds.attrs.pop("file_state", None)
        ds.attrs.pop("being_written", None)
        n = int(ds.attrs.pop(STEPS_WRITTEN, ds.sizes.get(TIME, 0)))
        ds.attrs["recovered_steps"] = n
        for var in ds.variables.values():
            # Chunk sizes larger than the trimmed length are invalid for a fixed dimension.
            var.encoding.pop("chunksizes", None)
            var.encoding.pop("unlimited_dims", None)
        try:
            ds.to_netcdf(tmp, engine="h5netcdf", unlimited_dims=[TIME])
            os.replace(tmp, dst)
        except BaseException:
            tmp.unlink(missing_ok=True)
            raise
    return dst
