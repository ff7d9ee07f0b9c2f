"""Problems found in a model file, each with its place, and the error that lists them all."""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from dataclasses import dataclass


def unknown_key(key: str, known: Sequence[str]) -> str:
    """The message for an unknown key: the keys expected there and the close matches."""
    close = difflib.get_close_matches(key, list(known), n=3, cutoff=0.6)
    hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
    return f"unknown key: expected one of {', '.join(known)}{hint}"


def format_path(loc: Sequence[str | int]) -> str:
    """``('lines', 0, 'geometry', 'start')`` -> ``lines[0].geometry.start``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _short(value: object, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


@dataclass(frozen=True)
class Problem:
    """One problem in a model file.

    Attributes
    ----------
    path : str
        Key path, e.g. ``lines[0].geometry.radius``.
    line : int or None
        1-based line in the file where the key (or its parent, for a missing key) is.
    message : str
        What was expected.
    value : object
        The offending value (``MISSING`` for a missing key).
    """

    path: str
    line: int | None
    message: str
    value: object = None
    has_value: bool = True

    def __str__(self) -> str:
        where = f" (line {self.line})" if self.line is not None else ""
        val = f": value {_short(self.value)}" if self.has_value else ""
        return f"{self.path}{where}{val}: {self.message}"


class ModelFileError(ValueError):
    """A model file is invalid; :attr:`problems` lists every problem found.

    Raised before any computation starts. ``str(error)`` is a readable report, one problem
    per line, each with the key path, the line in the file, the value and what was expected.
    """

    def __init__(self, source: str, problems: Sequence[Problem]) -> None:
        self.source = source
        self.problems = list(problems)
        n = len(self.problems)
        head = f"{source}: {n} problem{'s' if n != 1 else ''} in the model file"
        body = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(f"{head}\n{body}")
