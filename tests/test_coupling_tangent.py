"""The load-correction stiffness of the hook against finite differences of its own load."""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.coupling import HydroCoupling
from floatline.fem.properties import BeamSection
from floatline.fem.structure import State, Structure, chain, line_nodes
from floatline.fem.system import FESystem
from floatline.loads import ConstantAddedMass, HydroProperties
from floatline.sections import Circle
from floatline.waves import Current, Sea

RHO, G = 1025.0, 9.80665


def _setup(water_plane: str):
    n_el = 4
    # A straight line partly immersed (10 cm below its centre), so that the buoyancy, not the
    # frame rotation, is what the nodal Z changes.
    nodes = line_nodes([0.0, 0.0, -0.1], [8.0, 0.0, -0.1], n_el)
    structure = Structure.build(nodes, chain(n_el + 1),
                                BeamSection.from_stiffness(50.0, 1e7, 1e4, gj=1e4))
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0, rho=RHO), rho=RHO,
                            gravity=G)
    coupling = HydroCoupling(structure, Sea.still_water(), [props],
                             beam_section_type=np.zeros(n_el, dtype=int), water_plane=water_plane,
                             end_pressure=False)
    system = FESystem(structure, extra=coupling)
    return structure, system, coupling


def _assembled(matrices: np.ndarray, structure: Structure) -> np.ndarray:
    dofs = structure.beams.dofs
    out = np.zeros((structure.n_dof, structure.n_dof))
    for e in range(matrices.shape[0]):
        out[np.ix_(dofs[e], dofs[e])] += matrices[e]
    return out


def _numeric_z_columns(structure, system, coupling):  # noqa: ANN001, ANN202
    z_dofs = np.arange(structure.n_node) * 6 + 2
    step = 1e-6
    numeric = np.zeros((structure.n_dof, z_dofs.size))
    for j, dof in enumerate(z_dofs):
        forces = []
        for sign in (1.0, -1.0):
            s = State.initial(structure)
            s.position[dof // 6, 2] += sign * step
            system.evaluate(s, 0.0, 1.0)  # element kinematics of the shifted state
            forces.append(coupling.evaluate(s, 0.0).force)
        numeric[:, j] = -(forces[0] - forces[1]) / (2 * step)
    return z_dofs, numeric


@pytest.mark.parametrize("water_plane", ["consistent", "seed"])
def test_buoyancy_tangent_against_finite_differences_in_z(water_plane: str) -> None:
    structure, system, coupling = _setup(water_plane)
    state = State.initial(structure)
    system.evaluate(state, 0.0, 1.0)
    k = _assembled(coupling.evaluate(state, 0.0).stiffness.beam, structure)
    z_dofs, numeric = _numeric_z_columns(structure, system, coupling)
    # Rows other than the axial ones: with the end pressures off, the dropped axial part of
    # the buoyancy (ρ g A_S times the pitch a nodal Z gives) appears in the ux rows of the
    # finite differences, and the seed's end pressures are what carry it.
    rows = np.arange(structure.n_dof) % 6 != 0
    scale = np.abs(numeric[rows]).max()
    error = np.abs(k[rows][:, z_dofs] - numeric[rows]).max() / scale
    if water_plane == "consistent":
        # Central differences of a smooth load, O(step²); what the tangent leaves out (the
        # turn of the element frame with a nodal Z) is below 2 % of k_Z L for 2 m elements.
        assert error < 0.02, error
    else:
        # The seed's symmetric form misses the Z-dependence of the end moments q L²/12.
        assert error > 0.02, error


def test_seed_water_plane_tangent_is_symmetric_with_linear_functions() -> None:
    structure, system, coupling = _setup("seed")
    state = State.initial(structure)
    system.evaluate(state, 0.0, 1.0)
    k = coupling.evaluate(state, 0.0).stiffness.beam
    np.testing.assert_allclose(k, k.transpose(0, 2, 1), atol=1e-9 * np.abs(k).max())
    # Total vertical spring of the line: ρ g b_w L, b_w the chord 0.1 m below the centre.
    total = _assembled(k, structure)[2::6, 2::6].sum()
    b_w = 2 * math.sqrt(0.25**2 - 0.1**2)
    assert total == pytest.approx(RHO * G * b_w * 8.0, rel=1e-9)
    with pytest.raises(ValueError, match="water_plane"):
        HydroCoupling(structure, Sea.still_water(), [], water_plane="exact")
    assert math.isfinite(total)


@pytest.mark.parametrize("compiled", [True, False])
def test_drag_tangent_is_the_derivative_of_the_drag_load(
    compiled: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The hook's damping tangent against central differences of its force in the nodal
    velocities (translational and rotational), on a bent, partly immersed line moving
    through a current and a regular wave, for the compiled and the numpy path.

    The drag sees the secant velocity of the nodal translations at each sub-element, so the
    load's derivative has no columns for the nodal angular velocities and is not
    symmetric. Step 1e-5 m/s against relative velocities of about 1 m/s: the difference
    quotient's error is about 1e-10 of the entries; asserted at 1e-7 of the largest.
    """
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "1" if compiled else "0")
    n_el = 4
    nodes = line_nodes([0.0, 0.0, -0.05], [8.0, 0.0, -0.05], n_el)
    structure = Structure.build(nodes, chain(n_el + 1),
                                BeamSection.from_stiffness(50.0, 1e7, 1e4, gj=1e4))
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0, rho=RHO), cd_x=0.1,
                            cd_y=1.2, cd_z=0.9, rho=RHO, gravity=G)
    sea = Sea.regular(0.6, 5.0, direction=math.radians(20.0),
                      current=Current.uniform(0.7, math.radians(70.0)), gravity=G,
                      water_density=RHO)
    coupling = HydroCoupling(structure, sea, [props],
                             beam_section_type=np.zeros(n_el, dtype=int))
    assert (coupling._plans.get("beam") is not None) == compiled
    system = FESystem(structure, extra=coupling)
    rng = np.random.default_rng(3)
    state = State.initial(structure)
    state.position[:, 1] += 0.3 * np.sin(np.linspace(0.0, math.pi, n_el + 1))  # bent
    state.position[:, 2] += 0.05 * rng.normal(size=n_el + 1)
    state.velocity[:] = 0.4 * rng.normal(size=state.velocity.shape)
    t = 3.0
    system.evaluate(state, t, 1.0)
    tangent = coupling.evaluate(state, t).damping_tangent
    assert tangent is not None and tangent.beam is not None
    analytic = _assembled(tangent.beam, structure)
    step = 1e-5
    numeric = np.zeros_like(analytic)
    for dof in range(structure.n_dof):
        forces = []
        for sign in (1.0, -1.0):
            s = State(state.position.copy(), state.rotation.copy(), state.velocity.copy(),
                      state.acceleration.copy())
            s.velocity.reshape(-1)[dof] += sign * step
            system.evaluate(s, t, 1.0)
            forces.append(coupling.evaluate(s, t).force)
        numeric[:, dof] = -(forces[0] - forces[1]) / (2 * step)
    scale = np.abs(analytic).max()
    assert scale > 10.0  # the drag is there
    assert np.abs(numeric - analytic).max() <= 1e-7 * scale
    rotational = (np.arange(structure.n_dof) % 6) >= 3
    assert np.all(analytic[:, rotational] == 0.0)
