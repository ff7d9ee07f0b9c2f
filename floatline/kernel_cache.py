"""numba's on-disk cache of floatline's compiled kernels, kept consistent with their sources.

numba checks a cached function against the source stamp of its own module alone: its
invalidation does not see changes of symbols defined in another file (numba documentation,
"Notes on Caching", cache limitations).
floatline's kernels call one another across modules (the hook's one call,
:mod:`floatline.coupling._fused_kernel`, is built with the strip loads of
:mod:`floatline.coupling._circle_kernels` and the wave sums of
:mod:`floatline.waves._wave_numba` inside it). So an edit of a callee, or a reinstall that
changes it, would leave the caller's stale entry in use. Every kernel module calls
:func:`refresh_kernel_caches` when it is imported. The first call of a process drops the
entries written for other sources. Entries that numba keeps outside floatline's own
directories (its user-wide cache, where the package's are not writable) are not checked.
This module imports nothing of floatline, so that every layer may use it.
"""

from __future__ import annotations

import importlib.util
import os

#: Modules whose compiled kernels numba caches on disk (``cache=True``).
CACHED_KERNEL_MODULES = (
    "floatline.waves._wave_numba",
    "floatline.fem._beam_kernel",
    "floatline.fem._fem_kernels",
    "floatline.fem._block_lu",
    "floatline.coupling._circle_kernels",
    "floatline.coupling._fused_kernel",
    "floatline.analysis._step_kernel",
)

#: ... and those compiled only by the models that use them (radiation with memory), which
#: a first run therefore need not find cached
CACHED_WHEN_USED = ("floatline.coupling._memory_kernel",)

#: Every module whose source goes into a cached kernel: the cached modules, those whose
#: compiled functions they call (their code is built into the caller's cache entry) and
#: those they take constants from. numba checks a cache entry against its own module's
#: source stamp alone, so an edit of a callee (``_circle_kernels`` under ``_fused_kernel``,
#: say) would leave the caller's stale entry in use: :func:`refresh_kernel_caches` drops
#: every entry when any of these sources changed since they were written.
KERNEL_SOURCES = (*CACHED_KERNEL_MODULES, *CACHED_WHEN_USED,
                  "floatline.waves._trig", "floatline.waves._kernel")

#: The file, in each directory that holds cache entries, naming the sources they came from.
STAMP_NAME = "floatline-kernels.stamp"

_refreshed = False


def kernel_sources_digest(modules: tuple[str, ...] = KERNEL_SOURCES) -> str:
    """SHA-256 of the names and sources of ``modules`` (those found)."""
    import hashlib
    from pathlib import Path

    digest = hashlib.sha256()
    for name in modules:
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            continue
        digest.update(name.encode())
        digest.update(Path(spec.origin).read_bytes())
    return digest.hexdigest()


def refresh_kernel_caches(force: bool = False) -> int:
    """Delete numba's cache entries of the kernel modules where the sources have changed
    since they were written (the stamp file beside them names another digest, or is
    missing: entries written before the stamps), and stamp every cache directory with the
    digest of these sources, a new one too; returns the number of files deleted. Done
    once per process (``force``: again); a directory that cannot be written is left as it
    is (numba then keeps its entries in its own user cache directory)."""
    global _refreshed
    if _refreshed and not force:
        return 0
    _refreshed = True
    from pathlib import Path

    digest = kernel_sources_digest()
    root = os.environ.get("NUMBA_CACHE_DIR")
    stems: dict[Path, set[str]] = {}  # cache directory -> module file stems cached there
    for name in (*CACHED_KERNEL_MODULES, *CACHED_WHEN_USED):
        spec = importlib.util.find_spec(name)
        if spec is None or spec.origin is None:
            continue
        origin = Path(spec.origin)
        if root:  # where numba puts this source directory's entries under NUMBA_CACHE_DIR
            from numba.core.caching import UserProvidedCacheLocator

            where = Path(root) / UserProvidedCacheLocator.get_suitable_cache_subpath(
                str(origin))
        else:
            where = origin.parent / "__pycache__"
        stems.setdefault(where, set()).add(origin.stem)
    deleted = 0
    for where, names in stems.items():
        stamp = where / STAMP_NAME
        try:
            # a directory numba has not made yet is made with its stamp, so that the
            # entries this process writes there are known to be of these sources
            where.mkdir(parents=True, exist_ok=True)
            if stamp.is_file() and stamp.read_text().strip() == digest:
                continue
            for f in where.glob("*.nb[ic]"):
                if f.name.split(".", 1)[0] in names:
                    f.unlink()
                    deleted += 1
            stamp.write_text(digest + "\n")
        except OSError:
            continue
    return deleted
