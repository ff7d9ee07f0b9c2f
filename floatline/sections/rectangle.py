"""Rectangular cross section: closed-form clip of a rectangle by a half-plane, any roll.

Reduction. The rectangle |y| <= b/2, |z| <= h/2 is symmetric under y → −y and z → −z, so
the up-direction n is first reflected into the quadrant n_y, n_z >= 0 (the signs come back
on the first moments), and then, if n_y > n_z, the axes y and z are exchanged. In the
reduced frame (y', z') the rectangle is |y'| <= a, |z'| <= e and the up-direction is (p, q)
with 0 <= p <= q, q >= 1/√2, so the water line z' = λ − μ y' with μ = p/q ∈ [0, 1] and
λ = d/q is never steep.

Columns. The immersed part of the column at y' is −e <= z' < g(y') with
g = clip(λ − μ y', −e, e). The line meets z' = e at y1 = (λ − e)/μ and z' = −e at
y2 = (λ + e)/μ; with y1c, y2c those clipped to [−a, a] (±a when μ = 0):

* y' in [−a, y1c]: full columns, height 2e;
* y' in [y1c, y2c]: columns up to the water line, g linear from g1 = g(y1c) to g2 = g(y2c);
* y' in [y2c, a]: dry.

Integrating the three pieces exactly gives

    A_S   = 2e (y1c + a) + L (ḡ + e)                       L = y2c − y1c, ḡ = (g1 + g2)/2
    ∫y' dA = e (y1c² − a²) + L/6 [y1c (2G1 + G2) + y2c (G1 + 2G2)]    G = g + e
    ∫z' dA = L/2 [(g1² + g1 g2 + g2²)/3 − e²]
    L_W   = (y1c + a) + (y2c + a) + (g(−a) + e) + (g(a) + e)   (top, bottom, two sides)
    b_w   = L / q,   I_w = (v2³ − v1³)/3,   v = (y' − p d)/q at y1c and y2c,

and K = c (I_w + p ∫y' dA + q ∫z' dA) (see :class:`~floatline.sections.Immersion`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from floatline.sections.base import (
    TINY,
    FloatArray,
    Immersion,
    broadcast_poses,
    clamp,
    darea_from_waterline,
    evaluate,
)


class Rectangle:
    """Rectangular cross section centred on its geometric centre.

    Parameters
    ----------
    breadth : float
        Breadth b along local y [m], > 0.
    height : float
        Height h along local z [m], > 0.

    Attributes
    ----------
    area : float
        b·h [m^2].
    breadth, height : float
        b and h [m] (Ormberg 1991).
    perimeter : float
        2 (b + h) [m].
    centroid : tuple of float
        (0, 0).
    """

    def __init__(self, breadth: float, height: float) -> None:
        for name, value in (("breadth", breadth), ("height", height)):
            v = float(value)
            if not (math.isfinite(v) and v > 0.0):
                raise ValueError(f"Rectangle {name} = {value!r}: expected a finite number > 0 [m]")
        self.breadth = float(breadth)
        self.height = float(height)
        self.area = self.breadth * self.height
        self.perimeter = 2.0 * (self.breadth + self.height)
        self.centroid = (0.0, 0.0)

    def __repr__(self) -> str:
        return f"Rectangle(breadth={self.breadth!r}, height={self.height!r})"

    def half_outline(self) -> FloatArray:
        """(4, 2) points (y >= 0, z) [m]: keel centre, bottom corner, top corner, top centre."""
        a, e = 0.5 * self.breadth, 0.5 * self.height
        return np.array([[0.0, -e], [a, -e], [a, e], [0.0, e]])

    def immersion(self, z_rel: ArrayLike, t23: ArrayLike = 0.0, t33: ArrayLike = 1.0) -> Immersion:
        """Immersed part for poses (broadcast arrays), exact for any roll.

        Parameters
        ----------
        z_rel : array_like
            Height of the centre above the local wave surface Z_rel [m].
        t23, t33 : array_like
            Global-Z components of the local axes i2, i3 [-] (norm = cos pitch).
        """
        extent = 0.5 * math.hypot(self.breadth, self.height)
        return evaluate(self._kernel, broadcast_poses(z_rel, t23, t33), extent)

    def _kernel(
        self, c: FloatArray, n_y: FloatArray, n_z: FloatArray, d: FloatArray
    ) -> tuple[FloatArray | float, ...]:
        a0, e0 = 0.5 * self.breadth, 0.5 * self.height
        ay = np.abs(n_y)
        az = np.abs(n_z)
        swap = ay > az
        p = np.where(swap, az, ay)
        q = np.where(swap, ay, az)
        a = np.where(swap, e0, a0)
        e = np.where(swap, a0, e0)
        inv_q = 1.0 / q
        mu = p * inv_q
        lam = d * inv_q
        steep = mu > 0.0
        with np.errstate(over="ignore"):
            y1 = np.divide(lam - e, mu, out=np.where(lam > e, a, -a), where=steep)
            y2 = np.divide(lam + e, mu, out=np.where(lam > -e, a, -a), where=steep)
        neg_a, neg_e = -a, -e
        clamp(y1, neg_a, a, out=y1)
        clamp(y2, neg_a, a, out=y2)
        g1 = clamp(lam - mu * y1, neg_e, e)
        g2 = clamp(lam - mu * y2, neg_e, e)
        length = y2 - y1
        big_g1 = g1 + e
        big_g2 = g2 + e
        area = 2.0 * e * (y1 + a) + 0.5 * length * (big_g1 + big_g2)
        qy = e * (y1 * y1 - a * a) + length / 6.0 * (
            y1 * (2.0 * big_g1 + big_g2) + y2 * (big_g1 + 2.0 * big_g2)
        )
        qz = 0.5 * length * ((g1 * g1 + g1 * g2 + g2 * g2) / 3.0 - e * e)
        g_left = clamp(lam + mu * a, neg_e, e)
        g_right = clamp(lam - mu * a, neg_e, e)
        # grouped so that a submerged box gives exactly 4a + 4e = 2 (b + h), one rounding
        wetted = ((y1 + a) + (y2 + a)) + ((g_left + e) + (g_right + e))
        waterline = length * inv_q
        v1 = (y1 - p * d) * inv_q
        v2 = (y2 - p * d) * inv_q
        i_w = (v2 * v2 * v2 - v1 * v1 * v1) / 3.0
        roll = c * (i_w + p * qy + q * qz)
        qy_out = np.where(swap, qz, qy)
        qz_out = np.where(swap, qy, qz)
        # undo the reflection: multiply by sign(n_y), sign(n_z) (for n = ±0 the reduced
        # first moment is exactly 0 by symmetry, so the sign given to it does not matter)
        np.copysign(qy_out, qy_out * n_y, out=qy_out)
        np.copysign(qz_out, qz_out * n_z, out=qz_out)
        inv_area = 1.0 / np.maximum(area, TINY)
        return (
            area,
            wetted,
            qy_out * inv_area,
            qz_out * inv_area,
            waterline,
            darea_from_waterline(waterline, c),
            roll,
        )
