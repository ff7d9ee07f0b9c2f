"""Compiled (numba) helpers of the assembly and of frame rotations; numpy paths are the reference.

* :func:`scatter_add`: ``out[pos[i]] += w[i] * keep[i] * scale`` (one pass, no temporary);
* :func:`add_scaled`: ``y += scale * x``, the parts of one group summed contiguously before
  their one scatter;
* :func:`rotate_to_global` (:func:`add_rotated` adds it): ``L^T A L`` per element with
  ``L = blockdiag(T, ..., T)``,
  done block by block (3x3), two 3x3 products per block instead of two d x d ones
  (hose-200's three stacked hook matrices, 300 of 12 x 12: 94 -> 48 µs with T and each
  block in scalars and zero blocks skipped);
* :func:`element_matvec`: ``y[dofs] += A_e x[dofs]`` for batched element matrices;
* :func:`scatter_element_loads`: element load vectors turned to global axes and summed.

This module imports numba; callers import it only when numba is installed.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from floatline.kernel_cache import refresh_kernel_caches

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first


@njit(cache=True)
def scatter_add(pos: Any, w: Any, keep: Any, scale: float, out: Any) -> None:  # pragma: no cover
    for i in range(pos.shape[0]):
        out[pos[i]] += w[i] * keep[i] * scale


@njit(cache=True)
def add_element_vectors(dofs: Any, values: Any, out: Any) -> None:  # pragma: no cover
    """``out[dofs_e] += values_e`` for element vectors ``values`` (n, k)."""
    for e in range(dofs.shape[0]):
        for i in range(dofs.shape[1]):
            out[dofs[e, i]] += values[e, i]


@njit(cache=True)
def add_scaled(y: Any, x: Any, scale: float) -> None:  # pragma: no cover - compiled
    """``y += scale * x`` on flat arrays (the parts of one group summed before a scatter)."""
    for i in range(y.size):
        y[i] += scale * x[i]


@njit(cache=True, inline="always")
def _turn(a: Any, t: Any, out: Any, add: bool) -> None:  # pragma: no cover - compiled
    """L_e^T a_e L_e block by block, written to ``out`` or (``add``) added to it."""
    n = a.shape[0]
    n_frames = t.shape[0]  # a may stack several matrices per element: a[k n_frames + e]
    nb = a.shape[1] // 3
    for m in range(n):
        e = m % n_frames
        t00, t01, t02 = t[e, 0, 0], t[e, 0, 1], t[e, 0, 2]
        t10, t11, t12 = t[e, 1, 0], t[e, 1, 1], t[e, 1, 2]
        t20, t21, t22 = t[e, 2, 0], t[e, 2, 1], t[e, 2, 2]
        for bi in range(nb):
            r0 = 3 * bi
            for bj in range(nb):
                c0 = 3 * bj
                a00, a01, a02 = a[m, r0, c0], a[m, r0, c0 + 1], a[m, r0, c0 + 2]
                a10, a11, a12 = a[m, r0 + 1, c0], a[m, r0 + 1, c0 + 1], a[m, r0 + 1, c0 + 2]
                a20, a21, a22 = a[m, r0 + 2, c0], a[m, r0 + 2, c0 + 1], a[m, r0 + 2, c0 + 2]
                if (a00 == 0.0 and a01 == 0.0 and a02 == 0.0 and a10 == 0.0 and a11 == 0.0
                        and a12 == 0.0 and a20 == 0.0 and a21 == 0.0 and a22 == 0.0):
                    if not add:
                        for i in range(3):
                            for j in range(3):
                                out[m, r0 + i, c0 + j] = 0.0
                    continue
                # W = A_b T
                w00 = a00 * t00 + a01 * t10 + a02 * t20
                w01 = a00 * t01 + a01 * t11 + a02 * t21
                w02 = a00 * t02 + a01 * t12 + a02 * t22
                w10 = a10 * t00 + a11 * t10 + a12 * t20
                w11 = a10 * t01 + a11 * t11 + a12 * t21
                w12 = a10 * t02 + a11 * t12 + a12 * t22
                w20 = a20 * t00 + a21 * t10 + a22 * t20
                w21 = a20 * t01 + a21 * t11 + a22 * t21
                w22 = a20 * t02 + a21 * t12 + a22 * t22
                # T^T W
                b = (t00 * w00 + t10 * w10 + t20 * w20, t00 * w01 + t10 * w11 + t20 * w21,
                     t00 * w02 + t10 * w12 + t20 * w22, t01 * w00 + t11 * w10 + t21 * w20,
                     t01 * w01 + t11 * w11 + t21 * w21, t01 * w02 + t11 * w12 + t21 * w22,
                     t02 * w00 + t12 * w10 + t22 * w20, t02 * w01 + t12 * w11 + t22 * w21,
                     t02 * w02 + t12 * w12 + t22 * w22)
                for i in range(3):
                    for j in range(3):
                        if add:
                            out[m, r0 + i, c0 + j] += b[3 * i + j]
                        else:
                            out[m, r0 + i, c0 + j] = b[3 * i + j]


@njit(cache=True)
def rotate_to_global(a: Any, t: Any, out: Any) -> None:  # pragma: no cover - compiled
    """out_e = L_e^T a_e L_e, L_e = blockdiag(T_e, ...): per 3x3 block T^T (A_b T), in two
    3x3 products (54 multiply-adds a block) with T and the block held in scalars; an
    all-zero block (the rotational rows of added mass, say) stays zero without them.
    ``a`` may hold several matrices per element, stacked: matrix m has the frame
    m mod n_frames."""
    _turn(a, t, out, False)


@njit(cache=True)
def add_rotated(a: Any, t: Any, out: Any) -> None:  # pragma: no cover - compiled
    """out_e += L_e^T a_e L_e, as :func:`rotate_to_global` (``out`` (n, d, d))."""
    _turn(a, t, out, True)


@njit(cache=True)
def scatter_element_loads(load: Any, frame: Any, dofs: Any, scale: float,
                          out: Any) -> None:  # pragma: no cover - compiled
    """``out[dofs_e] += scale T_e^T s_e``: element load vectors ``load`` (n, d) in the
    element frames ``frame`` (n, 3, 3), turned to global axes 3-block by 3-block and summed
    into the global vector."""
    for e in range(load.shape[0]):
        for blk in range(load.shape[1] // 3):
            s0 = load[e, 3 * blk]
            s1 = load[e, 3 * blk + 1]
            s2 = load[e, 3 * blk + 2]
            for i in range(3):
                out[dofs[e, 3 * blk + i]] += scale * (
                    s0 * frame[e, 0, i] + s1 * frame[e, 1, i] + s2 * frame[e, 2, i])


@njit(cache=True)
def element_matvec(a: Any, dofs: Any, x: Any, scale: float, y: Any) -> None:  # pragma: no cover
    n, k = dofs.shape
    for e in range(n):
        for i in range(k):
            s = 0.0
            for j in range(k):
                s += a[e, i, j] * x[dofs[e, j]]
            y[dofs[e, i]] += scale * s


@njit(cache=True)
def framed_matvec(a: Any, t: Any, dofs: Any, x: Any, scale: float,
                  y: Any) -> None:  # pragma: no cover - compiled
    """``y += scale L_e^T a_e L_e x_e`` for element matrices ``a`` (n, d, d) in element axes,
    L_e = blockdiag(T_e, ...): the vector turned into element axes and back, not the
    matrix (2 d 3 multiply-adds for the turns against 2 d² 3 for the matrix)."""
    n, k = dofs.shape
    nb = k // 3
    xl = np.empty(k)
    yl = np.empty(k)
    for e in range(n):
        for b in range(nb):
            x0 = x[dofs[e, 3 * b]]
            x1 = x[dofs[e, 3 * b + 1]]
            x2 = x[dofs[e, 3 * b + 2]]
            for i in range(3):
                xl[3 * b + i] = t[e, i, 0] * x0 + t[e, i, 1] * x1 + t[e, i, 2] * x2
        for i in range(k):
            s = 0.0
            for j in range(k):
                s += a[e, i, j] * xl[j]
            yl[i] = s
        for b in range(nb):
            y0, y1, y2 = yl[3 * b], yl[3 * b + 1], yl[3 * b + 2]
            for i in range(3):
                y[dofs[e, 3 * b + i]] += scale * (t[e, 0, i] * y0 + t[e, 1, i] * y1
                                                  + t[e, 2, i] * y2)


@njit(cache=True)
def bar_kernel(
    pos: Any,
    conn: Any,
    ea: Any,
    l0: Any,
    no_comp: Any,
    slack_ratio: float,
    band: float,
    tangent: bool,
    direction: Any,
    length: Any,
    tension: Any,
    slack: Any,
    f: Any,
    k: Any,
) -> None:  # pragma: no cover - compiled
    """Bar forces and tangents (see floatline.fem.bar); same results as the numpy path."""
    for e in range(conn.shape[0]):
        a = conn[e, 0]
        b = conn[e, 1]
        d0 = pos[b, 0] - pos[a, 0]
        d1 = pos[b, 1] - pos[a, 1]
        d2 = pos[b, 2] - pos[a, 2]
        ln = (d0 * d0 + d1 * d1 + d2 * d2) ** 0.5
        length[e] = ln
        if ln <= 0.0:  # collapsed: the caller raises CollapsedElementError (no division)
            for i in range(3):
                direction[e, i] = 0.0
            tension[e] = 0.0
            slack[e] = True
            for i in range(6):
                f[e, i] = 0.0
                if tangent:
                    for j in range(6):
                        k[e, i, j] = 0.0
            continue
        ev = (d0 / ln, d1 / ln, d2 / ln)
        for i in range(3):
            direction[e, i] = ev[i]
        eps = ln / l0[e] - 1.0
        t = ea[e] * eps
        dn = ea[e]  # dN / d(strain)
        sl = no_comp[e] and eps < 0.0
        slack[e] = sl
        if sl:
            t = 0.0
            dn = slack_ratio * ea[e]
        elif no_comp[e] and band > 0.0:
            if eps < 2.0 * band:
                t = ea[e] * eps * eps / (4.0 * band)
                dn = max(ea[e] * eps / (2.0 * band), slack_ratio * ea[e])
            else:
                t = ea[e] * (eps - band)
        tension[e] = t
        for i in range(3):
            f[e, i] = -t * ev[i]
            f[e, 3 + i] = t * ev[i]
        if tangent:
            km = dn / l0[e]
            kg = t / ln
            for i in range(3):
                for j in range(3):
                    v = (km - kg) * ev[i] * ev[j]
                    if i == j:
                        v += kg
                    k[e, i, j] = v
                    k[e, 3 + i, 3 + j] = v
                    k[e, i, 3 + j] = -v
                    k[e, 3 + i, j] = -v


@njit(cache=True, nogil=True)
def gravity_moment_stiffness(i1: Any, length: Any, c_sq: Any, out: Any) -> None:
    """The load-correction stiffness of the consistent gravity end moments (n, 12, 12):
    blk = c skew(q) (I − i1 i1^T)/l with ``c_sq`` = c skew(q) per element, placed as
    −blk, +blk in the rows of θ1 and +blk, −blk in those of θ2 (columns of x1, x2)."""
    n = i1.shape[0]
    for e in range(n):
        for a in range(12):
            for b in range(12):
                out[e, a, b] = 0.0
        inv_l = 1.0 / length[e]
        for r in range(3):
            for c in range(3):
                acc = 0.0
                for m in range(3):
                    proj = (1.0 if m == c else 0.0) - i1[e, m] * i1[e, c]
                    acc += c_sq[e, r, m] * proj
                blk = acc * inv_l
                out[e, 3 + r, c] = -blk
                out[e, 3 + r, 6 + c] = blk
                out[e, 9 + r, c] = blk
                out[e, 9 + r, 6 + c] = -blk


@njit(cache=True, nogil=True)
def add_gravity_moments(i1: Any, q: Any, c: Any, dofs: Any, out: Any) -> None:
    """``out[θ1] += c (i1 × q)``, ``out[θ2] -= c (i1 × q)`` per beam: the consistent end
    moments of a uniform load q [N/m] on the current secant, c = l0²/12; ``dofs`` (n, 12)."""
    for e in range(i1.shape[0]):
        mx = c[e] * (i1[e, 1] * q[e, 2] - i1[e, 2] * q[e, 1])
        my = c[e] * (i1[e, 2] * q[e, 0] - i1[e, 0] * q[e, 2])
        mz = c[e] * (i1[e, 0] * q[e, 1] - i1[e, 1] * q[e, 0])
        out[dofs[e, 3]] += mx
        out[dofs[e, 4]] += my
        out[dofs[e, 5]] += mz
        out[dofs[e, 9]] -= mx
        out[dofs[e, 10]] -= my
        out[dofs[e, 11]] -= mz


@njit(cache=True, nogil=True)
def seabed_contact(position: Any, tangential: Any, tributary: Any, offset: Any,
                   depth: float, normal_stiffness: float, friction: float, regularisation: float,
                   with_friction: bool, dynamic: bool, secant: bool, force: Any, stiffness: Any,
                   damping: Any) -> bool:  # pragma: no cover - compiled
    """The flat seabed's penalty contact and regularised Coulomb friction per node, the
    arithmetic of :meth:`floatline.fem.seabed.FlatSeabed.response` (see its module notes)
    written into ``force`` (n, 3), ``stiffness`` and ``damping`` (n, 3, 3), zero for a node
    off the bed. ``tangential`` (n, 2): the sliding velocity (``dynamic``) or the static
    slip displacement; ``regularisation``: v_s or d_s. Returns whether a node touches."""
    touching = False
    for i in range(position.shape[0]):
        for a in range(3):
            force[i, a] = 0.0
            for b in range(3):
                stiffness[i, a, b] = 0.0
                damping[i, a, b] = 0.0
        pen = -depth + offset[i] - position[i, 2]
        if not pen >= 0.0:
            continue
        touching = True
        kn = normal_stiffness * tributary[i]
        fn = kn * pen
        force[i, 2] = fn
        stiffness[i, 2, 2] = kn
        if not with_friction:
            continue
        v0 = tangential[i, 0]
        v1 = tangential[i, 1]
        s = math.sqrt(v0 * v0 + v1 * v1 + regularisation * regularisation)
        c = friction * fn / s
        force[i, 0] = -c * v0
        force[i, 1] = -c * v1
        s2 = s * s
        if dynamic and secant:
            d00, d01, d11 = c, 0.0, c
        else:
            d00 = c * (1.0 - v0 * v0 / s2)
            d01 = c * (0.0 - v0 * v1 / s2)
            d11 = c * (1.0 - v1 * v1 / s2)
        target = damping if dynamic else stiffness
        target[i, 0, 0] = d00
        target[i, 0, 1] = d01
        target[i, 1, 0] = d01
        target[i, 1, 1] = d11
        ck = friction * kn / s
        stiffness[i, 0, 2] = -ck * v0
        stiffness[i, 1, 2] = -ck * v1
    return touching
