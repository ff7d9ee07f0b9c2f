"""Floating and submerged elements in the FE model, static checks (seed §6).

References: the circular-segment draft of a floating pipe (closed form, solved here by
bisection), and Irvine's elastic catenary with the buoyancy-reduced weight.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from floatline.analysis.static import solve_static
from floatline.coupling import HydroCoupling
from floatline.fem.loads import Gravity
from floatline.fem.properties import BeamSection
from floatline.fem.structure import Structure, chain, line_nodes
from floatline.fem.supports import Supports
from floatline.fem.system import FESystem
from floatline.loads import ConstantAddedMass, HydroProperties
from floatline.sections import Circle, Rectangle
from floatline.waves import Sea
from tests.closed_forms import elastic_catenary, segment_area

RHO = 1025.0
G = 9.80665


def _floating_line(section, mass_per_length: float, n_el: int = 10, length: float = 50.0,
                   z0: float = 0.0, inertia_x: float = 0.0):
    nodes = line_nodes([0.0, 0.0, z0], [length, 0.0, z0], n_el)
    beam = BeamSection.from_stiffness(mass_per_length, 1e8, 1e6, gj=1e6, inertia_x=inertia_x)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    # Soft horizontal springs at the ends remove the rigid-body modes the water does not.
    soft = [10.0, 10.0, 0.0, 10.0, 0.0, 10.0]
    supports = Supports(n_el + 1).spring(0, soft).spring(n_el, soft)
    props = HydroProperties(section, ConstantAddedMass(1.0, 1.0, rho=RHO), rho=RHO, gravity=G)
    coupling = HydroCoupling(structure, Sea.still_water(), [props],
                             beam_section_type=np.zeros(n_el, dtype=int), beam_n_sub=4)
    return FESystem(structure, supports, Gravity(G), extra=coupling), coupling


@pytest.mark.parametrize("draft_ratio", [0.2, 0.5, 0.83])
def test_static_draft_of_a_floating_pipe_matches_the_circle_segment(draft_ratio: float) -> None:
    radius = 0.25
    draft = draft_ratio * 2 * radius
    mass = RHO * segment_area(radius, draft)
    system, coupling = _floating_line(Circle(2 * radius), mass)
    state = solve_static(system).state
    # Independent: solve rho A_S(d) = m for d by bisection on the textbook segment area.
    d_ref = brentq(lambda d: RHO * segment_area(radius, d) - mass, 1e-9, 2 * radius - 1e-9,
                   xtol=1e-14)
    drafts = radius - state.position[:, 2]
    # The 1e-6: Newton converges to 1e-7 relative force, i.e. ~1e-9 m here.
    np.testing.assert_allclose(drafts, d_ref, rtol=1e-6)
    # Straight: no bending from the load distribution (exact sub-element integration).
    np.testing.assert_allclose(state.position[:, 1], 0.0, atol=1e-9)


def test_rectangular_pontoon_floats_at_its_box_draft_and_upright() -> None:
    breadth, height, draft = 2.0, 1.0, 0.35
    mass = RHO * breadth * draft
    system, _ = _floating_line(Rectangle(breadth, height), mass, n_el=6, length=18.0,
                               inertia_x=mass * (breadth**2 + height**2) / 12)
    state = solve_static(system).state
    # Box: draft = m / (rho b); the section centre sits at height h/2 - draft.
    np.testing.assert_allclose(state.position[:, 2], height / 2 - draft, rtol=1e-6)
    roll = np.arctan2(state.rotation[:, 2, 1], state.rotation[:, 1, 1])
    np.testing.assert_allclose(roll, 0.0, atol=1e-9)


def test_submerged_mooring_line_hangs_as_the_elastic_catenary_of_its_wet_weight() -> None:
    depth = 120.0
    diameter, mass, ea = 0.12, 40.0, 5e7
    length, span, rise = 150.0, 110.0, 70.0
    n_el = 60
    area = math.pi * diameter**2 / 4
    w_wet = (mass - RHO * area) * G  # buoyancy-reduced weight per unstretched length
    h, v0, shape = elastic_catenary(span, rise, length, w_wet, ea)

    # Start from a sagging guess (a parabola of roughly the right length).
    s = np.linspace(0.0, 1.0, n_el + 1)
    guess = np.column_stack([span * s, np.zeros_like(s), rise * s - 30.0 * np.sin(np.pi * s)])
    guess[:, 2] -= depth
    structure = Structure.build(
        guess, bar_connectivity=chain(n_el + 1), bar_ea=ea, bar_mass_per_length=mass,
        bar_unstretched_length=np.full(n_el, length / n_el),
    )
    supports = Supports(n_el + 1).fix(0, "translations").fix(n_el, "translations")
    props = HydroProperties(Circle(diameter), ConstantAddedMass(1.0, 1.0, rho=RHO), rho=RHO,
                            gravity=G)
    coupling = HydroCoupling(structure, Sea.still_water(depth=depth), [props],
                             bar_section_type=np.zeros(n_el, dtype=int), bar_n_sub=2)
    system = FESystem(structure, supports, Gravity(G), extra=coupling)
    state = solve_static(system, n_steps=5).state

    x_ref, z_ref = shape(h, v0, s * length)
    pos = state.position
    # The 0.5 %: of the span for the shape; lumped bar weights differ from the
    # continuous catenary by O((L/n)^2), far below it with 60 elements.
    np.testing.assert_allclose(pos[:, 0], x_ref, atol=0.005 * span * 0.1)
    np.testing.assert_allclose(pos[:, 2] + depth, z_ref, atol=0.005 * span * 0.1)
    tension = state.bar_kinematics.tension
    s_mid = (np.arange(n_el) + 0.5) * length / n_el
    t_ref = np.hypot(h, v0 + w_wet * s_mid)
    # Effective tension (end pressures included) against the closed form, 0.5 %.
    np.testing.assert_allclose(tension, t_ref, rtol=0.005)


def test_splitting_a_line_into_section_types_changes_nothing() -> None:
    """The same section under two type indices (boolean masks over the elements) gives the
    forces and matrices of one type (a slice over all of them); an element without
    hydrodynamics (type -1) gets nothing, and the others what they got before."""
    from floatline.waves import jonswap

    n_el = 8
    nodes = line_nodes([0.0, 0.0, 0.0], [40.0, 0.0, 0.0], n_el)
    beam = BeamSection.from_stiffness(120.0, 1e8, 1e6, gj=1e6, inertia_x=1.0)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0, rho=RHO), cd_y=1.0,
                            cd_z=1.0, cd_x=0.02, rho=RHO, gravity=G)
    sea = Sea.irregular(jonswap(1.5, 6.0), 30, seed=4)
    state = FESystem(structure, Supports(n_el + 1)).initial_state()
    state.position[:, 2] += 0.1 * np.sin(np.arange(n_el + 1))
    state.velocity[:, :3] = 0.2

    def evaluate(types: np.ndarray):
        coupling = HydroCoupling(structure, sea, [props, props], beam_section_type=types,
                                 reuse_kinematics=0.0)
        FESystem(structure, Supports(n_el + 1), extra=coupling).evaluate(state, 3.0)
        return coupling.evaluate(state, 3.0)

    one = evaluate(np.zeros(n_el, dtype=int))
    two = evaluate(np.array([0, 1, 1, 0, 0, 1, 0, 1]))
    np.testing.assert_allclose(two.force, one.force, rtol=1e-13, atol=1e-9)
    for name in ("stiffness", "mass", "damping", "damping_tangent"):
        # no potential damping (the simplified model) may come as none at all
        a, b = getattr(two, name).beam, getattr(one, name).beam
        np.testing.assert_allclose(np.zeros_like(one.mass.beam) if a is None else a,
                                   np.zeros_like(one.mass.beam) if b is None else b,
                                   rtol=1e-13, atol=1e-9)
    dry = evaluate(np.array([0, 0, 0, -1, 0, 0, 0, 0]))
    assert np.all(dry.mass.beam[3] == 0.0) and np.all(dry.stiffness.beam[3] == 0.0)
    np.testing.assert_allclose(dry.mass.beam[[0, 1, 2, 4, 5, 6, 7]],
                               one.mass.beam[[0, 1, 2, 4, 5, 6, 7]], rtol=1e-13, atol=1e-9)
