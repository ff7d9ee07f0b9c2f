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
