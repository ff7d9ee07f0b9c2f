"""YAML reading that keeps the place of every key, so that errors can name their line.

The text is composed into PyYAML's node tree (which records the start mark of every node)
and constructed into plain Python data with the safe constructor. :class:`Located` keeps the
tree and finds the line of a key path such as ``('lines', 0, 'geometry', 'radius')``.
Duplicate keys, which YAML loaders usually resolve silently by keeping the last, are reported.

What the loader refuses before it reads any further (each a
:class:`~floatline.model.errors.ModelFileError`, never a hang or a traceback):

* a file larger than :data:`MAX_FILE_BYTES`;
* bytes that are not UTF-8 text (a binary file, a file saved as Latin-1 or UTF-16);
* more than :data:`MAX_ALIASES` YAML aliases (``*name``), or aliases that would expand the
  document by more than :data:`MAX_ALIAS_VALUES` values (a "billion laughs" file);
* mappings and lists nested more than :data:`MAX_DEPTH` levels deep.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import yaml

from floatline.model.errors import Problem, format_path

#: Largest model file read [bytes]; long tables belong in a CSV file.
MAX_FILE_BYTES = 2_000_000
#: Most YAML aliases (``*name``) in one model file.
MAX_ALIASES = 100
#: Most values that aliases may add to the document when expanded.
MAX_ALIAS_VALUES = 100_000
#: Deepest nesting of mappings and lists.
MAX_DEPTH = 50
#: The fastest safe loader available (libyaml's when PyYAML was built with it).
_LOADER: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

#: A node reference like ring[3] written without quotes.
_UNQUOTED_REF = re.compile(r"(?<![\"'\w])[A-Za-z_][\w\-]*\[-?\d+\]")


@dataclass
class Located:
    """Plain data of a YAML document and its node tree."""

    data: Any
    root: yaml.Node | None
    duplicates: list[Problem] = field(default_factory=list)

    def line_of(self, loc: Sequence[str | int]) -> int | None:
        """1-based line of the deepest node reached along ``loc``.

        Parts of ``loc`` that are not keys of the YAML (e.g. the tag of a tagged union that
        pydantic adds to its paths) are skipped; a missing key gives the line of its parent.
        """
        node = self.root
        if node is None:
            return None
        line = node.start_mark.line + 1
        for part in loc:
            nxt = _child(node, part)
            if nxt is None:
                continue
            key_node, node = nxt
            line = (key_node or node).start_mark.line + 1
        return line

    def value_at(self, loc: Sequence[str | int]) -> tuple[bool, Any]:
        """(found, value) of the plain data along ``loc`` (skipping non-keys, as above)."""
        cur = self.data
        found_all = True
        for part in loc:
            if isinstance(cur, dict) and part in cur:
                cur = cur[part]
            elif isinstance(cur, list) and isinstance(part, int) and -len(cur) <= part < len(cur):
                cur = cur[part]
            else:
                found_all = False
        return found_all, cur


def _child(node: yaml.Node, part: str | int) -> tuple[yaml.Node | None, yaml.Node] | None:
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            if isinstance(k, yaml.ScalarNode) and k.value == str(part):
                return k, v
        return None
    if isinstance(node, yaml.SequenceNode) and isinstance(part, int):
        if -len(node.value) <= part < len(node.value):
            return None, node.value[part]
    return None


def _find_duplicates(node: yaml.Node, path: list[str | int], out: list[Problem],
                     seen_nodes: set[int]) -> None:
    if id(node) in seen_nodes:  # an alias: its keys were looked at where it was defined
        return
    seen_nodes.add(id(node))
    if isinstance(node, yaml.MappingNode):
        seen: dict[str, int] = {}
        for k, v in node.value:
            key = k.value if isinstance(k, yaml.ScalarNode) else str(k)
            line = k.start_mark.line + 1
            if key in seen:
                out.append(Problem(
                    format_path([*path, key]), line,
                    f"key given twice (first on line {seen[key]}): expected each key once",
                    has_value=False,
                ))
            else:
                seen[key] = line
            _find_duplicates(v, [*path, key], out, seen_nodes)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _find_duplicates(v, [*path, i], out, seen_nodes)


def _file_problem(source: str, message: str, line: int | None = None) -> Exception:
    from floatline.model.errors import ModelFileError

    return ModelFileError(source, [Problem("(file)", line, message, has_value=False)])


def decode_model_bytes(data: bytes, source: str = "<model>") -> str:
    """The text of a model file's bytes: UTF-8 (a UTF-8 byte-order mark is allowed).

    Raises
    ------
    floatline.model.errors.ModelFileError
        For a file larger than :data:`MAX_FILE_BYTES`, a binary file or text that is not
        UTF-8, with the line of the first offending byte.
    """
    check_size(len(data), source)
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise _file_problem(source, "the file is UTF-16 text: expected UTF-8 (save it as UTF-8)",
                            1)
    if b"\x00" in data:
        k = data.index(b"\x00")
        raise _file_problem(source, f"byte 0x00 at offset {k}: expected a YAML text file, this "
                            "looks like a binary file", data[:k].count(b"\n") + 1)
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        byte = data[exc.start]
        raise _file_problem(
            source, f"byte 0x{byte:02X} at line {line}, column {col} is not UTF-8: expected a "
            "UTF-8 text file (this one looks like Latin-1 or Windows-1252: save it as UTF-8)",
            line) from None


def check_size(n_bytes: int, source: str = "<model>") -> None:
    """Refuse a model file of more than :data:`MAX_FILE_BYTES` bytes."""
    if n_bytes > MAX_FILE_BYTES:
        raise _file_problem(
            source, f"the file is {n_bytes / 1e6:.3g} MB: expected at most "
            f"{MAX_FILE_BYTES / 1e6:g} MB (put long motion tables in a CSV file, "
            "forced_motions[].motion.csv)")


def _expanded_size(root: yaml.Node, source: str) -> tuple[int, int, int, yaml.Node | None]:
    """(nodes in the file, nodes after expanding aliases, alias uses, first aliased node).

    An alias is the same node object met again. Each node's expanded size is remembered, so
    a "billion laughs" file costs no more to measure than its own nodes; a node that refers
    back to one of its parents (a recursive alias) counts once.
    """
    size: dict[int, int] = {id(root): -1}
    uses = 0
    first: yaml.Node | None = None
    stack: list[tuple[yaml.Node, Iterator[yaml.Node]]] = [(root, iter(_children(root)))]
    while stack:
        node, todo = stack[-1]
        child = next(todo, None)
        if child is None:
            stack.pop()
            total = 1 + sum(max(size[id(c)], 1) for c in _children(node))
            size[id(node)] = min(total, 10**18)
        elif id(child) in size:
            uses += 1
            first = first or child
        else:
            size[id(child)] = -1
            stack.append((child, iter(_children(child))))
            if len(stack) > MAX_DEPTH:
                raise _file_problem(
                    source, f"mappings and lists nested more than {MAX_DEPTH} levels deep: "
                    "expected a model file a few levels deep", child.start_mark.line + 1)
    return len(size), size[id(root)], uses, first


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.MappingNode):
        return [n for kv in node.value for n in kv]
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    return []


def _check_aliases(root: yaml.Node, source: str) -> None:
    n_file, n_expanded, uses, first = _expanded_size(root, source)
    line = first.start_mark.line + 1 if first is not None else None
    if uses > MAX_ALIASES:
        raise _file_problem(
            source, f"{uses} uses of YAML aliases (*name): expected at most {MAX_ALIASES} "
            "(write the values out)", line)
    if n_expanded - n_file > MAX_ALIAS_VALUES:
        raise _file_problem(
            source, f"YAML aliases (*name) expand the file from {n_file} to {n_expanded:.3g} "
            f"values: expected at most {MAX_ALIAS_VALUES} values added by aliases (write the "
            "values out)", line)


def _syntax_error(exc: yaml.MarkedYAMLError, text: str, source: str) -> Exception:
    mark = exc.problem_mark or exc.context_mark
    line = mark.line + 1 if mark is not None else None
    msg = f"YAML syntax error: {exc.problem or exc}"
    if exc.context:
        msg += f" ({exc.context})"
    lines = text.splitlines()
    near = " ".join(lines[max(0, line - 2):line]) if line is not None else ""
    if _UNQUOTED_REF.search(near):
        msg += ("; a node reference with [i] inside {...} or [...] must be quoted, "
                "e.g. {node: \"ring[3]\"}")
    return _file_problem(source, msg, line)


def load_yaml(text: str, source: str = "<model>") -> Located:
    """Parse ``text``; a YAML syntax error becomes a :class:`Problem` with its line.

    Raises
    ------
    floatline.model.errors.ModelFileError
        For YAML syntax errors, a text larger than :data:`MAX_FILE_BYTES`, too many or too
        large aliases, or too deep a nesting (nothing else can be checked then).
    """
    check_size(len(text), source)
    loader = _LOADER(text)
    try:
        root = loader.get_single_node()
        if root is not None:
            _check_aliases(root, source)
        data = loader.construct_document(root) if root is not None else None
    except yaml.MarkedYAMLError as exc:
        raise _syntax_error(exc, text, source) from None
    except yaml.reader.ReaderError as exc:
        line = text[:exc.position].count("\n") + 1
        char = f"U+{exc.character:04X}" if isinstance(exc.character, int) else repr(exc.character)
        raise _file_problem(source, f"character {char} at line {line} is not allowed in YAML: "
                            "expected printable text", line) from None
    except yaml.YAMLError as exc:
        raise _file_problem(source, f"YAML error: {exc}") from None
    except RecursionError:
        raise _file_problem(source, "the YAML is nested too deeply: expected mappings and "
                            "lists a few levels deep") from None
    finally:
        loader.dispose()
    dups: list[Problem] = []
    if root is not None:
        _find_duplicates(root, [], dups, set())
    return Located(data, root, dups)
