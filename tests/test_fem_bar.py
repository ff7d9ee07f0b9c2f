"""Bar (cable) element: tangent, slack behaviour, and the elastic catenary (Irvine)."""

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from floatline.analysis import solve_static
from floatline.fem import BarElements, FESystem, Gravity, Structure, Supports, chain


def test_bar_tangent_equals_finite_differences():
    """Analytic tangent vs central differences (1e-6 relative: eps = 1e-6, O(eps^2) error)."""
    bars = BarElements(np.array([[0, 1]]), ea=1e4, mass_per_length=1.0, unstretched_length=1.0)
    pos = np.array([[0.0, 0.0, 0.0], [0.9, 0.4, -0.3]])
    _, _, k = bars.internal_force(pos)
    kfd = np.zeros((6, 6))
    for j in range(6):
        p1, p2 = pos.copy(), pos.copy()
        p1[j // 3, j % 3] += 1e-6
        p2[j // 3, j % 3] -= 1e-6
        kfd[:, j] = (
            bars.internal_force(p1, False)[1][0] - bars.internal_force(p2, False)[1][0]
        ) / 2e-6
    assert np.abs(k[0] - kfd).max() <= 1e-6 * np.abs(kfd).max()


def test_slack_bar_carries_no_compression():
    bars = BarElements(np.array([[0, 1]]), 1e4, 1.0, 2.0, no_compression=True)
    kin, f, k = bars.internal_force(np.array([[0.0, 0, 0], [1.5, 0, 0]]))
    assert kin.slack[0] and kin.tension[0] == 0.0 and np.all(f == 0.0)
    assert k[0, 0, 0] == pytest.approx(1e-6 * 1e4 / 2.0)  # the residual slack stiffness
    stiff = BarElements(np.array([[0, 1]]), 1e4, 1.0, 2.0)
    assert stiff.internal_force(np.array([[0.0, 0, 0], [1.5, 0, 0]]))[0].tension[
        0
    ] == pytest.approx(-2500.0)


def _elastic_catenary(s, h, v0, w, ea):
    """Irvine's elastic catenary: position at unstretched arc length s [m] from end A.

    H is the horizontal tension, v0 the vertical tension component at A (along s),
    w the weight per unstretched length, EA the axial stiffness.
    """
    v = v0 + w * s
    x = h * s / ea + (h / w) * (np.arcsinh(v / h) - np.arcsinh(v0 / h))
    z = (w * s**2 / 2 + v0 * s) / ea + (np.sqrt(h**2 + v**2) - np.sqrt(h**2 + v0**2)) / w
    return x, z


def test_elastic_catenary_shape_and_end_forces():
    """50 bars hanging between two anchors vs the closed-form elastic catenary.

    Lumping the weight at the nodes makes the chain differ from the continuous cable by
    O(1/n^2); with n = 50 this is ~1e-4, so 0.5 % on the shape (relative to the span)
    and on the end forces is a comfortable check of the physics, not of round-off.
    """
    l0, mass, g, ea, n = 100.0, 10.0, 9.81, 1e5, 50
    span = np.array([80.0, 30.0])
    w = mass * g
    h, v0 = fsolve(
        lambda p: np.array(_elastic_catenary(l0, *p, w, ea)) - span, [100.0, -200.0], xtol=1e-13
    )
    # start: a parabola through the anchors, nodes equally spaced in arc length, 3 % longer
    # than l0 so that every bar starts in tension
    xi = np.linspace(0, 1, n + 1)
    xd = np.linspace(0, 1, 2001)

    def parabola(f, x):
        return span[1] * x - 4 * f * x * (1 - x)

    def length(f):
        return np.sum(np.hypot(np.diff(span[0] * xd), np.diff(parabola(f, xd))))

    f = brentq(lambda f: length(f) - 1.03 * l0, 0.1, 100)
    sd = np.concatenate([[0], np.cumsum(np.hypot(np.diff(span[0] * xd), np.diff(parabola(f, xd))))])
    xs = np.interp(xi * sd[-1], sd, xd)
    nodes = np.stack([span[0] * xs, 0 * xs, parabola(f, xs)], 1)
    st = Structure.build(
        nodes,
        bar_connectivity=chain(n + 1),
        bar_ea=ea,
        bar_mass_per_length=mass,
        bar_unstretched_length=l0 / n,
        bar_no_compression=True,
    )
    sup = Supports(st.n_node).fix(0, "translations").fix(n, "translations")
    sysm = FESystem(st, sup, gravity=Gravity(g=g))
    res = solve_static(sysm, n_steps=1)
    xe, ze = _elastic_catenary(xi * l0, h, v0, w, ea)
    p = res.state.position
    scale = np.linalg.norm(span)
    assert np.abs(p[:, 0] - xe).max() < 5e-3 * scale
    assert np.abs(p[:, 2] - ze).max() < 5e-3 * scale
    reaction = sysm.reactions(res.state)

    assert reaction[0, [0, 2]] == pytest.approx([-h, -v0], rel=5e-3)
    assert reaction[n, [0, 2]] == pytest.approx([h, v0 + w * l0], rel=5e-3)
    # the last bar carries the cable tension at its middle, s = l0 (1 - 1/(2n))
    t_b = np.hypot(h, v0 + w * l0 * (1 - 0.5 / n))
    assert res.state.bar_kinematics.tension[-1] == pytest.approx(t_b, rel=5e-3)
