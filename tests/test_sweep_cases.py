"""Sweep files: schema errors with lines, key-path overrides, case generation and naming, and
errors of the cases reported (naming case, key, value and origin) before anything runs.

No analysis runs here. The expected case texts are checked by reading them back with plain
``yaml.safe_load`` and dictionary indexing, independently of the override code.
"""

from __future__ import annotations

import itertools
import textwrap
from pathlib import Path

import pytest
import yaml

from floatline.sweep import SweepFileError, apply_override, load_sweep, loads_sweep
from floatline.sweep.cases import sanitise
from floatline.sweep.store import load_dataset, save_dataset

ROOT = Path(__file__).resolve().parent.parent
TINY = ROOT / "tests" / "models" / "tiny_pipe.yaml"


def _sweep(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text).replace("MODEL", str(TINY)))
    return path


def _lines_of(text: str, needle: str) -> int:
    """1-based line of the first line of ``text`` that contains ``needle``."""
    for i, line in enumerate(text.splitlines(), start=1):
        if needle in line:
            return i
    raise AssertionError(needle)


# ---------------------------------------------------------------------------- overrides
def test_apply_override_dotted_bracket_and_created_mappings() -> None:
    data = {"lines": [{"elements": 8}], "environment": {"depth": 50}}
    assert apply_override(data, "lines.0.elements", 4) == ["lines", 0, "elements"]
    assert apply_override(data, "lines[-1].sub_elements", 3) == ["lines", 0, "sub_elements"]
    # a key the base file leaves at its default: the mappings on the way are created
    apply_override(data, "environment.current.speed", 0.5)
    assert data == {"lines": [{"elements": 4, "sub_elements": 3}],
                    "environment": {"depth": 50, "current": {"speed": 0.5}}}


def test_apply_override_copies_the_value() -> None:
    value = [0.0, 0.0, -1.0]
    a: dict[str, object] = {}
    apply_override(a, "x.start", value)
    value[2] = 99.0
    assert a == {"x": {"start": [0.0, 0.0, -1.0]}}


@pytest.mark.parametrize("key, expected", [
    ("lines.2.elements", "lines has 1 items, so index 2 is out of range"),
    ("lines.first.elements", "lines is a list, so 'first' must be an index"),
    ("environment.depth.x", "environment.depth is the value 50, not a mapping or list"),
    ("lines..elements", "part '' is not a key or a list index"),
])
def test_apply_override_errors(key: str, expected: str) -> None:
    data = {"lines": [{"elements": 8}], "environment": {"depth": 50}}
    with pytest.raises(ValueError, match="key path") as info:
        apply_override(data, key, 1)
    assert expected in str(info.value)


def test_sanitise() -> None:
    assert sanitise("hs2.5_dir 45/90") == "hs2.5_dir_45_90"
    assert sanitise("h=-1.0") == "h_-1.0"
    assert sanitise("../x") == "x"


# ---------------------------------------------------------------------------- cases
def test_grid_product_order_names_and_texts(tmp_path: Path) -> None:
    path = _sweep(tmp_path, """\
        name: waves
        model: MODEL
        case_name: "h{height:.2f}_dir{direction_deg}"
        overrides:
          analysis.dynamic.duration: 1.0
        grid:
          environment.waves.height: [0.25, 0.5, 1.0]
          environment.waves.direction_deg: [0, 90]
        """)
    sweep = load_sweep(path)
    heights, dirs = [0.25, 0.5, 1.0], [0, 90]
    expected = list(itertools.product(heights, dirs))  # the last key varies fastest
    assert [(c.parameters["environment.waves.height"],
             c.parameters["environment.waves.direction_deg"]) for c in sweep.cases] == expected
    assert [c.name for c in sweep.cases] == [f"h{h:.2f}_dir{d}" for h, d in expected]
    assert sweep.output_dir == tmp_path / "s"
    base = yaml.safe_load(TINY.read_text())
    for case, (h, d) in zip(sweep.cases, expected, strict=True):
        data = yaml.safe_load(case.text)
        assert data["environment"]["waves"]["height"] == h
        assert data["environment"]["waves"]["direction_deg"] == d
        assert data["analysis"]["dynamic"]["duration"] == 1.0
        # everything else is the base model's
        for key in ("section_types", "lines", "supports", "springs"):
            assert data[key] == base[key]
        assert case.origins["environment.waves.height"] == f"{path} line 7"


def test_table_csv_rows_types_empty_cells_and_case_column(tmp_path: Path) -> None:
    (tmp_path / "cases.csv").write_text(
        "case,environment.waves.height,lines[0].elements,lines.0.geometry.end\n"
        "calm,0.2,,\"[30, 0, 0]\"\n"
        "rough,1.5,4,\n"
    )
    path = _sweep(tmp_path, """\
        model: MODEL
        table: cases.csv
        grid:
          environment.waves.period: [4.0, 6.0]
        """)
    sweep = load_sweep(path)
    # the 'case' column names the rows; with a grid the case number tells them apart
    assert [c.name for c in sweep.cases] == ["calm_000", "calm_001", "rough_002", "rough_003"]
    c0 = yaml.safe_load(sweep.cases[0].text)
    assert c0["environment"]["waves"] == {"type": "regular", "height": 0.2, "period": 4.0}
    assert c0["lines"][0]["elements"] == 8  # empty cell: the base model's value
    assert c0["lines"][0]["geometry"]["end"] == [30, 0, 0]
    c3 = yaml.safe_load(sweep.cases[3].text)
    assert c3["lines"][0]["elements"] == 4 and c3["environment"]["waves"]["period"] == 6.0
    assert sweep.cases[0].parameters["lines.0.elements"] == 8
    assert sweep.cases[2].origins["environment.waves.height"] == "cases.csv row 3"


def test_table_case_column_names_rows(tmp_path: Path) -> None:
    (tmp_path / "cases.csv").write_text("case,environment.waves.height\ncalm,0.2\nrough,1.5\n")
    sweep = load_sweep(_sweep(tmp_path, "model: MODEL\ntable: cases.csv\n"))
    assert [c.name for c in sweep.cases] == ["calm", "rough"]


def test_default_names_and_single_case(tmp_path: Path) -> None:
    sweep = load_sweep(_sweep(tmp_path, "model: MODEL\n"))
    assert [c.name for c in sweep.cases] == ["case000"]
    grid = ", ".join(str(0.1 * (k + 1)) for k in range(11))
    sweep = loads_sweep(f"model: {TINY}\ngrid: {{environment.waves.height: [{grid}]}}\n")
    assert [c.name for c in sweep.cases][::5] == ["case000", "case005", "case010"]


# ---------------------------------------------------------------------------- errors
def test_sweep_file_schema_errors_are_located(tmp_path: Path) -> None:
    text = textwrap.dedent("""\
        model: MODEL
        grid:
          environment.waves.height: []
        statistcs: {}
        statistics: {time_range: [5, 1]}
        """)
    with pytest.raises(SweepFileError) as info:
        load_sweep(_sweep(tmp_path, text))
    msg = str(info.value)
    assert "3 problems" in msg
    assert "grid (line 2)" in msg and "has no values" in msg
    assert "statistcs (line 4)" in msg and "did you mean 'statistics'" in msg
    assert "statistics.time_range (line 5)" in msg and "expected t0 <= t1" in msg


def test_missing_model_file_and_key_in_two_places(tmp_path: Path) -> None:
    with pytest.raises(SweepFileError, match=r"model \(line 1\).*does not exist"):
        load_sweep(_sweep(tmp_path, "model: nowhere.yaml\n"))
    with pytest.raises(SweepFileError, match="in both overrides and grid"):
        load_sweep(_sweep(tmp_path, "model: MODEL\noverrides: {a.b: 1}\ngrid: {a.b: [1]}\n"))


def test_bad_override_values_name_case_key_value_and_origin(tmp_path: Path) -> None:
    text = """\
        model: MODEL
        case_name: "h{height}"
        overrides:
          lines.0.elemnts: 4
        grid:
          environment.waves.height: [0.5, -1.0]
        """
    path = _sweep(tmp_path, text)
    with pytest.raises(SweepFileError) as info:
        load_sweep(path)
    msg = str(info.value)
    # the negative height: only that case, with the model schema's own expectation
    assert (f"case 'h-1.0': environment.waves.height = -1.0 (from {path} line 6): expected "
            "greater than") in msg
    # the misspelt key of the fixed overrides: every case, once, with a suggestion
    assert "2 of the 2 cases ('h0.5', 'h-1.0'): lines.0.elemnts = 4" in msg
    assert "did you mean 'elements'" in msg


def test_problem_elsewhere_points_at_the_base_model_line(tmp_path: Path) -> None:
    base = TINY.read_text().replace("{node: pipe.end, dofs: [uy, uz]}",
                                    '{node: "pipe[8]", dofs: [uy, uz]}')
    model = tmp_path / "m.yaml"
    model.write_text(base)
    path = tmp_path / "s.yaml"
    path.write_text("model: m.yaml\ncase_name: 'n{elements}'\ngrid: {lines.0.elements: [8, 4]}\n")
    with pytest.raises(SweepFileError) as info:
        load_sweep(path)
    msg = str(info.value)
    line = _lines_of(base, '"pipe[8]"')
    assert "1 problem" in msg
    assert f"case 'n4': supports[1].node (m.yaml line {line})" in msg
    assert "index 8 is out of range" in msg and "(with lines.0.elements = 4)" in msg


def test_duplicate_names_and_unknown_pattern_field(tmp_path: Path) -> None:
    with pytest.raises(SweepFileError, match="is also that of case 0"):
        load_sweep(_sweep(tmp_path, "model: MODEL\ncase_name: same\n"
                                    "grid: {environment.waves.height: [0.5, 1.0]}\n"))
    with pytest.raises(SweepFileError, match=r"field \{hs\} is not a varied key"):
        load_sweep(_sweep(tmp_path, "model: MODEL\ncase_name: 'x{hs}'\n"
                                    "grid: {environment.waves.height: [0.5, 1.0]}\n"))


def test_statistics_variables_must_be_written(tmp_path: Path) -> None:
    with pytest.raises(SweepFileError, match=r"\['torsion'\] are not written by the model"):
        load_sweep(_sweep(tmp_path, "model: MODEL\nstatistics: {variables: [torsion]}\n"))


def test_base_model_error_is_the_model_error(tmp_path: Path) -> None:
    from floatline.model import ModelFileError

    model = tmp_path / "m.yaml"
    model.write_text(TINY.read_text().replace("depth: 50", "depth: -50"))
    (tmp_path / "s.yaml").write_text("model: m.yaml\n")
    with pytest.raises(ModelFileError, match=r"environment.depth \(line 4\)"):
        load_sweep(tmp_path / "s.yaml")


# ---------------------------------------------------------------------------- store
def test_store_round_trip(tmp_path: Path) -> None:
    import numpy as np
    import xarray as xr

    ds = xr.Dataset(
        {"a": (("statistic", "node"), np.arange(6.0).reshape(2, 3), {"units": "m"}),
         "label": (("node",), np.array(["p", "q", "r"]))},
        coords={"statistic": ["min", "max"], "node": [0, 1, 2]}, attrs={"model_name": "x"})
    save_dataset(ds, tmp_path / "s.h5")
    xr.testing.assert_identical(load_dataset(tmp_path / "s.h5"), ds)
