"""Derived outputs: reactions balance weight and buoyancy, rotations, per-line summaries,
warnings once each.

The reaction balance is an independent check: the total weight (mass per length times
length, and point masses) and the total buoyancy from the section geometry (the immersed
area of a circle of the static equilibrium's centre height, integrated along the line with
200 points per element), against the sum of the vertical forces that the supports, springs,
anchors, forced-motion nodes and the seabed apply.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from floatline.cli import app
from floatline.model import load_model
from floatline.model.response import line_frames, rotation_angles
from floatline.model.run import run_built
from floatline.results import open_results

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
TINY = ROOT / "tests" / "models" / "tiny_pipe.yaml"


def _circle_immersed_area(radius: float, zc: np.ndarray) -> np.ndarray:
    """Area of a circle of centre height ``zc`` below z = 0 (closed form of a segment)."""
    z = np.clip(zc, -radius, radius)
    return radius**2 * np.arccos(z / radius) - z * np.sqrt(radius**2 - z**2)


def _buoyancy(x: np.ndarray, elements: np.ndarray, radius: float, rho_g: float) -> float:
    """rho g times the immersed volume of a line of circles through the nodes ``x``."""
    a, b = x[elements[:, 0]], x[elements[:, 1]]
    s = (np.arange(200) + 0.5) / 200.0
    z = a[:, None, 2] + (b[:, None, 2] - a[:, None, 2]) * s[None, :]
    length = np.linalg.norm(b - a, axis=1)
    return rho_g * float(np.sum(_circle_immersed_area(radius, z).mean(axis=1) * length))


def _static_run(name: str, tmp_path: Path) -> tuple[object, object]:
    model = load_model(EXAMPLES / name)
    model.spec.analysis.dynamic = None
    built = model.build()
    run_built(built, tmp_path / "static.nc", model_text=model.text)
    return model, built


def test_hose_reactions_balance_weight_and_buoyancy(tmp_path: Path) -> None:
    model, built = _static_run("hose.yaml", tmp_path)
    env = model.spec.environment
    g, rho = env.gravity, env.water_density
    with open_results(tmp_path / "static.nc") as ds:
        x = ds["position"].isel(time=0).values
        r = ds["reaction"].isel(time=0).values
        kinds = list(ds["support_kind"].values)
        conn = ds["element_nodes"].values
    # the hose: 210 kg/m over 200 m; the buoy 3000 kg carried by its 29 420 N buoyancy force
    weight = 210.0 * 200.0 * g + 3000.0 * g - 29420.0
    buoyancy = _buoyancy(x, conn, 0.3, rho * g)
    assert sorted(kinds) == ["forced_motion", "spring"]  # both ends
    total = float(r[:, 2].sum())
    # 1e-4 of the weight: the load model integrates the immersion over 4 sub-elements per
    # element, this check over 200 points; measured 3820 N against 3805 N, 3.4e-5 of the
    # weight (441 kN)
    assert total == pytest.approx(weight - buoyancy, abs=1e-4 * weight), (
        f"sum of vertical reactions {total:.6g} N; weight - buoyancy = "
        f"{weight - buoyancy:.6g} N")


def test_ring_anchors_and_seabed_balance_weight_and_buoyancy(tmp_path: Path) -> None:
    model, built = _static_run("fish_farm_ring.yaml", tmp_path)
    env = model.spec.environment
    g, rho = env.gravity, env.water_density
    with open_results(tmp_path / "static.nc") as ds:
        x = ds["position"].isel(time=0).values
        r = ds["reaction"].isel(time=0).values
        kinds = np.asarray(ds["support_kind"].values).astype(str)
        seabed = ds["seabed_contact"].isel(time=0).values
        conn = ds["element_nodes"].values
        line = np.asarray(ds["element_line"].values).astype(str)
        support_node = ds["support_node"].values
    ring = line == "ring"
    ring_length = float(np.sum(np.linalg.norm(x[conn[ring, 1]] - x[conn[ring, 0]], axis=1)))
    assert ring_length == pytest.approx(2 * math.pi * 25.0, rel=2e-3)
    # model-file lengths: the ring's polygon of 48 chords, eight 100 m mooring lines
    chord = 2 * 25.0 * math.sin(math.pi / 48) * 48
    weight = (225.0 * chord + 8 * 25.0 * 100.0) * g
    chain_buoyancy = rho * g * math.pi * 0.03**2 * 800.0  # fully submerged
    buoyancy = _buoyancy(x, conn[ring], 0.707 / 2, rho * g) + chain_buoyancy
    held = np.isin(kinds, ["support", "anchor", "spring", "forced_motion"])
    assert int(np.sum(kinds == "anchor")) == 8 and int(np.sum(kinds == "fairlead")) == 8
    total = float(r[held, 2].sum() + seabed[:, 2].sum())
    # measured: 70 889 N against 70 811 N, 1.4e-4 of the weight (543 kN)
    assert total == pytest.approx(weight - buoyancy, abs=1e-3 * weight), (
        f"anchors + seabed {total:.6g} N; weight - buoyancy = {weight - buoyancy:.6g} N")
    # a fairlead's force is the mooring line's pull on the ring: outward, toward its anchor,
    # and down
    for i in np.flatnonzero(kinds == "fairlead"):
        node = int(support_node[i])
        assert float(np.dot(r[i, :2], x[node, :2])) > 0.0 and r[i, 2] < 0.0, (i, r[i])


def test_rotation_angles_are_roll_pitch_yaw_about_the_line() -> None:
    class Mesh:
        n_node = 3
        lines = [type("L", (), {"elements": np.array([[0, 1], [1, 2]])})()]

    built = type("B", (), {"mesh": Mesh()})()
    x = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])  # a line along X
    frames = line_frames(built, x)
    eye = np.broadcast_to(np.eye(3), (3, 3, 3))

    def rot(axis: int, deg: float) -> np.ndarray:
        a = math.radians(deg)
        c, s = math.cos(a), math.sin(a)
        i, j = (axis + 1) % 3, (axis + 2) % 3  # right-handed: y-z, z-x, x-y
        r = np.eye(3)
        r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
        return np.broadcast_to(r, (3, 3, 3))

    free = np.ones(3, dtype=bool)
    for axis, name in ((0, "roll"), (1, "pitch"), (2, "yaw")):
        ang = rotation_angles(rot(axis, 7.0) @ eye, eye, frames, free)
        expected = np.zeros(3)
        expected[axis] = 7.0
        np.testing.assert_allclose(ang, np.broadcast_to(expected, (3, 3)), atol=1e-12,
                                   err_msg=f"a 7 deg {name}")
    # along Y, a rotation about X is a pitch (about the horizontal axis across the line)
    y_frames = line_frames(built, x[:, [1, 0, 2]])
    ang = rotation_angles(rot(0, 5.0) @ eye, eye, y_frames, free)
    np.testing.assert_allclose(np.abs(ang[:, 1]), 5.0, atol=1e-12)
    np.testing.assert_allclose(ang[:, [0, 2]], 0.0, atol=1e-12)
    # from the static equilibrium, not from the model geometry
    static = rot(0, 3.0) @ eye
    ang = rotation_angles(rot(0, 10.0) @ eye, static, frames, free)
    np.testing.assert_allclose(ang[:, 0], 7.0, atol=1e-12)
    cable = rotation_angles(eye, eye, frames, np.array([True, False, True]))
    assert np.isnan(cable[1]).all() and np.isfinite(cable[0]).all()


def test_summary_is_per_line_on_its_own_arc_length(tmp_path: Path) -> None:
    model = load_model(EXAMPLES / "fish_farm_ring.yaml")
    assert model.spec.analysis.dynamic is not None
    model.spec.analysis.dynamic.duration = 0.5
    result = run_built(model.build(), tmp_path / "ring.nc", model_text=model.text)
    rows = result.summary_rows()
    tension = {r[1]: r for r in rows if r[0] == "effective tension"}
    assert sorted(tension) == sorted(["ring"] + [f"m{k}" for k in range(1, 9)])
    for line, row in tension.items():
        arc = float(row[3].rsplit(",", 1)[1].strip().removesuffix(" m"))
        top = 2 * math.pi * 25.0 if line == "ring" else 100.0
        assert 0.0 <= arc <= top + 1e-6, f"{line}: max tension at s = {arc} m, beyond {top}"
    assert {r[1] for r in rows if r[0] == "reaction, vertical"} >= {
        "m1[10] anchor", "m1 fairlead at ring[0]"}
    with open_results(tmp_path / "ring.nc") as ds:
        s = ds["node_arc_length"].values
        line = np.asarray(ds["node_line"].values).astype(str)
        assert float(s[line == "m1"].max()) == pytest.approx(100.0, rel=0.05)
        assert float(s[line == "ring"].max()) < 2 * math.pi * 25.0


def test_hose_summary_has_reactions_at_both_ends(tmp_path: Path) -> None:
    model = load_model(EXAMPLES / "hose.yaml")
    assert model.spec.analysis.dynamic is not None
    model.spec.analysis.dynamic.duration = 1.0
    result = run_built(model.build(), tmp_path / "hose.nc", model_text=model.text)
    points = {r[1] for r in result.summary_rows() if r[0].startswith("reaction")}
    assert points == {"hose[0] forced motion", "hose[40] spring"}
    with open_results(tmp_path / "hose.nc") as ds:
        r = ds["reaction"].values
        assert np.all(np.isfinite(r))
        # the spring's force is -k d: at t = 1 s from the model geometry
        d = ds["position"].isel(time=-1).values[40] - ds["initial_position"].values[40]
        np.testing.assert_allclose(r[-1, 1, :3], -np.array([5.0e4, 5.0e4, 7.1e4]) * d,
                                   rtol=1e-9, atol=1e-9)


def test_each_warning_once_counted_and_stored(tmp_path: Path) -> None:
    out = tmp_path / "w.nc"
    result = CliRunner().invoke(app, ["run", str(TINY), "-o", str(out), "--no-progress"])
    assert result.exit_code == 0, result.output
    text = " ".join(result.output.split())
    assert text.count("waves change phase by") == 1, result.output
    assert "1 warning" in text
    with open_results(out) as ds:
        assert int(ds.attrs["warnings"]) == 1
        assert "waves change phase by" in json.loads(ds.attrs["warning_messages"])[0]
    quiet = CliRunner().invoke(app, ["run", str(TINY), "-o", str(out), "-q"])
    assert quiet.exit_code == 0
    quiet_text = " ".join(quiet.output.split())  # the console wraps lines at its width
    assert "waves change phase" not in quiet_text and "1 warning" in quiet_text


def test_dynamic_reactions_from_the_step_equal_a_fresh_evaluation(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The time stepping leaves its equation of motion on the state it accepts
    (``State.balance``) and the reactions are taken from it; here each output step's
    reactions are also computed by evaluating ``M a + C v + f_int - f_ext`` at the state
    afresh. Steps accepted on an evaluated iterate must agree within 1e-5 of the reaction
    (the same state, but the wave kinematics within a step are reused from the nearest
    iterate within a thousandth of the shortest wave length, which need not be the same
    one for both; measured 6e-7); steps accepted
    on their last (unevaluated) correction within 1e-4 of the largest reaction: the
    balance then carries the iterate before plus the tangent's change over the correction,
    an error of the order of the Newton force tolerance (1e-6 of the reference force, about
    1 N here; measured 1.7 N of 66.8 kN over 60 s, 2.6 N without lazy iterations)."""
    from floatline.model import response

    original = response.SupportPoints.reactions
    seen: list[tuple[float, float, bool]] = []

    def both(self, system, state, t, static):  # type: ignore[no-untyped-def]
        kept = original(self, system, state, t, static)
        if not static:
            assert state.balance is not None, "an accepted dynamic state without its balance"
            balance, state.balance = state.balance, None
            fresh = original(self, system, state, t, static)
            state.balance = balance
            seen.append((float(np.max(np.abs(kept - fresh))), float(np.max(np.abs(fresh))),
                         balance.correction is not None))
        return kept

    monkeypatch.setattr(response.SupportPoints, "reactions", both)
    model = load_model(EXAMPLES / "hose.yaml")
    assert model.spec.analysis.dynamic is not None
    model.spec.analysis.dynamic.duration = 10.0
    model.spec.analysis.dynamic.output_interval = 0.1
    run_built(model.build(), tmp_path / "hose.nc", model_text=model.text)
    diff, size, corrected = (np.array(c) for c in zip(*seen, strict=True))
    assert corrected.any() and (~corrected).any(), "both kinds of accepted step expected"
    assert np.all(diff[~corrected] <= 1e-5 * size[~corrected])
    assert np.all(diff[corrected] <= 1e-4 * size.max()), diff.max()
