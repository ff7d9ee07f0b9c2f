"""Crash-safe netCDF4 writer for time-domain results, one output step at a time.

How the file survives a SIGKILL
-------------------------------
The file is a netCDF4 (HDF5) file laid out by h5netcdf (dimension scales, ``_Netcdf4Dimid``,
``_NCProperties``), written through h5py in HDF5 *single-writer/multiple-reader* (SWMR) mode:

1. The whole structure -- dimensions, coordinates, static variables, attributes and the empty,
   resizable time-dependent variables -- is built in a hidden temporary file next to ``path``
   (``.<name>.partial-<pid>``). It is flushed, switched to SWMR mode and only then renamed to
   ``path`` (``os.replace`` is atomic on POSIX). So ``path`` never exists in a half-built state;
   a kill during set-up leaves only the hidden temporary file.
2. After that no object or attribute is ever created again (SWMR forbids it). Each flush only
   extends the time-dependent datasets and writes their new rows. HDF5's SWMR mode orders its
   metadata writes so that the file is consistent for a reader at every instant; since a killed
   process loses nothing that it had handed to the operating system, a kill leaves a file in
   one of those consistent states.
3. The number of complete steps is kept in the scalar variable ``steps_written``. It is written
   only after every row of the block and the HDF5 metadata have been flushed, so it never counts
   a step whose data might not be on disk. A kill in the middle of a block leaves some variables
   a few rows longer than others; :func:`floatline.results.open_results` trims every variable to
   ``steps_written``.

A file that was closed normally is a plain netCDF4 file: ``xarray.open_dataset(path,
engine="h5netcdf")`` reads it with every variable exactly ``steps_written`` long. A file whose
writer was killed still carries HDF5's "open for SWMR write" flag, so a plain HDF5 open refuses
it; :func:`~floatline.results.open_results` opens it as a SWMR reader (which HDF5 allows) and
trims it, and :func:`~floatline.results.recover` rewrites it as a plain file. The same reader
works while a run is still writing (live monitoring).

Steps between two flushes are kept in a fixed-size buffer (bounded memory, independent of the
run's duration) and are lost if the process is killed before the next flush.

One writer per file: a writer holds the lock of :mod:`floatline.results.lock` from before it
builds the file until it is closed, so a second writer of the same path is refused
(:class:`~floatline.results.lock.ResultsFileBusy`) instead of replacing the file under the
first. A write that fails (disk full, a file-size limit, a file system gone read-only) raises
:class:`ResultsWriteError`, which says how many steps the file keeps; the writer then stops
writing and releases the file without touching its HDF5 metadata again.
"""

from __future__ import annotations

import json
import math
import os
import time as _time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from hashlib import sha256
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.results.lock import WriterLock

TIME = "time"
STEPS_WRITTEN = "steps_written"

#: Resolved paths of the files that writers of this process hold open. HDF5 shares one open
#: file between all handles of a process, so a reader in the writer's own process cannot tell
#: from the file that it is still being written; it looks here.
OPEN_PATHS: set[str] = set()

#: Default wall-clock interval between flushes [s]. See docs/results.md for the measurement
#: behind it: a flush of a 20-variable step costs a few milliseconds, which is a large fraction
#: of a solver step when paid every step, and negligible once a second.
DEFAULT_FLUSH_INTERVAL = 1.0
#: Default upper bound of the in-memory step buffer [bytes].
DEFAULT_BUFFER_BYTES = 16 * 2**20
#: Default target size of one HDF5 chunk [bytes].
DEFAULT_CHUNK_BYTES = 2**16


def _reason(cause: BaseException) -> str:
    """A short cause of a failed write: the system's words for HDF5's ``errno = N``."""
    import re

    code = getattr(cause, "errno", None)
    found = re.search(r"errno = (\d+)", str(cause))
    if found:
        code = int(found.group(1))
    if isinstance(code, int) and code > 0:
        return os.strerror(code)
    text = str(cause).strip().splitlines()
    return text[0] if text else type(cause).__name__


class ResultsWriteError(OSError):
    """Writing the results file failed (disk full, file-size limit, permissions).

    Attributes
    ----------
    path : Path
        The results file.
    steps_kept : int
        Output steps that the file holds completely (readable with ``open_results``).
    t_kept : float
        Time of the last of them [s] (NaN if none).
    """

    def __init__(self, path: Path, steps_kept: int, t_kept: float, cause: BaseException) -> None:
        reason = _reason(cause)
        self.path = path
        self.steps_kept = steps_kept
        self.t_kept = t_kept
        kept = (f"it keeps {steps_kept} complete output steps, up to t = {t_kept:.6g} s"
                if steps_kept else "it keeps no output step")
        super().__init__(f"writing the results file {path} failed ({reason}; is the disk "
                         f"full or a file-size limit reached?): {kept}; `floatline recover "
                         f"{path}` makes it a plain netCDF file")


@dataclass(frozen=True)
class VariableSpec:
    """Declaration of a time-dependent variable.

    Attributes
    ----------
    name : str
        Variable name in the file, e.g. ``"effective_tension"``.
    dims : tuple of str
        Dimensions after ``time``, e.g. ``("element",)``; each must be a declared coordinate.
    units : str
        Units attribute, e.g. ``"N"``; ``"1"`` for dimensionless.
    long_name : str
        Human-readable description (``long_name`` attribute).
    dtype : str
        Storage type: a float or integer numpy type code (``"f8"`` default, ``"f4"`` halves
        the file).
    attrs : mapping
        Further attributes.
    """

    name: str
    dims: tuple[str, ...]
    units: str
    long_name: str = ""
    dtype: str = "f8"
    attrs: Mapping[str, Any] = field(default_factory=dict)


StaticInput = tuple[Sequence[str], ArrayLike] | tuple[Sequence[str], ArrayLike, Mapping[str, Any]]
CoordInput = int | ArrayLike | tuple[ArrayLike, Mapping[str, Any]]


def _check_name(kind: str, name: object) -> str:
    if not isinstance(name, str) or not name or "/" in name:
        raise ValueError(f"{kind} name {name!r} is invalid: expected a non-empty str without '/'")
    return name


def _as_spec(item: VariableSpec | Sequence[Any] | Mapping[str, Any]) -> VariableSpec:
    if isinstance(item, VariableSpec):
        spec = item
    elif isinstance(item, Mapping):
        spec = VariableSpec(**item)
    else:
        spec = VariableSpec(*item)
    dims = tuple(spec.dims) if not isinstance(spec.dims, str) else (spec.dims,)
    return VariableSpec(spec.name, dims, spec.units, spec.long_name, spec.dtype, dict(spec.attrs))


def _attr_value(key: str, value: Any) -> Any:
    """Convert a Python value into something a netCDF attribute can hold."""
    if isinstance(value, bool | np.bool_):
        return np.int8(value)
    if isinstance(value, str | int | float | np.integer | np.floating):
        return value
    if value is None:
        return "None"
    if isinstance(value, Path):
        return str(value)
    arr = np.asarray(value)
    if arr.ndim == 1 and arr.dtype.kind in "iuf":
        return arr
    if arr.ndim == 1 and arr.dtype.kind == "b":
        return arr.astype(np.int8)
    # Anything else (nested lists, mixed types) is stored as its JSON text.
    try:
        return json.dumps(value, default=str)
    except TypeError as exc:  # pragma: no cover - json with default=str accepts everything
        raise ValueError(f"attribute {key!r}: cannot store value {value!r}") from exc


def _flatten(prefix: str, settings: Mapping[str, Any], out: dict[str, Any]) -> None:
    for key, value in settings.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            _flatten(f"{name}.", value, out)
        else:
            out[name] = _attr_value(name, value)


def pid_alive(pid: int) -> bool:
    """Whether a process ``pid`` exists on this host (one owned by another user counts)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _remove_stale_partials(path: Path) -> None:
    """Delete set-up temporaries of ``path`` left by killed writers (their pid is gone)."""
    for stale in path.parent.glob(f".{path.name}.partial-*"):
        pid = stale.name.rsplit("-", 1)[-1]
        if pid.isdigit() and int(pid) != os.getpid() and not pid_alive(int(pid)):
            stale.unlink(missing_ok=True)


class ResultsWriter:
    """Write a time-domain run to a netCDF4 file as the output steps come, crash-safely.

    Parameters
    ----------
    path : str or Path
        The results file (``.nc``).
    coords : mapping of str to int, array or (array, attrs)
        The static dimensions and their coordinate values, e.g.
        ``{"node": np.arange(101), "component": ["x", "y", "z"], "dof": 6}``. An int declares a
        dimension of that size without coordinate values. ``"time"`` is reserved.
    variables : sequence of VariableSpec (or tuples / dicts with its fields)
        Time-dependent variables; each has dimensions ``("time", *spec.dims)``.
    static : mapping of str to (dims, data) or (dims, data, attrs), optional
        Variables written once, e.g. ``{"initial_position": (("node", "component"), x0,
        {"units": "m"}), "section": (("element",), names)}``. String arrays are allowed.
    aux_coords : mapping, optional
        Like ``static`` but marked as non-index coordinates (e.g. ``arc_length`` along
        ``node``), so that xarray attaches them to the variables.
    attrs : mapping, optional
        Further global attributes.
    model_name : str, optional
        Name of the model (global attribute ``model_name``).
    model_text : str, optional
        The model file's text; stored as ``model_text`` with its SHA-256 in ``model_sha256``.
    settings : mapping, optional
        Analysis settings; stored as JSON in ``settings_json`` and flattened into
        ``setting.<key>`` attributes (nested keys joined by ``.``).
    flush_every : int, optional
        Flush after this many buffered steps. ``1`` makes every step durable at once.
    flush_interval : float, optional
        Flush at the first ``append`` that comes this many wall-clock seconds [s] after the last
        flush (default 1 s). ``None`` disables the time criterion.
    buffer_bytes : int
        Upper bound of the step buffer [bytes]; the buffer is flushed when full.
    chunk_bytes : int
        Target size of one HDF5 chunk of a time-dependent variable [bytes].
    overwrite : bool
        Replace an existing file at ``path`` (default: refuse with ``FileExistsError``).
    fsync : bool
        Also ``fsync`` the file at each flush, so that flushed steps survive a power loss or an
        operating-system crash, not only a killed process. Costs a disk round-trip per flush.
    time_units : str
        Units of the time coordinate (default ``"s"``).

    Notes
    -----
    Use as a context manager, or call :meth:`close`. Steps are made durable by :meth:`flush`;
    only the flushed ones survive a kill. See the module docstring for the crash-safety design.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        coords: Mapping[str, CoordInput],
        variables: Sequence[VariableSpec | Sequence[Any] | Mapping[str, Any]],
        static: Mapping[str, StaticInput] | None = None,
        aux_coords: Mapping[str, StaticInput] | None = None,
        attrs: Mapping[str, Any] | None = None,
        model_name: str | None = None,
        model_text: str | None = None,
        settings: Mapping[str, Any] | None = None,
        flush_every: int | None = None,
        flush_interval: float | None = DEFAULT_FLUSH_INTERVAL,
        buffer_bytes: int = DEFAULT_BUFFER_BYTES,
        chunk_bytes: int = DEFAULT_CHUNK_BYTES,
        overwrite: bool = False,
        fsync: bool = False,
        time_units: str = "s",
    ) -> None:
        import h5netcdf
        import h5py

        self.path = Path(path)
        if flush_every is not None and (not isinstance(flush_every, int) or flush_every < 1):
            raise ValueError(f"flush_every={flush_every!r}: expected a positive int or None")
        if flush_interval is not None and not (
            isinstance(flush_interval, int | float) and flush_interval > 0
        ):
            raise ValueError(f"flush_interval={flush_interval!r}: expected a float > 0 or None")
        if not isinstance(buffer_bytes, int) or buffer_bytes < 1:
            raise ValueError(f"buffer_bytes={buffer_bytes!r}: expected a positive int")
        if not isinstance(chunk_bytes, int) or chunk_bytes < 1:
            raise ValueError(f"chunk_bytes={chunk_bytes!r}: expected a positive int")
        if self.path.is_dir():
            raise IsADirectoryError(f"results file {self.path} is a folder: expected the path "
                                    "of a file (e.g. out/run.nc)")
        if self.path.exists() and not overwrite:
            raise FileExistsError(f"results file {self.path} exists; pass overwrite=True")
        if not self.path.parent.is_dir():
            raise ValueError(f"path={str(path)!r}: directory {self.path.parent} does not exist")
        if not os.access(self.path.parent, os.W_OK | os.X_OK):
            raise PermissionError(f"results file {self.path}: the folder {self.path.parent} "
                                  "is not writable: expected a folder you may write in")

        # ---- validate the layout before touching the disk --------------------------------
        sizes: dict[str, int] = {}
        coord_data: dict[str, tuple[NDArray[Any], dict[str, Any]]] = {}
        for dim, value in coords.items():
            _check_name("coordinate", dim)
            if dim == TIME:
                raise ValueError("coords: 'time' is reserved for the unlimited time dimension")
            if isinstance(value, int | np.integer) and not isinstance(value, bool):
                if value < 1:
                    raise ValueError(f"coords[{dim!r}]={value!r}: expected a size >= 1")
                sizes[dim] = int(value)
                continue
            cattrs: dict[str, Any] = {}
            raw: Any = value
            if isinstance(raw, tuple) and len(raw) == 2 and isinstance(raw[1], Mapping):
                raw, cattrs = raw[0], dict(raw[1])
            arr = np.asarray(raw)
            if arr.ndim != 1 or arr.size < 1:
                raise ValueError(
                    f"coords[{dim!r}] has shape {arr.shape}: expected a 1-D array of labels "
                    "or an int size"
                )
            sizes[dim] = arr.size
            coord_data[dim] = (arr, cattrs)

        specs = [_as_spec(v) for v in variables]
        if not specs:
            raise ValueError("variables: expected at least one time-dependent variable")
        taken = set(sizes) | {TIME, STEPS_WRITTEN}
        for spec in specs:
            _check_name("variable", spec.name)
            if spec.name in taken:
                raise ValueError(f"variable name {spec.name!r} is used twice or is reserved")
            taken.add(spec.name)
            for d in spec.dims:
                if d not in sizes:
                    raise ValueError(
                        f"variable {spec.name!r}: dimension {d!r} is not in coords "
                        f"{sorted(sizes)}"
                    )
            if np.dtype(spec.dtype).kind not in "iuf":
                raise ValueError(
                    f"variable {spec.name!r}: dtype {spec.dtype!r}; expected a float or int type"
                )

        statics: list[tuple[str, tuple[str, ...], NDArray[Any], dict[str, Any], bool]] = []
        for group, is_coord in ((static or {}, False), (aux_coords or {}, True)):
            for name, item in group.items():
                _check_name("static variable", name)
                if name in taken:
                    raise ValueError(f"static variable name {name!r} is used twice or reserved")
                taken.add(name)
                if not isinstance(item, tuple) or len(item) not in (2, 3):
                    raise ValueError(
                        f"static[{name!r}]: expected (dims, data) or (dims, data, attrs)"
                    )
                sdims = (item[0],) if isinstance(item[0], str) else tuple(item[0])
                sdata = np.asarray(item[1])
                sattrs = dict(item[2]) if len(item) == 3 else {}  # type: ignore[misc]
                for d in sdims:
                    if d not in sizes:
                        raise ValueError(
                            f"static variable {name!r}: dimension {d!r} is not in coords"
                        )
                expected = tuple(sizes[d] for d in sdims)
                if sdata.shape != expected:
                    raise ValueError(
                        f"static variable {name!r} has shape {sdata.shape}; expected {expected} "
                        f"for dims {sdims}"
                    )
                statics.append((name, sdims, sdata, sattrs, is_coord))

        self._specs = {s.name: s for s in specs}
        self._shapes = {s.name: tuple(sizes[d] for d in s.dims) for s in specs}
        row_bytes = {
            s.name: max(1, math.prod(self._shapes[s.name])) * np.dtype(s.dtype).itemsize
            for s in specs
        }
        step_bytes = sum(row_bytes.values()) + 8
        capacity = max(1, buffer_bytes // step_bytes)
        if flush_every is not None:
            capacity = min(capacity, flush_every)
        self._capacity = capacity
        self._flush_every = flush_every
        self._flush_interval = flush_interval
        self._fsync = fsync
        self._buffer = {
            s.name: np.empty((capacity, *self._shapes[s.name]), dtype=s.dtype) for s in specs
        }
        self._tbuf = np.empty(capacity, dtype="f8")
        self._n_buffered = 0
        self._n_written = 0
        self._last_t = -math.inf
        self._closed = True  # until the file is fully set up
        self._failed = False
        self._t_written = math.nan

        # ---- one writer per file, then build it in a hidden temporary next to the target --
        self._lock = WriterLock(self.path)
        _remove_stale_partials(self.path)
        tmp = self.path.with_name(f".{self.path.name}.partial-{os.getpid()}")
        try:
            # Chunk cache per dataset: room for a few chunks, bounded [bytes].
            h5 = h5py.File(
                tmp,
                "w",
                libver=("v110", "v110"),
                track_order=True,
                rdcc_nbytes=max(4 * chunk_bytes, 2**20),
            )
        except BaseException:
            self._lock.release()
            raise
        try:
            nc = h5netcdf.File(h5, "w")
            dims: dict[str, int | None] = {TIME: None}
            dims.update(sizes)
            nc.dimensions = dims
            tvar = nc.create_variable(
                TIME, (TIME,), "f8", chunks=(max(1, chunk_bytes // 8),)
            )
            tvar.attrs["units"] = time_units
            tvar.attrs["long_name"] = "time"
            tvar.attrs["standard_name"] = "time"
            for dim, (arr, cattrs) in coord_data.items():
                self._create_static(nc, h5py, dim, (dim,), arr, cattrs)
            coord_names = []
            for name, sdims, sdata, sattrs, is_coord in statics:
                self._create_static(nc, h5py, name, sdims, sdata, sattrs)
                if is_coord:
                    coord_names.append(name)
            for s in specs:
                shape = self._shapes[s.name]
                ct = max(1, min(4096, chunk_bytes // row_bytes[s.name]))
                var = nc.create_variable(
                    s.name, (TIME, *s.dims), s.dtype, chunks=(ct, *shape)
                )
                var.attrs["units"] = s.units
                if s.long_name:
                    var.attrs["long_name"] = s.long_name
                for key, val in s.attrs.items():
                    var.attrs[key] = _attr_value(key, val)
            marker = nc.create_variable(STEPS_WRITTEN, (), "i8")
            marker[...] = 0
            marker.attrs["long_name"] = "number of output steps completely written"
            marker.attrs["comment"] = (
                "Rows of the time dimension beyond this count are incomplete and must be "
                "ignored; floatline.results.open_results trims them."
            )

            gattrs: dict[str, Any] = {}
            from floatline import __version__

            gattrs["title"] = "floatline time-domain results"
            gattrs["floatline_version"] = __version__
            gattrs["created"] = datetime.now(UTC).isoformat(timespec="seconds")
            if coord_names:
                gattrs["coordinates"] = " ".join(coord_names)
            if model_name is not None:
                gattrs["model_name"] = str(model_name)
            if model_text is not None:
                gattrs["model_text"] = str(model_text)
                gattrs["model_sha256"] = sha256(str(model_text).encode()).hexdigest()
            if settings is not None:
                gattrs["settings_json"] = json.dumps(settings, default=str, sort_keys=True)
                _flatten("setting.", settings, gattrs)
            for key, val in (attrs or {}).items():
                gattrs[_check_name("attribute", key)] = _attr_value(key, val)
            for key, val in gattrs.items():
                nc.attrs[key] = val
            nc.close()  # writes _NCProperties; leaves the h5py file open (we passed it in)

            self._h5 = h5
            self._h5s = h5py.h5s
            self._dsets = {s.name: h5[s.name] for s in specs}
            self._tds = h5[TIME]
            self._marker = h5[STEPS_WRITTEN]
            h5.flush()
            h5.swmr_mode = True
            h5.flush()
            os.replace(tmp, self.path)
            if fsync:  # make the rename itself survive a power loss
                dir_fd = os.open(self.path.parent, os.O_RDONLY)
                try:
                    os.fsync(dir_fd)
                finally:
                    os.close(dir_fd)
        except BaseException:
            try:
                h5.close()
            finally:
                tmp.unlink(missing_ok=True)
                self._lock.release()
            raise
        self._closed = False
        self._last_flush = _time.monotonic()
        self._key = str(self.path.resolve())
        OPEN_PATHS.add(self._key)

    @staticmethod
    def _create_static(
        nc: Any,
        h5py: Any,
        name: str,
        dims: tuple[str, ...],
        data: NDArray[Any],
        attrs: Mapping[str, Any],
    ) -> None:
        if data.dtype.kind in "USO":
            values = np.asarray(data, dtype=object)
            var = nc.create_variable(name, dims, h5py.string_dtype(), data=values)
        elif data.dtype.kind == "b":  # netCDF has no boolean type
            var = nc.create_variable(name, dims, "i1", data=data.astype("i1"))
        elif data.dtype.kind in "iuf":
            var = nc.create_variable(name, dims, data.dtype, data=data)
        else:
            raise ValueError(f"static variable {name!r}: unsupported dtype {data.dtype}")
        for key, val in attrs.items():
            var.attrs[key] = _attr_value(key, val)

    def _write_rows(self, ds: Any, n0: int, block: NDArray[Any]) -> None:
        """Extend ``ds`` along time to ``n0 + len(block)`` rows and write ``block`` there.

        Low-level h5py calls: the high-level ``ds[a:b] = x`` builds and caches selection
        objects on every call, which is slower and holds memory.
        """
        shape = block.shape
        ds.id.set_extent((n0 + shape[0], *shape[1:]))
        fspace = ds.id.get_space()
        fspace.select_hyperslab((n0,) + (0,) * (len(shape) - 1), shape)
        mspace = self._h5s.create_simple(shape)
        ds.id.write(mspace, fspace, np.ascontiguousarray(block))

    # ------------------------------------------------------------------------------------
    @property
    def n_written(self) -> int:
        """Number of steps flushed to disk."""
        return self._n_written

    @property
    def n_steps(self) -> int:
        """Number of steps appended (flushed or still buffered)."""
        return self._n_written + self._n_buffered

    @property
    def variables(self) -> dict[str, VariableSpec]:
        """The time-dependent variable declarations, by name."""
        return dict(self._specs)

    @property
    def closed(self) -> bool:
        return self._closed

    @property
    def failed(self) -> bool:
        """Whether a write failed (the file keeps the steps flushed before it)."""
        return self._failed

    def append(self, t: float, values: Mapping[str, ArrayLike]) -> None:
        """Add one output step.

        Parameters
        ----------
        t : float
            Time of the step [s]; must be finite and larger than the previous step's.
        values : mapping of str to array
            One array per declared variable, of shape ``sizes of spec.dims``.
        """
        if self._closed:
            raise ValueError(f"ResultsWriter for {self.path} is closed")
        t = float(t)
        if not math.isfinite(t) or t <= self._last_t:
            raise ValueError(
                f"t={t!r}: expected a finite time larger than the previous step's "
                f"{self._last_t!r}"
            )
        if values.keys() != self._specs.keys():
            missing = sorted(set(self._specs) - set(values))
            extra = sorted(set(values) - set(self._specs))
            raise ValueError(
                f"values for t={t}: missing variables {missing}, undeclared variables {extra}"
            )
        row = self._n_buffered
        for name, value in values.items():
            arr = np.asarray(value)
            if arr.shape != self._shapes[name]:
                raise ValueError(
                    f"values[{name!r}] has shape {arr.shape}; expected {self._shapes[name]} "
                    f"for dims {self._specs[name].dims}"
                )
            self._buffer[name][row] = arr
        self._tbuf[row] = t
        self._n_buffered = row + 1
        self._last_t = t
        if (
            self._n_buffered >= self._capacity
            or (self._flush_every is not None and self._n_buffered >= self._flush_every)
            or (
                self._flush_interval is not None
                and _time.monotonic() - self._last_flush >= self._flush_interval
            )
        ):
            self.flush()

    def flush(self) -> None:
        """Write the buffered steps and make them durable (readable after a kill)."""
        if self._closed:
            raise ValueError(f"ResultsWriter for {self.path} is closed")
        if self._failed:
            raise ResultsWriteError(self.path, self._n_written, self._t_written,
                                    OSError("an earlier write failed"))
        k = self._n_buffered
        if k:
            n0 = self._n_written
            n1 = n0 + k
            try:
                for name, ds in self._dsets.items():
                    self._write_rows(ds, n0, self._buffer[name][:k])
                self._write_rows(self._tds, n0, self._tbuf[:k])
                # Data and metadata first, then the count that declares them complete.
                self._h5.flush()
                self._marker[()] = n1
                self._h5.flush()
                if self._fsync:
                    os.fsync(self._h5.id.get_vfd_handle())
            except (OSError, RuntimeError) as exc:
                self._failed = True
                raise ResultsWriteError(self.path, self._n_written, self._t_written,
                                        exc) from exc
            self._n_written = n1
            self._t_written = float(self._tbuf[k - 1])
            self._n_buffered = 0
        self._last_flush = _time.monotonic()

    def close(self) -> None:
        """Flush the remaining steps and close the file (idempotent)."""
        if self._closed:
            return
        try:
            if not self._failed:
                self.flush()
        finally:
            self._closed = True
            OPEN_PATHS.discard(self._key)
            try:
                if self._failed:
                    self._abandon()
                else:
                    self._h5.close()
            finally:
                self._lock.release()

    def _abandon(self) -> None:
        """Let go of a file whose last write failed, without writing to it again.

        Closing it normally would make HDF5 flush its metadata once more, onto the same full
        disk: that fails again, and HDF5 then crashes the process when it ends. So the file's
        descriptor is first pointed at ``/dev/null`` (``dup2``): HDF5's last writes go
        nowhere and it closes cleanly, and the file on disk stays as the last successful
        flush left it, ``steps_written`` counting its complete steps.
        """
        import contextlib

        with contextlib.suppress(Exception):
            fd = int(self._h5.id.get_vfd_handle())
            null = os.open(os.devnull, os.O_WRONLY)
            try:
                os.dup2(null, fd)
            finally:
                os.close(null)
        with contextlib.suppress(Exception):
            self._h5.close()

    @property
    def t_written(self) -> float:
        """Time of the last flushed step [s] (NaN before the first)."""
        return self._t_written

    def __enter__(self) -> ResultsWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._closed else "open"
        return f"<ResultsWriter {self.path} {state}, {self.n_steps} steps>"



def update_attributes(path: str | os.PathLike[str], attrs: Mapping[str, Any]) -> None:
    """Set global attributes of a closed results file (e.g. the run's quality counts).

    The writer keeps the file in SWMR mode, where no attribute can be added; this reopens
    it for writing once the run is over.
    """
    import h5py

    with _reopened(lambda: h5py.File(path, "r+"), path) as h5:
        for key, val in attrs.items():
            h5.attrs[_check_name("attribute", key)] = _attr_value(key, val)


#: How long a closed file's reopening for writing waits for readers that hold it [s].
REOPEN_WAIT = 30.0


def _reopened(open_file: Any, path: str | os.PathLike[str], wait: float = REOPEN_WAIT) -> Any:
    """``open_file()`` (a reopening of a closed results file for writing), tried again while
    HDF5 refuses it because another process holds the file open for reading (errno 11,
    "unable to lock file": a plot or a script looking at the results as the run ends);
    after ``wait`` seconds the refusal is raised, naming the file."""
    deadline = _time.monotonic() + wait
    pause = 0.02
    while True:
        try:
            return open_file()
        except OSError as exc:  # BlockingIOError among them
            text = str(exc)
            locked = isinstance(exc, BlockingIOError) or (
                "unable to lock file" in text and "errno = 11" in text)
            if not locked:
                raise
            if _time.monotonic() >= deadline:
                raise OSError(
                    f"results file {path}: held open by another process for more than "
                    f"{wait:g} s after the run; the run's quality attributes could not be "
                    "added (its steps are all written)") from exc
            _time.sleep(pause)
            pause = min(2.0 * pause, 0.5)


def write_modes(path: str | os.PathLike[str], modes: Any) -> None:
    """Add natural modes to a closed results file: dimension ``mode``, variables
    ``mode_period`` [s], ``mode_frequency`` [Hz] and ``mode_shape`` (mode, node, dof),
    mass-normalised (translations [m], rotations [rad] per unit modal mass)."""
    import h5netcdf

    period = np.asarray(modes.period, dtype=float)
    shapes = np.asarray(modes.shapes, dtype=float)
    with _reopened(lambda: h5netcdf.File(path, "a"), path) as nc:
        nc.dimensions["mode"] = period.size
        if "dof" not in nc.dimensions:
            nc.dimensions["dof"] = shapes.shape[2]
        mode = nc.create_variable("mode", ("mode",), "i8", data=np.arange(period.size))
        mode.attrs["long_name"] = "natural mode number, lowest frequency first"
        dof = nc.create_variable("dof", ("dof",), h5py_str(), data=np.array(
            ["ux", "uy", "uz", "rx", "ry", "rz"][: shapes.shape[2]], dtype=object))
        dof.attrs["long_name"] = "degree of freedom"
        var = nc.create_variable("mode_period", ("mode",), "f8", data=period)
        var.attrs.update({"units": "s", "long_name": "natural period about the static "
                          "equilibrium"})
        var = nc.create_variable("mode_frequency", ("mode",), "f8",
                                 data=np.asarray(modes.frequency, dtype=float))
        var.attrs.update({"units": "Hz", "long_name": "natural frequency"})
        var = nc.create_variable("mode_shape", ("mode", "node", "dof"), "f8", data=shapes)
        var.attrs.update({"units": "1", "long_name": "mass-normalised mode shape "
                          "(translations in m, rotations in rad, per unit modal mass)"})


def h5py_str() -> Any:
    """The variable-length string type of h5py."""
    import h5py

    return h5py.string_dtype()
