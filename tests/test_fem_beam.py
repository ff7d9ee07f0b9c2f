"""Co-rotated beam element: consistent tangent, rigid-body invariance, mass, shape functions."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from floatline.fem import (
    BeamElements,
    BeamSection,
    element_frames,
    exp_so3,
    frame_transformation,
    hermite,
    interpolation_matrix,
    local_to_global,
    log_so3,
    n_u,
    n_v,
    n_w,
    section_forces,
)
from floatline.fem.rotations import inverse_tangent_operator, moment_correction, tangent_operator


def _element(timoshenko: bool = False) -> BeamElements:
    nodes = np.array([[0.0, 0.0, 0.0], [1.0, 0.2, 0.1]])
    conn = np.array([[0, 1]])
    sec = BeamSection.from_stiffness(
        2.0,
        100.0,
        2.0,
        3.0,
        1.5,
        shear_y=40.0 if timoshenko else None,
        shear_z=50.0 if timoshenko else None,
    )
    return BeamElements(conn, nodes, sec, element_frames(nodes, conn))


def _finite_difference_tangent(b, pos, rot, eps=1e-6):
    """Central differences of the internal force w.r.t. translations and spatial spins."""
    k = np.zeros((12, 12))
    for j in range(12):
        out = []
        for sgn in (1.0, -1.0):
            p, r = pos.copy(), rot.copy()
            node, c = divmod(j, 6)
            if c < 3:
                p[node, c] += sgn * eps
            else:
                dw = np.zeros(3)
                dw[c - 3] = sgn * eps
                r[node] = exp_so3(dw[None])[0] @ r[node]
            out.append(b.internal_force(p, r, tangent=False)[1][0])
        k[:, j] = (out[0] - out[1]) / (2 * eps)
    return k


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), scale=st.floats(0.01, 0.6), timo=st.booleans())
def test_tangent_equals_finite_differences(seed, scale, timo):
    """The analytic tangent is the derivative of the internal force (large local rotations).

    Tolerance 1e-6 relative: central differences with eps = 1e-6 have truncation error
    ~eps^2 and round-off ~1e-16/eps ~ 1e-10 relative to the force.
    """
    b = _element(timo)
    rng = np.random.default_rng(seed)
    pos = b_nodes = np.array([[0.0, 0.0, 0.0], [1.0, 0.2, 0.1]])
    pos = b_nodes + rng.normal(size=(2, 3)) * scale * 0.3
    rot = exp_so3(rng.normal(size=(2, 3)) * scale)
    _, _, k = b.internal_force(pos, rot)
    kfd = _finite_difference_tangent(b, pos, rot)
    assert np.abs(k[0] - kfd).max() <= 1e-6 * max(np.abs(kfd).max(), 1.0)


def test_rigid_body_motion_gives_no_force():
    """A finite rigid rotation and translation of the element leaves it stress free."""
    b = _element()
    r = exp_so3(np.array([[0.7, -1.9, 0.4]]))[0]
    x0 = np.array([[0.0, 0.0, 0.0], [1.0, 0.2, 0.1]])
    pos = x0 @ r.T + np.array([3.0, -2.0, 5.0])
    rot = np.stack([r, r])
    kin, f, _ = b.internal_force(pos, rot)
    assert np.abs(f).max() < 1e-11  # round-off of O(1) stiffness times O(1) coordinates
    # the frame turns with the body: T = T0 R^T
    t0 = element_frames(x0, np.array([[0, 1]]))[0]
    assert np.allclose(kin.frame[0], t0 @ r.T, atol=1e-12)


def test_small_deformation_matches_linear_beam_stiffness():
    """Near the initial state the tangent is the classical 12x12 Euler-Bernoulli matrix."""
    l, ea, ei_y, ei_z, gj = 2.0, 300.0, 5.0, 7.0, 3.0
    nodes = np.array([[0.0, 0.0, 0.0], [l, 0.0, 0.0]])
    sec = BeamSection.from_stiffness(1.0, ea, ei_y, ei_z, gj)
    conn = np.array([[0, 1]])
    b = BeamElements(conn, nodes, sec, element_frames(nodes, conn))
    _, _, k = b.internal_force(nodes, np.stack([np.eye(3)] * 2))
    # textbook (Przemieniecki) stiffness entries, written independently
    assert k[0, 0, 0] == pytest.approx(ea / l)
    assert k[0, 3, 3] == pytest.approx(gj / l)
    assert k[0, 1, 1] == pytest.approx(12 * ei_z / l**3)
    assert k[0, 1, 5] == pytest.approx(6 * ei_z / l**2)
    assert k[0, 2, 2] == pytest.approx(12 * ei_y / l**3)
    assert k[0, 2, 4] == pytest.approx(-6 * ei_y / l**2)
    assert k[0, 4, 4] == pytest.approx(4 * ei_y / l)
    assert k[0, 4, 10] == pytest.approx(2 * ei_y / l)
    assert k[0, 5, 11] == pytest.approx(2 * ei_z / l)


def test_consistent_mass_is_the_textbook_matrix():
    """Translational consistent mass: m l/420 [156, 22l, 54, -13l; ...]; total mass m l."""
    l, m = 3.0, 2.5
    nodes = np.array([[0.0, 0.0, 0.0], [l, 0.0, 0.0]])
    conn = np.array([[0, 1]])
    b = BeamElements(
        conn, nodes, BeamSection.from_stiffness(m, 1.0, 1.0), element_frames(nodes, conn)
    )
    mm = b.local_mass()[0]
    c = m * l / 420.0
    assert mm[1, 1] == pytest.approx(156 * c)
    assert mm[1, 5] == pytest.approx(22 * l * c)
    assert mm[1, 7] == pytest.approx(54 * c)
    assert mm[1, 11] == pytest.approx(-13 * l * c)
    assert mm[2, 4] == pytest.approx(-22 * l * c)  # w' = -thy flips the sign
    assert mm[0, 0] == pytest.approx(m * l / 3)
    # rigid translation along any local axis carries the total mass
    for axis in range(3):
        d = np.zeros(12)
        d[axis] = d[6 + axis] = 1.0
        assert d @ mm @ d == pytest.approx(m * l)
    lump = b.local_mass(lumped=True)[0]
    assert np.trace(lump[:3, :3]) + np.trace(lump[6:9, 6:9]) == pytest.approx(3 * m * l)


def test_shape_functions_conventions():
    """Partition of unity, end values, and w' = -thy, v' = +thz (right-handed frame)."""
    xi = np.linspace(0, 1, 11)
    l = 2.0
    assert np.allclose(n_u(xi).sum(-1), 1.0)
    hv = n_v(xi, l)
    assert np.allclose(hv[:, 0] + hv[:, 2], 1.0)
    # a small rigid rotation phi about i3 gives v = phi x; about i2 gives w = -phi x
    phi = 1e-3
    x = xi * l
    assert np.allclose(n_v(xi, l) @ np.array([0.0, phi, phi * l, phi]), phi * x)
    assert np.allclose(n_w(xi, l) @ np.array([0.0, phi, -phi * l, phi]), -phi * x)
    n = interpolation_matrix(xi, l)
    assert n.shape == (11, 3, 12)
    with pytest.raises(ValueError, match="xi"):
        hermite(1.5, l)


def test_local_to_global_matches_transformation_matrix():
    rng = np.random.default_rng(2)
    t = exp_so3(rng.normal(size=(4, 3)))
    a = rng.normal(size=(4, 12, 12))
    a[:, 3:6, :] = 0.0  # all-zero 3x3 blocks (the compiled rotation skips them)
    a[:, 6:9, 9:12] = 0.0
    lam = frame_transformation(t)
    assert np.allclose(local_to_global(a, t), lam.transpose(0, 2, 1) @ a @ lam)
    stacked = np.stack([a, 2.0 * a])  # several matrices per element take its frame
    assert np.allclose(local_to_global(stacked, t)[1], 2.0 * (lam.transpose(0, 2, 1) @ a @ lam))


def test_rotation_maps_and_operators():
    """exp/log round trip, and T_s^-1, d(T_s^-T m)/dtheta against finite differences."""
    rng = np.random.default_rng(5)
    th = rng.normal(size=(50, 3))
    th *= (np.pi * 0.999 * rng.random(50) / np.linalg.norm(th, axis=1))[:, None]
    assert np.allclose(log_so3(exp_so3(th)), th, atol=1e-10)
    t = rng.normal(size=3) * 0.8
    d = rng.normal(size=3)
    e = 1e-6
    r0, r1 = exp_so3(t[None])[0], exp_so3((t + e * d)[None])[0]
    w = (r1 - r0) / e @ r0.T
    spin = np.array([w[2, 1], w[0, 2], w[1, 0]])
    assert np.allclose(inverse_tangent_operator(t[None])[0] @ spin, d, atol=1e-5)
    assert np.allclose(tangent_operator(t[None])[0] @ d, spin, atol=1e-5)
    assert np.allclose(
        tangent_operator(t[None])[0] @ inverse_tangent_operator(t[None])[0], np.eye(3)
    )
    m = rng.normal(size=3)

    def f(x):
        return inverse_tangent_operator(x[None])[0].T @ m

    jac = np.array(
        [(f(t + e * np.eye(3)[k]) - f(t - e * np.eye(3)[k])) / (2 * e) for k in range(3)]
    ).T
    assert np.allclose(moment_correction(t[None], m[None])[0], jac, atol=1e-8)


def test_section_forces_of_pure_bending():
    """Equal and opposite end rotations about i3: constant moment EI kappa, no shear."""
    l, ei = 2.0, 5.0
    nodes = np.array([[0.0, 0.0, 0.0], [l, 0.0, 0.0]])
    conn = np.array([[0, 1]])
    b = BeamElements(
        conn, nodes, BeamSection.from_stiffness(1.0, 1e3, ei, ei, ei), element_frames(nodes, conn)
    )
    kappa = 1e-3
    rot = exp_so3(np.array([[0, 0, -kappa * l / 2], [0, 0, kappa * l / 2]]))
    kin = b.kinematics(nodes, rot)
    sf = section_forces(b, kin)
    assert np.allclose(sf.moment_z, ei * kappa, rtol=1e-6)
    assert np.allclose(sf.curvature_z, kappa, rtol=1e-6)
    assert abs(sf.shear_y[0]) < 1e-9


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="ea"):
        BeamSection.from_stiffness(1.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="wall_thickness"):
        BeamSection.pipe(0.5, 0.3, 7850.0, 2.1e11)
    nodes = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]])
    with pytest.raises(ValueError, match="zero length"):
        BeamElements(
            np.array([[0, 1]]), nodes, BeamSection.from_stiffness(1, 1, 1), np.eye(3)[None]
        )


def test_pipe_section_properties():
    """Pipe formulas: A, I, J = 2I, mass with contents."""
    d, t, rho, e = 0.5, 0.02, 7850.0, 2.1e11
    s = BeamSection.pipe(d, t, rho, e, poisson_ratio=0.3, content_density=1025.0)
    di = d - 2 * t
    area = np.pi / 4 * (d**2 - di**2)
    inertia = np.pi / 64 * (d**4 - di**4)
    assert s.ea[0] == pytest.approx(e * area)
    assert s.eiy[0] == pytest.approx(e * inertia)
    assert s.gj[0] == pytest.approx(e / 2.6 * 2 * inertia)
    assert s.mass_per_length[0] == pytest.approx(rho * area + 1025.0 * np.pi * di**2 / 4)


@pytest.mark.parametrize("compiled", [True, False])
@pytest.mark.parametrize("d", [6, 12])
def test_local_to_global_of_stacked_bar_and_beam_matrices(d: int, compiled: bool,
                                                         monkeypatch) -> None:
    """(k, n, d, d) stacks for bars (d = 6) and beams (d = 12), compiled and numpy paths, a
    non-contiguous input, against L^T A L with L written out block by block."""
    from floatline.fem import shape_functions

    if compiled and not shape_functions.NUMBA_AVAILABLE:
        pytest.skip("numba not installed")
    monkeypatch.setattr(shape_functions, "NUMBA_AVAILABLE", compiled)
    rng = np.random.default_rng(5)
    n = 7
    t = np.linalg.qr(rng.standard_normal((n, 3, 3)))[0]
    a = rng.standard_normal((3, n, d, d))
    lam = np.zeros((n, d, d))
    for b in range(d // 3):
        lam[:, 3 * b : 3 * b + 3, 3 * b : 3 * b + 3] = t
    expected = lam.transpose(0, 2, 1)[None] @ a @ lam[None]
    np.testing.assert_allclose(local_to_global(a, t), expected, rtol=0, atol=1e-13)
    strided = np.swapaxes(np.swapaxes(a, -1, -2).copy(), -1, -2)  # same values, F-ordered
    np.testing.assert_allclose(local_to_global(strided, t), expected, rtol=0, atol=1e-13)
    with pytest.raises(ValueError, match="multiple of 3"):
        local_to_global(np.zeros((n, 4, 4)), t)


def test_compiled_kinematics_equal_the_numpy_reference() -> None:
    """The co-rotated frames, lengths and local rotations of a bent, twisted and stretched
    line: the compiled kernel (used by ``kinematics`` with numba) against the numpy path,
    to round-off (1e-12 of unit-sized quantities)."""
    from floatline.fem.beam import NUMBA_AVAILABLE

    if not NUMBA_AVAILABLE:
        pytest.skip("numba not installed")
    rng = np.random.default_rng(3)
    n_el = 9
    nodes = np.column_stack([np.linspace(0.0, 9.0, n_el + 1), np.zeros(n_el + 1),
                             np.zeros(n_el + 1)])
    conn = np.column_stack([np.arange(n_el), np.arange(1, n_el + 1)])
    b = BeamElements(conn, nodes, BeamSection.from_stiffness(1.0, 1e3, 5.0, 5.0, 5.0),
                     element_frames(nodes, conn))
    pos = nodes + 0.05 * rng.standard_normal(nodes.shape)
    rot = exp_so3(0.2 * rng.standard_normal((n_el + 1, 3)))
    compiled = b.kinematics(pos, rot)
    reference = b._kinematics(pos, rot)[0]
    for name in ("frame", "length", "extension", "local_rotation"):
        np.testing.assert_allclose(getattr(compiled, name), getattr(reference, name),
                                   rtol=0, atol=1e-12, err_msg=name)


@pytest.mark.parametrize("size", [0.0, 1e-6, 3e-5, 0.3, 2.5])
def test_exp_and_tangent_of_one_vector_equal_the_batched_functions(size: float) -> None:
    """The scalar pair used for prescribed nodes against exp_so3 and tangent_operator, on
    both sides of the series threshold (1e-4 rad), to round-off."""
    from floatline.fem.rotations import exp_and_tangent

    direction = np.array([0.3, -0.5, 0.81])
    theta = size * direction / np.linalg.norm(direction)
    r, ts = exp_and_tangent(theta)
    np.testing.assert_allclose(r, exp_so3(theta[None])[0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(ts, tangent_operator(theta[None])[0], rtol=0, atol=1e-15)


def test_cross3_equals_numpy_cross() -> None:
    from floatline.fem.rotations import cross3

    rng = np.random.default_rng(11)
    for _ in range(5):
        a, b = rng.standard_normal(3), rng.standard_normal(3)
        np.testing.assert_allclose(cross3(a, b), np.cross(a, b), rtol=0, atol=1e-15)


@pytest.mark.parametrize("angle", [1e-6, 1e-3, 0.03, 0.0999, 0.1001, 0.7])
def test_compiled_rotation_functions_on_both_sides_of_their_series(angle: float) -> None:
    """The beam kernel's logarithm, T_s^{-1} and moment correction take Taylor series below
    0.1 rad and libm above: log(exp θ) = θ; T_s^{-1} against the closed form with tan of
    ``inverse_tangent_operator`` (its two-term series below 1e-4 rad, exact there to 1e-27);
    the moment correction against a central difference of T_s^{-T}(θ) m (step 1e-6:
    truncation and round-off both near 1e-10 of the entries' size) and the closed form of
    ``moment_correction``. The tolerances are round-off of unit-sized entries."""
    from floatline.fem.beam import NUMBA_AVAILABLE

    if not NUMBA_AVAILABLE:
        pytest.skip("numba not installed")
    from floatline.fem._beam_kernel import _log3, _moment_correction, _tinv

    rng = np.random.default_rng(int(angle * 1e7))
    axis = rng.standard_normal(3)
    theta = angle * axis / np.linalg.norm(axis)
    out = np.empty(3)
    _log3(exp_so3(theta), out)
    np.testing.assert_allclose(out, theta, rtol=0, atol=2e-15 * max(angle, 1.0))
    t_inv = np.empty((3, 3))
    _tinv(theta, t_inv)
    np.testing.assert_allclose(t_inv, inverse_tangent_operator(theta), rtol=0, atol=1e-15)
    m = rng.standard_normal(3)
    mc = np.empty((3, 3))
    _moment_correction(theta, m, mc)
    h = 1e-6
    fd = np.empty((3, 3))
    for j in range(3):
        step = np.zeros(3)
        step[j] = h
        fd[:, j] = (inverse_tangent_operator(theta + step).T @ m
                    - inverse_tangent_operator(theta - step).T @ m) / (2.0 * h)
    np.testing.assert_allclose(mc, fd, rtol=0, atol=1e-9)
    np.testing.assert_allclose(mc, moment_correction(theta, m), rtol=0, atol=1e-14)
    if 0.01 <= angle < 0.1 and np.finfo(np.longdouble).eps < 1e-18:
        # the series against the closed form in extended precision, whose cancellation
        # (about a^-4 ulp of μ) is then below 1e-15: tight enough to see each series term
        # (the closed form in double, above 0.1 rad, carries about 3e-15 here)
        t = theta.astype(np.longdouble)
        mm = m.astype(np.longdouble)
        a2 = t @ t
        a = np.sqrt(a2)
        sh, ch = np.sin(a / 2), np.cos(a / 2)
        eta = (sh - a / 2 * ch) / (a2 * sh)
        mu = (a * (a + np.sin(a)) - 8 * sh * sh) / (4 * a2 * a2 * sh * sh)
        tm = t @ mm
        ssm = t * tm - a2 * mm
        ref = eta * (np.outer(t, mm) - 2 * np.outer(mm, t)) + mu * np.outer(ssm, t)
        ref += eta * tm * np.eye(3, dtype=np.longdouble)
        ref[0, 1] += mm[2] / 2
        ref[0, 2] -= mm[1] / 2
        ref[1, 0] -= mm[2] / 2
        ref[1, 2] += mm[0] / 2
        ref[2, 0] += mm[1] / 2
        ref[2, 1] -= mm[0] / 2
        np.testing.assert_allclose(mc, ref.astype(float), rtol=0, atol=4e-16)
