"""Shape-preserving piecewise-cubic (PCHIP) interpolation, vectorised over many curves.

Fritsch & Carlson (1980) slopes with the three-point end formula of Fritsch & Butland, as in
:class:`scipy.interpolate.PchipInterpolator`, written out so that the knot values may differ
per query point (needed for the frequency direction of a table, where the knot values are
themselves interpolated in Z_rel first). The interpolant is C¹, passes through the knots and
adds no extrema between them: an added mass that is zero when dry never dips below zero.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def pchip_slopes(x: FloatArray, y: FloatArray) -> FloatArray:
    """Slopes dy/dx at the knots ``x`` (n,) of values ``y`` (n, ...) along axis 0."""
    n = len(x)
    if n == 1:
        return np.zeros_like(y)
    h = np.diff(x).reshape((-1,) + (1,) * (y.ndim - 1))
    delta = np.diff(y, axis=0) / h
    if n == 2:
        return np.broadcast_to(delta, y.shape).copy()
    d = np.zeros_like(y)
    h0, h1 = h[:-1], h[1:]
    w1 = 2.0 * h1 + h0
    w2 = h1 + 2.0 * h0
    dl, dr = delta[:-1], delta[1:]
    same = (np.sign(dl) * np.sign(dr)) > 0
    with np.errstate(divide="ignore", invalid="ignore"):
        harm = (w1 + w2) / (w1 / dl + w2 / dr)
    d[1:-1] = np.where(same, harm, 0.0)

    def end(h_a: FloatArray, h_b: FloatArray, m_a: FloatArray, m_b: FloatArray) -> FloatArray:
        s = ((2.0 * h_a + h_b) * m_a - h_a * m_b) / (h_a + h_b)
        s = np.where(np.sign(s) != np.sign(m_a), 0.0, s)
        flip = (np.sign(m_a) != np.sign(m_b)) & (np.abs(s) > np.abs(3.0 * m_a))
        return np.where(flip, 3.0 * m_a, s)

    d[0] = end(h[0], h[1], delta[0], delta[1])
    d[-1] = end(h[-1], h[-2], delta[-1], delta[-2])
    return d


def hermite(
    x: FloatArray,
    y: FloatArray,
    d: FloatArray,
    xq: FloatArray,
    derivative: bool = False,
    per_column: bool = False,
) -> FloatArray:
    """Evaluate the cubic Hermite interpolant of knots (x, y, d) at ``xq`` (clipped to x).

    Knots on axis 0 of ``y`` and ``d``. Without ``per_column`` the result has shape
    ``xq.shape + y.shape[1:]``. With ``per_column``, ``y`` is (n, m, ...) holding one curve
    per column and ``xq`` (m,) one query per curve; the result is (m, ...).
    """
    xq = np.clip(xq, x[0], x[-1])
    i = np.clip(np.searchsorted(x, xq, side="right") - 1, 0, len(x) - 2)
    h = x[i + 1] - x[i]
    t = (xq - x[i]) / h
    if per_column:
        cols = np.arange(len(xq))
        y0, y1, d0, d1 = y[i, cols], y[i + 1, cols], d[i, cols], d[i + 1, cols]
    else:
        y0, y1, d0, d1 = y[i], y[i + 1], d[i], d[i + 1]
    extra = (1,) * (y0.ndim - t.ndim)
    t = t.reshape(t.shape + extra)
    h = h.reshape(h.shape + extra)
    if derivative:
        t2 = t * t
        return (
            (6.0 * t2 - 6.0 * t) / h * y0
            + (3.0 * t2 - 4.0 * t + 1.0) * d0
            + (-6.0 * t2 + 6.0 * t) / h * y1
            + (3.0 * t2 - 2.0 * t) * d1
        )
    t2 = t * t
    t3 = t2 * t
    return (
        (2.0 * t3 - 3.0 * t2 + 1.0) * y0
        + (t3 - 2.0 * t2 + t) * h * d0
        + (-2.0 * t3 + 3.0 * t2) * y1
        + (t3 - t2) * h * d1
    )


def three_point_slopes(x: FloatArray, y: NDArray[Any]) -> NDArray[Any]:
    """dy/dx at the knots ``x`` (n,) of values ``y`` (n, ...) by the three-point formula of
    non-uniform knots, one-sided at the ends. Linear in ``y`` (no limiter, unlike
    :func:`pchip_slopes`), so interpolating a linear combination of curves is the same as
    combining their interpolants; real or complex values."""
    h = np.diff(x).reshape((-1,) + (1,) * (y.ndim - 1))
    delta = np.diff(y, axis=0) / h
    d = np.empty_like(delta, shape=y.shape)
    h0, h1 = h[:-1], h[1:]
    d[1:-1] = (h1 * delta[:-1] + h0 * delta[1:]) / (h0 + h1)
    d[0] = delta[0]
    d[-1] = delta[-1]
    return d


def cubic_pieces(x: FloatArray, y: NDArray[Any], d: NDArray[Any]) -> NDArray[Any]:
    """Per-interval cubic Hermite coefficients (n − 1, 4, ...) in t = (x − x_i)/h_i of knots
    ``x`` (n,), values ``y`` and slopes ``d`` (n, ...): p(t) = y0 + h d0 t + (3Δ − h(2d0 +
    d1)) t² + (h(d0 + d1) − 2Δ) t³, Δ = y1 − y0, so that a lookup is one gather and a
    Horner step."""
    h = np.diff(x).reshape((-1,) + (1,) * (y.ndim - 1))
    y0, y1, d0, d1 = y[:-1], y[1:], d[:-1], d[1:]
    delta = y1 - y0
    return np.stack([y0, h * d0, 3.0 * delta - h * (2.0 * d0 + d1),
                     h * (d0 + d1) - 2.0 * delta], axis=1)
