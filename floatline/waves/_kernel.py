"""Optional compiled wave kinematics (numba): availability, and the entry points that share
the points of one call among threads.

The kernels themselves are in :mod:`floatline.waves._wave_numba`, which imports numba and is
imported here on the first call only, so that importing floatline stays fast and works
without numba. The numpy path of :meth:`floatline.waves.Sea.kinematics` is the reference;
tests compare the two.

The kernels release the GIL, so the points of a large call are cut into one contiguous slice
per thread: the caller computes the last slice, a small pool of threads the others. Our own
pool rather than numba's ``parallel=True``: on this two-core machine numba's fork-safe
"workqueue" layer made the median load evaluation 25 % slower and far more scattered
(quartiles 16–23 ms against 15.8–16.7 ms), and its "omp" layer (GNU OpenMP)
hangs any process forked after the first call. The pool is dropped in a forked child, which
starts its own. ``FLOATLINE_THREADS`` sets the number of threads (default: the cores this
process may run on, capped by a container's CPU quota); 1 computes everything in the
calling thread.
"""

from __future__ import annotations

import importlib.util
import os
import threading
from concurrent.futures import Future, ThreadPoolExecutor, wait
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

#: Below this many point-components a call is not shared (waking a thread costs ~50 µs).
MIN_SHARED_WORK = 40_000


def _default_threads() -> int:
    value = os.environ.get("FLOATLINE_THREADS", "").strip()
    if value:
        try:
            threads = int(value)
        except ValueError:
            threads = 0
        if threads < 1:
            raise ValueError(
                f"FLOATLINE_THREADS = {value!r}: expected a whole number of threads >= 1"
            )
        return threads
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    return max(1, min(cores, _cgroup_cpu_limit() or cores))


def _cgroup_cpu_limit(root: str = "/sys/fs/cgroup") -> int | None:
    """CPUs a container's cgroup allows (quota / period, rounded up); None when unlimited or
    not found. cgroup v2 has "quota period" in cpu.max, v1 two files."""
    def read(path: str) -> str | None:
        try:
            with open(path, encoding="ascii") as fh:
                return fh.read().strip()
        except OSError:
            return None

    v2 = read(f"{root}/cpu.max")
    if v2 is not None:
        quota, _, period = v2.partition(" ")
    else:
        quota = read(f"{root}/cpu/cpu.cfs_quota_us") or "max"
        period = read(f"{root}/cpu/cpu.cfs_period_us") or "100000"
    try:
        q, p = float(quota), float(period)
    except ValueError:  # "max": no limit
        return None
    return max(1, -int(-q // p)) if q > 0 and p > 0 else None


#: Threads that share a large call (the caller included).
THREADS = _default_threads()

_pool: ThreadPoolExecutor | None = None
_pool_lock = threading.Lock()


def _get_pool() -> ThreadPoolExecutor:
    global _pool
    with _pool_lock:
        if _pool is None:
            _pool = ThreadPoolExecutor(max(1, THREADS - 1), thread_name_prefix="floatline-waves")
        return _pool


def _forget_pool() -> None:  # in a forked child: the parent's threads do not exist there
    global _pool, _pool_lock
    _pool = None
    _pool_lock = threading.Lock()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pool)


def _shared(kernel: Any, n: int, m: int, per_point: tuple[Any, ...], shared: tuple[Any, ...],
            outputs: tuple[Any, ...]) -> None:
    """kernel(*per_point, *shared, *outputs) over n points, sliced among ``THREADS``.

    The pool threads run compiled kernels only, which never call back into Python, so a
    pool thread never waits for the pool (which could deadlock it)."""
    threads = min(THREADS, max(1, n * m // MIN_SHARED_WORK), n)
    if threads <= 1:
        kernel(*per_point, *shared, *outputs)
        return
    edges = [n * i // threads for i in range(threads + 1)]

    def part(i: int) -> tuple[Any, ...]:
        sl = slice(edges[i], edges[i + 1])
        return (*(a[sl] for a in per_point), *shared, *(o[sl] for o in outputs))

    pool = _get_pool()
    futures: list[Future[None]] = [pool.submit(kernel, *part(i)) for i in range(threads - 1)]
    try:
        kernel(*part(threads - 1))
    finally:
        wait(futures)  # every slice has stopped writing before anything is raised
    for f in futures:
        f.result()


def kinematics_kernel(
    x: Any, y: Any, z: Any, kx: Any, ky: Any, base: Any, k: Any, a: Any, q: Any, w: Any,
    depth: float, deep: bool, mode: int, r: float, eta: Any, vel: Any, acc: Any, pdyn: Any,
) -> None:
    """Fill η, u, ∂u/∂t, p_dyn at points (arguments of
    :func:`floatline.waves._wave_numba.kinematics`); compiles, or loads numba's on-disk
    cache, on first use."""
    from floatline.waves import _wave_numba

    _shared(_wave_numba.kinematics, x.size, k.size, (x, y, z),
            (kx, ky, base, k, a, q, w, depth, deep, mode, r), (eta, vel, acc, pdyn))


def elevation_kernel(x: Any, y: Any, kx: Any, ky: Any, base: Any, a: Any, r: float,
                     eta: Any) -> None:
    """Fill η at points (arguments of :func:`floatline.waves._wave_numba.elevation`)."""
    from floatline.waves import _wave_numba

    _shared(_wave_numba.elevation, x.size, a.size, (x, y), (kx, ky, base, a, r), (eta,))


def elevation_slope_kernel(x: Any, y: Any, kx: Any, ky: Any, base: Any, a: Any, akx: Any,
                           aky: Any, r: float, eta: Any, gx: Any, gy: Any) -> None:
    """Fill η, ∂η/∂X, ∂η/∂Y at points (arguments of
    :func:`floatline.waves._wave_numba.elevation_slope`)."""
    from floatline.waves import _wave_numba

    _shared(_wave_numba.elevation_slope, x.size, a.size, (x, y), (kx, ky, base, a, akx, aky, r),
            (eta, gx, gy))
