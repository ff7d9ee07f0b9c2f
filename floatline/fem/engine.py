"""Which compute engine the FE kernels use.

numba is optional (not a declared dependency of floatline). When it is installed the
element loops (beam, bar), the scatter into the global matrix, the block rotations and
the nodal rotation update run as compiled loops; otherwise the numpy paths, which are the
reference, run. Setting the environment variable ``FLOATLINE_NUMBA=0`` forces numpy (to
test the fallback as CI without numba sees it).
"""

from __future__ import annotations

import importlib
import importlib.util
import os
from typing import Any

from floatline.kernel_cache import CACHED_KERNEL_MODULES, refresh_kernel_caches

#: True when the compiled kernels are used.
NUMBA_AVAILABLE: bool = (
    importlib.util.find_spec("numba") is not None and os.environ.get("FLOATLINE_NUMBA", "1") != "0"
)


__all__ = ["CACHED_KERNEL_MODULES", "NUMBA_AVAILABLE", "kernel", "kernels_cached",
           "refresh_kernel_caches"]


def kernels_cached() -> bool:
    """True when numba's on-disk cache holds every module of :data:`CACHED_KERNEL_MODULES`
    (an index file ``<module>.<function>-<line>.pyXY.nbi`` anywhere under
    ``NUMBA_CACHE_DIR`` when it is set, where numba then looks alone, else next to the
    module); False means the first run compiles them (about 35 s)."""
    if not NUMBA_AVAILABLE:
        return True
    from pathlib import Path

    refresh_kernel_caches()
    root = os.environ.get("NUMBA_CACHE_DIR")
    for name in CACHED_KERNEL_MODULES:
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            continue
        origin = Path(spec.origin)
        pattern = f"{origin.stem}.*.nbi"
        if root:
            if Path(root).is_dir() and any(Path(root).rglob(pattern)):
                continue
            return False
        here = origin.parent / "__pycache__"
        if here.is_dir() and any(here.glob(pattern)):
            continue
        return False
    return True


_KERNELS: dict[tuple[str, str], Any] = {}


def kernel(module: str, name: str) -> Any:
    """The compiled function ``name`` of ``module``, imported on first use (the kernel
    modules import numba) and then kept: an ``import`` statement in a function called
    every iteration costs microseconds each time, this a dictionary look-up."""
    key = (module, name)
    found = _KERNELS.get(key)
    if found is None:
        found = _KERNELS[key] = getattr(importlib.import_module(module), name)
    return found
