"""The water-entry (slamming) force of momentum theory (HydroProperties.water_entry).

References: von Kármán's (1929) closed form for a circle, F = ρ π (R − h) v² per unit
length at the keel's immersion h (the flat plate of the water line, A33 = π ρ b_w²/8), i.e.
½ ρ C_s D v² with C_s = π at the first contact; and central differences of the hook force
for its tangent.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.analysis.dynamic import solve_dynamic
from floatline.coupling import HydroCoupling
from floatline.fem.loads import Gravity
from floatline.fem.properties import BeamSection
from floatline.fem.structure import State, Structure, chain, line_nodes
from floatline.fem.system import FESystem
from floatline.loads import ConstantAddedMass, HydroProperties
from floatline.sections import Circle
from floatline.waves import Sea

RHO, G = 1025.0, 9.80665
D = 0.5
R = D / 2
N_EL, LENGTH = 2, 4.0


def _coupling(model: str, mass: float = 100.0) -> tuple[Structure, HydroCoupling]:
    nodes = line_nodes([0.0, 0.0, 0.0], [LENGTH, 0.0, 0.0], N_EL)
    beam = BeamSection.from_stiffness(mass, 1e8, 1e6, gj=1e6, inertia_x=1.0)
    structure = Structure.build(nodes, chain(N_EL + 1), beam)
    props = HydroProperties(Circle(D), ConstantAddedMass(1.0, 1.0, RHO), cd_y=0.0, cd_z=0.0,
                            rho=RHO, gravity=G, water_entry=model)
    return structure, HydroCoupling(structure, Sea.still_water(), [props],
                                    beam_section_type=np.zeros(N_EL, dtype=int))


def _slamming(structure: Structure, coupling: HydroCoupling, h: float, v: float) -> float:
    """Vertical hook force per unit length less the buoyancy ρ g A_S, keel at immersion h,
    every node moving down at v (no acceleration, no drag: what is left is the entry
    force)."""
    s = State.initial(structure)
    s.position[:, 2] = R - h
    s.velocity[:, 2] = -v
    FESystem(structure, extra=coupling).update_kinematics(s)
    fz = coupling.evaluate(s, 0.0).force.reshape(-1, 6)[:, 2].sum() / LENGTH
    return fz - RHO * G * float(Circle(D).immersion(R - h).area)


def test_von_karman_history_of_a_circle() -> None:
    # through the hook's integration: within 1 % of the first-contact force ½ρπDv² from
    # h = 0.002R to 0.9R (the table's PCHIP slope of b_w² is exact at the knots; 0.4 % off
    # between them up to h = R/2, 1.3 % of the peak at 0.9R where the force itself is small)
    structure, coupling = _coupling("von_karman")
    v = 2.0
    peak = 0.5 * RHO * math.pi * D * v * v
    for hr in (0.002, 0.005, 0.01, 0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 0.9):
        h = hr * R
        assert _slamming(structure, coupling, h, v) == pytest.approx(
            RHO * math.pi * (R - h) * v * v, abs=0.015 * peak), hr
    c_s = _slamming(structure, coupling, 0.001 * R, v) / (0.5 * RHO * D * v * v)
    assert c_s == pytest.approx(math.pi * 0.999, rel=5e-3)


def test_momentum_force_starts_at_von_karman_and_falls_below_it() -> None:
    # with A∞ of the wetted segment: C_s → π at the first contact (within 5 % of von Kármán
    # for h ≤ 0.01R), below it during the entry (the segment is not a plate)
    structure, coupling = _coupling("momentum")
    v = 2.0
    for hr in (0.003, 0.005, 0.01):
        h = hr * R
        vk = RHO * math.pi * (R - h) * v * v
        assert _slamming(structure, coupling, h, v) == pytest.approx(vk, rel=0.05), hr
    for hr in (0.05, 0.2, 0.5):
        h = hr * R
        assert _slamming(structure, coupling, h, v) < RHO * math.pi * (R - h) * v * v


def test_no_entry_force_when_leaving_the_water_or_dry() -> None:
    structure, coupling = _coupling("von_karman")
    assert _slamming(structure, coupling, 0.2 * R, -2.0) == pytest.approx(0.0, abs=1e-9)
    assert _slamming(structure, coupling, -0.1 * R, 2.0) == pytest.approx(0.0, abs=1e-9)


def test_entry_force_tangent_matches_central_differences() -> None:
    # −∂(hook force)/∂(nodal velocities) against the damping tangent the hook returns
    # (drag off, so the entry force is the only velocity-dependent term)
    structure, coupling = _coupling("momentum")
    s = State.initial(structure)
    s.position[:, 2] = R - 0.1 * R
    rng = np.random.default_rng(5)
    s.velocity[:, :] = 0.1 * rng.normal(size=s.velocity.shape)
    s.velocity[:, 2] = -1.5 + 0.1 * rng.normal(size=N_EL + 1)
    FESystem(structure, extra=coupling).update_kinematics(s)
    c = coupling.evaluate(s, 0.0)
    dofs = coupling._dofs[0]
    tangent = np.zeros((structure.n_dof, structure.n_dof))
    for e in range(N_EL):
        tangent[np.ix_(dofs[e], dofs[e])] += c.damping_tangent.beam[e]
    step = 1e-6
    fd = np.zeros_like(tangent)
    for k in range(structure.n_dof):
        for sign in (1.0, -1.0):
            s2 = s.copy()
            s2.velocity.reshape(-1)[k] += sign * step
            fd[:, k] -= sign * coupling.evaluate(s2, 0.0).force / (2 * step)
    scale = np.max(np.abs(fd))
    assert scale > 0.0
    np.testing.assert_allclose(tangent, fd, rtol=0, atol=1e-6 * scale)


def test_a_heavy_pipe_dropped_through_the_surface() -> None:
    # The whole chain in time: a pipe of 2.5 ρA per length released at 3 m/s just above the
    # water falls through it; the entry force the hook applied at each step against von
    # Kármán's ρπ(R − h)v² at that step's own immersion and velocity (first half of the
    # entry), within 2 % of the first-contact value; no step halved.
    mass = 2.5 * RHO * math.pi * R**2
    structure, coupling = _coupling("von_karman", mass=mass)
    system = FESystem(structure, gravity=Gravity(G), extra=coupling)
    s = State.initial(structure)
    s.position[:, 2] = R + 0.01
    s.velocity[:, 2] = -3.0
    records: list[tuple[float, float, float]] = []

    def record(state: State) -> None:
        hydro = coupling.last["beam"]
        if hydro.entry_force is not None:
            records.append((R - float(np.mean(state.position[:, 2])),
                            -float(np.mean(state.velocity[:, 2])),
                            float(np.mean(hydro.entry_force[:, 2]))))

    history = solve_dynamic(system, 0.1, 0.001, state=s, callback=record)
    assert not history.events
    checked = 0
    for h, v, f in records:
        if 0.002 * R < h < 0.5 * R:
            vk = RHO * math.pi * (R - h) * v * v
            assert f == pytest.approx(vk, abs=0.02 * 0.5 * RHO * math.pi * D * v * v), h
            checked += 1
    assert checked > 20


def test_model_file_key(tmp_path) -> None:
    from pathlib import Path

    from floatline.model import loads_model
    from floatline.model.errors import ModelFileError

    text = (Path(__file__).resolve().parents[1] / "examples" / "hose.yaml").read_text()
    anchor = "      shape: {type: circle, diameter: 0.6}\n"
    assert anchor in text
    on = text.replace(anchor, anchor + "      water_entry: von_karman\n")
    built = loads_model(on, "hose.yaml").build(cache_dir=tmp_path)
    assert built.coupling.properties[0].water_entry == "von_karman"
    bad = text.replace(anchor, anchor + "      water_entry: wagner\n")
    with pytest.raises(ModelFileError, match="water_entry"):
        loads_model(bad, "hose.yaml")


def test_no_entry_force_rising_in_the_lower_half_or_submerged() -> None:
    # von Kármán's plate shrinks again below the centre (h > R): a circle rising there is
    # leaving the water and gets no force; a submerged section going down gets none from
    # the momentum model's A∞ (which keeps growing with depth)
    structure, coupling = _coupling("von_karman")
    for hr in (1.1, 1.5, 1.9):
        assert _slamming(structure, coupling, hr * R, -2.0) == pytest.approx(0.0, abs=1e-9)
        assert _slamming(structure, coupling, hr * R, 2.0) == pytest.approx(0.0, abs=1e-9)
    structure, coupling = _coupling("momentum")
    for hr in (2.02, 3.0, 4.0):
        assert _slamming(structure, coupling, hr * R, 2.0) == pytest.approx(0.0, abs=1e-6)
