"""Small, fast files of the case folder: the statistics of a case and the check of its results.

A sweep reads the statistics of every case each time it builds its summary, and checks every
results file each time it is run again, so both must be cheap for thousands of cases. Through
xarray's h5netcdf backend one open costs about 0.4 s on this machine (measured: 0.39 s for
``open_results`` of a 30-step results file, 0.42 s for ``open_dataset`` of a statistics file,
against 0.02 s to read the whole results file with h5py), so these go through h5py directly:

- :func:`save_dataset` / :func:`load_dataset`: an :class:`xarray.Dataset` of plain numeric and
  string arrays as HDF5 datasets, each with its dimensions (JSON) and attributes (JSON).
- :func:`results_complete`: whether a results file was closed normally and holds the run of a
  given model text. A normally closed file opens as plain HDF5; a file whose writer was killed
  keeps the "open for SWMR write" flag and a plain open refuses it (see
  :mod:`floatline.results.writer`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

__all__ = ["load_dataset", "results_complete", "save_dataset"]

_FORMAT = "floatline-sweep-dataset-1"


def save_dataset(ds: xr.Dataset, path: str | os.PathLike[str]) -> None:
    """Write ``ds`` (numeric and string variables only) to ``path``, replacing it atomically."""
    import h5py

    target = Path(path)
    tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}")
    try:
        with h5py.File(tmp, "w", track_order=True) as f:
            f.attrs["format"] = _FORMAT
            f.attrs["attrs"] = json.dumps(ds.attrs, default=str)
            f.attrs["coords"] = json.dumps([str(c) for c in ds.coords])
            for name, var in ds.variables.items():
                data = np.asarray(var.values)
                if data.dtype.kind == "U":
                    dset = f.create_dataset(str(name), data=data.astype(object),
                                            dtype=h5py.string_dtype())
                elif data.dtype.kind in "biuf":
                    dset = f.create_dataset(str(name), data=data)
                else:
                    raise ValueError(f"variable {name!r} has dtype {data.dtype}: expected "
                                     "numbers or strings")
                dset.attrs["dims"] = json.dumps(list(var.dims))
                dset.attrs["attrs"] = json.dumps(var.attrs, default=str)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def load_dataset(path: str | os.PathLike[str]) -> xr.Dataset:
    """Read a dataset written by :func:`save_dataset`.

    Raises
    ------
    ValueError
        If ``path`` is not such a file.
    """
    import h5py

    with h5py.File(path, "r") as f:
        if f.attrs.get("format") != _FORMAT:
            raise ValueError(f"{path} is not a floatline sweep dataset (format "
                             f"{f.attrs.get('format')!r}, expected {_FORMAT!r})")
        coords = set(json.loads(f.attrs["coords"]))
        variables: dict[str, Any] = {}
        for name, dset in f.items():
            data = dset[()]
            if h5py.check_string_dtype(dset.dtype) is not None:
                data = np.array([x.decode() if isinstance(x, bytes) else str(x)
                                 for x in np.ravel(data)], dtype=str).reshape(np.shape(data))
            variables[name] = xr.Variable(json.loads(dset.attrs["dims"]), data,
                                          json.loads(dset.attrs["attrs"]))
        attrs = json.loads(f.attrs["attrs"])
    return xr.Dataset({k: v for k, v in variables.items() if k not in coords},
                      coords={k: v for k, v in variables.items() if k in coords}, attrs=attrs)


def results_complete(path: str | os.PathLike[str], model_sha256: str) -> bool:
    """Whether ``path`` is a normally closed results file of the model with that SHA-256."""
    import h5py

    try:
        with h5py.File(path, "r") as f:
            sha = f.attrs.get("model_sha256")
            if isinstance(sha, bytes):
                sha = sha.decode()
            return bool(sha == model_sha256 and "steps_written" in f)
    except (OSError, ValueError):
        return False
