"""Influence of straight source segments of unit strength, in closed form, vectorised.

For a segment from ``a`` to ``b`` (length L, unit tangent t) the potential at a field
point P of a unit source density with the Green function G of
:mod:`floatline.hydro2d.green` is ``∫_0^L G(P; q(τ)) dτ``. Both parts are integrated
exactly:

* the Rankine parts ``ln r`` and ``−ln r'`` in local segment coordinates
  (ξ along t from ``a``, η normal to it, ``u = τ − ξ``)::

      ∫ ln r dτ = [ u ln √(u² + η²) − u + |η| atan(u/|η|) ]_{u=−ξ}^{L−ξ}
      ∂/∂ξ = ln(r_a / r_b),        ∂/∂η = β, the angle the segment subtends at P;

* the wave part: along the segment ``s = (z + ζ) + i(y − η)`` is linear in τ with
  ``c = ds/dτ = t_z − i t_y`` (|c| = 1), so with H' = F̃ and dF̃/ds = KF̃ − 1/s::

      ∫ F̃ dτ = (H_b − H_a)/c,   ∂/∂z ∫ F̃ dτ = (F̃_b − F̃_a)/c,   ∂/∂y = i(F̃_b − F̃_a)/c,
      ∫ e^{Ks} dτ = (e^{Ks_b} − e^{Ks_a})/(K c).

The wave functions are evaluated once per (field point, node) pair and differenced along
the segments, so a contour of n segments costs (n + 1) evaluations per field point.
All arrays are (n_field, n_segments); there is no loop over panels.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from floatline.hydro2d.green import wave_functions

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]
IntArray = NDArray[np.intp]


@dataclass(frozen=True)
class Segments:
    """Straight source segments given by node indices into a node array.

    Attributes
    ----------
    nodes : ndarray (n_nodes, 2)
        Node coordinates (y, z) [m] in the water-line frame (z = 0 still water, z <= 0).
    start, end : ndarray of int (n_segments,)
        Index of the first and last node of each segment.
    """

    nodes: FloatArray
    start: IntArray
    end: IntArray

    @property
    def a(self) -> FloatArray:
        return self.nodes[self.start]

    @property
    def b(self) -> FloatArray:
        return self.nodes[self.end]

    def mirrored(self) -> Segments:
        """The images across the centre line y = 0 (same node order)."""
        return Segments(self.nodes * np.array([-1.0, 1.0]), self.start, self.end)


def _log_integrals(
    points: FloatArray, a: FloatArray, b: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """∫ ln|P − q| dτ over segments a→b and the pieces of its gradient.

    Returns the integral (n_p, n_s) [m], ∂/∂ξ and ∂/∂η [-] and the local frame is implicit
    (tangent of each segment). ``points`` (n_p, 2), ``a``, ``b`` (n_s, 2).
    """
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    ty, tz = d[:, 0] / length, d[:, 1] / length
    rel_y = points[:, 0:1] - a[None, :, 0]
    rel_z = points[:, 1:2] - a[None, :, 1]
    xi = rel_y * ty + rel_z * tz
    eta = -rel_y * tz + rel_z * ty
    aeta = np.abs(eta)

    def primitive(u: FloatArray) -> FloatArray:
        rho2 = u * u + eta * eta
        with np.errstate(divide="ignore", invalid="ignore"):
            ulog = np.where(rho2 > 0.0, 0.5 * u * np.log(np.where(rho2 > 0, rho2, 1.0)), 0.0)
        return ulog - u + aeta * np.arctan2(u, aeta)

    integral = primitive(length - xi) - primitive(-xi)
    ra2 = xi * xi + eta * eta
    rb2 = (xi - length) ** 2 + eta * eta
    with np.errstate(divide="ignore"):
        d_xi = 0.5 * (np.log(ra2) - np.log(rb2))
    d_eta = np.arctan2(eta * length, xi * (xi - length) + eta * eta)
    return integral, d_xi, d_eta, np.stack([ty, tz])


def rankine_influence(
    points: FloatArray,
    segments: Segments,
    self_pairs: tuple[IntArray, IntArray] | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``∫ (ln r − ln r') dτ`` and its y- and z-gradient at ``points`` [m, -, -].

    ``self_pairs`` (rows, cols) mark the field points lying at the mid-point of their own
    segment; there the gradient is taken on the fluid side (to the right of the segment's
    direction), i.e. the subtended angle is −π.
    """
    a, b = segments.a, segments.b
    image = np.array([1.0, -1.0])
    pot_d, dxi_d, deta_d, t_d = _log_integrals(points, a, b)
    if self_pairs is not None:
        deta_d[self_pairs] = -np.pi
    pot_i, dxi_i, deta_i, t_i = _log_integrals(points, a * image, b * image)
    # gradient = dξ t + dη e_η with e_η = (−t_z, t_y)
    gy = dxi_d * t_d[0] - deta_d * t_d[1] - (dxi_i * t_i[0] - deta_i * t_i[1])
    gz = dxi_d * t_d[1] + deta_d * t_d[0] - (dxi_i * t_i[1] + deta_i * t_i[0])
    return pot_d - pot_i, gy, gz


def wave_influence(
    points: FloatArray,
    segments: Segments,
    k: float,
    potential: bool = True,
    gradient: bool = True,
) -> tuple[ComplexArray | None, ComplexArray | None, ComplexArray | None]:
    """Wave part ``−2 Re F̃ − 2πi Re e^{Ks}`` of G integrated over the segments.

    Returns the potential (n_p, n_s) [m] and the y- and z-gradients [-] (complex), each None
    when not asked for.
    """
    nodes = segments.nodes
    s = (points[:, 1:2] + nodes[None, :, 1]) + 1j * (points[:, 0:1] - nodes[None, :, 0])
    f_tilde, e_ks, h = wave_functions(s, k, need_h=potential)
    d = segments.b - segments.a
    length = np.hypot(d[:, 0], d[:, 1])
    c = (d[:, 1] - 1j * d[:, 0]) / length
    i0, i1 = segments.start, segments.end
    de = (e_ks[:, i1] - e_ks[:, i0]) / c
    pot: ComplexArray | None = None
    gy: ComplexArray | None = None
    gz: ComplexArray | None = None
    if potential:
        assert h is not None
        dh = (h[:, i1] - h[:, i0]) / c
        pot = np.asarray(-2.0 * dh.real - 2j * np.pi * de.real / k, dtype=np.complex128)
    if gradient:
        df = (f_tilde[:, i1] - f_tilde[:, i0]) / c
        gz = np.asarray(-2.0 * df.real - 2j * np.pi * de.real, dtype=np.complex128)
        gy = np.asarray(2.0 * df.imag + 2j * np.pi * de.imag, dtype=np.complex128)
    return pot, gy, gz


def curvature_correction(nodes: FloatArray, corner_angle: float) -> FloatArray:
    """Correction (n, n) to the normal-derivative matrix of n chords on a smooth curve [-].

    Constant-strength sources on the chords of a curved contour, collocated at the chord
    mid-points, carry an error of first order in the segment length: each chord misses the
    principal-value contribution of its own arc, κh/2 (the kernel ∂ln r/∂n_P tends to κ/2
    along a curve of curvature κ), and sees its neighbour as a chord kinked by the turning
    angle δ at the shared node instead of as an arc. Summed over all n nodes this is an
    O(1/n) error in the forces. To first order in δ the kinked neighbour chord of length
    h_k seen from the mid-point of chord i (length h_i) gives

        δ [ ln((h_i/2 + h_k)/(h_i/2)) + (h_i/2)/(h_i/2 + h_k) − 1 ],

    the arc gives κ h_k/2 with κ = 2δ/(h_i + h_k). The differences are added here for the
    nodes inside the polyline whose turning angle is below ``corner_angle`` [rad] (real
    corners, the keel and the water line are left alone; a single uncorrected node costs
    only O(1/n²)). With it a circle converges at second order.
    """
    d = np.diff(nodes, axis=0)
    h = np.hypot(d[:, 0], d[:, 1])
    n = len(h)
    corr = np.zeros((n, n))
    if n < 2:
        return corr
    cross = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    dot = np.sum(d[:-1] * d[1:], axis=1)
    delta = np.arctan2(cross, dot)  # turning angle at inner node j+1, > 0 convex (CCW)
    smooth = np.abs(delta) < corner_angle
    delta = np.where(smooth, delta, 0.0)
    hi, hk = h[:-1], h[1:]  # chords before and after each inner node
    kappa = 2.0 * delta / (hi + hk)

    def chord(h_field: FloatArray, h_nbr: FloatArray) -> FloatArray:
        half = 0.5 * h_field
        return np.log((half + h_nbr) / half) + half / (half + h_nbr) - 1.0

    j = np.arange(n - 1)
    # field chord j sees chord j+1 across node j+1, and chord j+1 sees chord j
    corr[j, j + 1] += kappa * hk / 2.0 - delta * chord(hi, hk)
    corr[j + 1, j] += kappa * hi / 2.0 - delta * chord(hk, hi)
    # own arc: mean curvature of the (smooth) end nodes
    k_sum = np.zeros(n)
    k_cnt = np.zeros(n)
    np.add.at(k_sum, j, kappa)
    np.add.at(k_cnt, j, smooth)
    np.add.at(k_sum, j + 1, kappa)
    np.add.at(k_cnt, j + 1, smooth)
    k_self = np.where(k_cnt > 0, k_sum / np.maximum(k_cnt, 1), 0.0)
    corr[np.arange(n), np.arange(n)] += k_self * h / 2.0
    return corr
