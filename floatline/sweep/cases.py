"""The cases of a sweep: key-path overrides of the base model, case names, validation.

:func:`load_sweep` reads a sweep file (:mod:`floatline.sweep.schema`), reads its base model and
its table, forms the cases (table rows x grid product, with the fixed ``overrides`` on every
case), applies each case's values to the parsed YAML of the base model and checks every case
with the model layer's own validation (:func:`floatline.model.loads_model`: the schema, then
the references and the geometry). Every problem of every case is reported at once, naming the
case, the key path, the value and where that value came from, before anything is computed.
"""

from __future__ import annotations

import copy
import csv
import itertools
import os
import re
from dataclasses import dataclass, field
from hashlib import sha256
from pathlib import Path
from typing import Any

import pydantic
import yaml

from floatline.model import Model, ModelFileError, load_model, loads_model
from floatline.model.errors import format_path
from floatline.model.schema import ModelFile
from floatline.model.yamlio import Located, load_yaml
from floatline.sweep.schema import SweepFile, SweepFileError, parse_key, validate_sweep_text

__all__ = ["Case", "Sweep", "apply_override", "load_sweep", "loads_sweep", "sanitise"]


@dataclass(frozen=True)
class Case:
    """One case of a sweep.

    Attributes
    ----------
    index : int
        0-based position in the sweep.
    name : str
        File-name safe case name (the stem of its files).
    parameters : dict
        The varied key paths (table columns, then grid keys) and this case's values.
    origins : dict
        Key path -> where the value came from (``"sweep.yaml line 12"``, ``"cases.csv
        row 3"``).
    text : str
        The case's model file (base model with the overrides applied), YAML.
    """

    index: int
    name: str
    parameters: dict[str, Any]
    origins: dict[str, str]
    text: str

    @property
    def sha256(self) -> str:
        """SHA-256 of :attr:`text`; the results file stores the same (``model_sha256``)."""
        return sha256(self.text.encode()).hexdigest()


@dataclass
class Sweep:
    """A checked sweep: every case is a valid model.

    Attributes
    ----------
    spec : SweepFile
        The validated sweep file.
    source : str
        Name of the sweep file (in messages).
    model_path : Path
        The base model file.
    model_dir : Path
        Folder that relative file names of the model are taken from.
    output_dir : Path
        Folder of the case files and the summary.
    cases : list of Case
    keys : list of str
        The varied key paths, in the order of :attr:`Case.parameters`.
    """

    spec: SweepFile
    source: str
    model_path: Path
    model_dir: Path
    output_dir: Path
    cases: list[Case]
    keys: list[str] = field(default_factory=list)
    fixed: dict[str, Any] = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.spec.name

    def case(self, name: str) -> Case:
        """The case called ``name``."""
        for c in self.cases:
            if c.name == name:
                return c
        raise ValueError(f"case {name!r} is not in sweep {self.name!r}: expected one of "
                         f"{[c.name for c in self.cases][:10]}")

    def __repr__(self) -> str:
        return (f"<Sweep {self.name!r}: {len(self.cases)} cases of {self.model_path.name}, "
                f"varied {self.keys}>")


def normalise_key(key: str) -> str:
    """``lines[0].elements`` -> ``lines.0.elements`` (the canonical spelling)."""
    return ".".join(parse_key(key))


def apply_override(data: Any, key: str, value: Any) -> list[str | int]:
    """Set the value at key path ``key`` of the parsed model ``data`` (in place).

    A part of the path is a list index where the data holds a list there, a mapping key
    otherwise. Missing mappings on the way are created (so an override may add a key the
    base model leaves at its default, e.g. ``environment.current.speed``); list items are
    never created.

    Returns
    -------
    list
        The path as keys and int indices (as the model layer's error paths spell it).

    Raises
    ------
    ValueError
        If the path runs into a value that is not a mapping or list, or a list index is not
        an integer within the list.
    """
    parts = parse_key(key)
    loc: list[str | int] = []
    cur = data
    for k, part in enumerate(parts):
        last = k == len(parts) - 1
        here = format_path(loc) if loc else "the top level"
        if isinstance(cur, dict):
            loc.append(part)
            if last:
                cur[part] = copy.deepcopy(value)
            else:
                if cur.get(part) is None:
                    cur[part] = {}
                cur = cur[part]
        elif isinstance(cur, list):
            if not re.fullmatch(r"-?[0-9]+", part):
                raise ValueError(f"key path {key!r}: {here} is a list, so {part!r} must be an "
                                 f"index from 0 to {len(cur) - 1}")
            i = int(part)
            if not -len(cur) <= i < len(cur):
                raise ValueError(f"key path {key!r}: {here} has {len(cur)} items, so index {i} "
                                 f"is out of range (expected 0 to {len(cur) - 1})")
            loc.append(i if i >= 0 else len(cur) + i)
            if last:
                cur[i] = copy.deepcopy(value)
            else:
                cur = cur[i]
        else:
            raise ValueError(f"key path {key!r}: {here} is the value {cur!r}, not a mapping or "
                             f"list, so it has no key {part!r}")
    return loc


def sanitise(name: str) -> str:
    """A file-name safe case name: runs of characters other than ``A-Za-z0-9._+-`` -> ``_``."""
    out = re.sub(r"[^A-Za-z0-9._+\-]+", "_", name).strip("._")
    return out


_FIELD = re.compile(r"\{([^{}:]*)(?::([^{}]*))?\}")


def _resolve_field(name: str, keys: list[str], fixed: list[str]) -> str:
    """The key path (or ``index``) that a field of the case-name pattern stands for."""
    if name in ("index", "case"):
        return name
    try:
        norm = normalise_key(name)
    except ValueError:
        norm = name
    if norm in keys or norm in fixed:
        return norm
    matches = [k for k in keys if k.split(".")[-1] == name]
    if len(matches) == 1:
        return matches[0]
    if len(matches) > 1:
        raise ValueError(f"case_name: field {{{name}}} matches the keys {matches}: expected "
                         "one of them in full")
    raise ValueError(f"case_name: field {{{name}}} is not a varied key: expected 'index' or "
                     f"one of {keys + fixed} (or the last part of one)")


def _format_name(pattern: str, index: int, values: dict[str, Any]) -> str:
    def sub(m: re.Match[str]) -> str:
        key, spec = m.group(1), m.group(2)
        value = index if key == "index" else values[key]
        return format(value, spec) if spec else str(value)

    return _FIELD.sub(sub, pattern)


def _parse_cell(text: str) -> Any:
    """A CSV cell as YAML: numbers, booleans, null, lists like [0, 0, -5], or a string."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


def _read_table(spec: SweepFile, located: Located, source: str, base_dir: Path,
                problems: list[str]) -> list[tuple[dict[str, Any], dict[str, str], str | None]]:
    """Rows of the table: (key -> value, key -> origin, case name or None)."""
    table = spec.table
    if table is None:
        return [({}, {}, None)]
    rows: list[tuple[dict[str, Any], dict[str, str], str | None]] = []
    if isinstance(table, list):
        for i, row in enumerate(table):
            rows.append((
                {normalise_key(k): v for k, v in row.items() if k != "case"},
                {normalise_key(k): f"{source} line {located.line_of(['table', i, k])}"
                 for k in row if k != "case"},
                str(row["case"]) if "case" in row else None,
            ))
        return rows
    path = base_dir / table
    line = located.line_of(["table"])
    if not path.is_file():
        problems.append(f"table (line {line}): value {table!r}: the file {path} does not exist")
        return []
    with open(path, newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            problems.append(f"table (line {line}): {path} is empty: expected a header row of "
                            "key paths and one row per case")
            return []
        keys: list[str] = []
        for h in header:
            if h == "case":
                keys.append(h)
                continue
            try:
                keys.append(normalise_key(h))
            except ValueError as exc:
                problems.append(f"{path.name} header: {exc}")
                keys.append(h)
        dup = sorted({k for k in keys if keys.count(k) > 1})
        if dup:
            problems.append(f"{path.name} header: columns {dup} given twice: expected each "
                            "key once")
        for r, cells in enumerate(reader, start=2):
            if not any(c.strip() for c in cells):
                continue
            if len(cells) != len(keys):
                problems.append(f"{path.name} row {r}: {len(cells)} cells: expected "
                                f"{len(keys)} (one per column of the header)")
                continue
            values: dict[str, Any] = {}
            origins: dict[str, str] = {}
            name = None
            for k, c in zip(keys, cells, strict=True):
                if k == "case":
                    name = c.strip() or None
                elif c.strip():  # an empty cell keeps the base model's value
                    values[k] = _parse_cell(c.strip())
                    origins[k] = f"{path.name} row {r}"
            rows.append((values, origins, name))
    if not rows and not problems:
        problems.append(f"table (line {line}): {path} has no rows: expected one row per case")
    clash = {k for vals, _, _ in rows for k in vals} & (set(spec.grid) | set(spec.overrides))
    if clash:
        problems.append(f"table: columns {sorted(clash)} are also in overrides or grid: "
                        "expected each key in one place")
    return rows


def _get(data: Any, key: str) -> Any:
    """The value at a key path of the base model, None where it has none (a default)."""
    cur = data
    for part in parse_key(key):
        if isinstance(cur, dict) and part in cur:
            cur = cur[part]
        elif isinstance(cur, list) and re.fullmatch(r"-?[0-9]+", part) and \
                -len(cur) <= int(part) < len(cur):
            cur = cur[int(part)]
        else:
            return None
    return cur


def _split_path(path: str) -> list[str | int]:
    """``lines[0].geometry.start`` -> ``['lines', 0, 'geometry', 'start']``."""
    out: list[str | int] = []
    for m in re.finditer(r"\[(-?[0-9]+)\]|([^.\[\]]+)", path):
        out.append(int(m.group(1)) if m.group(1) is not None else m.group(2))
    return out


def _case_problems(exc: ModelFileError, name: str, locs: dict[str, list[str | int]],
                   values: dict[str, Any], origins: dict[str, str], base: Located,
                   model_name: str) -> list[tuple[str, str]]:
    """The model layer's problems of a case, told in terms of the sweep: (case, message)."""
    out: list[tuple[str, str]] = []
    paths = {k: format_path(loc) for k, loc in locs.items()}
    for p in exc.problems:
        key = None
        for k, kp in sorted(paths.items(), key=lambda kv: -len(kv[1])):
            if p.path == kp or p.path.startswith(kp + ".") or p.path.startswith(kp + "["):
                key = k
                break
        if key is not None:
            deeper = f" (at {p.path})" if p.path != paths[key] else ""
            out.append((name, f"{key} = {values[key]!r} (from {origins[key]}){deeper}: "
                              f"{p.message}"))
        else:
            line = base.line_of(_split_path(p.path))
            given = ", ".join(f"{k} = {v!r}" for k, v in values.items())
            val = f": value {p.value!r}" if p.has_value else ""
            out.append((name, f"{p.path} ({model_name} line {line}){val}: {p.message}"
                        + (f" (with {given})" if given else "")))
    return out


_DUMPER = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


def _check_case(data: Any, text: str, name: str, model_dir: Path) -> Model:
    """The case as a :class:`~floatline.model.Model`, checked by the model layer.

    The schema is applied to the data directly and the mesh built from it (the YAML text is
    ``data`` dumped, so parsing it gives the same data); only when that finds a problem is
    the text parsed and checked again by :func:`~floatline.model.loads_model`, whose
    :class:`~floatline.model.ModelFileError` locates every problem. Parsing YAML in pure
    Python is what a case costs most (about 40 ms for the tiny test model), and a valid case
    needs none.
    """
    source = f"{name}.yaml"
    try:
        spec = ModelFile.model_validate(data)
        return Model(spec, text, model_dir / source, None, source)
    except (pydantic.ValidationError, ModelFileError):
        return loads_model(text, source, model_dir)


def _grouped(problems: list[tuple[str, str]], n_cases: int) -> list[str]:
    """One line per distinct message, naming the cases that have it."""
    by_msg: dict[str, list[str]] = {}
    for name, msg in problems:
        by_msg.setdefault(msg, []).append(name)
    out = []
    for msg, names in by_msg.items():
        if len(names) == 1:
            out.append(f"case {names[0]!r}: {msg}")
        else:
            shown = ", ".join(repr(n) for n in names[:4]) + (", ..." if len(names) > 4 else "")
            out.append(f"{len(names)} of the {n_cases} cases ({shown}): {msg}")
    return out


def loads_sweep(text: str, source: str = "<sweep>",
                base_dir: str | os.PathLike[str] | None = None) -> Sweep:
    """A :class:`Sweep` from the text of a sweep file; relative paths are from ``base_dir``.

    Raises
    ------
    SweepFileError
        Every problem of the sweep file and of every case (each case is validated as a
        model file), before anything is computed.
    floatline.model.ModelFileError
        If the base model itself is invalid.
    """
    spec, located = validate_sweep_text(text, source)
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    problems: list[str] = []
    model_path = base / spec.model
    if not model_path.is_file():
        raise SweepFileError(source, [f"model (line {located.line_of(['model'])}): value "
                                      f"{spec.model!r}: the model file {model_path} does not "
                                      "exist"])
    base_model = load_model(model_path)  # ModelFileError if the base itself is invalid
    base_located = load_yaml(base_model.text, str(model_path))
    model_dir = model_path.parent
    if spec.output_dir is not None:
        out_dir = base / spec.output_dir
    else:
        out_dir = base / (spec.name if source.startswith("<") else Path(source).stem)

    rows = _read_table(spec, located, source, base, problems)
    grid_keys = [normalise_key(k) for k in spec.grid]
    fixed = {normalise_key(k): v for k, v in spec.overrides.items()}
    fixed_origin = {normalise_key(k): f"{source} line {located.line_of(['overrides', k])}"
                    for k in spec.overrides}
    grid_origin = {normalise_key(k): f"{source} line {located.line_of(['grid', k])}"
                   for k in spec.grid}
    table_keys = list(dict.fromkeys(k for vals, _, _ in rows for k in vals))
    keys = table_keys + [k for k in grid_keys if k not in table_keys]
    if problems:
        raise SweepFileError(source, problems)

    combos: list[tuple[dict[str, Any], dict[str, str], str | None]] = []
    for vals, origins, row_name in rows:
        for combo in itertools.product(*spec.grid.values()):
            v = dict(vals)
            o = dict(origins)
            for k, x in zip(grid_keys, combo, strict=True):
                v[k] = x
                o[k] = grid_origin[k]
            combos.append((v, o, row_name))
    n = len(combos)
    pattern = spec.case_name
    has_case_column = any(row_name is not None for _, _, row_name in combos)
    width = max(3, len(str(n - 1)))
    if pattern is None:
        if has_case_column:
            pattern = "{case}" if not spec.grid else f"{{case}}_{{index:0{width}d}}"
        else:
            pattern = f"case{{index:0{width}d}}"
    fields: dict[str, str] = {}
    try:
        for m in _FIELD.finditer(pattern):
            fields[m.group(1)] = _resolve_field(m.group(1), keys, list(fixed))
    except ValueError as exc:
        line = located.line_of(["case_name"])
        raise SweepFileError(source, [f"case_name (line {line}): {exc}"]) from None
    remap = {m.group(0): "{" + fields[m.group(1)] + (f":{m.group(2)}" if m.group(2) else "")
             + "}" for m in _FIELD.finditer(pattern)}
    for a, b in remap.items():
        pattern = pattern.replace(a, b)

    base_name = base_model.spec.name
    cases: list[Case] = []
    case_problems: list[tuple[str, str]] = []
    seen: dict[str, int] = {}
    for index, (values, origins, row_name) in enumerate(combos):
        all_values = {**fixed, **values}
        all_origins = {**fixed_origin, **origins}
        try:
            raw = _format_name(pattern, index, {**all_values, "case": row_name or ""})
        except (ValueError, TypeError) as exc:
            problems.append(f"case {index}: case_name {pattern!r}: {exc}")
            continue
        name = sanitise(raw)
        if not name:
            problems.append(f"case {index}: the name {raw!r} has no file-name safe characters")
            continue
        if name in seen:
            problems.append(f"case {index}: the name {name!r} is also that of case "
                            f"{seen[name]}: expected a case_name pattern that tells the cases "
                            "apart (add '{index}' or more keys)")
            continue
        seen[name] = index
        data = copy.deepcopy(base_located.data)
        locs: dict[str, list[str | int]] = {}
        for key, value in all_values.items():
            try:
                locs[key] = apply_override(data, key, value)
            except ValueError as exc:
                case_problems.append((name, f"{key} = {value!r} (from {all_origins[key]}): "
                                            f"{exc}"))
        if "name" not in all_values:
            data["name"] = f"{base_name}-{name}"
        given = "; ".join(f"{k} = {v!r}" for k, v in all_values.items())
        # The header names files, not the paths as typed: the case's identity (the SHA-256
        # of its text) must not depend on how the sweep file's path was spelt.
        text_case = (f"# case {name!r} of sweep {spec.name!r} ({Path(source).name}): "
                     f"{model_path.name}"
                     f" with {given or 'no overrides'}\n"
                     + yaml.dump(data, Dumper=_DUMPER, sort_keys=False, allow_unicode=True,
                                 width=100))
        try:
            case_model = _check_case(data, text_case, name, model_dir)
        except ModelFileError as exc:
            case_problems.extend(_case_problems(exc, name, locs, all_values, all_origins,
                                           base_located, model_path.name))
            continue
        wanted = spec.statistics.variables or []
        missing = [v for v in wanted if v not in case_model.spec.output.variables]
        if missing:
            case_problems.append((name, f"statistics.variables (line "
                                  f"{located.line_of(['statistics', 'variables'])}): {missing} "
                                  "are not written by the model: expected some of its "
                                  f"output.variables {list(case_model.spec.output.variables)}"))
            continue
        params = {k: values[k] if k in values else _get(base_located.data, k) for k in keys}
        cases.append(Case(index, name, params, all_origins, text_case))
    problems.extend(_grouped(case_problems, len(combos)))
    if problems:
        raise SweepFileError(source, problems)
    return Sweep(spec, source, model_path, model_dir, out_dir, cases, keys, fixed)


def load_sweep(path: str | os.PathLike[str]) -> Sweep:
    """Read and check a sweep file and every one of its cases.

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    SweepFileError
        Listing every problem (of the sweep file and of each case) before any computation.
    floatline.model.ModelFileError
        If the base model is invalid.
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"sweep file {p} does not exist")
    return loads_sweep(p.read_text(encoding="utf-8"), str(p), p.parent)
