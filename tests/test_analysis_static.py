"""Static Newton-Raphson: cantilever, elastica, 45-degree bend, prescribed offsets, errors."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from floatline.analysis import ConvergenceError, NewtonOptions, solve_static
from floatline.fem import (
    BeamSection,
    FESystem,
    HarmonicMotion,
    NodalLoads,
    Structure,
    Supports,
    chain,
    line_nodes,
    section_forces,
)


def _cantilever(n: int, length: float = 1.0, ei: float = 1.0, ea: float = 1e5):
    x = line_nodes([0, 0, 0], [length, 0, 0], n)
    st = Structure.build(x, chain(n + 1), BeamSection.from_stiffness(1.0, ea, ei, ei, ei))
    return st, Supports(st.n_node).fix(0)


def test_small_load_cantilever_tip_deflection_and_rotation():
    """Tip deflection P L^3 / (3 EI) and rotation P L^2 / (2 EI) for a small load.

    The Hermite element is exact for a tip-loaded cantilever in linear theory; the load
    (P L^2 / EI = 1e-4) makes the geometric nonlinearity ~1e-8 relative, so 1e-6.
    """
    length, ei, p = 2.0, 3.0, 1.5e-4
    st, sup = _cantilever(4, length, ei)
    res = solve_static(FESystem(st, sup, loads=[NodalLoads.single(4, force=(0, p, -p))]), n_steps=1)
    d = res.state.displacement(st)[-1]
    w = p * length**3 / (3 * ei)
    th = p * length**2 / (2 * ei)
    assert d[2] == pytest.approx(-w, rel=1e-6)
    assert d[1] == pytest.approx(w, rel=1e-6)
    assert d[4] == pytest.approx(th, rel=1e-6)  # tip turns nose-down: +thy for -z load
    assert d[5] == pytest.approx(th, rel=1e-6)
    sf = section_forces(st.beams, res.state.beam_kinematics)
    assert abs(sf.moment_y[0, 0]) == pytest.approx(p * length, rel=1e-5)


def _elastica_reference(k: float) -> tuple[float, float]:
    """Cantilever with a fixed-direction tip load, by shooting on EI th'' = -P cos th.

    Arc length s in [0, 1] (L = EI = 1, P = k): th(0) = 0, th'(1) = 0. Returns
    (u/L, w/L): the tip's shortening and its deflection. An independent second method.
    """

    def rhs(s, y):
        th, dth, _, _ = y
        return [dth, -k * np.cos(th), np.cos(th), np.sin(th)]

    def end_slope(c):
        sol = solve_ivp(rhs, (0, 1), [0, c, 0, 0], rtol=1e-12, atol=1e-12)
        return sol.y[1, -1]

    c = brentq(end_slope, 1e-6, k, xtol=1e-14)
    sol = solve_ivp(rhs, (0, 1), [0, c, 0, 0], rtol=1e-12, atol=1e-12)
    return 1.0 - sol.y[2, -1], sol.y[3, -1]


#: Mattiasson (1981), Table 1: tip (u/L, w/L) for P L^2 / EI = k (5 digits as published).
MATTIASSON = {
    1.0: (0.05643, 0.30172),
    2.0: (0.16064, 0.49346),
    5.0: (0.38763, 0.71379),
    10.0: (0.55500, 0.81061),
}


@pytest.mark.parametrize("k", sorted(MATTIASSON))
def test_elastica_matches_mattiasson_and_the_ode(k):
    """Large-deflection cantilever, 20 elements, within 0.5 % of Mattiasson (1981).

    The shooting solution checks the table itself to 5 digits (its precision). 20 linear
    co-rotated elements converge as 1/n^2; the observed error is below 0.1 %.
    """
    u_ref, w_ref = _elastica_reference(k)
    u_tab, w_tab = MATTIASSON[k]
    assert u_ref == pytest.approx(u_tab, abs=1e-5)
    assert w_ref == pytest.approx(w_tab, abs=1e-5)
    st, sup = _cantilever(20)
    res = solve_static(
        FESystem(st, sup, loads=[NodalLoads.single(20, force=(0, 0, -k))]), n_steps=5
    )
    tip = res.state.position[-1]
    assert 1.0 - tip[0] == pytest.approx(u_tab, rel=5e-3)
    assert -tip[2] == pytest.approx(w_tab, rel=5e-3)


def test_newton_converges_quadratically_near_the_solution():
    """With the exact tangent the residual falls quadratically: few iterations per step."""
    st, sup = _cantilever(20)
    res = solve_static(
        FESystem(st, sup, loads=[NodalLoads.single(20, force=(0, 0, -2.0))]), n_steps=5
    )
    assert max(res.iterations) <= 7


def test_bathe_bolourchi_45_degree_bend():
    """45-degree bend, R = 100, 8 elements, tip load 600 out of plane (Bathe & Bolourchi 1979).

    Published tip positions: Bathe & Bolourchi (47.2, 15.9, 53.4); Simo & Vu-Quoc (1986)
    (47.23, 15.79, 53.37); Crisfield (1990) (47.38, 15.55, 53.50). The published 8-element
    results scatter by ~0.5 (about 1 % of the tip displacement of ~60), so each component
    must be within 0.6 of Simo & Vu-Quoc.
    """
    r, n = 100.0, 8
    phi = np.linspace(0, np.pi / 4, n + 1)
    x = np.stack([r * np.sin(phi), r * (1 - np.cos(phi)), 0 * phi], 1)
    e, g = 1e7, 0.5e7
    sec = BeamSection.from_stiffness(0.0, e * 1.0, e / 12, e / 12, g * 0.141)
    st = Structure.build(x, chain(n + 1), sec)
    sup = Supports(st.n_node).fix(0)
    res = solve_static(
        FESystem(st, sup, loads=[NodalLoads.single(n, force=(0, 0, 600.0))]), n_steps=6
    )
    tip = res.state.position[-1]
    assert tip == pytest.approx(np.array([47.23, 15.79, 53.37]), abs=0.6)  # Simo & Vu-Quoc
    assert tip == pytest.approx(np.array([47.2, 15.9, 53.4]), abs=0.6)  # Bathe & Bolourchi



def test_prescribed_offset_gives_the_linear_reaction():
    """Prescribed tip offset d on a cantilever: reaction 3 EI d / L^3 (small d, 1e-5 rel)."""
    length, ei, d = 2.0, 3.0, 1e-4
    st, sup = _cantilever(4, length, ei)
    sup = sup.prescribe(
        4, HarmonicMotion(amplitude=0.0, omega=0.0, offset=[0, 0, d, 0, 0, 0]), dofs=["uz"]
    )
    sysm = FESystem(st, sup)
    res = solve_static(sysm, n_steps=2)
    assert res.state.position[-1, 2] == pytest.approx(d, rel=1e-12)
    ev = sysm.evaluate(res.state, 0.0)
    reaction = (ev.f_int - ev.f_ext)[6 * 4 + 2]
    assert reaction == pytest.approx(3 * ei * d / length**3, rel=1e-5)


def test_nonconvergence_raises_a_clear_message():
    """A mechanism (nothing fixed) cannot be solved: the error names the load factor."""
    x = line_nodes([0, 0, 0], [1, 0, 0], 2)
    st = Structure.build(x, chain(3), BeamSection.from_stiffness(1.0, 1.0, 1.0))
    sysm = FESystem(st, loads=[NodalLoads.single(2, force=(0, 0, -1.0))])
    with pytest.raises(ConvergenceError, match="load factor"):
        solve_static(sysm, n_steps=1, min_step=0.25, options=NewtonOptions(max_iterations=5))


def test_timoshenko_cantilever_includes_shear_deflection():
    """Tip deflection P L^3 / (3 EI) + P L / (G A_s) with a finite shear stiffness.

    The shear-flexible (Phi) element is exact for this linear case; small load (1e-6).
    """
    length, ei, gas, p = 2.0, 50.0, 400.0, 1e-5
    x = line_nodes([0, 0, 0], [length, 0, 0], 2)
    sec = BeamSection.from_stiffness(1.0, 1e6, ei, ei, ei, shear_y=gas, shear_z=gas)
    st = Structure.build(x, chain(3), sec)
    res = solve_static(
        FESystem(st, Supports(3).fix(0), loads=[NodalLoads.single(2, force=(0, p, -p))]),
        n_steps=1,
    )
    d = res.state.displacement(st)[-1]
    w = p * length**3 / (3 * ei) + p * length / gas
    assert d[1] == pytest.approx(w, rel=1e-6)
    assert d[2] == pytest.approx(-w, rel=1e-6)
