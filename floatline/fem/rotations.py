"""Finite rotations on arrays: skew matrices, the exponential and logarithm of SO(3).

Every function works on a batch: rotation vectors have shape ``(n, 3)``, rotation matrices
``(n, 3, 3)``. Nodal rotations are updated with the exponential map from the *left*
(spatial, incremental rotation vector ``dtheta`` in global axes)::

    R_new = exp(skew(dtheta)) @ R

which is exact for any size of increment; there is no additive update of angles.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: Below this angle [rad] the series expansions replace the closed forms.
_SMALL = 1e-4


def skew(v: FloatArray) -> FloatArray:
    """Skew-symmetric matrices ``S`` with ``S @ a = v x a``, shape ``v.shape + (3,)``."""
    v = np.asarray(v, dtype=float)
    s = np.zeros(v.shape + (3,))
    s[..., 0, 1] = -v[..., 2]
    s[..., 0, 2] = v[..., 1]
    s[..., 1, 0] = v[..., 2]
    s[..., 1, 2] = -v[..., 0]
    s[..., 2, 0] = -v[..., 1]
    s[..., 2, 1] = v[..., 0]
    return s


def exp_so3(theta: FloatArray) -> FloatArray:
    """Rotation matrices from rotation vectors (Rodrigues' formula).

    ``R = I + sin(a)/a S + (1 - cos a)/a^2 S^2`` with ``a = |theta|`` and ``S = skew(theta)``.

    Parameters
    ----------
    theta : array (..., 3)
        Rotation vectors [rad].
    """
    theta = np.asarray(theta, dtype=float)
    a2 = np.einsum("...i,...i->...", theta, theta)
    a = np.sqrt(a2)
    small = a < _SMALL
    a_safe = np.where(small, 1.0, a)
    c1 = np.where(small, 1.0 - a2 / 6.0, np.sin(a_safe) / a_safe)
    c2 = np.where(small, 0.5 - a2 / 24.0, (1.0 - np.cos(a_safe)) / a_safe**2)
    s = skew(theta)
    eye = np.broadcast_to(np.eye(3), s.shape)
    return eye + c1[..., None, None] * s + c2[..., None, None] * (s @ s)


def log_so3(r: FloatArray) -> FloatArray:
    """Rotation vectors of rotation matrices, angle in [0, pi].

    Goes through the unit quaternion (Shepperd's choice of the largest pivot), so it is
    accurate near 0 and near pi alike.

    Parameters
    ----------
    r : array (..., 3, 3)
        Proper orthogonal matrices.
    """
    r = np.asarray(r, dtype=float)
    shape = r.shape[:-2]
    m = r.reshape(-1, 3, 3)
    tr = m[:, 0, 0] + m[:, 1, 1] + m[:, 2, 2]
    c = 0.5 * (tr - 1.0)
    if np.all(c > -0.99):
        # fast path away from pi: theta = a / (2 sin a) axial(R - R^T), series near 0
        ax = np.stack(
            [m[:, 2, 1] - m[:, 1, 2], m[:, 0, 2] - m[:, 2, 0], m[:, 1, 0] - m[:, 0, 1]], 1
        )
        a = np.arccos(np.clip(c, -1.0, 1.0))
        small = a < 1e-4
        a_s = np.where(small, 1.0, a)
        f = np.where(small, 0.5 + a * a / 12.0, a_s / (2.0 * np.sin(a_s)))
        return (ax * f[:, None]).reshape(shape + (3,))

    cand = np.stack([tr, m[:, 0, 0], m[:, 1, 1], m[:, 2, 2]], axis=1)
    k = np.argmax(cand, axis=1)
    q = np.empty((m.shape[0], 4))  # w, x, y, z
    # case 0: w largest
    w = np.sqrt(np.maximum(1.0 + tr, 0.0)) / 2.0
    i0 = k == 0
    q[i0, 0] = w[i0]
    q[i0, 1] = (m[i0, 2, 1] - m[i0, 1, 2]) / (4.0 * w[i0])
    q[i0, 2] = (m[i0, 0, 2] - m[i0, 2, 0]) / (4.0 * w[i0])
    q[i0, 3] = (m[i0, 1, 0] - m[i0, 0, 1]) / (4.0 * w[i0])
    for axis in range(3):
        sel = k == axis + 1
        if not np.any(sel):
            continue
        i, j, l = axis, (axis + 1) % 3, (axis + 2) % 3
        s = np.sqrt(np.maximum(1.0 + m[sel, i, i] - m[sel, j, j] - m[sel, l, l], 0.0)) * 2.0
        q[sel, 0] = (m[sel, l, j] - m[sel, j, l]) / s
        q[sel, 1 + i] = s / 4.0
        q[sel, 1 + j] = (m[sel, j, i] + m[sel, i, j]) / s
        q[sel, 1 + l] = (m[sel, l, i] + m[sel, i, l]) / s
    # the shortest rotation: w >= 0
    q[q[:, 0] < 0] *= -1.0
    vn = np.linalg.norm(q[:, 1:], axis=1)
    angle = 2.0 * np.arctan2(vn, q[:, 0])
    small = vn < 1e-12
    factor = np.where(small, 2.0, angle / np.where(small, 1.0, vn))
    return (q[:, 1:] * factor[:, None]).reshape(shape + (3,))


def tangent_operator(theta: FloatArray) -> FloatArray:
    """``T_s(theta)``: the left spin of ``R = exp(skew(theta))``, ``dR R^T = skew(T_s dtheta)``.

    ``T_s = I + (1 - cos a)/a^2 S + (a - sin a)/a^3 S^2`` with ``S = skew(theta)``.
    """
    theta = np.asarray(theta, dtype=float)
    a2 = np.einsum("...i,...i->...", theta, theta)
    a = np.sqrt(a2)
    small = a < _SMALL
    a_s = np.where(small, 1.0, a)
    c1 = np.where(small, 0.5 - a2 / 24.0, (1.0 - np.cos(a_s)) / a_s**2)
    c2 = np.where(small, 1.0 / 6.0 - a2 / 120.0, (a_s - np.sin(a_s)) / a_s**3)
    s = skew(theta)
    eye = np.broadcast_to(np.eye(3), s.shape)
    return eye + c1[..., None, None] * s + c2[..., None, None] * (s @ s)


def inverse_tangent_operator(theta: FloatArray) -> FloatArray:
    """``T_s^{-1}(theta)``: maps a left spin ``dw`` (``dR R^T = skew(dw)``) to ``dtheta``.

    ``T_s^{-1} = (a/2)/tan(a/2) I + (1 - (a/2)/tan(a/2)) e e^T - 1/2 skew(theta)``,
    ``e = theta/a`` (Battini & Pacoste 2002, eq. 9).
    """
    theta = np.asarray(theta, dtype=float)
    a2 = np.einsum("...i,...i->...", theta, theta)
    a = np.sqrt(a2)
    small = a < _SMALL
    half = np.where(small, 1.0, a / 2.0)
    c = np.where(small, 1.0 - a2 / 12.0, half / np.tan(half))
    # (1 - c) e e^T = (1 - c)/a^2 theta theta^T ; (1 - c)/a^2 -> 1/12 for small a
    d = np.where(small, 1.0 / 12.0 + a2 / 720.0, (1.0 - c) / np.where(small, 1.0, a2))
    eye = np.broadcast_to(np.eye(3), theta.shape + (3,))
    return (
        c[..., None, None] * eye
        + d[..., None, None] * np.einsum("...i,...j->...ij", theta, theta)
        - 0.5 * skew(theta)
    )


def moment_correction(theta: FloatArray, m: FloatArray) -> FloatArray:
    """Derivative of ``T_s^{-T}(theta) m`` with respect to ``theta`` at fixed ``m``.

    Returned matrix is ``d(T_s^{-T} m)/dtheta`` (Battini & Pacoste 2002, eq. 22 without the
    trailing ``T_s^{-1}``)::

        eta [theta m^T - 2 m theta^T + (theta.m) I] + mu S^2 m theta^T - 1/2 skew(m)

    with ``eta = (sin(a/2) - (a/2) cos(a/2)) / (a^2 sin(a/2))`` and
    ``mu = (a (a + sin a) - 8 sin^2(a/2)) / (4 a^4 sin^2(a/2))``.
    """
    theta = np.asarray(theta, dtype=float)
    m = np.asarray(m, dtype=float)
    a2 = np.einsum("...i,...i->...", theta, theta)
    a = np.sqrt(a2)
    small = a < 1e-2
    a_s = np.where(small, 1.0, a)
    h = a_s / 2.0
    eta = np.where(
        small, 1.0 / 12.0 + a2 / 720.0, (np.sin(h) - h * np.cos(h)) / (a_s**2 * np.sin(h))
    )
    mu = np.where(
        small,
        1.0 / 360.0 + a2 / 7560.0,
        (a_s * (a_s + np.sin(a_s)) - 8.0 * np.sin(h) ** 2) / (4.0 * a_s**4 * np.sin(h) ** 2),
    )
    tm = np.einsum("...i,...i->...", theta, m)
    eye = np.broadcast_to(np.eye(3), theta.shape + (3,))
    s = skew(theta)
    ssm = np.einsum("...ij,...j->...i", s @ s, m)
    return (
        eta[..., None, None]
        * (
            np.einsum("...i,...j->...ij", theta, m)
            - 2.0 * np.einsum("...i,...j->...ij", m, theta)
            + tm[..., None, None] * eye
        )
        + mu[..., None, None] * np.einsum("...i,...j->...ij", ssm, theta)
        - 0.5 * skew(m)
    )


def exp_and_tangent(theta: FloatArray) -> tuple[FloatArray, FloatArray]:
    """``exp(skew(theta))`` and ``T_s(theta)`` of one rotation vector (3,), together.

    The formulas of :func:`exp_so3` and :func:`tangent_operator` (the same series below
    :data:`_SMALL`), in scalar arithmetic: for the few prescribed nodes of a model, where the
    batched functions' array overhead would dominate.
    """
    x, y, z = (float(v) for v in theta)
    a2 = x * x + y * y + z * z
    if a2 < _SMALL * _SMALL:
        e1, e2 = 1.0 - a2 / 6.0, 0.5 - a2 / 24.0
        t2 = 1.0 / 6.0 - a2 / 120.0
    else:
        a = math.sqrt(a2)
        sin_a, cos_a = math.sin(a), math.cos(a)
        e1, e2 = sin_a / a, (1.0 - cos_a) / a2
        t2 = (a - sin_a) / (a2 * a)
    # skew(θ)² = θ θ^T − a² I, so  exp = (1 − e2 a²) I + e1 skew(θ) + e2 θ θ^T  and
    # T_s = (1 − t2 a²) I + e2 skew(θ) + t2 θ θ^T  (T_s's first coefficient (1 − cos a)/a²
    # is exp's second), entry by entry: two array constructions instead of ten operations
    d_r, d_t = 1.0 - e2 * a2, 1.0 - t2 * a2
    xy, xz, yz = x * y, x * z, y * z
    rot = np.array([
        [d_r + e2 * x * x, e2 * xy - e1 * z, e2 * xz + e1 * y],
        [e2 * xy + e1 * z, d_r + e2 * y * y, e2 * yz - e1 * x],
        [e2 * xz - e1 * y, e2 * yz + e1 * x, d_r + e2 * z * z],
    ])
    tan = np.array([
        [d_t + t2 * x * x, t2 * xy - e2 * z, t2 * xz + e2 * y],
        [t2 * xy + e2 * z, d_t + t2 * y * y, t2 * yz - e2 * x],
        [t2 * xz - e2 * y, t2 * yz + e2 * x, d_t + t2 * z * z],
    ])
    return rot, tan


def cross3(a: FloatArray, b: FloatArray) -> FloatArray:
    """a × b of two 3-vectors, written out: ``np.cross`` spends about 10 µs a call on its
    axis handling, which dominates where a few vectors are crossed at a time."""
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])
