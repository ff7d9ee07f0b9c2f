"""Circular cross section: closed-form circular segment.

With R the radius, d the distance of the water line from the centre along the up-direction
(``floatline.sections.base``) and s = clip(d/R, −1, 1), the immersed part is a circular
segment of half-angle α = arccos(−s) ∈ [0, π], measured at the centre from the lowest point:

    A_S   = R² (α − sin α cos α)          L_W = 2 R α          b_w = 2 R sin α
    ∫u dA = −(2/3) R³ sin³α               (u: height above the centre along n)

so the centroid lies on the up-direction at u_B = −(2/3) R³ sin³α / A_S, and
r_B = u_B·(n_y, n_z). The roll stiffness K = c (b_w³/12 + ∫u dA) vanishes identically: the
buoyancy of a circle always acts through its centre.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from floatline.sections.base import (
    BLOCK_VALUES,
    TINY,
    FloatArray,
    Immersion,
    broadcast_poses,
    clamp,
    darea_from_waterline,
    evaluate,
    normalise,
)

#: Below this half-angle [rad] α − sinα cosα is summed as a series (avoids cancellation).
_SERIES_ALPHA = 0.1


def _segment_area_factor(alpha: FloatArray, s: FloatArray, sin_a: FloatArray) -> FloatArray:
    """α − sin α cos α = α + s·sin α, by its Taylor series in x = 2α for small α."""
    direct = alpha + s * sin_a
    small = alpha < _SERIES_ALPHA
    if small.any():
        x = 2.0 * alpha[small]
        x2 = x * x
        # (x − sin x)/2 = x³/12 − x⁵/240 + x⁷/10080 − x⁹/725760 + x¹¹/79833600 − ...
        series = (
            x2
            * x
            * (
                1.0 / 12.0
                - x2
                * (1.0 / 240.0 - x2 * (1.0 / 10080.0 - x2 * (1.0 / 725760.0 - x2 / 79833600.0)))
            )
        )
        direct[small] = series
    return direct


class Circle:
    """Circular cross section (hollow pipes included: hydrodynamically only the outside counts).

    Parameters
    ----------
    diameter : float
        Outer diameter D [m], > 0.

    Attributes
    ----------
    area : float
        π D²/4 [m^2].
    breadth, height : float
        Both D [m] (Ormberg 1991).
    perimeter : float
        π D [m].
    radius : float
        D/2 [m].
    centroid : tuple of float
        (0, 0): the centre is the geometric centre.
    axisymmetric : bool
        True: every pressure on the outline passes through the centre, so the load model
        gives a circle no pressure moment about it (:mod:`floatline.loads.strip`).
    """

    axisymmetric = True

    def __init__(self, diameter: float) -> None:
        d = float(diameter)
        if not (math.isfinite(d) and d > 0.0):
            raise ValueError(f"Circle diameter = {diameter!r}: expected a finite number > 0 [m]")
        self.diameter = d
        self.radius = 0.5 * d
        self.area = math.pi * self.radius**2
        self.breadth = d
        self.height = d
        self.perimeter = math.pi * d
        self.centroid = (0.0, 0.0)

    def __repr__(self) -> str:
        return f"Circle(diameter={self.diameter!r})"

    def half_outline(self, n: int = 1025) -> FloatArray:
        """(n, 2) points (y >= 0, z) [m] on the circle from the keel to the top.

        Parameters
        ----------
        n : int
            Number of points, >= 3; they are equally spaced in angle, so the inscribed
            polygon (mirrored) has 2n − 2 vertices. The default 1025 gives 2048 vertices,
            whose area is short of the circle's by 1 − sin(2π/2048)/(2π/2048) ≈ 1.6·10⁻⁶.
            The Frank tables are computed on this polygon, so it must not be what limits
            their accuracy: against Ursell's solution for the half-immersed circle at
            ω²R/g = 3 to 5, the heave damping on a 128-gon stayed 0.5 to 1.3 % off however
            many segments, while on the 2048-gon it is within 0.005 % at 160 segments and
            0.06 to 0.19 % at the default 40.
        """
        if n < 3:
            raise ValueError(f"n = {n!r}: expected at least 3 points on the half outline")
        theta = np.linspace(-0.5 * np.pi, 0.5 * np.pi, n)
        pts = np.column_stack([self.radius * np.cos(theta), self.radius * np.sin(theta)])
        pts[0, 0] = 0.0
        pts[-1, 0] = 0.0
        return pts

    def immersion(self, z_rel: ArrayLike, t23: ArrayLike = 0.0, t33: ArrayLike = 1.0) -> Immersion:
        """Immersed segment for poses (broadcast arrays).

        Parameters
        ----------
        z_rel : array_like
            Height of the centre above the local wave surface Z_rel [m].
        t23, t33 : array_like
            Global-Z components of the local axes i2, i3 [-] (norm = cos pitch).

        Returns
        -------
        Immersion
            See :class:`floatline.sections.Immersion`; ``roll_stiffness`` is exactly 0.
        """
        return evaluate(
            None,
            broadcast_poses(z_rel, t23, t33),
            self.radius,
            block=4 * BLOCK_VALUES,
            raw_kernel=self._raw_kernel,
        )

    def _raw_kernel(
        self, z: FloatArray, t23: FloatArray, t33: FloatArray, out: list[FloatArray]
    ) -> None:
        """The closed form on raw poses, in place in ``out`` (the hot path)."""
        area, wetted, y_b, z_b, waterline, darea, roll = out
        c2 = t23 * t23 + t33 * t33
        if (c2 == 0.0).any():  # a vertical element somewhere in the block: general path
            values = self._kernel(*normalise(z, t23, t33, self.radius))
            for o, v in zip(out, values, strict=True):
                o[...] = v
            return
        r = self.radius
        inv_c = np.sqrt(np.atleast_1d(c2))
        np.divide(1.0, inv_c, out=inv_c)
        s = np.multiply(z, inv_c)
        s /= -r  # a division, so that Z_rel = ±R with c = 1 gives s = ∓1 exactly (tangency)
        clamp(s, -1.0, 1.0, out=s)  # d/R; beyond ±1 the circle is wholly wet or dry
        sin_a = np.subtract(1.0, s, out=waterline)
        sin_a *= 1.0 + s
        np.sqrt(sin_a, out=sin_a)
        alpha = np.negative(s, out=wetted)
        np.arccos(alpha, out=alpha)
        np.multiply(s, sin_a, out=area)
        area += alpha
        small = alpha < _SERIES_ALPHA
        if small.any():
            area[small] = _segment_area_factor(alpha[small], s[small], sin_a[small])
        area *= r * r
        np.minimum(area, self.area, out=area)  # α + s sin α may pass π by an ulp
        u_b = np.multiply(sin_a, sin_a, out=s)
        u_b *= sin_a
        u_b *= -2.0 / 3.0 * r**3
        u_b /= np.maximum(area, TINY)
        u_b *= inv_c
        np.multiply(u_b, t23, out=y_b)
        np.multiply(u_b, t33, out=z_b)
        wetted *= 2.0 * r
        waterline *= 2.0 * r
        np.multiply(waterline, inv_c, out=darea)
        np.negative(darea, out=darea)
        roll[...] = 0.0

    def _kernel(
        self, c: FloatArray, n_y: FloatArray, n_z: FloatArray, d: FloatArray
    ) -> tuple[FloatArray | float, ...]:
        r = self.radius
        s = clamp(d / r, -1.0, 1.0)
        sin_a = np.sqrt((1.0 - s) * (1.0 + s))
        alpha = np.arccos(-s)
        area = _segment_area_factor(alpha, s, sin_a)
        area *= r * r
        np.minimum(area, self.area, out=area)  # α + s sin α may pass π by an ulp
        # u_B = ∫u dA / A_S; where A_S = 0 the first moment is 0 too, and so is r_B.
        u_b = sin_a * sin_a
        u_b *= sin_a
        u_b *= -2.0 / 3.0 * r**3
        u_b /= np.maximum(area, TINY)
        waterline = (2.0 * r) * sin_a
        alpha *= 2.0 * r
        return (
            area,
            alpha,
            u_b * n_y,
            u_b * n_z,
            waterline,
            darea_from_waterline(waterline, c),
            0.0,
        )
