"""The seabed friction's tangents, and the exact tangent near convergence in dynamics.

The regularised Coulomb law F_t = −μ F_n v_t / sqrt(|v_t|² + v_s²) has the exact derivative
−dF_t/dv_t = μ F_n (I/s − v vᵀ/s³), s = sqrt(|v|² + v_s²); the secant μ F_n / s I is what the
iterations start with. Checked here against central differences of the force, and, in a
time-domain run of a line dragged to and fro over the bed (nodes that slide, stop and turn),
that switching to the exact tangent near convergence gives the answer of a run converged
far tighter, in fewer iterations.
"""

from __future__ import annotations

import numpy as np
import pytest

from floatline.analysis import NewtonOptions, solve_dynamic
from floatline.fem import FESystem, FlatSeabed, Gravity, Structure, Supports
from floatline.fem.structure import chain, line_nodes
from floatline.fem.supports import HarmonicMotion

DEPTH, KN, MU, VS = 30.0, 2e4, 0.5, 0.01


def _force(seabed: FlatSeabed, v: np.ndarray) -> np.ndarray:
    pos = np.array([[0.0, 0.0, -DEPTH - 0.05]])
    return seabed.response(pos, np.array([[*v, 0.0]]), np.array([2.0])).force[0, :2]


def test_exact_friction_tangent_is_the_derivative_of_the_force() -> None:
    """−dF/dv by central differences (step 1e-7 m/s; measured error ~1e-11 of the entries),
    at a velocity of a few v_s, where along the sliding direction the exact tangent is
    v_s²/s² = 1/7.25 of the secant."""
    seabed = FlatSeabed(depth=DEPTH, normal_stiffness=KN, friction=MU, slip_velocity=VS)
    v = np.array([0.02, -0.015])
    pos = np.array([[0.0, 0.0, -DEPTH - 0.05]])
    exact = seabed.response(pos, np.array([[*v, 0.0]]), np.array([2.0]),
                            secant=False).damping[0, :2, :2]
    h = 1e-7
    fd = -np.column_stack([(_force(seabed, v + h * e) - _force(seabed, v - h * e)) / (2 * h)
                           for e in np.eye(2)])
    np.testing.assert_allclose(exact, fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())
    secant = seabed.response(pos, np.array([[*v, 0.0]]), np.array([2.0])).damping[0, :2, :2]
    f_n = KN * 2.0 * 0.05
    s = np.hypot(np.hypot(*v), VS)
    np.testing.assert_allclose(secant, MU * f_n / s * np.eye(2), rtol=1e-12)
    assert not np.allclose(secant, exact, rtol=0.1)  # the two differ here


def _dragged_line(options: NewtonOptions, slip_velocity: float = VS
                  ) -> tuple[np.ndarray, float, int]:
    """A 20 m chain of bars lying on the bed, its first node dragged ±1 m along the line
    and across it (period 6 s): the nodes slide, stop and turn. Returns the positions, the
    mean iterations per step and the exact tangent's reverts."""
    n_el, mass = 10, 20.0
    x = line_nodes([0.0, 0.0, -DEPTH], [20.0, 0.0, -DEPTH], n_el)
    st = Structure.build(x, bar_connectivity=chain(n_el + 1), bar_ea=1e7,
                         bar_mass_per_length=mass)
    motion = HarmonicMotion(amplitude=np.array([1.0, 1.0, 0, 0, 0, 0]),
                            omega=2 * np.pi / 6.0, phase=np.array([-np.pi / 2, 0, 0, 0, 0, 0]),
                            offset=np.array([0.0, -1.0, 0, 0, 0, 0]))
    sup = Supports(n_el + 1).prescribe(0, motion, dofs=["ux", "uy", "uz"]).fix(n_el, ["uz"])
    seabed = FlatSeabed(depth=DEPTH, normal_stiffness=KN, friction=MU,
                        slip_velocity=slip_velocity)
    sysm = FESystem(st, sup, gravity=Gravity(g=9.81), seabed=seabed)
    s0 = sysm.initial_state()
    s0.position[:, 2] -= mass * 9.81 / KN  # resting penetration under its own weight
    hist = solve_dynamic(sysm, t_end=9.0, dt=0.05, state=s0, options=options, output_every=20)
    assert not hist.events  # no halving
    return hist.position, float(np.mean(hist.iterations)), hist.friction_reverts


#: the reference: converged to 1e-12 with the secant alone (independent of the switch)
_TIGHT = NewtonOptions(force_tolerance=1e-12, displacement_tolerance=1e-13,
                       accept_contracting=False, max_iterations=400, exact_friction=False)


@pytest.mark.parametrize("modified", [False, True])
def test_exact_tangent_near_convergence_gives_the_tight_answer_in_fewer_iterations(
        modified: bool) -> None:
    """The tangent changes the iterations, not the solution: at the default tolerances both
    runs stay within a millimetre (a thousandth of the 1 m drag; measured 0.20 mm with the
    switch, 0.42 / 0.32 mm with the secant alone, full / modified Newton) of a run converged
    to 1e-12, and the switch takes at most 70 % of the secant's iterations (measured 5.7
    against 11.1 / 11.6 per step: quadratic, not linear, convergence at the end of a step).
    Modified Newton (the model files' default) must not carry the exact tangent into the
    next step's first iteration."""
    tight, _, _ = _dragged_line(_TIGHT)
    switched, its_switched, _ = _dragged_line(NewtonOptions(modified=modified))
    secant, its_secant, _ = _dragged_line(NewtonOptions(modified=modified,
                                                        exact_friction=False))
    assert np.max(np.abs(switched - tight)) < 1e-3
    assert np.max(np.abs(secant - tight)) < 1e-3
    assert its_switched < 0.7 * its_secant


def test_an_overshooting_exact_tangent_is_taken_back() -> None:
    """With a ten times sharper friction law (v_s = 1 mm/s) the exact tangent's correction
    sometimes raises the residual (measured: 17 times in 180 steps); the iterate is then
    evaluated again with the secant, and the run still converges without a halving to the
    tight run's answer within a millimetre (measured 0.005 mm). Without the return to the
    secant this run halves steps (tried); so does the secant alone at 25 iterations."""
    tight, _, _ = _dragged_line(_TIGHT, slip_velocity=1e-3)
    switched, _, reverts = _dragged_line(NewtonOptions(modified=True), slip_velocity=1e-3)
    assert reverts > 0
    assert np.max(np.abs(switched - tight)) < 1e-3


def test_no_contact_is_reported_and_adds_nothing() -> None:
    """Nodes above the bed: ``touching`` is False and force, stiffness and damping are zero
    (the system then adds no seabed matrices at all)."""
    seabed = FlatSeabed(depth=DEPTH, normal_stiffness=KN, friction=MU, slip_velocity=VS)
    pos = np.array([[0.0, 0.0, -DEPTH + 0.5], [1.0, 0.0, -1.0]])
    resp = seabed.response(pos, np.ones((2, 3)), np.ones(2))
    assert resp.touching is False
    for arr in (resp.force, resp.stiffness, resp.damping):
        assert not np.any(arr)
    assert seabed.response(pos - [0.0, 0.0, 0.6], np.ones((2, 3)), np.ones(2)).touching


@pytest.mark.parametrize("case", ["dynamic secant", "dynamic exact", "static", "no friction"])
def test_compiled_seabed_response_equals_the_numpy_one(case: str, monkeypatch) -> None:
    """The compiled loop over the nodes (FlatSeabed._compiled_response) against the numpy
    reference path of FlatSeabed.response: nodes above, on and in the bed, a per-node offset,
    sliding in every direction and at rest; the same to round-off."""
    import floatline.fem.seabed as seabed_module
    from floatline.fem.seabed import FlatSeabed

    rng = np.random.default_rng(11)
    n = 40
    position = rng.normal(size=(n, 3))
    position[:, 2] = -50.0 + rng.uniform(-0.2, 0.3, n)
    position[3, 2] = -50.0 + 0.05  # exactly touching with the offset below
    velocity = rng.normal(size=(n, 3))
    velocity[5] = 0.0  # at rest on the bed
    reference = position + rng.normal(scale=0.3, size=(n, 3))
    tributary = rng.uniform(1.0, 5.0, n)
    offset = np.full(n, 0.05)
    bed = FlatSeabed(50.0, 2e4, friction=0.0 if case == "no friction" else 0.6,
                     slip_velocity=0.02, offset=offset)
    kwargs = {"secant": case != "dynamic exact"}
    if case == "static":
        args = (position, None, tributary)
        kwargs["reference"] = reference
    else:
        args = (position, velocity, tributary)
    monkeypatch.setattr(seabed_module, "NUMBA_AVAILABLE", True)
    new = bed.response(*args, **kwargs)
    monkeypatch.setattr(seabed_module, "NUMBA_AVAILABLE", False)
    ref = bed.response(*args, **kwargs)
    assert new.touching == ref.touching
    for name in ("force", "stiffness", "damping"):
        a, b = getattr(new, name), getattr(ref, name)
        scale = max(float(np.abs(b).max()), 1e-300)
        assert np.abs(a - b).max() <= 1e-13 * scale, name
    assert np.abs(ref.force).max() > 0.0
