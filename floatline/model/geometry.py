"""Initial node positions of a line: straight, through given points, ring, catenary guess.

The catenary guess is the shape of an inextensible chain of length L hanging between two
points, ``z(x) = a cosh((x - x_m)/a) + c`` in the vertical plane through them, with the
parameter ``a`` from ``sqrt(L^2 - dz^2) = 2 a sinh(X / (2 a))`` (X the horizontal span, dz
the height difference). Where that shape would dip below the seabed, the line is laid on the
seabed from its lower end and the rest hangs as a catenary that touches the seabed
tangentially (the classic touch-down solution: ``h = a (cosh(x_s/a) - 1)``, suspended length
``s = a sinh(x_s/a)``, ``L - s + x_s = X``). It is only a start for the static analysis.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

FloatArray = NDArray[np.float64]


def straight(start: FloatArray, end: FloatArray, n_elements: int) -> FloatArray:
    """``n_elements + 1`` equally spaced nodes from ``start`` to ``end`` [m]."""
    t = np.linspace(0.0, 1.0, n_elements + 1)[:, None]
    return start + t * (end - start)


def ring(centre: FloatArray, radius: float, n_elements: int, start_angle: float) -> FloatArray:
    """``n_elements`` nodes on a horizontal circle (the ring closes on node 0) [m]."""
    phi = start_angle + 2.0 * np.pi * np.arange(n_elements) / n_elements
    return centre + radius * np.column_stack([np.cos(phi), np.sin(phi), np.zeros_like(phi)])


def polyline_length(points: FloatArray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))


def _resample(x: FloatArray, z: FloatArray, n_elements: int) -> tuple[FloatArray, FloatArray]:
    """Points at equal arc length along a densely sampled planar curve."""
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(z)))])
    target = np.linspace(0.0, s[-1], n_elements + 1)
    return np.interp(target, s, x), np.interp(target, s, z)


def catenary(
    start: FloatArray, end: FloatArray, length: float, n_elements: int, seabed_z: float | None
) -> FloatArray:
    """Nodes at equal arc length on a catenary guess of unstretched length ``length`` [m].

    Raises
    ------
    ValueError
        If ``length`` is shorter than the distance between the ends.
    """
    chord = float(np.linalg.norm(end - start))
    if length < chord * (1.0 - 1e-9):
        raise ValueError(
            f"length = {length:g} m: expected at least the distance between the ends, "
            f"{chord:g} m"
        )
    horiz = end[:2] - start[:2]
    span = float(np.linalg.norm(horiz))
    dz = float(end[2] - start[2])
    if span < 1e-9 or length <= chord * (1.0 + 1e-9):
        return straight(start, end, n_elements)
    e_h = horiz / span
    dense = 2001
    # free-hanging catenary between (0, 0) and (span, dz)
    rhs = math.sqrt(length**2 - dz**2)

    def f(a: float) -> float:
        return 2.0 * a * math.sinh(min(span / (2.0 * a), 700.0)) - rhs

    a_lo, a_hi = span * 1e-3, span * 1e6
    while f(a_lo) < 0.0:  # pragma: no cover - only for extreme slack
        a_lo /= 10.0
    a = brentq(f, a_lo, a_hi, xtol=1e-10 * span)
    # z = a cosh((x - xm)/a) + c through both ends
    xm = span / 2.0 - a * math.asinh(dz / (2.0 * a * math.sinh(span / (2.0 * a))))
    c = -a * math.cosh(-xm / a)
    x = np.linspace(0.0, span, dense)
    z = a * np.cosh((x - xm) / a) + c
    z_abs = start[2] + z
    if seabed_z is not None and float(np.min(z_abs)) < seabed_z - 1e-6:
        x, z = _touchdown(start, end, length, span, dense, seabed_z)
    xs, zs = _resample(x, z, n_elements)
    out = np.empty((n_elements + 1, 3))
    out[:, :2] = start[:2] + xs[:, None] * e_h
    out[:, 2] = start[2] + zs
    out[0], out[-1] = start, end
    return out


def _touchdown(
    start: FloatArray, end: FloatArray, length: float, span: float, dense: int, seabed_z: float
) -> tuple[FloatArray, FloatArray]:
    """Planar (x from start, z from start) shape lying on the seabed from the lower end."""
    low_is_start = start[2] <= end[2]
    low, high = (start, end) if low_is_start else (end, start)
    h = float(high[2] - seabed_z)  # the suspended part rises from the bed to the high end
    h = max(h, 1e-9)
    grounded = float(max(0.0, low[2] - seabed_z))  # low end above the seabed: drop first
    # measured from the low end: suspended part over horizontal distance x_s
    def resid(a: float) -> float:
        xs = a * math.acosh(1.0 + h / a)
        s = a * math.sinh(xs / a)
        return (length - grounded - s + xs) - span

    longest = grounded + h + span  # hanging straight down, then laid out to the far end
    if length > longest * (1.0 + 1e-9):
        raise ValueError(
            f"length = {length:g} m: a line longer than its drop to the seabed plus its span "
            f"({longest:g} m) would lie slack on the seabed, which this initial shape cannot "
            f"lay; expected at most {longest:g} m (or move the anchor out)"
        )
    a_lo, a_hi = 1e-6 * span + 1e-9, 1e6 * span
    if resid(a_hi) < 0.0:
        # too short to touch down: a straight line is the best simple guess
        xq = np.linspace(0.0, span, dense)
        return xq, (end[2] - start[2]) * xq / span
    # within a hair of the longest length the root lies below a_lo: take the tautest shape
    a = a_lo if resid(a_lo) > 0.0 else brentq(resid, a_lo, a_hi)
    xs = a * math.acosh(1.0 + h / a)
    x_td = span - xs  # from the low end
    xq = np.linspace(0.0, span, dense)
    zq = np.where(xq <= x_td, seabed_z, seabed_z + a * (np.cosh(np.clip(xq - x_td, 0, None) / a)
                                                           - 1.0))
    if grounded > 0.0:
        zq[0] = low[2]
    if not low_is_start:
        xq = span - xq[::-1]
        zq = zq[::-1]
    return xq, zq - start[2]
