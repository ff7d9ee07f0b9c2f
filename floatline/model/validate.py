"""Schema validation of a model file with every problem located in the file.

:func:`validate_text` parses the YAML, validates it against :class:`~floatline.model.schema.
ModelFile` and turns each pydantic error into a :class:`~floatline.model.errors.Problem`
with the key path, the line, the value and what was expected. An unknown key gets the
closest known keys of its mapping as a suggestion.
"""

from __future__ import annotations

import re
import types
import typing
from collections.abc import Sequence
from typing import Any

import pydantic
from pydantic import BaseModel

from floatline.model.errors import ModelFileError, Problem, format_path, unknown_key
from floatline.model.schema import ModelFile
from floatline.model.yamlio import Located, load_yaml


def _unwrap(tp: Any) -> list[Any]:
    """The candidate classes/types inside Annotated / Optional / Union / list / dict."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        out: list[Any] = []
        for a in typing.get_args(tp):
            out.extend(_unwrap(a))
        return out
    return [tp]


def _model_at(loc: Sequence[str | int]) -> type[BaseModel] | None:
    """The schema class of the mapping at ``loc`` (pydantic's loc, tags included)."""
    cur = _annotation_at(loc)
    for c in _unwrap(cur):
        if isinstance(c, type) and issubclass(c, BaseModel):
            return c
    return None


def _tags_at(loc: Sequence[str | int]) -> list[str]:
    """The `type` values accepted by the tagged union at ``loc``."""
    tags: list[str] = []
    for c in _unwrap(_annotation_at(loc)):
        if isinstance(c, type) and issubclass(c, BaseModel) and "type" in c.model_fields:
            for a in _unwrap(c.model_fields["type"].annotation):
                tags.extend(str(x) for x in typing.get_args(a))
    return tags


def _annotation_at(loc: Sequence[str | int]) -> Any:
    """The schema annotation at ``loc`` (pydantic's loc, tags included), None if unknown."""
    cur: Any = ModelFile
    for part in loc:
        cands = _unwrap(cur)
        nxt: Any = None
        for c in cands:
            origin = typing.get_origin(c)
            if isinstance(c, type) and issubclass(c, BaseModel) and isinstance(part, str):
                if part in c.model_fields:
                    nxt = c.model_fields[part].annotation
                    break
            elif origin is list and isinstance(part, int):
                nxt = typing.get_args(c)[0]
                break
            elif origin is dict and isinstance(part, str):
                nxt = typing.get_args(c)[1]
                break
        if nxt is None:
            # a union tag: pick the member whose `type` literal equals it
            for c in cands:
                if isinstance(c, type) and issubclass(c, BaseModel) and "type" in c.model_fields:
                    lit = typing.get_args(_unwrap(c.model_fields["type"].annotation)[0])
                    if part in lit:
                        nxt = c
                        break
        if nxt is None:
            return None
        cur = nxt
    return cur


def _clean_loc(loc: Sequence[str | int], located: Located) -> list[str | int]:
    """Drop the parts of a pydantic loc that are not keys in the file (union tags)."""
    out: list[str | int] = []
    cur = located.data
    for part in loc:
        if isinstance(cur, dict) and part in cur:
            out.append(part)
            cur = cur[part]
        elif isinstance(cur, list) and isinstance(part, int) and -len(cur) <= part < len(cur):
            out.append(part)
            cur = cur[part]
        elif isinstance(cur, dict | list):
            # a tag (skip) or a missing key (keep: it names what is missing)
            if isinstance(part, str) and part in _TAG_NAMES:
                continue
            out.append(part)
            cur = None
        else:
            if isinstance(part, str) and part in _TAG_NAMES:
                continue
            out.append(part)
    return out


def _tag_names() -> set[str]:
    names: set[str] = set()
    seen: set[type] = set()

    def visit(tp: Any) -> None:
        for c in _unwrap(tp):
            origin = typing.get_origin(c)
            if origin in (list, dict):
                for a in typing.get_args(c):
                    visit(a)
            if isinstance(c, type) and issubclass(c, BaseModel) and c not in seen:
                seen.add(c)
                if "type" in c.model_fields:
                    for a in _unwrap(c.model_fields["type"].annotation):
                        names.update(str(x) for x in typing.get_args(a))
                for f in c.model_fields.values():
                    visit(f.annotation)

    visit(ModelFile)
    # pydantic's names for union members of plain types
    names.update({"list[float]", "str", "float", "int", "literal", "list[literal]",
                  "function-plain[_point_or_ref()]", "function-after[_check_node_ref(), str]"})
    return names


_TAG_NAMES = _tag_names()


def _message(err: Any, loc: Sequence[str | int]) -> str:
    kind = err["type"]
    msg = str(err["msg"])
    ctx = err.get("ctx") or {}
    if kind == "extra_forbidden":
        model = _model_at(list(err["loc"])[:-1])
        key = str(loc[-1]) if loc else ""
        if model is not None:
            return unknown_key(key, list(model.model_fields))
        return "unknown key"
    if kind == "missing":
        return "required key is missing"
    if kind == "union_tag_invalid":
        return f"unknown type {ctx.get('tag')!r}: expected one of {ctx.get('expected_tags')}"
    if kind == "union_tag_not_found":
        tags = ", ".join(repr(t) for t in _tags_at(list(err["loc"])))
        return f"the mapping needs a 'type' key: expected one of {tags}"
    if kind == "value_error":
        return msg.removeprefix("Value error, ")
    if msg.startswith("Input should be "):
        return "expected " + msg.removeprefix("Input should be ")
    if msg.startswith("Input should "):
        return "expected to " + msg.removeprefix("Input should ")
    return msg


_NAMED = re.compile(r"^(?:Value error, )?(?P<key>[a-z_]+)(?: = |: )")


def _named_key(loc: list[str | int], raw_loc: Sequence[str | int], msg: str,
               located: Located) -> list[str | int]:
    """A mapping's check that names one of its keys first (``wall_thickness = 0.3: ...``) is
    a problem of that key: its path goes down to it when the key is in the file."""
    m = _NAMED.match(msg)
    model = _model_at(list(raw_loc))
    if m is None or model is None or m.group("key") not in model.model_fields:
        return loc
    found, value = located.value_at(loc)
    if found and isinstance(value, dict) and m.group("key") in value:
        return [*loc, m.group("key")]
    return loc


def _problems(exc: pydantic.ValidationError, located: Located) -> list[Problem]:
    out: list[Problem] = []
    seen: set[tuple[str, str]] = set()
    for err in exc.errors(include_url=False):
        raw_loc = list(err["loc"])
        loc = _clean_loc(raw_loc, located)
        if err["type"] == "union_tag_invalid":
            loc = [*loc, "type"]
        elif err["type"] == "value_error":
            loc = _named_key(loc, raw_loc, str(err["msg"]), located)
        path = format_path(loc)
        msg = _message(err, loc)
        if (path, msg) in seen:
            continue
        seen.add((path, msg))
        line = located.line_of(loc)
        if err["type"] == "missing":
            out.append(Problem(path, line, msg, has_value=False))
        else:
            found, value = located.value_at(loc)
            out.append(Problem(path, line, msg, value if found else err.get("input"), True))
    return _merge_union_errors(out)


def _merge_union_errors(problems: list[Problem]) -> list[Problem]:
    """Several failed alternatives of one value become one problem with all of them."""
    by_path: dict[str, list[Problem]] = {}
    order: list[str] = []
    for p in problems:
        if p.path not in by_path:
            order.append(p.path)
        by_path.setdefault(p.path, []).append(p)
    out: list[Problem] = []
    for path in order:
        ps = by_path[path]
        if len(ps) == 1:
            out.append(ps[0])
        else:
            msgs = "; or ".join(dict.fromkeys(p.message for p in ps))
            out.append(Problem(path, ps[0].line, msgs, ps[0].value, ps[0].has_value))
    return out


def validate_text(text: str, source: str = "<model>") -> tuple[ModelFile, Located]:
    """Parse and validate a model file's text.

    Raises
    ------
    ModelFileError
        With every problem the schema finds (and every duplicate key), each located.
    """
    located = load_yaml(text, source)
    problems = list(located.duplicates)
    if not isinstance(located.data, dict):
        problems.append(Problem(
            "(top level)", 1 if located.root is None else located.line_of([]),
            "expected a mapping with the keys environment, section_types, lines, ...",
            located.data,
        ))
        raise ModelFileError(source, problems)
    try:
        model = ModelFile.model_validate(located.data)
    except pydantic.ValidationError as exc:
        problems.extend(_problems(exc, located))
        raise ModelFileError(source, problems) from None
    if problems:
        raise ModelFileError(source, problems)
    return model, located
