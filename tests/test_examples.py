"""Each shipped example runs to the end (at a reduced duration) and gives sensible results."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from floatline.model import load_model

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("frank-cache")


def _short(name: str) -> Any:
    model = load_model(EXAMPLES / f"{name}.yaml")
    dyn = model.spec.analysis.dynamic
    assert dyn is not None
    dyn.duration = 2 * dyn.time_step
    dyn.output_interval = None
    return model


def test_every_example_file_is_valid() -> None:
    names = sorted(p.stem for p in EXAMPLES.glob("*.yaml"))
    assert {"hose", "fish_farm_ring", "pontoon"} <= set(names)
    for n in names:
        load_model(EXAMPLES / f"{n}.yaml")


def test_hose_example_runs(cache: Path) -> None:
    ds = _short("hose").run(cache_dir=cache)
    assert ds.sizes["time"] == 3
    assert np.all(np.isfinite(ds["position"].values))
    # the vessel end follows the prescribed motion: ux = 1 m cos(2 pi t / 9) ramped in over
    # 2 x 9 s; at t = 0.2 s the ramp r = (1 - cos(pi 0.2/18))/2 = 3.0e-4 gives 0.3 mm
    r = 0.5 * (1.0 - np.cos(np.pi * 0.2 / 18.0))
    dx = ds["position"].isel(time=-1, node=0).values[0]
    assert dx == pytest.approx(r * np.cos(2 * np.pi * 0.2 / 9.0), abs=1e-9)
    # floating: every sub-element centre within one diameter of the surface
    assert np.all(np.abs(ds["z_rel"].values) < 0.6)


def test_pontoon_example_floats_at_half_its_height(cache: Path) -> None:
    ds = _short("pontoon").run(cache_dir=cache)
    # mass 4100 kg/m = rho * 4 m * 1 m: the static centre is in the water plane
    # (Newton tolerance: far below a millimetre)
    z0 = ds["position"].isel(time=0).values[:, 2]
    assert np.allclose(z0, 0.0, atol=1e-4)
    assert np.allclose(ds["immersed_area"].isel(time=0).values, 4.0, rtol=1e-4)


def test_fish_farm_ring_example_runs(cache: Path) -> None:
    ds = _short("fish_farm_ring").run(cache_dir=cache)
    assert set(ds["element_kind"].values.tolist()) == {"beam", "bar"}
    assert set(ds["element_line"].values.tolist()) >= {"ring", "m1", "m8"}
    assert np.all(np.isfinite(ds["position"].values))
    ten = ds["effective_tension"].isel(time=0).values
    lines = ds["element_line"].values
    bars = ds["element_kind"].values == "bar"
    # mooring lines hang in tension (no_compression bars: never negative)
    assert np.all(ten[bars] >= 0.0) and np.max(ten[bars]) > 0.0
    # waves (ramped from zero at t = 0) and current both along X: the static state is
    # mirror-symmetric about the XZ plane, so the lines m2/m8, m3/m7, m4/m6 carry the same
    # fairlead tension (to 1e-4: the Newton tolerance 1e-7 of the forces and round-off)
    top = {k: ten[bars & (lines == f"m{k}")][0] for k in range(1, 9)}
    for a, b in ((2, 8), (3, 7), (4, 6)):
        assert top[a] == pytest.approx(top[b], rel=1e-4)
    # the current pushes the ring toward +X: the upstream line m5 pulls hardest
    assert top[5] > top[1]
