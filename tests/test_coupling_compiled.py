"""The compiled evaluation of the hook against the numpy path (the reference).

Both paths compute the same sums in different orders, so they agree to round-off: the
tolerance is 1e-12 of each quantity's largest entry (measured: 1e-14 on the element mass
matrices, whose pair sums are the longest; 1e-16 elsewhere).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import floatline
from floatline.analysis.static import solve_static
from floatline.coupling import HydroCoupling
from floatline.fem.loads import Gravity
from floatline.fem.properties import BeamSection
from floatline.fem.structure import Structure, chain, line_nodes
from floatline.fem.supports import Supports
from floatline.fem.system import FESystem
from floatline.hydro2d import ImmersionTable
from floatline.loads import ConstantAddedMass, FrankRadiation, HydroProperties, SubmergenceDrag
from floatline.sections import Circle
from floatline.waves import Current, Sea, jonswap

ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]
TOL = 1e-12


def _close(a, b) -> None:
    """Agreement to TOL of the largest entry; NaN (no immersion: no section) where the
    reference has NaN."""
    a, b = np.asarray(a), np.asarray(b)
    gap = np.isnan(b)
    assert np.array_equal(np.isnan(a), gap)
    a, b = a[~gap], b[~gap]
    if b.size == 0:
        return
    scale = max(float(np.max(np.abs(b))), 1e-300)
    assert float(np.max(np.abs(a - b))) <= TOL * scale


def _compare(numpy_path: HydroCoupling, compiled: HydroCoupling, state, times) -> None:
    assert all(p is not None for p in compiled._plans.values())
    assert all(p is None for p in numpy_path._plans.values())
    for t in times:
        ref, new = numpy_path.evaluate(state, t), compiled.evaluate(state, t)
        _close(new.force, ref.force)
        for name in ("stiffness", "mass", "damping", "damping_tangent"):
            for kind in ("beam", "bar"):
                a = getattr(getattr(ref, name), kind, None)
                b = getattr(getattr(new, name), kind, None)
                if a is not None and b is None:  # left out where it is zero
                    assert name == "damping" and np.all(a == 0.0)
                elif a is not None:
                    _close(b, a)
        # a residual alone (tangent=False): the same force, mass and damping, to the bit
        # of the compiled call with its tangent; no stiffness and no drag tangent
        alone = compiled.evaluate(state, t, tangent=False)
        assert alone.stiffness is None and alone.damping_tangent is None
        np.testing.assert_array_equal(alone.force, new.force)
        for name in ("mass", "damping"):
            for kind in ("beam", "bar"):
                a = getattr(getattr(new, name), kind, None)
                b = getattr(getattr(alone, name), kind, None)
                assert (a is None) == (b is None)
                if a is not None:
                    np.testing.assert_array_equal(b.local, a.local)
        for kind, hydro in numpy_path.last.items():
            other = compiled.last[kind]
            _close(other.z_rel, hydro.z_rel)
            _close(other.area, hydro.area)
            for term, value in hydro.term_forces.items():
                _close(other.term_forces[term], value)


@pytest.mark.parametrize("example", ["hose.yaml", "fish_farm_ring.yaml", "hose_calm_buoy.yaml"])
def test_examples_agree_with_the_numpy_path(example: str, tmp_path, monkeypatch) -> None:
    model = floatline.load_model(ROOT / "examples" / example)
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "0")
    reference = model.build(cache_dir=tmp_path)
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "1")
    built = model.build(cache_dir=tmp_path)
    state = solve_static(built.start_system or built.system).state
    rng = np.random.default_rng(1)
    state.velocity[:] = rng.normal(0.0, 0.5, state.velocity.shape)
    # accelerations too: the immersion tangent's radiation terms act on them
    state.acceleration[:] = rng.normal(0.0, 0.5, state.acceleration.shape)
    _compare(reference.coupling, built.coupling, state, (0.0, 7.3, 21.1))


@pytest.mark.parametrize(("end_pressure", "drag"),
                         [(True, "constant"), (False, "constant"), (True, "submergence")])
@pytest.mark.parametrize("radiation", ["full", "simplified"])
def test_a_pitched_wavy_pipe_with_current_agrees(radiation: str, end_pressure: bool,
                                                 drag: str, tmp_path, monkeypatch) -> None:
    """A pipe laid through the surface at 20° (dry, awash and submerged sub-elements, one
    vertical element at the end), twisted and moving, in an irregular sea with a sheared
    current (a profile table: the compiled call interpolates it itself), during the
    start-up ramp (t = 1, 4.4 s of 6 s) and after it; with constant drag coefficients or
    coefficients versus submergence."""
    section = Circle(0.6)
    n_el = 12
    nodes = line_nodes([0.0, 0.0, 1.5], [20.0, 3.0, -5.8], n_el)
    nodes[-1] = nodes[-2] + [0.0, 0.0, -1.0]  # a vertical last element
    beam = BeamSection.from_stiffness(150.0, 1e8, 1e6, gj=1e5, inertia_x=10.0)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    supports = Supports(n_el + 1).fix(0)
    current = Current.profile([-30.0, -4.0, 0.0], [0.2, 0.5, 0.6], [0.1, 0.3, 0.4])
    sea = Sea.irregular(jonswap(2.0, 7.0), 30, seed=4, current=current, ramp_duration=6.0)
    if radiation == "full":
        table = ImmersionTable.build(section, 0.9, n_immersions=21, cache_dir=tmp_path)
        rad = FrankRadiation(table)
    else:
        rad = ConstantAddedMass(1.0, 0.8)
    table = None if drag == "constant" else SubmergenceDrag(
        np.array([-0.6, -0.2, 0.3, 0.8, 2.0]), np.array([0.0, 0.4, 0.9, 1.3, 1.0]),
        np.array([0.1, 0.3, 1.2, 0.9, 0.8]))
    props = HydroProperties(section, rad, cd_y=1.1, cd_z=0.9, cd_x=0.03,
                            drag_submergence=table)
    types = np.zeros(n_el, dtype=int)
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "0")
    reference = HydroCoupling(structure, sea, [props], beam_section_type=types, beam_n_sub=3,
                              end_pressure=end_pressure, reuse_kinematics=0.0)
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "1")
    compiled = HydroCoupling(structure, sea, [props], beam_section_type=types, beam_n_sub=3,
                             end_pressure=end_pressure, reuse_kinematics=0.0)
    system = FESystem(structure, supports, Gravity(), extra=compiled)
    state = system.initial_state()
    rng = np.random.default_rng(2)
    state.velocity[:] = rng.normal(0.0, 0.7, state.velocity.shape)
    state.acceleration[:] = rng.normal(0.0, 0.7, state.acceleration.shape)
    rotation = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(0.4), -math.sin(0.4)],
                         [0.0, math.sin(0.4), math.cos(0.4)]])
    state.rotation[3:7] = rotation @ state.rotation[3:7]  # a twisted stretch
    state.beam = structure.beams.kinematics(state.position, state.rotation)
    _compare(reference, compiled, state, (1.0, 4.4, 9.0))


def test_the_compiled_call_reuses_wave_sums_point_by_point() -> None:
    """Within one time, a point keeps its wave sums while it has moved by at most the
    tolerance, and only the points that moved further are summed again: after one node
    moves sideways by ten tolerances, only points of its two elements are summed again;
    the loads of the nodes away from them equal a fresh evaluation to round-off, and the
    rest within the reuse's bound (a phase error of at most k_max times the tolerance,
    2π/1000 rad: measured 4e-9 of the largest load here, asserted at 1e-6); a new time sums
    all again."""
    n_el = 10
    structure = Structure.build(line_nodes([0.0, 0.0, -0.05], [30.0, 0.0, -0.05], n_el),
                                chain(n_el + 1),
                                BeamSection.from_stiffness(100.0, 1e8, 1e6, gj=1e5))
    sea = Sea.irregular(jonswap(2.0, 7.0), 40, seed=5, current=Current.uniform(0.3, 1.0))
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0), cd_y=1.0, cd_z=1.0)
    types = np.zeros(n_el, dtype=int)
    kept = HydroCoupling(structure, sea, [props], beam_section_type=types, beam_n_sub=2)
    fresh = HydroCoupling(structure, sea, [props], beam_section_type=types, beam_n_sub=2,
                          reuse_kinematics=0.0)
    plan = kept._plans["beam"]
    assert plan is not None
    tol = kept.sea.tolerance
    assert 0.0 < tol < 0.01
    state = FESystem(structure).initial_state()
    state.beam = structure.beams.kinematics(state.position, state.rotation)
    kept.evaluate(state, 3.0)
    first = plan.reuse.counts.copy()  # all summed: every surface point and wet point
    n_surface = plan.reuse.surface_valid.size
    assert first[0] == 0 and first[2] == 0
    assert first[1] == n_surface and np.all(plan.reuse.surface_valid)
    assert first[3] == np.sum(plan.reuse.kinematics_valid) > 0
    kept.evaluate(state, 3.0)  # nothing moved: everything kept, nothing summed
    again = plan.reuse.counts - first
    assert again.tolist() == [n_surface, 0, first[3], 0]
    first = plan.reuse.counts.copy()
    state.position[4, 1] += 10.0 * tol  # one node sideways: its elements' points move
    state.beam = structure.beams.kinematics(state.position, state.rotation)
    new, ref = kept.evaluate(state, 3.0), fresh.evaluate(state, 3.0)
    counts = plan.reuse.counts - first
    assert 0 < counts[1] < first[1] and 0 < counts[3] < first[3]  # only some summed again
    assert counts[0] > counts[1] and counts[2] > counts[3]  # most kept
    away = np.r_[0:3, 7:n_el + 1]  # nodes of no element at node 4
    _close(new.force.reshape(-1, 6)[away], ref.force.reshape(-1, 6)[away])
    scale = np.abs(ref.force).max()
    assert np.abs(new.force - ref.force).max() <= 1e-6 * scale
    before = plan.reuse.counts.copy()
    kept.evaluate(state, 3.1)  # a new time: everything summed again
    assert plan.reuse.counts[0] == before[0] and plan.reuse.counts[2] == before[2]


def test_compiled_chord_frames_equal_the_numpy_ones() -> None:
    """The bars' frames of the compiled path (:func:`~floatline.coupling._circle_kernels.
    vertical_frames`) against :func:`floatline.coupling.hydro._vertical_frames`, vertical
    elements (up and down) included."""
    from floatline.coupling._circle_kernels import vertical_frames
    from floatline.coupling.hydro import _vertical_frames

    rng = np.random.default_rng(7)
    position = rng.normal(size=(12, 3))
    position[10] = position[9] + [0.0, 0.0, 2.0]  # vertical, upward
    position[11] = position[10] - [0.0, 0.0, 3.0]  # vertical, downward
    conn = np.stack([np.arange(11), np.arange(1, 12)], axis=1)
    d = position[conn[:, 1]] - position[conn[:, 0]]
    ref = _vertical_frames(d / np.linalg.norm(d, axis=1)[:, None])
    out = np.empty((11, 3, 3))
    vertical_frames(d / np.linalg.norm(d, axis=1)[:, None], out)
    np.testing.assert_allclose(out, ref, rtol=0.0, atol=1e-14)


def test_a_sea_summed_by_numpy_takes_the_numpy_path() -> None:
    """A sea with ``engine="numpy"`` has no compiled sums: the hook of its circular line
    takes the numpy path and still runs."""
    n_el = 6
    structure = Structure.build(line_nodes([0.0, 0.0, -0.05], [20.0, 0.0, -0.05], n_el),
                                chain(n_el + 1),
                                BeamSection.from_stiffness(100.0, 1e8, 1e6, gj=1e5))
    sea = Sea.irregular(jonswap(2.0, 7.0), 12, seed=5, engine="numpy",
                        current=Current.uniform(0.3, 1.0))
    props = HydroProperties(Circle(0.5), ConstantAddedMass(1.0, 1.0), cd_y=1.0, cd_z=1.0)
    coupling = HydroCoupling(structure, sea, [props], beam_section_type=np.zeros(n_el, int))
    assert coupling._plans["beam"] is None
    state = FESystem(structure).initial_state()
    state.beam = structure.beams.kinematics(state.position, state.rotation)
    assert np.all(np.isfinite(coupling.evaluate(state, 1.0).force))


N_EL_STEEP = 2  # the 50° and the vertical element


def test_the_validity_check_reads_the_compiled_surface(monkeypatch) -> None:
    """The compiled call's surface slope at the sub-element centres equals the sea's exact
    slope (the numpy path's) to round-off, and the ±30° check warns for the same elements on
    both paths: the steep end of a pipe laid through the surface (pitched 50°) and its
    vertical last element; at another time than the evaluation's the check takes the
    state's frames and the sea's surface, with the same warnings."""
    import warnings

    from floatline.loads import ValidityMonitor, ValidityWarning
    from floatline.loads.strip import surface_slope

    n_el = 12
    nodes = line_nodes([0.0, 0.0, 1.5], [20.0, 3.0, -5.8], n_el)
    nodes[-2] = nodes[-3] + [1.0, 0.0, -1.2]  # pitched 50°
    nodes[-1] = nodes[-2] + [0.0, 0.0, -1.0]  # vertical
    structure = Structure.build(nodes, chain(n_el + 1),
                                BeamSection.from_stiffness(150.0, 1e8, 1e6, gj=1e5))
    sea = Sea.irregular(jonswap(2.0, 7.0), 30, seed=4, ramp_duration=6.0)
    props = HydroProperties(Circle(0.6), ConstantAddedMass(1.0, 0.8), cd_y=1.1, cd_z=0.9)
    types = np.zeros(n_el, dtype=int)
    warned = []
    for flag in ("0", "1"):
        monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", flag)
        coupling = HydroCoupling(structure, sea, [props], beam_section_type=types)
        state = FESystem(structure).initial_state()
        state.beam = structure.beams.kinematics(state.position, state.rotation)
        coupling.evaluate(state, 9.0)
        hydro = coupling.last["beam"]
        if flag == "1":
            assert hydro.surface_slope is not None
            centre, _ = coupling._sub_points(coupling.sets[0], state)
            _, gx, gy = surface_slope(coupling.sea, centre[:, 0], centre[:, 1], 9.0)
            ref = np.column_stack([gx, gy])
            assert np.abs(hydro.surface_slope - ref).max() <= TOL * np.abs(ref).max()
        else:
            assert hydro.surface_slope is None
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", ValidityWarning)
            warned.append(coupling.check_validity(state, 9.0, ValidityMonitor()))
            if flag == "1":  # not the evaluation's time: from the state and the sea
                coupling.evaluate(state, 8.0)
                warned.append(coupling.check_validity(state, 9.0, ValidityMonitor()))
    assert warned[0] and warned[0] == warned[1] == warned[2]
    assert N_EL_STEEP <= len(warned[0])


def test_the_phases_are_carried_along_midpoint_layouts_only() -> None:
    """The compiled call carries the wave phases from each element's start node to its
    sub-element centres at ξ = (i + ½)/n: a layout of another kind (centres elsewhere,
    sub-elements out of element order) is not given to it."""
    from floatline.coupling.compiled import _centres_at_midpoints

    element = np.array([0, 0, 1, 2, 2, 2])
    xi = np.array([0.25, 0.75, 0.5, 1 / 6, 0.5, 5 / 6])
    assert _centres_at_midpoints(element, xi, 3)
    assert not _centres_at_midpoints(element, np.array([0.2, 0.75, 0.5, 1 / 6, 0.5, 5 / 6]), 3)
    assert not _centres_at_midpoints(np.array([0, 1, 0, 2, 2, 2]), xi, 3)
    assert not _centres_at_midpoints(element, xi, 2)  # an element index beyond the set


def test_a_wet_buoyancy_centre_above_the_surface_feels_no_wave(monkeypatch) -> None:
    """A level pipe across a steep regular wave (H 1 m, T 2.5 s), a little before a crest
    where the surface slopes by 0.19 and curves down, immersed by a 1 mm sliver below the
    surface's tangent line: the slivers' buoyancy centres lie 0.1 m downslope, where the
    curved surface is below them. As Sea.kinematics, no wave field acts there: zero wave
    velocity at the sub-elements (both paths) and zero p_dyn at the element ends (the
    compiled call's reuse buffer), the points checked above the surface independently."""
    radius, sliver = 0.5, 1e-3
    sea = Sea.regular(1.0, 2.5)
    x0, t = -1.0, 0.0
    eta = float(sea.elevation(np.array([x0]), np.array([0.0]), t)[0])
    h = 1e-6
    slope = float((sea.elevation(np.array([x0 + h]), np.array([0.0]), t)
                   - sea.elevation(np.array([x0 - h]), np.array([0.0]), t))[0] / (2 * h))
    assert eta > 0.3 and abs(slope) > 0.15
    z = eta + math.sqrt(1.0 + slope * slope) * (radius - sliver)  # Z_rel = |t'| (R − 1 mm)
    nodes = np.array([[x0, -2.0, z], [x0, 0.0, z], [x0, 2.0, z]])
    structure = Structure.build(nodes, chain(3),
                                BeamSection.from_stiffness(100.0, 1e8, 1e6, gj=1e5))
    props = HydroProperties(Circle(2 * radius), ConstantAddedMass(1.0, 1.0), cd_y=1.0,
                            cd_z=1.0)
    types = np.zeros(2, dtype=int)
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "0")
    reference = HydroCoupling(structure, sea, [props], beam_section_type=types, beam_n_sub=2,
                              reuse_kinematics=0.0)
    monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", "1")
    compiled = HydroCoupling(structure, sea, [props], beam_section_type=types, beam_n_sub=2,
                             reuse_kinematics=0.0)
    state = FESystem(structure).initial_state()
    state.beam = structure.beams.kinematics(state.position, state.rotation)
    _compare(reference, compiled, state, (t,))
    for coupling in (reference, compiled):
        hydro = coupling.last["beam"]
        assert np.all(hydro.area > 0.0) and np.all(hydro.area < 1e-4)  # slivers, all wet
        assert np.all(hydro.wave_velocity == 0.0)
    compiled.evaluate(state, t + 0.5)  # a new time: the element-by-element path...
    compiled.evaluate(state, t)  # ...back at t, summed there again
    reuse = compiled._plans["beam"].reuse
    n_sub = 4
    ends = np.arange(n_sub, reuse.kinematics_valid.size)
    assert np.all(reuse.kinematics_valid[ends])  # wet element ends
    p = reuse.kinematics_points[ends]
    assert np.all(p[:, 2] > sea.elevation(p[:, 0], p[:, 1], t))  # above the surface
    assert np.all(reuse.kinematics_values[ends, 6] == 0.0)  # no dynamic pressure there
