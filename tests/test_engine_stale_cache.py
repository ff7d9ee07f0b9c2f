"""numba checks a cached kernel against its own module's source alone: an edit of a kernel
it calls would leave its entry stale. floatline drops the kernels' entries when any kernel
source has changed since they were written (``kernel_cache.refresh_kernel_caches``)."""

from __future__ import annotations

import pytest

import floatline.kernel_cache as engine


def _where(tmp_path, module: str):
    """The directory numba keeps ``module``'s entries in under NUMBA_CACHE_DIR."""
    import importlib.util
    from pathlib import Path

    from numba.core.caching import UserProvidedCacheLocator

    origin = importlib.util.find_spec(module).origin
    return Path(tmp_path) / UserProvidedCacheLocator.get_suitable_cache_subpath(origin)


def _cache_dir(tmp_path, monkeypatch):
    pytest.importorskip("numba")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    coupling = _where(tmp_path, "floatline.coupling._fused_kernel")
    fem = _where(tmp_path, "floatline.fem._beam_kernel")
    entries = [coupling / "_fused_kernel.circle_line_terms-203.py311.nbi",
               coupling / "_fused_kernel.circle_line_terms-203.py311.1.nbc",
               fem / "_beam_kernel.beam_kernel-170.py311.nbi"]
    other = coupling / "someone_else.f-1.py311.nbi"  # not floatline's: kept
    for f in [*entries, other]:
        f.parent.mkdir(exist_ok=True)
        f.write_bytes(b"x")
    return entries, other


def test_entries_without_a_stamp_are_dropped_and_the_stamp_written(tmp_path, monkeypatch):
    entries, other = _cache_dir(tmp_path, monkeypatch)
    assert engine.refresh_kernel_caches(force=True) == len(entries)
    assert not any(f.exists() for f in entries) and other.exists()
    for f in entries:
        assert (f.parent / engine.STAMP_NAME).read_text().strip() == (
            engine.kernel_sources_digest())


def test_entries_of_the_same_sources_are_kept(tmp_path, monkeypatch):
    entries, _ = _cache_dir(tmp_path, monkeypatch)
    for f in entries:
        (f.parent / engine.STAMP_NAME).write_text(engine.kernel_sources_digest() + "\n")
    assert engine.refresh_kernel_caches(force=True) == 0
    assert all(f.exists() for f in entries)


def test_a_changed_callee_source_drops_the_callers_entries(tmp_path, monkeypatch):
    """The digest covers the modules whose functions the cached ones call: a different
    source of _circle_kernels alone (here: a stamp written for other sources) drops the
    entries of _fused_kernel, whose own file did not change."""
    entries, _ = _cache_dir(tmp_path, monkeypatch)
    assert "floatline.coupling._circle_kernels" in engine.KERNEL_SOURCES
    before = engine.kernel_sources_digest(tuple(m for m in engine.KERNEL_SOURCES
                                                if m != "floatline.coupling._circle_kernels"))
    assert before != engine.kernel_sources_digest()
    for f in entries:
        (f.parent / engine.STAMP_NAME).write_text(before + "\n")
    assert engine.refresh_kernel_caches(force=True) == len(entries)
    assert not any(f.exists() for f in entries)


def test_a_cache_directory_not_made_yet_gets_its_stamp(tmp_path, monkeypatch):
    """A fresh install: numba has written nothing yet. The stamp is written now, so that
    the entries compiled in this process are not taken for stale ones by the next."""
    pytest.importorskip("numba")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    where = _where(tmp_path, "floatline.coupling._fused_kernel")
    assert not where.exists()
    assert engine.refresh_kernel_caches(force=True) == 0
    assert (where / engine.STAMP_NAME).read_text().strip() == engine.kernel_sources_digest()
    entry = where / "_fused_kernel.circle_line_terms-203.py311.nbi"
    entry.write_bytes(b"x")  # compiled after the check
    assert engine.refresh_kernel_caches(force=True) == 0  # the next process keeps it
    assert entry.exists()
