"""The warnings of a run, once each: collected, reported as they come, counted and stored.

Python's warnings raised while a run computes (validity limits of the load model, say) are
recorded instead of printed, so that each reaches the user once, through one channel (the
command line prints them; a sweep records them with the case's name), and the results file
keeps their count and text (attributes ``warnings`` and ``warning_messages``).
"""

from __future__ import annotations

import json
import logging
import warnings
from collections.abc import Callable
from typing import Any


def quiet_library_logger() -> None:
    """Give the ``floatline`` logger a null handler (the library convention).

    floatline's modules both warn and log a validity limit; without any handler Python's
    last-resort handler prints every such log record, so that each warning reached the
    terminal twice. Applications that configure logging still get the records.
    """
    logger = logging.getLogger("floatline")
    if not any(isinstance(h, logging.NullHandler) for h in logger.handlers):
        logger.addHandler(logging.NullHandler())


quiet_library_logger()


class WarningLog:
    """Warnings of one run, in order, each message once.

    Parameters
    ----------
    report : callable or None
        Called with each new message as it comes. None: the messages are re-issued as Python
        warnings by :meth:`flush_deferred` (when the run is over, outside the recording).
    """

    def __init__(self, report: Callable[[str], None] | None) -> None:
        self.report = report
        self.messages: list[str] = []
        self._seen: set[str] = set()
        self._taken = 0
        self._deferred: list[tuple[str, type[Warning] | None]] = []

    def known(self, text: str) -> None:
        """Count a warning that the user has already been shown (model-file warnings)."""
        if text not in self._seen:
            self._seen.add(text)
            self.messages.append(text)

    def add(self, text: str, category: type[Warning] | None = None) -> None:
        """A new warning: stored, and reported unless it came before. ``category``: the
        Python warning class it is re-issued as (default :class:`RunWarning`)."""
        if text in self._seen:
            return
        self._seen.add(text)
        self.messages.append(text)
        if self.report is not None:
            self.report(text)
        else:
            self._deferred.append((text, category))

    def take(self, caught: list[warnings.WarningMessage]) -> None:
        """Add the warnings recorded since the last call."""
        for w in caught[self._taken:]:
            if issubclass(w.category, DeprecationWarning | PendingDeprecationWarning):
                continue
            self.add(str(w.message), w.category)
        self._taken = len(caught)

    def flush_deferred(self) -> None:
        """Re-issue the deferred messages as Python warnings (once each)."""
        from floatline.model.run import RunWarning

        for text, category in self._deferred:
            warnings.warn(text, category or RunWarning, stacklevel=3)
        self._deferred.clear()

    def attributes(self) -> dict[str, Any]:
        """The results-file attributes: count and messages (JSON list)."""
        return {"warnings": len(self.messages),
                "warning_messages": json.dumps(self.messages)}
