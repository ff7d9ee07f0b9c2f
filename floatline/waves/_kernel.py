"""Optional compiled wave kinematics (numba): availability, constants and the entry points.

The kernels themselves are in :mod:`floatline.waves._wave_numba`, which imports numba and is
imported here on the first call only, so that importing floatline stays fast and works
without numba. The numpy path of :meth:`floatline.waves.Sea.kinematics` is the reference;
tests compare the two.

The compiled kernels are threaded over points. numba's default "workqueue" threading layer
must not be entered by two Python threads at once, so the calls are serialised by a lock:
two threads of one process then take turns on the same cores instead of aborting.
"""

from __future__ import annotations

import importlib.util
import threading
from typing import Any


def _numba_available() -> bool:
    try:
        return importlib.util.find_spec("numba") is not None
    except (ImportError, ValueError):  # e.g. numba blocked by sys.modules["numba"] = None
        return False


#: numba is optional (not a declared dependency of floatline).
AVAILABLE = _numba_available()

#: Wave-zone codes of the kernel (same meaning as floatline.waves.WaveZone).
WHEELER, VERTICAL, EXTRAPOLATED, AIRY = 0, 1, 2, 3

_LOCK = threading.Lock()


def kinematics_kernel(*args: Any) -> None:
    """Fill η, u, ∂u/∂t, p_dyn at points (see :func:`floatline.waves._wave_numba.kinematics`
    for the arguments); compiles, or loads numba's on-disk cache, on first use."""
    from floatline.waves import _wave_numba

    with _LOCK:
        _wave_numba.kinematics(*args)


def elevation_kernel(*args: Any) -> None:
    """Fill η at points (see :func:`floatline.waves._wave_numba.elevation`)."""
    from floatline.waves import _wave_numba

    with _LOCK:
        _wave_numba.elevation(*args)
