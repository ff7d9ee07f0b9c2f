"""`floatline check MODEL`: validation, then the overview at the static equilibrium.

The overview's figures against independent values: the mass of a line from its mass per
length and length in the model file; the hose's buoyancy at equilibrium close to its weight
less the supports' vertical forces; natural periods positive and ascending. (Its speed, under
10 s after the first compile, is measured in the report, not asserted here.)
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from floatline.cli import EXIT_NOT_CONVERGED, app
from floatline.model import load_model
from floatline.model.overview import overview

ROOT = Path(__file__).resolve().parent.parent
runner = CliRunner()


def _flat(text: str) -> str:
    return " ".join(text.split())


@pytest.mark.parametrize("name", ["hose.yaml", "pontoon.yaml", "fish_farm_ring.yaml"])
def test_check_prints_the_overview_of_each_example(name: str) -> None:
    result = runner.invoke(app, ["check", str(ROOT / "examples" / name)],
                           env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    out = _flat(result.output)
    assert "valid" in out and "at its static equilibrium" in out
    assert "length [m]" in out and "buoyancy [kN]" in out  # units survive the markup
    periods = re.search(r"lowest natural periods about the static equilibrium \[s\]: "
                        r"([0-9., e+-]+)", out)
    assert periods, out
    values = [float(p) for p in periods.group(1).strip(" ,;").split(",")]
    assert values and all(p > 0 for p in values)
    assert values == sorted(values, reverse=True), values


def test_overview_of_the_hose_against_its_model_file() -> None:
    model = load_model(ROOT / "examples" / "hose.yaml")
    built = model.build()
    ov = overview(built)
    (hose,) = ov.lines
    assert hose.length == pytest.approx(200.0, rel=1e-12)
    assert hose.mass == pytest.approx(210.0 * 200.0, rel=1e-12)
    g = model.spec.environment.gravity
    held = sum(v for _, _, v in ov.supports)
    # vertical balance: weight = buoyancy + supports (the buoy's mass and force cancel to
    # 10 N); 1e-3 of the weight allows the sub-element immersion sampling
    assert hose.buoyancy + held == pytest.approx(hose.mass * g + 3000 * g - 29420,
                                                 rel=1e-3)
    assert [label for label, _, _ in ov.supports] == ["hose[0] forced motion",
                                                      "hose[40] spring"]
    assert 0 < hose.tension_end <= hose.tension_max


def test_check_without_a_static_equilibrium_exits_3(tmp_path: Path) -> None:
    text = (ROOT / "tests" / "models" / "tiny_pipe.yaml").read_text()
    text = text.replace("  - {node: pipe.end, dofs: [uy, uz]}\n", "").replace(
        "springs:\n  - {node: pipe.end, ux: 1.0e4}\n", "")
    text = text.replace("  - {node: pipe.start, dofs: [ux, uy, uz, rx]}\n",
                        "  - {node: pipe.start, dofs: [uz]}\n")
    path = tmp_path / "free.yaml"
    path.write_text(text)
    result = runner.invoke(app, ["check", str(path)], env={"COLUMNS": "200"})
    assert result.exit_code == EXIT_NOT_CONVERGED, result.output
    assert "no static equilibrium" in _flat(result.output)
    assert "Traceback" not in result.output


def test_eigen_analysis_selected_in_the_model_file(tmp_path: Path) -> None:
    import numpy as np

    from floatline.results import open_results, plot_command

    text = (ROOT / "tests" / "models" / "tiny_pipe.yaml").read_text().replace(
        "  static: {load_steps: 2}\n", "  static: {load_steps: 2}\n  eigen: {modes: 4}\n")
    path = tmp_path / "eigen.yaml"
    path.write_text(text)
    out = tmp_path / "eigen.nc"
    result = runner.invoke(app, ["run", str(path), "-o", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    assert "natural periods (lowest)" in _flat(result.output)
    with open_results(out) as ds:
        period = ds["mode_period"].values
        shape = ds["mode_shape"].values
        assert period.shape == (4,) and shape.shape == (4, ds.sizes["node"], 6)
        assert np.all(np.diff(period[np.isfinite(period)]) <= 0.0)
        assert ds["mode_period"].attrs["units"] == "s"
    names = [p.name for p in plot_command(out, tmp_path, kinds=["envelopes"])]
    assert "eigen_modes.png" in names
