"""The deep-water source Green function and its closed-form segment integrals."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from floatline.hydro2d.green import source_potential
from floatline.hydro2d.influence import Segments, rankine_influence, wave_influence

K = 1.3
Q = np.array([0.2, -0.7])


def test_free_surface_condition_holds() -> None:
    # ∂G/∂z = K G on z = 0, by a second-order one-sided difference with h = 1e-5
    # (truncation ~ h² |G'''| ≈ 1e-9; the bound 1e-7 leaves room for round-off / h).
    h = 1e-5
    for y in (-1.0, 0.2, 0.5, 3.0):
        g0, g1, g2 = (source_potential(np.array([y, -j * h]), Q, K) for j in range(3))
        dz = (3 * g0 - 4 * g1 + g2) / (2 * h)
        assert abs(dz - K * g0) < 1e-7


def test_wave_term_equals_the_principal_value_integral() -> None:
    # Textbook form (Wehausen & Laitone 1960): G = ln r − ln r' − 2 PV∫ e^{k(z+ζ)} cos kx
    # /(k−K) dk − 2πi e^{K(z+ζ)} cos Kx, integrated numerically (quad, Cauchy weight).
    for p in (np.array([1.1, -0.4]), np.array([-2.0, -0.05]), np.array([0.2, -1.5])):
        x, zz = p[0] - Q[0], p[1] + Q[1]

        def f(k: float, x: float = x, zz: float = zz) -> float:
            return float(np.exp(k * zz) * np.cos(k * x))

        pv = quad(f, 0, 2 * K, weight="cauchy", wvar=K, limit=400)[0]
        pv += quad(lambda k: f(k) / (k - K), 2 * K, np.inf, limit=400)[0]
        r, rp = np.hypot(x, p[1] - Q[1]), np.hypot(x, zz)
        ref = np.log(r) - np.log(rp) - 2 * pv - 2j * np.pi * np.exp(K * zz) * np.cos(K * x)
        # quad's tolerance ~1e-8 on an O(1) integral
        assert abs(source_potential(p, Q, K) - ref) < 1e-7


def test_outgoing_waves_far_away() -> None:
    # G → −2πi e^{K(z+ζ)} e^{iK|y−η|}; the local part decays like 1/(K r)², so at
    # K r = 80 the ratio is 1 within 1e-3.
    for y in (60.0, -60.0):
        p = np.array([y, -0.3])
        far = -2j * np.pi * np.exp(K * (p[1] + Q[1])) * np.exp(1j * K * abs(y - Q[0]))
        assert source_potential(p, Q, K) / far == pytest.approx(1.0, abs=1e-3)


def test_reciprocity_and_smoothness_across_the_vertical_through_the_source() -> None:
    p = np.array([1.7, -0.2])
    assert source_potential(p, Q, K) == pytest.approx(source_potential(Q, p, K), rel=1e-12)
    above = np.array([Q[0], -0.1])
    left, right = above - [1e-7, 0], above + [1e-7, 0]
    # continuous and with zero y-slope where y = η (the branch cut of E1 is compensated)
    assert abs(source_potential(left, Q, K) - source_potential(right, Q, K)) < 1e-9


def _gauss_segment(points: np.ndarray, a: np.ndarray, b: np.ndarray, n: int = 400):
    """Reference: composite Gauss–Legendre of the point Green function along a→b."""
    xg, wg = np.polynomial.legendre.leggauss(8)
    edges = np.linspace(0.0, 1.0, n // 8 + 1)
    t = (0.5 * (edges[:-1, None] + edges[1:, None]) + 0.5 * np.diff(edges)[:, None] * xg)
    w = (0.5 * np.diff(edges)[:, None] * wg).ravel()
    q = a + t.ravel()[:, None] * (b - a)
    length = np.hypot(*(b - a))
    vals = source_potential(points[:, None, :], q[None, :, :], K)
    return (vals * w).sum(axis=1) * length


def test_closed_form_segment_integrals_match_quadrature() -> None:
    a, b = np.array([0.3, -0.9]), np.array([0.8, -0.2])
    seg = Segments(np.array([a, b]), np.array([0]), np.array([1]))
    pts = np.array([[1.5, -0.6], [0.0, -0.05], [0.6, -1.4], [-0.7, -0.3]])
    p_r, gy_r, gz_r = rankine_influence(pts, seg)
    p_w, gy_w, gz_w = wave_influence(pts, seg, K)
    total = p_r[:, 0] + p_w[:, 0]
    # 400-point composite Gauss on a smooth integrand (points off the segment): ~1e-12
    np.testing.assert_allclose(total, _gauss_segment(pts, a, b), rtol=0, atol=1e-9)
    # gradients against central differences of the closed-form potential (h = 1e-6)
    h = 1e-6

    def potential(p: np.ndarray) -> np.ndarray:
        return rankine_influence(p, seg)[0][:, 0] + wave_influence(p, seg, K)[0][:, 0]

    for axis, grad in ((0, gy_r[:, 0] + gy_w[:, 0]), (1, gz_r[:, 0] + gz_w[:, 0])):
        dp = np.zeros(2)
        dp[axis] = h
        fd = (potential(pts + dp) - potential(pts - dp)) / (2 * h)
        np.testing.assert_allclose(grad, fd, rtol=0, atol=1e-7)


def test_segment_on_the_free_surface_has_a_finite_integral() -> None:
    # A lid segment (on z = 0) seen from a point on the surface beside it: the log
    # singularity of the wave term is integrated in closed form; compare with quadrature
    # of the point function, which is integrable (ln) and well resolved off the segment.
    a, b = np.array([1.0, 0.0]), np.array([0.5, 0.0])
    seg = Segments(np.array([a, b]), np.array([0]), np.array([1]))
    pts = np.array([[1.4, 0.0], [0.2, -0.1]])
    total = rankine_influence(pts, seg)[0][:, 0] + wave_influence(pts, seg, K)[0][:, 0]
    np.testing.assert_allclose(total, _gauss_segment(pts, a, b, n=800), rtol=0, atol=1e-8)


def test_vectorised_exponential_integral_matches_scipy_over_the_left_half_plane() -> None:
    # F̃(w) = e^w [E1(w) + iπ sgn Im w] by series / continued fraction / asymptotic branches
    # against scipy.special.exp1 on 60,000 points with Re w <= 0, including the imaginary
    # axis (the free surface) and both sides of the negative real axis. 2e-7 relative: the
    # asymptotic branch near the negative real axis at |w| = 20 (error ~e^-20 / |F̃|).
    from floatline.hydro2d.green import _f_tilde, f_tilde_reference

    rng = np.random.default_rng(1)
    n = 60_000
    w = -rng.uniform(0, 60, n) * rng.uniform(0, 1, n) ** 0.3 + 1j * rng.uniform(-40, 40, n) * (
        rng.uniform(0, 1, n) ** 2
    )
    w = np.concatenate([w, 1j * rng.uniform(-30, 30, 500), -rng.uniform(1e-6, 50, 500) + 0j,
                        complex(0.0, -0.0) - rng.uniform(1e-6, 50, 500)])
    w.real = -np.abs(w.real)
    ref = f_tilde_reference(w)
    got = _f_tilde(w, np.exp(w), np.log(-w))
    assert np.max(np.abs(got - ref) / np.abs(ref)) < 2e-7
