"""One writer per results file: an advisory lock held for as long as a writer is open.

The lock is ``flock`` on a hidden file beside the results file (``.<name>.lock``), which
holds the writer's process id and host. The operating system releases it when the writer's
process ends in any way (a SIGKILL included), so a stale lock file never blocks anyone:
what counts is whether a process holds the lock, not whether the file exists.

A second writer of the same path (another run, another sweep case with the same output)
is refused with :class:`ResultsFileBusy`, and so is :func:`floatline.results.recover` on
a file that is still being written.
"""

from __future__ import annotations

import os
import socket
from pathlib import Path
from typing import IO

try:  # POSIX; on other systems the lock is a no-op
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]


class ResultsFileBusy(RuntimeError):
    """The results file is being written by another process (or another writer here)."""


def lock_path(path: str | os.PathLike[str]) -> Path:
    """The lock file of the results file ``path``."""
    p = Path(path)
    return p.with_name(f".{p.name}.lock")


def _holder(lock: Path) -> str:
    try:
        text = lock.read_text(encoding="utf-8").strip()
    except OSError:
        return "another process"
    return f"process {text}" if text else "another process"


class WriterLock:
    """The exclusive lock of one results file; :meth:`release` (or process exit) frees it."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self.file = lock_path(self.path)
        self._fh: IO[str] | None = None
        if fcntl is None:  # pragma: no cover
            return
        for _ in range(10):
            fh = open(self.file, "a+", encoding="utf-8")  # noqa: SIM115 - held until release
            try:
                fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                fh.close()
                raise ResultsFileBusy(
                    f"results file {self.path} is being written by {_holder(self.file)}: "
                    "expected one writer per file; choose another output file (-o) or wait "
                    "for that run to end"
                ) from None
            # The previous holder may have removed the file between our open and our lock:
            # then we hold a lock on a deleted file; open it again.
            try:
                same = os.path.samestat(os.fstat(fh.fileno()), os.stat(self.file))
            except FileNotFoundError:
                same = False
            if same:
                fh.seek(0)
                fh.truncate()
                fh.write(f"{os.getpid()} on {socket.gethostname()}")
                fh.flush()
                self._fh = fh
                return
            fh.close()
        raise ResultsFileBusy(f"results file {self.path}: could not take its lock {self.file}")

    def release(self) -> None:
        """Remove the lock file and free the lock (idempotent)."""
        if self._fh is None:
            return
        try:
            self.file.unlink(missing_ok=True)
        finally:
            self._fh.close()  # closing the descriptor releases the flock
            self._fh = None


def is_being_written(path: str | os.PathLike[str]) -> str | None:
    """Who writes ``path`` now (``"process 123 on host"``), or None if nobody does."""
    if fcntl is None:  # pragma: no cover
        return None
    lock = lock_path(path)
    if not lock.exists():
        return None
    try:
        fh = open(lock, encoding="utf-8")  # noqa: SIM115
    except OSError:
        return None
    try:
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_SH | fcntl.LOCK_NB)
        except BlockingIOError:
            return _holder(lock)
        fcntl.flock(fh.fileno(), fcntl.LOCK_UN)
        return None
    finally:
        fh.close()
