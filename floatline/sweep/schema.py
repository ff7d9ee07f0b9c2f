"""The sweep file: a base model and the variations of it, validated with every problem located.

A sweep file is YAML::

    name: hose-sea-states
    model: hose.yaml                      # the base model file (relative to this file)
    output_dir: hose-sea-states           # default: the sweep file's stem, beside it
    case_name: "hs{hs}_dir{direction_deg}"
    overrides:                            # applied to every case
      analysis.dynamic.duration: 600
    grid:                                 # the product of these lists
      environment.waves.spectrum.hs: [1.0, 2.0, 3.0]
      environment.waves.direction_deg: [0, 45, 90]
    table: cases.csv                      # or a list of mappings; rows x grid
    statistics: {time_range: [100, null]}

Keys of ``overrides``, ``grid`` and of the table's columns are *key paths* into the model
file: mapping keys joined by dots, list items by their 0-based index (``lines.0.elements``;
``lines[0].elements`` is accepted too).

:func:`validate_sweep_text` parses and checks the file against :class:`SweepFile` and raises
:class:`SweepFileError` listing every problem with its key path and line, like model files.
"""

from __future__ import annotations

import re
from typing import Any

import pydantic
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from floatline.model.errors import Problem, format_path, unknown_key
from floatline.model.yamlio import Located, load_yaml

__all__ = ["StatisticsSettings", "SweepFile", "SweepFileError", "parse_key", "validate_sweep_text"]

_KEY_PART = re.compile(r"^[A-Za-z_][A-Za-z0-9_\-]*$|^-?[0-9]+$")


def parse_key(key: str) -> list[str]:
    """Split a key path (``lines.0.elements`` or ``lines[0].elements``) into its parts.

    Parts are returned as strings; whether a part is a list index depends on the model
    data it is applied to (see :func:`floatline.sweep.cases.apply_override`).

    Raises
    ------
    ValueError
        If ``key`` is empty or has an empty or malformed part.
    """
    if not isinstance(key, str) or not key.strip():
        raise ValueError(f"key path {key!r}: expected dotted keys such as "
                         "'environment.waves.spectrum.hs'")
    text = re.sub(r"\[(-?[0-9]+)\]", r".\1", key.strip())
    parts = text.split(".")
    for p in parts:
        if not _KEY_PART.match(p):
            raise ValueError(
                f"key path {key!r}: part {p!r} is not a key or a list index; expected dotted "
                "keys such as 'environment.waves.spectrum.hs' or 'lines.0.elements'"
            )
    return parts


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=False)


class StatisticsSettings(_Strict):
    """What the summary holds of each case (see :func:`floatline.results.statistics`)."""

    variables: list[str] | None = Field(
        None, description="Variables to summarise (default: every time-dependent variable)."
    )
    time_range: tuple[float | None, float | None] | None = Field(
        None, description="[t0, t1] [s] of the samples summarised (null: open end); "
        "e.g. [100, null] skips a start-up transient.",
    )

    @field_validator("time_range")
    @classmethod
    def _ordered(cls, v: tuple[float | None, float | None] | None
                 ) -> tuple[float | None, float | None] | None:
        if v is not None and v[0] is not None and v[1] is not None and not v[0] <= v[1]:
            raise ValueError(f"time_range = {list(v)}: expected t0 <= t1")
        return v


class SweepFile(_Strict):
    """A floatline sweep file."""

    name: str = Field("sweep", description="Name of the sweep (stored in the summary).")
    description: str = Field("", description="Free text.")
    model: str = Field(description="The base model file, relative to the sweep file.")
    output_dir: str | None = Field(
        None, description="Folder of the case files and the summary, relative to the sweep "
        "file (default: the sweep file's name without .yaml, beside it).",
    )
    case_name: str | None = Field(
        None, description="Pattern of the case names: '{key}' is replaced by the case's value "
        "of that key path (or of its last part when that is unambiguous), '{index}' by the "
        "case number, '{case}' by the table's 'case' column; format specs as in Python "
        "('{hs:.1f}', '{index:03d}'). Default 'case{index:03d}', or the table's 'case' "
        "column ('{case}', '{case}_{index:03d}' with a grid).",
    )
    overrides: dict[str, Any] = Field(
        default_factory=dict, description="Key path -> value, applied to every case."
    )
    grid: dict[str, list[Any]] = Field(
        default_factory=dict, description="Key path -> list of values; the cases are their "
        "product (the last key varies fastest).",
    )
    table: str | list[dict[str, Any]] | None = Field(
        None, description="A CSV file (header row: key paths; an optional column 'case' names "
        "the case) or a list of mappings key path -> value; one case per row (times the grid).",
    )
    statistics: StatisticsSettings = Field(
        default_factory=lambda: StatisticsSettings.model_validate({}),
        description="What the summary holds of each case.",
    )

    @field_validator("overrides", "grid")
    @classmethod
    def _keys(cls, v: dict[str, Any]) -> dict[str, Any]:
        for key in v:
            parse_key(key)
        return v

    @field_validator("grid")
    @classmethod
    def _non_empty(cls, v: dict[str, list[Any]]) -> dict[str, list[Any]]:
        for key, values in v.items():
            if len(values) == 0:
                raise ValueError(f"grid key {key!r} has no values: expected a non-empty list")
        return v

    @field_validator("table")
    @classmethod
    def _table(cls, v: str | list[dict[str, Any]] | None) -> str | list[dict[str, Any]] | None:
        if isinstance(v, list):
            if not v:
                raise ValueError("expected at least one row")
            for row in v:
                for key in row:
                    if key != "case":
                        parse_key(key)
        return v

    @model_validator(mode="after")
    def _disjoint(self) -> SweepFile:
        grid = set(self.grid)
        both = grid & set(self.overrides)
        if both:
            raise ValueError(f"keys {sorted(both)} are in both overrides and grid: expected "
                             "each key in one place")
        if isinstance(self.table, list):
            cols = {k for row in self.table for k in row} - {"case"}
            both = cols & (grid | set(self.overrides))
            if both:
                raise ValueError(f"keys {sorted(both)} are in the table and in overrides or "
                                 "grid: expected each key in one place")
        return self


class SweepFileError(ValueError):
    """A sweep file (or one of its cases) is invalid; :attr:`problems` lists every problem.

    Raised before any case is submitted. Each problem names its place: the key path and line
    in the sweep file, or the case, the key path it overrides and the line of the base model.
    """

    def __init__(self, source: str, problems: list[str]) -> None:
        self.source = source
        self.problems = list(problems)
        n = len(self.problems)
        head = f"{source}: {n} problem{'s' if n != 1 else ''} in the sweep"
        shown = self.problems[:50]
        body = "\n".join(f"  - {p}" for p in shown)
        if n > len(shown):
            body += f"\n  ... and {n - len(shown)} more"
        super().__init__(f"{head}\n{body}")


def _message(err: Any, model: type[BaseModel] | None) -> str:
    kind = err["type"]
    msg = str(err["msg"])
    if kind == "extra_forbidden":
        if model is not None:
            return unknown_key(str(err["loc"][-1]), list(model.model_fields))
        return "unknown key"
    if kind == "missing":
        return "required key is missing"
    if kind == "value_error":
        return msg.removeprefix("Value error, ")
    if msg.startswith("Input should be "):
        return "expected " + msg.removeprefix("Input should be ")
    return msg


def _owner(loc: list[str | int]) -> type[BaseModel] | None:
    """The schema class holding the last key of ``loc`` (for unknown-key suggestions)."""
    if len(loc) == 1:
        return SweepFile
    if len(loc) == 2 and loc[0] == "statistics":
        return StatisticsSettings
    return None


def validate_sweep_text(text: str, source: str = "<sweep>") -> tuple[SweepFile, Located]:
    """Parse and validate the text of a sweep file.

    Raises
    ------
    SweepFileError
        Every problem, each with its key path and line.
    """
    try:
        located = load_yaml(text, source)
    except ValueError as exc:  # ModelFileError of a YAML syntax error
        found = getattr(exc, "problems", [str(exc)])
        raise SweepFileError(source, [str(p) for p in found]) from None
    problems: list[Problem] = list(located.duplicates)
    if not isinstance(located.data, dict):
        raise SweepFileError(source, [str(Problem(
            "(top level)", 1, "expected a mapping with the keys model, grid, table, ...",
            located.data))])
    try:
        spec = SweepFile.model_validate(located.data)
    except pydantic.ValidationError as exc:
        for err in exc.errors(include_url=False):
            loc = _clean_loc(list(err["loc"]), located.data)
            path = format_path(loc)
            line = located.line_of(loc)
            if err["type"] == "missing":
                problems.append(Problem(path, line, "required key is missing", has_value=False))
            else:
                found, value = located.value_at(loc)
                problems.append(Problem(path, line, _message(err, _owner(list(loc))),
                                        value if found else err.get("input")))
        raise SweepFileError(source, [str(p) for p in _merge(problems)]) from None
    if problems:
        raise SweepFileError(source, [str(p) for p in problems])
    return spec, located


def _merge(problems: list[Problem]) -> list[Problem]:
    """Failed alternatives of one value (a union) become one problem listing them all."""
    by_path: dict[str, list[Problem]] = {}
    for p in problems:
        by_path.setdefault(p.path, []).append(p)
    out = []
    for path, ps in by_path.items():
        msg = "; or ".join(dict.fromkeys(p.message for p in ps))
        out.append(Problem(path, ps[0].line, msg, ps[0].value, ps[0].has_value))
    return out


def _clean_loc(loc: list[str | int], data: Any) -> list[str | int]:
    """Drop pydantic's union-member names (``str``, ``list[...]``) from an error location."""
    out: list[str | int] = []
    cur = data
    for part in loc:
        if isinstance(cur, dict) and part in cur:
            out.append(part)
            cur = cur[part]
        elif isinstance(cur, list) and isinstance(part, int) and -len(cur) <= part < len(cur):
            out.append(part)
            cur = cur[part]
        elif isinstance(part, str) and (part in _PLAIN_TAGS or re.search(r"[\[\](), ]", part)):
            continue
        else:
            out.append(part)
            cur = None
    return out


# pydantic's names of union members of plain types, which are not keys of the file
_PLAIN_TAGS = {"str", "int", "float", "bool", "none"}
