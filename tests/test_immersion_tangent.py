"""The immersion tangent of the hook against finite differences of the residual terms.

The consistent water-plane stiffness is the derivative, with respect to the nodal Z, of
the element residual terms that depend on the immersion Z_rel (the wave field held):
minus the strip load (buoyancy and Froude–Krylov, diffraction, cross-flow drag) plus the
added-mass and potential-damping forces A(Z_rel) r̈ + B(Z_rel) ṙ on the structure's motion.

A heave of the whole line moves every sub-element by the same ΔZ and turns no element
frame, so the tangent's Z columns summed must equal the difference quotient of
``−F + M r̈ + C ṙ`` along that heave exactly — up to the quotient's own error: step 1e-6 m
on loads of a few kN per element gives about 1e-10 of the entries (measured: 3e-11 to
2e-10); asserted at 1e-6 of the largest. The axial skin friction's slope is not in the
tangent, so cd_x is 0 here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.coupling import HydroCoupling
from floatline.fem.properties import BeamSection
from floatline.fem.structure import State, Structure, chain, line_nodes
from floatline.fem.system import FESystem
from floatline.hydro2d import ImmersionTable
from floatline.loads import ConstantAddedMass, FrankRadiation, HydroProperties, SubmergenceDrag
from floatline.sections import Circle
from floatline.waves import Current, Sea

RHO, G = 1025.0, 9.80665
N_EL = 5


@pytest.fixture(scope="module")
def frank_table(tmp_path_factory: pytest.TempPathFactory) -> ImmersionTable:
    return ImmersionTable.build(Circle(0.5), 1.1, n_immersions=21, rho=RHO, g=G,
                                cache_dir=tmp_path_factory.mktemp("tables"))


def _assembled(matrices: np.ndarray | None, structure: Structure) -> np.ndarray:
    out = np.zeros((structure.n_dof, structure.n_dof))
    if matrices is None:
        return out
    dofs = structure.beams.dofs
    for e in range(matrices.shape[0]):
        out[np.ix_(dofs[e], dofs[e])] += matrices[e]
    return out


def _residual_terms(coupling: HydroCoupling, structure: Structure, state: State,
                    t: float) -> tuple[np.ndarray, np.ndarray]:
    """−F + M r̈ + C ṙ of the hook, and its stiffness (assembled)."""
    c = coupling.evaluate(state, t)
    mass = _assembled(c.mass.beam, structure)
    damping = _assembled(c.damping.beam if c.damping is not None else None, structure)
    r = (-np.asarray(c.force) + mass @ state.acceleration.reshape(-1)
         + damping @ state.velocity.reshape(-1))
    return r, _assembled(c.stiffness.beam, structure)


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize("radiation", ["full", "simplified"])
@pytest.mark.parametrize("drag", ["constant", "submergence"])
@pytest.mark.parametrize("sea_kind", ["current", "waves"])
@pytest.mark.parametrize("rolled", [False, True])
def test_immersion_tangent_is_the_heave_derivative(
    compiled: bool, radiation: str, drag: str, sea_kind: str, rolled: bool,
    frank_table: ImmersionTable, monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A pitched line through the surface (dry, awash and submerged sub-elements), bent and
    moving with random velocities and accelerations, in a current alone or in a regular
    wave with the current (the wave sums held within the coupling's reuse tolerance, as
    within a time step, so that the difference quotient sees the immersion alone); its
    nodes at rest or turned 0.7 rad about the line (the element frames rolled: the slopes
    turned from the sub-elements' level frames to the elements')."""
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "1" if compiled else "0")
    section = Circle(0.5)
    nodes = line_nodes([0.0, 0.0, 0.3], [10.0, 0.0, -0.5], N_EL)
    nodes[:, 1] += 0.4 * np.sin(np.linspace(0.0, math.pi, N_EL + 1))  # bent in plan
    structure = Structure.build(nodes, chain(N_EL + 1),
                                BeamSection.from_stiffness(60.0, 1e7, 1e4, gj=1e4))
    rad = (FrankRadiation(frank_table) if radiation == "full"
           else ConstantAddedMass(1.0, 0.8, rho=RHO))
    table = None if drag == "constant" else SubmergenceDrag(
        np.array([-0.6, -0.2, 0.3, 0.8, 2.0]), np.array([0.0, 0.4, 0.9, 1.3, 1.0]),
        np.array([0.1, 0.3, 1.2, 0.9, 0.8]))
    props = HydroProperties(section, rad, cd_x=0.0, cd_y=1.2, cd_z=0.9, rho=RHO, gravity=G,
                            drag_submergence=table)
    current = Current.uniform(0.6, math.radians(70.0))
    if sea_kind == "current":
        sea, reuse = Sea.still_water(current=current), 0.0
    else:
        sea = Sea.regular(0.8, 6.0, direction=math.radians(20.0), current=current,
                          gravity=G, water_density=RHO)
        reuse = 1e-3  # m: far above the step below
    coupling = HydroCoupling(structure, sea, [props],
                             beam_section_type=np.zeros(N_EL, dtype=int), end_pressure=False,
                             reuse_kinematics=reuse)
    assert (coupling._plans.get("beam") is not None) == compiled
    system = FESystem(structure, extra=coupling)
    rng = np.random.default_rng(5)
    state = State.initial(structure)
    if rolled:
        c, s_ = math.cos(0.7), math.sin(0.7)
        state.rotation[:] = np.array([[1.0, 0.0, 0.0], [0.0, c, -s_], [0.0, s_, c]])
    state.velocity[:] = 0.5 * rng.normal(size=state.velocity.shape)
    state.acceleration[:] = 0.8 * rng.normal(size=state.acceleration.shape)
    t = 2.7
    system.evaluate(state, t, 1.0)  # element kinematics
    _, stiffness = _residual_terms(coupling, structure, state, t)
    z_dofs = np.arange(structure.n_node) * 6 + 2
    analytic = stiffness[:, z_dofs].sum(axis=1)
    step = 1e-6
    residual = []
    for sign in (1.0, -1.0):
        s = State(state.position.copy(), state.rotation.copy(), state.velocity.copy(),
                  state.acceleration.copy())
        s.position[:, 2] += sign * step
        system.evaluate(s, t, 1.0)
        residual.append(_residual_terms(coupling, structure, s, t)[0])
    numeric = (residual[0] - residual[1]) / (2.0 * step)
    scale = np.abs(numeric).max()
    assert scale > 0.0
    np.testing.assert_allclose(analytic, numeric, rtol=0.0, atol=1e-6 * scale)
    # the terms beyond the buoyancy spring matter here: the still-water spring alone misses
    buoyancy_only = _buoyancy_spring_sum(coupling, structure, state, t)
    assert np.abs(buoyancy_only - numeric).max() > 1e-3 * scale


def _buoyancy_spring_sum(coupling: HydroCoupling, structure: Structure, state: State,
                         t: float) -> np.ndarray:
    """The same heave column with the structure at rest in still water's sense: only
    −ρ g dA/dZ (velocities, accelerations and the wave field's terms dropped)."""
    still = HydroCoupling(structure, Sea.still_water(), coupling.properties,
                          beam_section_type=np.zeros(N_EL, dtype=int), end_pressure=False)
    s = State(state.position.copy(), state.rotation.copy(), np.zeros_like(state.velocity),
              np.zeros_like(state.acceleration))
    FESystem(structure, extra=still).evaluate(s, t, 1.0)
    k = _assembled(still.evaluate(s, t).stiffness.beam, structure)
    return k[:, np.arange(structure.n_node) * 6 + 2].sum(axis=1)
