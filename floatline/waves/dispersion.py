"""Linear dispersion relation of surface gravity waves.

The relation between angular frequency ω and wave number k on water of depth h is

    ω² = g k tanh(k h)

(deep water, h → ∞: ω² = g k; shallow water, k h → 0: ω = k √(g h)).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.constants import STANDARD_GRAVITY

#: Relative Newton step below which the dimensionless wave number kh is taken as converged.
_TOLERANCE = 4.0 * np.finfo(float).eps
_MAX_ITERATIONS = 60


def _check_depth(depth: float) -> float:
    depth = float(depth)
    if math.isnan(depth) or depth <= 0.0:
        raise ValueError(f"depth = {depth!r}: expected a positive water depth [m] or float('inf')")
    return depth


def _solve_kh(y: NDArray[np.float64]) -> NDArray[np.float64]:
    """Solve x tanh(x) = y for x >= 0, elementwise, to machine precision.

    Start from Guo's (2002) explicit approximation x ≈ y (1 − exp(−y^(5/4)))^(−2/5), which is
    within about 1 % everywhere, then take Newton steps on f(x) = x tanh x − y.
    """
    x = np.zeros_like(y)
    pos = y > 0.0
    if not np.any(pos):
        return x
    yp = y[pos]
    xp = yp / (-np.expm1(-(yp**1.25))) ** 0.4
    for _ in range(_MAX_ITERATIONS):
        t = np.tanh(xp)
        f = xp * t - yp
        # f'(x) = tanh x + x sech^2 x = tanh x + x (1 - tanh^2 x)
        df = t + xp * (1.0 - t * t)
        step = f / df
        xp = xp - step
        if np.all(np.abs(step) <= _TOLERANCE * xp):
            break
    x[pos] = xp
    return x


def wave_number(
    omega: ArrayLike, depth: float = math.inf, gravity: float = STANDARD_GRAVITY
) -> NDArray[np.float64]:
    """Wave number k [rad/m] from the linear dispersion relation ω² = g k tanh(k h).

    Parameters
    ----------
    omega : array_like
        Angular frequencies ω [rad/s], >= 0.
    depth : float
        Water depth h [m]; ``float('inf')`` for deep water (then k = ω²/g exactly).
    gravity : float
        Acceleration due to gravity g [m/s²].

    Returns
    -------
    ndarray
        k [rad/m], same shape as ``omega``; solved by Newton iteration on k h to a relative
        accuracy of a few machine epsilons for any depth.
    """
    w = np.asarray(omega, dtype=float)
    if not np.all(np.isfinite(w)) or np.any(w < 0.0):
        raise ValueError(f"omega = {w!r}: expected finite angular frequencies >= 0 [rad/s]")
    if not (gravity > 0.0):
        raise ValueError(f"gravity = {gravity!r}: expected a positive number [m/s^2]")
    depth = _check_depth(depth)
    k_deep = w * w / gravity
    if math.isinf(depth):
        return k_deep
    y = np.atleast_1d(k_deep * depth)
    return (_solve_kh(y) / depth).reshape(w.shape)


def wave_length(
    omega: ArrayLike, depth: float = math.inf, gravity: float = STANDARD_GRAVITY
) -> NDArray[np.float64]:
    """Wave length λ = 2π / k [m] of the linear dispersion relation."""
    with np.errstate(divide="ignore"):
        return 2.0 * np.pi / wave_number(omega, depth, gravity)


def angular_frequency(
    k: ArrayLike, depth: float = math.inf, gravity: float = STANDARD_GRAVITY
) -> NDArray[np.float64]:
    """Angular frequency ω = √(g k tanh(k h)) [rad/s] of wave number k [rad/m]."""
    kk = np.asarray(k, dtype=float)
    if not np.all(np.isfinite(kk)) or np.any(kk < 0.0):
        raise ValueError(f"k = {kk!r}: expected finite wave numbers >= 0 [rad/m]")
    depth = _check_depth(depth)
    t = np.ones_like(kk) if math.isinf(depth) else np.tanh(kk * depth)
    return np.sqrt(gravity * kk * t)
