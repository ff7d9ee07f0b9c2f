"""A∞ and the retardation functions per immersion (floatline.hydro2d.memory).

* Kramers–Kronig: A(ω) − A∞ = (2/π) P∫_0^∞ B(ω′)/(ω′² − ω²) dω′ (Ogilvie 1964; the
  causality of the radiation force), evaluated here by quadrature on the Frank damping alone,
  must give the Frank added mass less the independently solved A∞.
* The fit against direct Frank solves at frequencies and immersions it was not fitted at.
* The recursion of the memory's states against quadrature of the convolution.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad

from floatline.hydro2d import frank_coefficients
from floatline.hydro2d.memory import MODES, RadiationMemory, recursion_weights
from floatline.sections import Circle, Rectangle

RHO = 1025.0
G = 9.80665


@pytest.fixture(scope="module")
def circle(tmp_path_factory: pytest.TempPathFactory) -> RadiationMemory:
    return RadiationMemory.build(Circle(0.5), rho=RHO, g=G,
                                 cache_dir=tmp_path_factory.mktemp("cache"))


@pytest.fixture(scope="module")
def box(tmp_path_factory: pytest.TempPathFactory) -> RadiationMemory:
    return RadiationMemory.build(Rectangle(2.0, 1.0), rho=RHO, g=G,
                                 cache_dir=tmp_path_factory.mktemp("cache"))


def _kramers_kronig(omega: np.ndarray, b: np.ndarray, at: float) -> float:
    """(2/π) P∫_0^∞ B(ω′)/(ω′² − ω²) dω′ from samples B(ω) (log-spaced, ω_0 > 0): B linear
    in ω below ω_0 (B → 0 as ω → 0), cubic in ln ω between samples, and beyond the last a
    power law B_N (ω_N/ω)^n with n from the last two samples (a circle's heave damping
    falls like ω⁻⁷, a shallow segment's sway damping far more slowly); the pole by
    subtraction, P∫_0^W dω′/(ω′² − ω²) = ln((W − ω)/(W + ω))/(2ω)."""
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(np.log(omega), b)

    def b_of(w: float) -> float:
        return float(b[0] * w / omega[0]) if w < omega[0] else float(spline(math.log(w)))

    top = float(omega[-1])
    b_at = b_of(at)

    def integrand(w: float) -> float:
        if abs(w - at) < 1e-9 * at:
            return 0.0
        return (b_of(w) - b_at) / (w * w - at * at)

    points = [at] + [float(w) for w in omega[::8]]
    regular, _ = quad(integrand, 0.0, top, points=sorted(points), limit=400)
    pole = b_at * math.log((top - at) / (top + at)) / (2.0 * at)
    tail = 0.0
    if b[-1] != 0.0 and b[-2] != 0.0 and b[-1] * b[-2] > 0.0:
        n = math.log(b[-2] / b[-1]) / math.log(omega[-1] / omega[-2])
        tail = quad(lambda w: b[-1] * (top / w) ** n / (w * w - at * at), top, math.inf)[0]
    return (2.0 / math.pi) * (regular + pole + tail)


@pytest.mark.parametrize("which", ["circle", "box"])
@pytest.mark.parametrize("z_rel", [0.0, 0.1])
def test_added_mass_and_damping_obey_kramers_kronig(which: str, z_rel: float, circle, box
                                                    ) -> None:
    # The Frank A(ω) and B(ω) at one immersion (direct solves on the memory's frequencies)
    # and A∞ from the separate infinite-frequency solve: A − A∞ from B by the dispersion
    # relation within 0.5 % of the largest |A − A∞| (0.1 % found; the quadrature of 64
    # samples and the band's ends), in sway and heave, at five frequencies across the band.
    memory = circle if which == "circle" else box
    section = Circle(0.5) if which == "circle" else Rectangle(2.0, 1.0)
    omega = memory.omega
    c = frank_coefficients(section, z_rel, omega, RHO, G)
    a_inf = memory.infinite_at(z_rel)
    for mode, (a, b) in enumerate(((c.a22, c.b22), (c.a33, c.b33))):
        diff = np.asarray(a) - a_inf[mode]
        scale = float(np.max(np.abs(diff)))
        for k in (12, 24, 32, 40, 48):
            got = _kramers_kronig(omega, np.asarray(b), float(omega[k]))
            assert abs(got - diff[k]) < 0.005 * scale, (MODES[mode], omega[k], got, diff[k])


@pytest.mark.parametrize("which", ["circle", "box"])
def test_fit_reproduces_direct_solves_between_its_samples(which: str, circle, box) -> None:
    # Immersions between the knots and frequencies between the fitted ones, off the
    # submergence band: A and B within 0.5 % of each one's largest value over frequency at
    # that immersion (the fit's and the cubic-in-Z interpolation's error together); the
    # box's roll within 1 %: near dry (draft 0.115 m) its flat bottom's coefficients do
    # not go smoothly to zero and the roll damping there is 0.55 % off (0.24 % elsewhere).
    memory = circle if which == "circle" else box
    section = Circle(0.5) if which == "circle" else Rectangle(2.0, 1.0)
    half = 0.25 if which == "circle" else 0.5
    omega = np.sqrt(memory.omega[:-1] * memory.omega[1:])[::5]  # between the samples
    modes = [0, 1] if which == "circle" else [0, 1, 2]
    names = ("a22", "a33", "a44"), ("b22", "b33", "b44")
    for z in np.array([-0.6, -0.33, 0.07, 0.41, 0.77]) * half:
        direct = frank_coefficients(section, float(z), omega, RHO, G)
        a_fit, b_fit = memory.coefficients(float(z), omega)
        for m in modes:
            a_d = np.asarray(getattr(direct, names[0][m]))
            b_d = np.asarray(getattr(direct, names[1][m]))
            tol = 1e-2 if m == 2 else 5e-3
            assert np.max(np.abs(a_fit[:, m] - a_d)) < tol * np.max(np.abs(a_d)), (z, m)
            assert np.max(np.abs(b_fit[:, m] - b_d)) < tol * np.max(np.abs(b_d)), (z, m)


def test_fit_error_is_small_at_floating_immersions(circle, box) -> None:
    # 1 %: the largest misfit, 0.85 % of the peak, is the heave added mass at the band's
    # lowest frequency, where the data's ln(1/ω) growth meets the constant continuation
    # below the band; elsewhere it is below 0.3 %
    for memory, height in ((circle, 0.5), (box, 1.0)):
        z = memory.z_rel
        floating = (z > -0.4 * height) & (z < 0.45 * height)
        assert np.max(memory.fit_error[floating, :2]) < 1e-2


def test_kernel_is_the_cosine_transform_of_the_damping(circle) -> None:
    # B(ω) = ∫_0^∞ K(τ) cos ωτ dτ of the fitted K(τ) (quadrature), against the fit's B.
    tau = np.linspace(0.0, 40.0, 40001)
    k = circle.kernel(0.0, tau)[:, 1]
    for w in (2.0, 5.0, 9.0):
        b = np.trapezoid(k * np.cos(w * tau), tau)
        assert b == pytest.approx(circle.coefficients(0.0, w)[1][1], rel=2e-3)


def test_recursion_is_exact_for_a_linear_velocity() -> None:
    # I(h) = e^{ph} I(0) + β w(0) + α w(h) against ∫_0^h e^{p(h − s)} w(s) ds by quadrature,
    # w linear; steps from 1e-5 to 10 times 1/|p| (both branches of the weights).
    poles = np.array([-0.3 + 2.0j, -5.0 + 1.0j, -40.0 + 60.0j])
    i0, w0, w1 = 0.7 - 0.2j, 1.3, -0.4
    for h in (1e-5, 1e-3, 0.05, 0.5, 3.0):
        e, beta, alpha = recursion_weights(poles, h)
        for p, ek, bk, ak in zip(poles, e, beta, alpha, strict=True):
            def part(s: float, p: complex = p, fn: object = np.real, h: float = h) -> float:
                w = w0 + (w1 - w0) * s / h
                return float(fn(np.exp(p * (h - s)) * w))  # type: ignore[operator]
            re = quad(part, 0.0, h, args=(p, np.real), limit=200)[0]
            im = quad(part, 0.0, h, args=(p, np.imag), limit=200)[0]
            exact = np.exp(p * h) * i0 + re + 1j * im
            got = ek * i0 + bk * w0 + ak * w1
            assert abs(got - exact) < 1e-10 * max(1.0, abs(exact)), (p, h)


def _largest_growth_rate(memory: RadiationMemory, section, z: float, roll: bool) -> float:
    """max Re λ of a section on springs with the memory: M q̈ + Σ 2 Re(r I) + C q = 0,
    İ_k = p_k I_k + q̇, with M the section's mass (ρ A_S, floating at z) plus A∞, C the
    water plane in heave, a sway spring of period 30 s, the roll stiffness (its magnitude)."""
    imm = section.immersion(z)
    area = float(imm.area)
    mass = RHO * area
    a_inf = memory.infinite_at(z)  # 22, 33, 44, 24
    n = 3 if roll else 2
    m_mat = np.diag([mass + a_inf[0], mass + a_inf[1], mass * 0.2 + a_inf[2]])[:n, :n]
    if roll:
        m_mat[0, 2] = m_mat[2, 0] = a_inf[3]
    c_mat = np.diag([(mass + a_inf[0]) * (2 * math.pi / 30.0) ** 2,
                     RHO * G * float(imm.waterline),
                     RHO * G * max(abs(float(imm.roll_stiffness)), 1e-3)])[:n, :n]
    r = memory.residues_at(z)  # (4, n_p)
    poles = memory.poles
    n_p = poles.size
    # which residue couples force row i to velocity j: 22, 33, 44, 24
    pair = {(0, 0): 0, (1, 1): 1, (2, 2): 2, (0, 2): 3, (2, 0): 3}
    size = 2 * n + 2 * n * n_p  # q, q̇, I_jk and their conjugates
    sys_mat = np.zeros((size, size), dtype=complex)
    m_inv = np.linalg.inv(m_mat)
    sys_mat[:n, n:2 * n] = np.eye(n)
    sys_mat[n:2 * n, :n] = -m_inv @ c_mat
    base = 2 * n
    for j in range(n):
        for k in range(n_p):
            for conj, offset in ((False, 0), (True, n * n_p)):
                col = base + offset + j * n_p + k
                sys_mat[col, n + j] = 1.0
                sys_mat[col, col] = np.conj(poles[k]) if conj else poles[k]
                for i in range(n):
                    m_idx = pair.get((i, j))
                    if m_idx is None:
                        continue
                    coef = np.conj(r[m_idx, k]) if conj else r[m_idx, k]
                    sys_mat[n:2 * n, col] -= m_inv[:, i] * coef
    return float(np.max(np.linalg.eigvals(sys_mat).real))


@pytest.mark.parametrize("which", ["circle", "box"])
def test_memory_of_every_floating_immersion_is_stable(which: str, circle, box) -> None:
    # A section on springs with the fitted memory decays at every knot of its floating range
    # (the radiation is passive: the fit holds Re K̂ ≥ 0 for the diagonal modes over
    # 1e-3 … 100 × its band; before that constraint a freely floating circle's sway grew
    # at +0.04 to +0.09 /s)
    memory = circle if which == "circle" else box
    section = Circle(0.5) if which == "circle" else Rectangle(2.0, 1.0)
    height = section.height
    for z in memory.z_rel[(memory.z_rel > -0.45 * height) & (memory.z_rel < 0.45 * height)]:
        rate = _largest_growth_rate(memory, section, float(z), roll=which == "box")
        # the sway on its 30 s spring is all but undamped (B22 ∝ ω³ there): up to +6e-6 /s
        # (an e-folding time of two days) from the constraint's 1e-4 slack between its
        # frequencies; 1e-4 /s bounds that, a thousandth of the unconstrained growth
        assert rate < 1e-4, (z, rate)


@pytest.mark.parametrize("which", ["circle", "box"])
def test_fit_is_passive_and_vanishes_at_zero_frequency(which: str, circle, box) -> None:
    # Re K̂ = B_ii ≥ 0 from 1e-4 to 300 times the band's ends (to 0.2 % of the peak B
    # between the constrained frequencies) and K̂(0) = ∫K dτ within 2 % of the peak B (1.7 %
    # found, in heave at the deeper floating immersions; sway's is 1e-4): a steady velocity
    # (a current, a drift) feels next to no radiation damping
    memory = circle if which == "circle" else box
    height = 0.5 if which == "circle" else 1.0
    knots = np.flatnonzero((memory.z_rel > -0.45 * height) & (memory.z_rel < 0.45 * height))
    w = np.geomspace(1e-4 * memory.omega[0], 300 * memory.omega[-1], 1500)
    modes = 2 if which == "circle" else 3
    for iz in knots:
        zk = memory.z_rel[iz]
        k = memory.transfer(float(zk), w)
        peak = np.max(np.abs(memory.data.values[:, iz, 4:4 + modes]), axis=0)
        assert np.all(np.min(k[:, :modes].real, axis=0) > -2e-3 * peak), zk
        assert np.all(np.abs(memory.transfer(float(zk), 0.0)[:modes]) < 2e-2 * peak), zk
