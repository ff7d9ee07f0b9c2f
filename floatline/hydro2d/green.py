"""The deep-water pulsating-source Green function of the 2D radiation problem.

Time dependence ``Re[φ e^{−iωt}]``; fluid in ``z < 0`` (``z = 0`` the still water line),
``K = ω²/g`` the deep-water wave number. The potential at the field point ``P = (y, z)`` of
a unit source at ``Q = (η, ζ)`` (``ζ <= 0``) is

    G(P; Q) = ln r − ln r' − 2 Re F̃(s) − 2πi Re e^{Ks},                                 (1)

    s = (z + ζ) + i (y − η),     F̃(s) = e^{Ks} [E1(Ks) + iπ sgn(Im s)],

with ``r = |P − Q|`` and ``r' = |P − Q'| = |s|`` the distance to the image
``Q' = (η, −ζ)`` above the free surface. ``E1`` is the complex exponential integral
(:func:`scipy.special.exp1`, principal branch). The term ``iπ sgn(Im s)`` continues E1
analytically across its branch cut on the negative real axis, so that F̃ is analytic in the
whole lower half plane ``Re s < 0``: it folds the principal-value part ``2π e^{K(z+ζ)}
sin K|y−η|`` of the classical form (Wehausen & Laitone 1960, eq. 13.17'; Frank 1967) into one
analytic function. ``G`` satisfies ``∂G/∂z = K G`` on ``z = 0`` and radiates outgoing waves,
``G ~ −2πi e^{K(z+ζ)} e^{iK|y−η|}`` for ``|y − η| → ∞``.

Everything the panel method needs follows from two identities:

    dF̃/ds = K F̃ − 1/s,        d/ds [ (F̃(s) + ln(−s)) / K ] = F̃(s),

so the wave part of (1) integrates in closed form along a straight source segment (``s``
is linear in the position of ``Q``), see :mod:`floatline.hydro2d.influence`.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.special import exp1

ComplexArray = NDArray[np.complex128]
FloatArray = NDArray[np.float64]

#: Euler–Mascheroni constant.
EULER_GAMMA = 0.5772156649015329

#: |Ks| above which e^{Ks} E1(Ks) is taken from its asymptotic series (the series error
#: is below n!/|Ks|^(n+1) ≈ 3e-11 with 12 terms at |Ks| = 30, and it avoids overflowing
#: E1 deep below the surface).
_ASYMPTOTIC_RADIUS = 30.0
_ASYMPTOTIC_TERMS = 12


def _exp_e1(w: ComplexArray) -> ComplexArray:
    """e^w E1(w), principal branch, for complex ``w`` with ``Re w <= 0`` [-]."""
    out = np.empty_like(w)
    big = np.abs(w) > _ASYMPTOTIC_RADIUS
    small = ~big
    if np.any(small):
        ws = w[small]
        out[small] = np.exp(ws) * exp1(ws)
    if np.any(big):
        wb = w[big]
        # e^w E1(w) ~ sum_n (-1)^n n! / w^(n+1), valid for |arg w| < 3π/2.
        inv = 1.0 / wb
        term = inv.copy()
        acc = inv.copy()
        for n in range(1, _ASYMPTOTIC_TERMS):
            term = -term * n * inv
            acc += term
        out[big] = acc
    return out


def wave_functions(
    s: ComplexArray, k: float, need_h: bool = True
) -> tuple[ComplexArray, ComplexArray, ComplexArray | None]:
    """F̃(s), e^{Ks} and the antiderivative H(s) = (F̃(s) + ln(−s))/K.

    Parameters
    ----------
    s : ndarray of complex
        ``(z + ζ) + i(y − η)`` [m], with ``Re s <= 0``; ``s = 0`` only where ``need_h``
        (H has the finite limit ``−(γ + ln K)/K`` there, F̃ is log-singular).
    k : float
        Wave number K = ω²/g [1/m], > 0.
    need_h : bool
        Also return H (for potentials; gradients need only F̃ and e^{Ks}).

    Returns
    -------
    f_tilde, e_ks, h : ndarray of complex
        F̃(s) [-], e^{Ks} [-] and H(s) [m] (None unless ``need_h``).
    """
    w = k * s
    zero = np.abs(w) < 1e-300
    w_safe = np.where(zero, -1.0 + 0.0j, w)
    e_ks = np.exp(w)
    sign = np.copysign(1.0, w_safe.imag)
    f_tilde = _exp_e1(w_safe) + 1j * np.pi * sign * np.exp(w_safe)
    h = None
    if need_h:
        h = (f_tilde + np.log(-w_safe)) / k  # ln(−s) = ln(−Ks) − ln K; the −ln K is
        h = h - np.log(k) / k  # split off so that H is exact when s = 0 below
        h = np.where(zero, -(EULER_GAMMA + np.log(k)) / k, h)
    return f_tilde, e_ks, h


def source_potential(
    field: FloatArray, source: FloatArray, k: float
) -> ComplexArray:
    """G(P; Q) of eq. (1) for points ``field`` (..., 2) and ``source`` (..., 2) [m] (broadcast).

    A direct point evaluation, used for the far field and for checks; the panel method
    integrates G over segments in :mod:`floatline.hydro2d.influence` instead.
    """
    field = np.asarray(field, dtype=float)
    source = np.asarray(source, dtype=float)
    dy = field[..., 0] - source[..., 0]
    r = np.hypot(dy, field[..., 1] - source[..., 1])
    s = (field[..., 1] + source[..., 1]) + 1j * dy
    f_tilde, e_ks, _ = wave_functions(np.asarray(s, dtype=complex), k, need_h=False)
    with np.errstate(divide="ignore"):
        logs = np.log(r) - np.log(np.abs(s))
    return logs - 2.0 * f_tilde.real - 2j * np.pi * e_ks.real
