"""Supports, springs, loads, seabed and the extra-terms hook in static equilibrium."""

import numpy as np
import pytest

from floatline.analysis import solve_static
from floatline.fem import (
    BeamSection,
    Contribution,
    ElementMatrices,
    FESystem,
    FlatSeabed,
    Gravity,
    HarmonicMotion,
    NodalLoads,
    Structure,
    Supports,
    chain,
    line_nodes,
)


def test_cantilever_under_self_weight():
    """Tip deflection q L^4 / (8 EI) with the consistent gravity load (small load: 1e-6).

    Hermite elements with consistent nodal loads are exact at the nodes for a uniform
    load; the load is small enough that geometric nonlinearity is ~1e-7.
    """
    length, ei, m, g = 4.0, 1e6, 2.0, 9.81
    x = line_nodes([0, 0, 0], [length, 0, 0], 4)
    st = Structure.build(x, chain(5), BeamSection.from_stiffness(m, 1e8, ei, ei, ei))
    res = solve_static(FESystem(st, Supports(5).fix(0), gravity=Gravity(g=g)), n_steps=1)
    q = m * g
    assert res.state.position[-1, 2] == pytest.approx(-q * length**4 / (8 * ei), rel=1e-6)


def test_springs_to_ground():
    """A node held only by springs moves F/k along each loaded DOF (linear springs)."""
    x = line_nodes([0, 0, 0], [1.0, 0, 0], 1)
    st = Structure.build(x, chain(2), BeamSection.from_stiffness(1.0, 1e9, 1e9, 1e9, 1e9))
    k = np.array([1e3, 2e3, 4e3, 5e2, 6e2, 7e2])
    sup = Supports(2).fix(0).spring(1, k)
    f = np.array([1.0, -2.0, 3.0, 0.1, 0.2, -0.3]) * 1e-3
    res = solve_static(FESystem(st, sup, loads=[NodalLoads(np.array([1]), f[None])]), n_steps=1)
    d = res.state.displacement(st)[1]
    # the very stiff beam adds its own stiffness on top of the springs: compare the
    # displacement of a spring-only system: a free node with springs (no beam)
    st2 = Structure.build(
        np.array([[0.0, 0, 0], [1.0, 0, 0]]),
        chain(2),
        BeamSection.from_stiffness(1.0, 1e-6, 1e-6, 1e-6, 1e-6),
    )
    sup2 = Supports(2).fix(0).spring(1, k)
    res2 = solve_static(FESystem(st2, sup2, loads=[NodalLoads(np.array([1]), f[None])]), n_steps=1)
    d2 = res2.state.displacement(st2)[1]
    assert d2 == pytest.approx(f / k, rel=1e-5)  # the weak beam takes ~1e-6 of the load
    assert np.all(np.abs(d) < np.abs(f / k))


def test_line_resting_on_the_seabed():
    """Each node sinks w / k_n into the seabed, where the contact force carries the weight."""
    depth, mass, g, kn = 30.0, 50.0, 9.81, 1e5
    x = line_nodes([0, 0, -depth], [20.0, 0, -depth], 10)
    st = Structure.build(x, bar_connectivity=chain(11), bar_ea=1e8, bar_mass_per_length=mass)
    sup = Supports(11).fix(0, ["ux", "uy"]).fix(5, ["uy"])
    for i in range(11):
        sup = sup.fix(i, ["uy"])
    sysm = FESystem(
        st, sup, gravity=Gravity(g=g), seabed=FlatSeabed(depth=depth, normal_stiffness=kn)
    )
    res = solve_static(sysm, n_steps=1)
    assert res.state.position[:, 2] == pytest.approx(-depth - mass * g / kn, rel=1e-9)
    assert (
        FlatSeabed(depth=1.0, normal_stiffness=1.0)
        .response(np.zeros((1, 3)), None, np.ones(1))
        .force[0, 2]
        == 0.0
    )


class BuoyancySpring:
    """A vertical spring force k l_i (z0 - z) per node (k per length, l_i the node's
    tributary length), with its load-correction stiffness."""

    def __init__(self, k: float, z0: float, tributary) -> None:
        self.k, self.z0, self.trib = k, z0, tributary
        self.n = tributary.size

    def evaluate(self, state, t, load_factor=1.0):
        f = np.zeros(6 * self.n)
        kl = load_factor * self.k * self.trib
        f[2::6] = kl * (self.z0 - state.position[:, 2])
        kk = np.zeros((self.n, 6, 6))
        kk[:, 2, 2] = kl
        return Contribution(force=f, stiffness=ElementMatrices(node=kk))


def test_hook_with_load_correction_stiffness_finds_the_floating_equilibrium():
    """A heavy free line on buoyancy springs sinks uniformly to z0 - m g / k (rigidly).

    Nodal weights and nodal springs both scale with the tributary length, so the exact
    discrete answer is a uniform sinkage; with the hook's stiffness Newton needs one or
    two corrections per step.
    """
    mass, g, k = 10.0, 9.81, 5e3
    n = 8
    x = line_nodes([0, 0, 0], [8.0, 0, 0], n)
    st = Structure.build(x, chain(n + 1), BeamSection.from_stiffness(mass, 1e7, 1e5, 1e5, 1e5))
    sup = Supports(n + 1).fix(0, ["ux", "uy", "rz", "rx"]).fix(n, ["uy"])
    hook = BuoyancySpring(k, 0.5, st.tributary_length())
    sysm = FESystem(st, sup, gravity=Gravity(g=g, consistent_moments=False), extra=hook)
    res = solve_static(sysm, n_steps=2)
    assert res.state.position[:, 2] == pytest.approx(np.full(n + 1, 0.5 - mass * g / k), rel=1e-9)
    assert max(res.iterations) <= 3


def test_supports_input_checks():
    sup = Supports(3)
    with pytest.raises(ValueError, match="dof"):
        sup.fix(0, ["uq"])
    with pytest.raises(ValueError, match="node"):
        sup.fix(5)
    with pytest.raises(ValueError, match="rotation"):
        sup.prescribe(0, HarmonicMotion(np.zeros(6), 1.0), dofs=["ux", "rx"])
    with pytest.raises(ValueError, match="motion"):
        sup.prescribe(0, object())  # type: ignore[arg-type]
    m = HarmonicMotion(amplitude=[1, 0, 0, 0, 0, 0], omega=2.0, phase=[0.3, 0, 0, 0, 0, 0])
    t, e = 0.7, 1e-6
    assert m.velocity(t)[0] == pytest.approx(
        (m.displacement(t + e)[0] - m.displacement(t - e)[0]) / (2 * e)
    )
    assert m.acceleration(t)[0] == pytest.approx(
        (m.velocity(t + e)[0] - m.velocity(t - e)[0]) / (2 * e)
    )


def test_prescribed_rotation_turns_a_free_cantilever_rigidly():
    """A beam hanging from a node whose rotation is prescribed turns with it, stress free."""
    x = line_nodes([0, 0, 0], [3.0, 0, 0], 3)
    st = Structure.build(x, chain(4), BeamSection.from_stiffness(1.0, 1e4, 10.0, 10.0, 10.0))
    rz = 0.6
    sup = Supports(4).prescribe(0, HarmonicMotion(np.zeros(6), 0.0, offset=[0, 0, 0, 0, 0, rz]))
    res = solve_static(FESystem(st, sup), n_steps=3)
    tip = res.state.position[-1]
    assert tip == pytest.approx([3 * np.cos(rz), 3 * np.sin(rz), 0.0], abs=1e-9)


def test_several_hooks_add_up():
    """Two buoyancy hooks of stiffness k/2 each float the line like one of stiffness k."""
    mass, g, k = 10.0, 9.81, 5e3
    n = 4
    x = line_nodes([0, 0, 0], [4.0, 0, 0], n)
    st = Structure.build(x, chain(n + 1), BeamSection.from_stiffness(mass, 1e7, 1e5, 1e5, 1e5))
    sup = Supports(n + 1).fix(0, ["ux", "uy", "rz", "rx"]).fix(n, ["uy"])
    trib = st.tributary_length()
    hooks = [BuoyancySpring(k / 2, 0.5, trib), BuoyancySpring(k / 2, 0.5, trib)]
    gravity = Gravity(g=g, consistent_moments=False)
    res = solve_static(FESystem(st, sup, gravity=gravity, extra=hooks), n_steps=2)
    assert res.state.position[:, 2] == pytest.approx(np.full(n + 1, 0.5 - mass * g / k), rel=1e-9)
    with pytest.raises(ValueError, match="evaluate"):
        FESystem(st, sup, extra=[object()])  # type: ignore[list-item]


def test_assembled_tangent_is_the_derivative_of_the_residual():
    """System level: K (beams, bars, springs, seabed, consistent gravity moments) equals
    -d(f_ext - f_int)/du by central differences (translations and spatial rotations).

    1e-6 relative: central differences with eps = 1e-6 on O(1) coordinates.
    """
    from floatline.fem import exp_so3

    x = line_nodes([0, 0, -9.9], [4.0, 1.0, -10.0], 4)
    st = Structure.build(
        x,
        chain(5),
        BeamSection.from_stiffness(30.0, 1e4, 50.0, 80.0, 40.0),
        bar_connectivity=[[4, 2]],
        bar_ea=300.0,
        bar_mass_per_length=2.0,
    )
    sup = Supports(5).fix(0).spring(3, [10.0, 20.0, 30.0, 1.0, 2.0, 3.0])
    sysm = FESystem(st, sup, gravity=Gravity(), seabed=FlatSeabed(10.0, 500.0))
    rng = np.random.default_rng(7)
    s = sysm.initial_state()
    s.position += rng.normal(size=s.position.shape) * 0.05
    s.rotation = exp_so3(rng.normal(size=(5, 3)) * 0.3)
    ev = sysm.evaluate(s.copy(), 0.0)
    k = sysm.assembler.to_csc(ev.stiffness).toarray()
    eps = 1e-6
    free = np.flatnonzero(sysm.free)
    kfd = np.zeros((sysm.n_dof, free.size))
    for col, j in enumerate(free):
        res = []
        for sgn in (1.0, -1.0):
            t = s.copy()
            du = np.zeros(sysm.n_dof)
            du[j] = sgn * eps
            sysm.apply_increment(t, du)
            res.append(sysm.evaluate(t, 0.0, matrices=False).residual)
        kfd[:, col] = -(res[0] - res[1]) / (2 * eps)
    kf = k[np.ix_(free, free)]
    assert np.abs(kf - kfd[free]).max() <= 1e-6 * np.abs(kfd).max()


def test_seabed_offset_per_node_lifts_each_contact_point() -> None:
    """Nodes with an offset touch the seabed that much higher: the force is k_n l (p + r)."""
    bed = FlatSeabed(depth=10.0, normal_stiffness=1e4, offset=np.array([0.0, 0.3, 0.5]))
    pos = np.array([[0.0, 0, -10.1], [1.0, 0, -10.1], [2.0, 0, -9.4]])
    resp = bed.response(pos, None, np.array([1.0, 2.0, 1.0]))
    np.testing.assert_allclose(resp.force[:, 2], [1e4 * 0.1, 1e4 * 2.0 * 0.4, 0.0])
    with pytest.raises(ValueError, match="offset .*expected one height >= 0"):
        FlatSeabed(depth=10.0, normal_stiffness=1e4, offset=np.array([0.1, -0.2]))
    with pytest.raises(ValueError, match="3 values for 2 nodes"):
        bed.response(pos[:2], None, np.ones(2))


def test_compiled_springs_equal_the_numpy_ones(monkeypatch):
    """The compiled springs to ground (translational and rotational, θ = log R and its
    tangent k T_s^{-1}(θ)) against the numpy path, at a displaced and turned state: to
    round-off (1e-12 of the largest entry)."""
    import floatline.fem.system as system_module
    from floatline.fem import exp_so3

    x = line_nodes([0, 0, 0], [4.0, 1.0, 0.5], 4)
    st = Structure.build(x, chain(5), BeamSection.from_stiffness(30.0, 1e4, 50.0, 80.0, 40.0))
    sup = (Supports(5).spring(0, [10.0, 20.0, 30.0, 1.0, 2.0, 3.0])
           .spring(3, [5.0, 0.0, 7.0, 0.0, 0.0, 4.0]).spring(4, [1.0, 2.0, 3.0, 0, 0, 0]))
    sysm = FESystem(st, sup)
    rng = np.random.default_rng(11)
    s = sysm.initial_state()
    s.position += rng.normal(size=s.position.shape) * 0.1
    s.rotation = exp_so3(rng.normal(size=(5, 3)) * 0.7)
    out = {}
    for compiled in (True, False):
        monkeypatch.setattr(system_module, "NUMBA_AVAILABLE", compiled)
        ev = sysm.evaluate(s.copy(), 0.0)
        nodes = [m for name, m in ev.stiffness if name == "node"]
        out[compiled] = (ev.f_int, np.asarray(nodes[0]))
    for a, b in zip(out[True], out[False], strict=True):
        assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()
    assert np.any(out[True][1][0, 3:, 3:] != np.diag(np.diag(out[True][1][0, 3:, 3:])))
