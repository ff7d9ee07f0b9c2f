"""Invalid model files: every problem listed, each with its key path, line, value, expectation."""

from __future__ import annotations

import textwrap

import pytest

from floatline.model import ModelFileError, loads_model

BASE = """\
name: t
environment:
  depth: 50
section_types:
  pipe:
    structure: {type: pipe, outer_diameter: 0.5, wall_thickness: 0.03, density: 950,
                youngs_modulus: 1.0e9}
    hydrodynamics:
      shape: {type: circle, diameter: 0.5}
lines:
  - name: pipe
    section: pipe
    geometry: {type: straight, start: [0, 0, 0], end: [40, 0, 0]}
    elements: 8
"""


def _problems(text: str) -> list[str]:
    with pytest.raises(ModelFileError) as info:
        loads_model(textwrap.dedent(text), "m.yaml")
    return [str(p) for p in info.value.problems]


def test_the_base_file_is_valid() -> None:
    model = loads_model(BASE, "m.yaml")
    assert model.mesh.n_node == 9


# (replace this, by that, expected path, expected line, words of the message)
CASES = [
    ("depth: 50", "depth: -5", "environment.depth", 3, "greater than 0"),
    ("depth: 50", "depht: 50", "environment.depht", 3, "did you mean 'depth'"),
    ("elements: 8", "elements: 8\n    sub_elemnts: 2", "lines[0].sub_elemnts", 15,
     "did you mean 'sub_elements'"),
    ("type: circle", "type: circel", "section_types.pipe.hydrodynamics.shape.type", 9,
     "'circle', 'rectangle', 'polygon'"),
    ("end: [40, 0, 0]", "end: [40, 0]", "lines[0].geometry.end", 13, "three finite numbers"),
    ("elements: 8", "elements: 0", "lines[0].elements", 14, "greater than or equal to 1"),
    ("section: pipe", "section: pipes", "lines[0].section", 12, "expected one of pipe"),
    ("wall_thickness: 0.03", "wall_thickness: 0.3",
     "section_types.pipe.structure.wall_thickness", 6, "at most outer_diameter/2"),
    ("elements: 8", "elements: 8\nsupports:\n  - {node: 'pipe[9]'}", "supports[0].node", 16,
     "nodes 0 to 8"),
    ("elements: 8", "elements: 8\nsupports:\n  - {node: hose.start}", "supports[0].node", 16,
     "no line named 'hose'"),
    ("elements: 8", "elements: 8\nsupports:\n  - {node: pipe.middle}", "supports[0].node", 16,
     "node reference like"),
    ("depth: 50", "depth: 50\n  waves: {type: regular, height: 1}", "environment.waves.period",
     4, "required key is missing"),
    ("elements: 8", "elements: 8\nanalysis:\n  dynamic: {duration: 10, time_step: 0.3, "
     "output_interval: 0.5}", "analysis.dynamic.output_interval", 16,
     "whole multiple of time_step"),
    ("depth: 50", "depth: 50\n  current: {speed: 0.5, profile: [{z: 0, speed: 1}]}",
     "environment.current", 4, "exactly one of 'speed'"),
    ("elements: 8", "elements: 8\nforced_motions:\n  - node: pipe.start\n    dofs: [ux, rx]\n"
     "    motion: {type: harmonic, ux: {amplitude: 1, period: 8}}", "forced_motions[0].dofs",
     17, "all three rotation DOF"),
    ("name: t", "name: t\nname: u", "name", 2, "key given twice"),
    ("elements: 8", "elements: 8\nforced_motions:\n  - node: pipe.start\n"
     "    motion: {type: table, csv: no-such-file.csv}", "forced_motions[0].motion.csv", 17,
     "does not exist"),
    ("elements: 8", "elements: 8\nmooring_lines:\n  - {name: m, fairlead: pipe.end, "
     "anchor: [100, 0, -50], length: 20, section: pipe}", "mooring_lines[0].length", 16,
     "at least the distance between the ends"),
]


@pytest.mark.parametrize(("old", "new", "path", "line", "words"), CASES,
                         ids=[c[2] + ":" + c[4][:20] for c in CASES])
def test_invalid_file_names_path_line_and_expectation(
    old: str, new: str, path: str, line: int, words: str
) -> None:
    assert old in BASE
    problems = _problems(BASE.replace(old, new, 1))
    hits = [p for p in problems if p.startswith(f"{path} (line {line})") and words in p]
    assert hits, f"no problem at {path} line {line} with {words!r} in {problems}"


def test_every_problem_is_listed_at_once() -> None:
    text = (BASE.replace("depth: 50", "depth: -1").replace("elements: 8", "elements: -2")
            .replace("diameter: 0.5}", "diameter: 0.5, cd: 1}"))
    problems = _problems(text)
    assert len(problems) == 3, problems
    assert any("value -1" in p for p in problems)
    assert any("value -2" in p for p in problems)
    assert any(p.startswith("section_types.pipe.hydrodynamics.shape.cd (line 9)")
               and "unknown key" in p for p in problems)


def test_yaml_syntax_error_has_its_line() -> None:
    problems = _problems(BASE.replace("elements: 8", "elements: [8"))
    assert len(problems) == 1 and "YAML syntax error" in problems[0]
    assert "(line 1" in problems[0]


def test_unquoted_node_reference_in_flow_style_gets_a_hint() -> None:
    problems = _problems(BASE + "supports:\n  - {node: pipe[3]}\n")
    assert len(problems) == 1 and "must be quoted" in problems[0]


def test_message_lists_problems_one_per_line() -> None:
    with pytest.raises(ModelFileError) as info:
        loads_model(BASE.replace("depth: 50", "depth: x"), "m.yaml")
    text = str(info.value)
    assert text.splitlines()[0] == "m.yaml: 1 problem in the model file"
    assert "environment.depth (line 3): value 'x': expected a valid number" in text
