"""`frank: {radiation: memory}` in a model file: built, run to its end, and in a regular
wave's steady state the same heave as the one-frequency table at that wave's frequency
(both hold A(ω), B(ω) there; the memory also at every other frequency)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from floatline.loads import MemoryRadiation
from floatline.model import loads_model
from floatline.model.run import Progress, run_built
from floatline.results import open_results

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "pontoon.yaml"


def _run(text: str, path: Path) -> tuple[np.ndarray, np.ndarray, dict, object]:
    built = loads_model(text, "pontoon.yaml").build(cache_dir=path.parent / "cache")
    run_built(built, path, progress=Progress(), handle_sigint=False)
    with open_results(path) as ds:
        ds = ds.load()
    return ds["time"].values, ds["position"].values, dict(ds.attrs), built


def test_pontoon_with_memory_runs_and_heaves_as_the_one_frequency_table(tmp_path) -> None:
    text = EXAMPLE.read_text().replace("duration: 60", "duration: 36")
    assert "duration: 36" in text
    memory_text = text.replace("      approach: full\n",
                               "      approach: full\n      frank: {radiation: memory}\n")
    t, one, attrs_one, _ = _run(text, tmp_path / "one.nc")
    t_m, mem, attrs_mem, built = _run(memory_text, tmp_path / "memory.nc")
    assert isinstance(built.coupling.properties[0].radiation, MemoryRadiation)
    assert "pontoon" not in built.frank_omega  # no table frequency to choose
    assert attrs_mem["quality.verdict"] == "ok" and attrs_mem["quality.step_halvings"] == 0
    np.testing.assert_array_equal(t, t_m)
    after = t >= 24.0  # two periods after the ramp (12 s): the heave transient is gone
    mid = one.shape[1] // 2
    heave_one = np.std(one[after, mid, 2])
    heave_mem = np.std(mem[after, mid, 2])
    # 1.5 %: the memory's fit and its time discretisation (0.2-0.5 % in the tests of the
    # steady state) and the slower sway drift, which a one-frequency table damps with the
    # wave frequency's B22 (the heave of a box couples to it only weakly)
    assert heave_mem == pytest.approx(heave_one, rel=0.015)


def test_memory_with_the_simplified_approach_is_an_error_naming_the_key() -> None:
    from floatline.model.errors import ModelFileError

    text = (Path(__file__).resolve().parents[1] / "examples" / "hose.yaml").read_text()
    anchor = "      shape: {type: circle, diameter: 0.6}\n"
    assert anchor in text and "approach: simplified" in text
    bad = text.replace(anchor, anchor + "      frank: {radiation: memory}\n")
    with pytest.raises(ModelFileError, match=r"frank\.radiation.*approach: full"):
        loads_model(bad, "hose.yaml").build()
