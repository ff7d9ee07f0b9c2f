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
from floatline.waves import Sea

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
