"""YAML reading that keeps the place of every key, so that errors can name their line.

The text is composed into PyYAML's node tree (which records the start mark of every node)
and constructed into plain Python data with the safe constructor. :class:`Located` keeps the
tree and finds the line of a key path such as ``('lines', 0, 'geometry', 'radius')``.
Duplicate keys, which YAML loaders usually resolve silently by keeping the last, are reported.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import yaml

from floatline.model.errors import Problem, format_path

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


def _find_duplicates(node: yaml.Node, path: list[str | int], out: list[Problem]) -> None:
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
            _find_duplicates(v, [*path, key], out)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _find_duplicates(v, [*path, i], out)


def load_yaml(text: str, source: str = "<model>") -> Located:
    """Parse ``text``; a YAML syntax error becomes a :class:`Problem` with its line.

    Raises
    ------
    floatline.model.errors.ModelFileError
        For YAML syntax errors (nothing else can be checked then).
    """
    from floatline.model.errors import ModelFileError

    loader = yaml.SafeLoader(text)
    try:
        root = loader.get_single_node()
        data = loader.construct_document(root) if root is not None else None
    except yaml.MarkedYAMLError as exc:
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
        raise ModelFileError(source, [Problem("(file)", line, msg, has_value=False)]) from None
    except yaml.YAMLError as exc:
        raise ModelFileError(source, [Problem("(file)", None, f"YAML error: {exc}",
                                              has_value=False)]) from None
    finally:
        loader.dispose()
    dups: list[Problem] = []
    if root is not None:
        _find_duplicates(root, [], dups)
    return Located(data, root, dups)
