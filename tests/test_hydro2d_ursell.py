"""Frank close-fit against Ursell's (1949) multipole solution for the half-immersed circle.

The reference is a second, independent method written here: the potential is a wave
source (heave) or wave dipole (sway) at the centre of the water line plus wave-free
multipoles that satisfy the free-surface condition term by term,

    heave:  cos(2mθ)/r^{2m} + K/(2m−1) · cos((2m−1)θ)/r^{2m−1},
    sway:   sin((2m+1)θ)/r^{2m+1} + K/(2m) · sin(2mθ)/r^{2m},        m = 1, 2, …

(θ from the downward vertical), with the coefficients fitted to the body condition on
r = R by least squares. Only the source at the origin uses the free-surface Green function,
coded here again from its textbook form.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import exp1

from floatline.hydro2d import frank_coefficients

G = 9.81
RHO = 1025.0
R = 1.0


def _wave_source(s: np.ndarray, k: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """F(s) = e^{Ks}[E1(Ks) + iπ sgn Im s] and its first two s-derivatives."""
    w = k * s
    f = np.exp(w) * (exp1(w) + 1j * np.pi * np.copysign(1.0, w.imag))
    f1 = k * f - 1.0 / s
    f2 = k * f1 + 1.0 / s**2
    return f, f1, f2


def ursell(kr: float, mode: str, n_mult: int = 25, n_col: int = 160) -> tuple[float, float]:
    """(A/(ρπR²/2), B/(ρωπR²/2)) of the half-immersed circle in heave or sway."""
    k = kr / R
    th = (np.arange(n_col) + 0.5) / n_col * np.pi / 2  # starboard quarter, from keel
    y, z = R * np.sin(th), -R * np.cos(th)
    s = z + 1j * y
    f, f1, f2 = _wave_source(s, k)
    e = np.exp(k * s)
    ny, nz = np.sin(th), -np.cos(th)
    m = np.arange(1, n_mult + 1)[:, None]
    if mode == "heave":
        # source at the origin: G0 = −2 Re F − 2πi Re e^{Ks}
        pot0 = -2 * f.real - 2j * np.pi * e.real
        gz = -2 * f1.real - 2j * np.pi * (k * e).real
        gy = -2 * (1j * f1).real - 2j * np.pi * (1j * k * e).real
        basis = np.cos(2 * m * th) / R ** (2 * m) + k / (2 * m - 1) * np.cos(
            (2 * m - 1) * th
        ) / R ** (2 * m - 1)
        dbasis = -2 * m * np.cos(2 * m * th) / R ** (2 * m + 1) - k * np.cos(
            (2 * m - 1) * th
        ) / R ** (2 * m)
        nmode = nz
    else:
        # horizontal wave dipole: ∂G0/∂y
        pot0 = 2 * f1.imag + 2j * np.pi * (k * e).imag
        gz = -2 * (1j * f2).real - 2j * np.pi * (1j * k * k * e).real
        gy = 2 * f2.real + 2j * np.pi * (k * k * e).real
        basis = np.sin((2 * m + 1) * th) / R ** (2 * m + 1) + k / (2 * m) * np.sin(
            2 * m * th
        ) / R ** (2 * m)
        dbasis = -(2 * m + 1) * np.sin((2 * m + 1) * th) / R ** (2 * m + 2) - k * np.sin(
            2 * m * th
        ) / R ** (2 * m + 1)
        nmode = ny
    mat = np.column_stack([gy * ny + gz * nz, dbasis.T.astype(complex)])
    coef, *_ = np.linalg.lstsq(mat, nmode.astype(complex), rcond=None)
    phi = np.column_stack([pot0, basis.T]) @ coef
    integral = 2.0 * np.sum(phi * nmode) * (np.pi / 2 / n_col) * R  # ∫ φ n dl, midpoint rule
    half = np.pi * R**2 / 2
    return float(-integral.real / half), float(-integral.imag / half)


def circle_nodes(n: int) -> np.ndarray:
    """Half outline with nodes exactly on the circle (n chords)."""
    th = np.linspace(-np.pi / 2, np.pi / 2, n + 1)
    pts = np.column_stack([R * np.cos(th), R * np.sin(th)])
    pts[0, 0] = pts[-1, 0] = 0.0
    return pts


def frank(kr: float, n: int, outline: np.ndarray | None = None) -> np.ndarray:
    omega = np.sqrt(kr * G / R)
    c = frank_coefficients(circle_nodes(n) if outline is None else outline, 0.0, omega,
                           RHO, G, n)
    half = RHO * np.pi * R**2 / 2
    return np.array([float(c.a33) / half, float(c.b33) / (half * omega),
                     float(c.a22) / half, float(c.b22) / (half * omega)])


def test_multipole_reference_is_converged() -> None:
    # The reference itself: doubling multipoles and collocation points changes it by less
    # than 5e-4 (the midpoint rule of the force integral), so the 2 % comparison below
    # measures the panel method alone.
    for kr in (0.05, 1.0, 2.5):
        for mode in ("heave", "sway"):
            a1, b1 = ursell(kr, mode, n_mult=12, n_col=80)
            a2, b2 = ursell(kr, mode, n_mult=25, n_col=160)
            assert a1 == pytest.approx(a2, rel=5e-4)
            assert b1 == pytest.approx(b2, rel=5e-4)


@pytest.mark.parametrize("kr", [0.05, 0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 2.5])
def test_half_immersed_circle_matches_ursell_within_2_percent(kr: float) -> None:
    # 2 % is the acceptance figure at the default 40 segments; the largest error
    # found is the heave damping at ω²R/g = 2.5 (about 0.9 %), where B33 is small.
    ref = np.array([*ursell(kr, "heave"), *ursell(kr, "sway")])
    got = frank(kr, 40)
    np.testing.assert_allclose(got, ref, rtol=0.02)


def test_circle_from_a_coarse_polyline_also_matches() -> None:
    # The path the tables take: a 64-chord polyline (as a section's half_outline gives)
    # resampled to 40 segments whose nodes lie on the chords, not on the circle. The
    # polyline's own area deficit is 0.16 %, so 2 % still holds.
    th = np.linspace(-np.pi / 2, np.pi / 2, 65)
    poly = np.column_stack([R * np.cos(th), R * np.sin(th)])
    poly[0, 0] = poly[-1, 0] = 0.0
    for kr in (0.1, 1.0, 2.5):
        ref = np.array([*ursell(kr, "heave"), *ursell(kr, "sway")])
        np.testing.assert_allclose(frank(kr, 40, poly), ref, rtol=0.02)


def test_convergence_is_second_order_in_the_number_of_segments() -> None:
    # Heave damping at ω²R/g = 2 converges most slowly; the error against the multipole
    # reference must fall at least as N^-1.7 (second order with the curvature correction;
    # the plain method would give N^-1).
    ns = np.array([10, 20, 40, 80])
    ref = ursell(2.0, "heave")[1]
    err = np.array([abs(frank(2.0, int(n))[1] / ref - 1.0) for n in ns])
    slope = -np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert slope > 1.7, (err, slope)
    assert np.all(np.diff(err) < 0)
