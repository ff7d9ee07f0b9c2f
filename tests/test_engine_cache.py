"""The first-run compile is announced when numba's cache lacks a kernel module."""

from __future__ import annotations

import floatline.fem.engine as engine


def test_a_module_without_cache_files_reads_as_not_cached(monkeypatch) -> None:
    monkeypatch.setattr(engine, "NUMBA_AVAILABLE", True)
    monkeypatch.setattr(engine, "CACHED_KERNEL_MODULES", ("floatline.constants",))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    assert engine.kernels_cached() is False


def test_cache_files_under_numba_cache_dir_count(monkeypatch, tmp_path) -> None:
    monkeypatch.setattr(engine, "NUMBA_AVAILABLE", True)
    monkeypatch.setattr(engine, "CACHED_KERNEL_MODULES", ("floatline.constants",))
    (tmp_path / "deep").mkdir()
    (tmp_path / "deep" / "constants.kernel-10.py311.nbi").write_bytes(b"")
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert engine.kernels_cached() is True


def test_with_numba_cache_dir_set_only_that_directory_counts(monkeypatch, tmp_path) -> None:
    """numba looks only under NUMBA_CACHE_DIR when it is set: cache files next to the
    module (a run without it) then do not make the kernels cached."""
    monkeypatch.setattr(engine, "NUMBA_AVAILABLE", True)
    monkeypatch.setattr(engine, "CACHED_KERNEL_MODULES", ("floatline.fem._fem_kernels",))
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    beside = engine.kernels_cached()  # this checkout's __pycache__, after the tests compiled
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))  # empty
    assert engine.kernels_cached() is False
    if beside:  # the same files, moved under the directory, count again
        (tmp_path / "sub").mkdir()
        (tmp_path / "sub" / "_fem_kernels.scatter_add-20.py311.nbi").write_bytes(b"")
        assert engine.kernels_cached() is True
