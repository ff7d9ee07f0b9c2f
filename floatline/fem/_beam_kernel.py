"""Compiled (numba) kernel of the co-rotated beam: internal force and consistent tangent.

The same computation as :meth:`floatline.fem.beam.BeamElements.internal_force` (whose numpy
path stays the reference, and the fallback when numba is not installed), fused into one loop
over elements with small fixed-size work arrays, so that a 100-element line costs tens of
microseconds instead of the numpy path's per-call overhead. Tests compare the two paths.
This module imports numba; :mod:`floatline.fem.beam` imports it only on first use.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from floatline.kernel_cache import refresh_kernel_caches

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first

#: Full fast-math (about 2x faster here; reassociation changes results at the 1e-15
#: level). It assumes finite inputs: the solvers reject a non-finite correction before it
#: reaches the state, so positions and rotations given to the kernel are finite.
_FAST = True


#: Below this rotation angle [rad] (the local rotations of a line that bends as a hose or a
#: pipe in waves, 0.01 to 0.09 rad in ``hose-200``) the kernel's rotation functions take
#: their Taylor series in a² (sin² a for the logarithm) instead of libm's trigonometric
#: functions, which cost more than the rest of an element's internal force; the series are
#: truncated where the next term is below 1e-19 of the first at this angle.
_SERIES_ANGLE = 0.1
_SERIES_A2 = _SERIES_ANGLE**2
_SERIES_COS = math.cos(_SERIES_ANGLE)


@njit(cache=True, fastmath=_FAST, error_model="numpy", inline="always")
def _x_cot_x(a2: float) -> tuple[float, float]:
    """c = (a/2) cot(a/2) and (1 − c)/a² for a² <= _SERIES_A2, from their Taylor series."""
    d = 1.0 / 12.0 + a2 * (1.0 / 720.0 + a2 * (1.0 / 30240.0 + a2 * (
        1.0 / 1209600.0 + a2 * (1.0 / 47900160.0 + a2 * (691.0 / 1307674368000.0)))))
    return 1.0 - a2 * d, d


@njit(cache=True, fastmath=_FAST, error_model="numpy")
def _log3(r: Any, out: Any) -> None:  # pragma: no cover - compiled
    """Rotation vector of a 3x3 rotation matrix (quaternion route near pi)."""
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    c = 0.5 * (tr - 1.0)
    if c > _SERIES_COS:
        # small angle: theta = axial(R - R^T)/2 * asin(s)/s, s = |axial(R - R^T)/2| = sin a,
        # asin(s)/s = sum (2k)! / (4^k k!^2 (2k + 1)) s^2k
        vx = 0.5 * (r[2, 1] - r[1, 2])
        vy = 0.5 * (r[0, 2] - r[2, 0])
        vz = 0.5 * (r[1, 0] - r[0, 1])
        s2 = vx * vx + vy * vy + vz * vz
        f = 1.0 + s2 * (1.0 / 6.0 + s2 * (3.0 / 40.0 + s2 * (5.0 / 112.0 + s2 * (
            35.0 / 1152.0 + s2 * (63.0 / 2816.0 + s2 * (231.0 / 13312.0 + s2 * (
                143.0 / 10240.0 + s2 * (6435.0 / 557056.0))))))))
        out[0] = vx * f
        out[1] = vy * f
        out[2] = vz * f
        return
    if c > -0.99:
        ang = math.acos(c)
        f = ang / (2.0 * math.sin(ang))
        out[0] = f * (r[2, 1] - r[1, 2])
        out[1] = f * (r[0, 2] - r[2, 0])
        out[2] = f * (r[1, 0] - r[0, 1])
        return
    # near pi: Shepperd's quaternion
    d0, d1, d2 = r[0, 0], r[1, 1], r[2, 2]
    if tr >= d0 and tr >= d1 and tr >= d2:
        w = math.sqrt(max(1.0 + tr, 0.0)) / 2.0
        x = (r[2, 1] - r[1, 2]) / (4.0 * w)
        y = (r[0, 2] - r[2, 0]) / (4.0 * w)
        z = (r[1, 0] - r[0, 1]) / (4.0 * w)
    elif d0 >= d1 and d0 >= d2:
        s = math.sqrt(max(1.0 + d0 - d1 - d2, 0.0)) * 2.0
        w = (r[2, 1] - r[1, 2]) / s
        x = s / 4.0
        y = (r[0, 1] + r[1, 0]) / s
        z = (r[0, 2] + r[2, 0]) / s
    elif d1 >= d2:
        s = math.sqrt(max(1.0 + d1 - d0 - d2, 0.0)) * 2.0
        w = (r[0, 2] - r[2, 0]) / s
        x = (r[0, 1] + r[1, 0]) / s
        y = s / 4.0
        z = (r[1, 2] + r[2, 1]) / s
    else:
        s = math.sqrt(max(1.0 + d2 - d0 - d1, 0.0)) * 2.0
        w = (r[1, 0] - r[0, 1]) / s
        x = (r[0, 2] + r[2, 0]) / s
        y = (r[1, 2] + r[2, 1]) / s
        z = s / 4.0
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    vn = math.sqrt(x * x + y * y + z * z)
    ang = 2.0 * math.atan2(vn, w)
    f = ang / vn if vn > 1e-300 else 2.0
    out[0] = x * f
    out[1] = y * f
    out[2] = z * f


@njit(cache=True, fastmath=_FAST, error_model="numpy")
def _tinv(th: Any, out: Any) -> None:  # pragma: no cover - compiled
    """T_s^{-1}(theta) (see floatline.fem.rotations.inverse_tangent_operator)."""
    a2 = th[0] * th[0] + th[1] * th[1] + th[2] * th[2]
    if a2 < _SERIES_A2:
        c, d = _x_cot_x(a2)
    else:
        a = math.sqrt(a2)
        h = a / 2.0
        c = h / math.tan(h)
        d = (1.0 - c) / a2
    for i in range(3):
        for j in range(3):
            out[i, j] = d * th[i] * th[j]
        out[i, i] += c
    out[0, 1] += 0.5 * th[2]
    out[0, 2] -= 0.5 * th[1]
    out[1, 0] -= 0.5 * th[2]
    out[1, 2] += 0.5 * th[0]
    out[2, 0] += 0.5 * th[1]
    out[2, 1] -= 0.5 * th[0]


@njit(cache=True, fastmath=_FAST, error_model="numpy")
def _moment_correction(th: Any, m: Any, out: Any) -> None:  # pragma: no cover - compiled
    """d(T_s^{-T} m)/d(theta) (see floatline.fem.rotations.moment_correction)."""
    a2 = th[0] * th[0] + th[1] * th[1] + th[2] * th[2]
    if a2 < _SERIES_A2:  # eta is the (1 - c)/a² of _x_cot_x
        eta = _x_cot_x(a2)[1]
        mu = 1.0 / 360.0 + a2 * (1.0 / 7560.0 + a2 * (1.0 / 201600.0 + a2 * (
            1.0 / 5987520.0 + a2 * (691.0 / 130767436800.0 + a2 / 6227020800.0))))
    else:
        a = math.sqrt(a2)
        h = a / 2.0
        sh = math.sin(h)
        eta = (sh - h * math.cos(h)) / (a2 * sh)
        mu = (a * (a + math.sin(a)) - 8.0 * sh * sh) / (4.0 * a2 * a2 * sh * sh)
    tm = th[0] * m[0] + th[1] * m[1] + th[2] * m[2]
    # S^2 m = th (th.m) - |th|^2 m
    ssm0 = th[0] * tm - a2 * m[0]
    ssm1 = th[1] * tm - a2 * m[1]
    ssm2 = th[2] * tm - a2 * m[2]
    ssm = (ssm0, ssm1, ssm2)
    for i in range(3):
        for j in range(3):
            out[i, j] = eta * (th[i] * m[j] - 2.0 * m[i] * th[j]) + mu * ssm[i] * th[j]
        out[i, i] += eta * tm
    # - 1/2 skew(m)
    out[0, 1] += 0.5 * m[2]
    out[0, 2] -= 0.5 * m[1]
    out[1, 0] -= 0.5 * m[2]
    out[1, 2] += 0.5 * m[0]
    out[2, 0] += 0.5 * m[1]
    out[2, 1] -= 0.5 * m[0]


@njit(cache=True, fastmath=_FAST, error_model="numpy", inline="always")
def _turn_node(rot: Any, i: int, x: float, y: float, z: float, r: Any) -> None:
    """``R_i <- exp(skew((x, y, z))) R_i`` (Rodrigues; ``r`` 3 x 3 scratch), skipping a
    zero increment."""
    a2 = x * x + y * y + z * z
    if a2 == 0.0:
        return
    if a2 < 1e-8:
        c1 = 1.0 - a2 / 6.0
        c2 = 0.5 - a2 / 24.0
    else:
        a = math.sqrt(a2)
        c1 = math.sin(a) / a
        c2 = (1.0 - math.cos(a)) / a2
    # R = I + c1 S + c2 S^2, S^2 = v v^T - a2 I
    r[0, 0] = 1.0 + c2 * (x * x - a2)
    r[1, 1] = 1.0 + c2 * (y * y - a2)
    r[2, 2] = 1.0 + c2 * (z * z - a2)
    r[0, 1] = -c1 * z + c2 * x * y
    r[1, 0] = c1 * z + c2 * x * y
    r[0, 2] = c1 * y + c2 * x * z
    r[2, 0] = -c1 * y + c2 * x * z
    r[1, 2] = -c1 * x + c2 * y * z
    r[2, 1] = c1 * x + c2 * y * z
    for j in range(3):
        c0 = rot[i, 0, j]
        cc1 = rot[i, 1, j]
        cc2 = rot[i, 2, j]
        for k in range(3):
            rot[i, k, j] = r[k, 0] * c0 + r[k, 1] * cc1 + r[k, 2] * cc2


@njit(cache=True, fastmath=_FAST, error_model="numpy")
def move_nodes(pos: Any, rot: Any, du: Any) -> None:  # pragma: no cover - compiled
    """A state's increment in place: ``x_i += du_t``, ``R_i <- exp(skew(du_r)) R_i``, from
    the global vector ``du`` (6 DOF a node)."""
    r = np.empty((3, 3))
    for i in range(pos.shape[0]):
        for k in range(3):
            pos[i, k] += du[6 * i + k]
        _turn_node(rot, i, du[6 * i + 3], du[6 * i + 4], du[6 * i + 5], r)


@njit(cache=True, fastmath=_FAST, error_model="numpy")
def beam_kernel(
    pos: Any,
    rot: Any,
    conn: Any,
    r0: Any,
    l0: Any,
    kl: Any,
    tangent: bool,
    local_axes: bool,
    frame: Any,
    length: Any,
    theta: Any,
    fl: Any,
    fg: Any,
    kout: Any,
) -> None:  # pragma: no cover - compiled
    """Fill frame (n,3,3), length (n,), theta (n,2,3), fl (n,7), fg (n,12), kout (n,12,12).

    ``pos`` (n_node, 3) and ``rot`` (n_node, 3, 3) are the nodal arrays, ``conn`` the
    (n, 2) connectivity. The tangent is formed in element axes, where the operators of the
    co-rotated formulation (B_a, G, P) are sparse and need no turning, and is then turned
    to global axes, E K E^T block by block; with ``local_axes`` it is handed out in element
    axes (the frames ``frame``: global = L^T K L), for an assembly that turns it together
    with the other matrices of the element's frame.
    """
    n = conn.shape[0]
    q1m = np.empty((3, 3))
    q2m = np.empty((3, 3))
    rr = np.empty((3, 3))
    rb = np.empty((3, 3))
    gt = np.zeros((3, 12))
    p = np.zeros((6, 12))
    bx = np.zeros((7, 12))
    w3 = np.empty((3, 3))
    u3 = np.empty((3, 12))
    ti = np.empty((2, 3, 3))
    kh = np.empty((3, 3))
    bl = np.zeros((7, 7))
    ka = np.empty((7, 7))
    tmp7 = np.empty((7, 7))
    tmp712 = np.empty((7, 12))
    kloc = np.empty((12, 12))
    cm = np.empty((12, 12))
    pl = np.empty(7)
    fa = np.empty(7)
    mb = np.empty(6)
    mm = np.empty(6)
    th = np.empty(3)
    nvec = np.empty(12)
    ga = np.empty(12)
    r1 = np.empty(3)
    r2 = np.empty(3)
    r3 = np.empty(3)
    q = np.empty(3)
    ql = np.empty(3)
    q1l = np.empty(3)
    q2l = np.empty(3)
    j2 = np.empty((3, 12))
    jq = np.empty((3, 12))
    for e in range(n):
        na = conn[e, 0]
        nb = conn[e, 1]
        dx = pos[nb, 0] - pos[na, 0]
        dy = pos[nb, 1] - pos[na, 1]
        dz = pos[nb, 2] - pos[na, 2]
        ln = math.sqrt(dx * dx + dy * dy + dz * dz)
        r1[0], r1[1], r1[2] = dx / ln, dy / ln, dz / ln
        for i in range(3):
            for j in range(3):
                s1 = 0.0
                s2 = 0.0
                for k in range(3):
                    s1 += rot[na, i, k] * r0[e, k, j]
                    s2 += rot[nb, i, k] * r0[e, k, j]
                q1m[i, j] = s1
                q2m[i, j] = s2
        for i in range(3):
            q[i] = 0.5 * (q1m[i, 1] + q2m[i, 1])
        r3[0] = r1[1] * q[2] - r1[2] * q[1]
        r3[1] = r1[2] * q[0] - r1[0] * q[2]
        r3[2] = r1[0] * q[1] - r1[1] * q[0]
        nr = math.sqrt(r3[0] ** 2 + r3[1] ** 2 + r3[2] ** 2)
        for i in range(3):
            r3[i] /= nr
        r2[0] = r3[1] * r1[2] - r3[2] * r1[1]
        r2[1] = r3[2] * r1[0] - r3[0] * r1[2]
        r2[2] = r3[0] * r1[1] - r3[1] * r1[0]
        for i in range(3):
            rr[i, 0] = r1[i]
            rr[i, 1] = r2[i]
            rr[i, 2] = r3[i]
            for j in range(3):
                frame[e, j, i] = rr[i, j]
        length[e] = ln
        # local rotations
        for node in range(2):
            qm = q1m if node == 0 else q2m
            for i in range(3):
                for j in range(3):
                    s = 0.0
                    for k in range(3):
                        s += rr[k, i] * qm[k, j]
                    rb[i, j] = s
            _log3(rb, th)
            for i in range(3):
                theta[e, node, i] = th[i]
            _tinv(th, ti[node])
        for i in range(3):
            s = 0.0
            s1 = 0.0
            s2 = 0.0
            for k in range(3):
                s += rr[k, i] * q[k]
                s1 += rr[k, i] * q1m[k, 1]
                s2 += rr[k, i] * q2m[k, 1]
            ql[i] = s
            q1l[i] = s1
            q2l[i] = s2
        eta = ql[0] / ql[1]
        e11, e12 = q1l[0] / ql[1], q1l[1] / ql[1]
        e21, e22 = q2l[0] / ql[1], q2l[1] / ql[1]
        gt[:, :] = 0.0
        gt[0, 2] = eta / ln
        gt[0, 3] = e12 / 2.0
        gt[0, 4] = -e11 / 2.0
        gt[0, 8] = -eta / ln
        gt[0, 9] = e22 / 2.0
        gt[0, 10] = -e21 / 2.0
        gt[1, 2] = 1.0 / ln
        gt[1, 8] = -1.0 / ln
        gt[2, 1] = -1.0 / ln
        gt[2, 7] = 1.0 / ln
        for a in range(3):
            for c in range(12):
                p[a, c] = -gt[a, c]
                p[a + 3, c] = -gt[a, c]
            p[a, 3 + a] += 1.0
            p[a + 3, 9 + a] += 1.0
        # B_a in element axes (bx): row 0 the extension's, -e1 at the first node and e1
        # at the second; rows 1-6 P
        for c in range(12):
            bx[0, c] = 0.0
        bx[0, 0] = -1.0
        bx[0, 6] = 1.0
        for a in range(6):
            for c in range(12):
                bx[1 + a, c] = p[a, c]
        # local forces
        pl[0] = ln - l0[e]
        for i in range(3):
            pl[1 + i] = theta[e, 0, i]
            pl[4 + i] = theta[e, 1, i]
        for a in range(7):
            s = 0.0
            for b in range(7):
                s += kl[e, a, b] * pl[b]
            fl[e, a] = s
        for i in range(6):
            mm[i] = fl[e, 1 + i]
        for node in range(2):
            for i in range(3):
                s = 0.0
                for k in range(3):
                    s += ti[node, k, i] * mm[3 * node + k]
                mb[3 * node + i] = s
        fa[0] = fl[e, 0]
        for i in range(6):
            fa[1 + i] = mb[i]
        # f = E B^T f_a: in element axes, then each 3-block turned to global axes
        for c in range(12):
            s = 0.0
            for a in range(7):
                s += bx[a, c] * fa[a]
            nvec[c] = s
        for k in range(4):
            for i in range(3):
                fg[e, 3 * k + i] = (rr[i, 0] * nvec[3 * k] + rr[i, 1] * nvec[3 * k + 1]
                                    + rr[i, 2] * nvec[3 * k + 2])
        if not tangent:
            continue
        # K_a = B_l^T K_l B_l + K_h
        bl[:, :] = 0.0
        bl[0, 0] = 1.0
        for i in range(3):
            for j in range(3):
                bl[1 + i, 1 + j] = ti[0, i, j]
                bl[4 + i, 4 + j] = ti[1, i, j]
        # B_l is block-diagonal (1, T_s^-1 of each node): only its blocks are summed
        for a in range(7):
            for b in range(7):
                lo = 0 if b == 0 else (1 if b < 4 else 4)
                s = 0.0
                for c in range(lo, lo + (1 if b == 0 else 3)):
                    s += kl[e, a, c] * bl[c, b]
                tmp7[a, b] = s
        for a in range(7):
            lo = 0 if a == 0 else (1 if a < 4 else 4)
            for b in range(7):
                s = 0.0
                for c in range(lo, lo + (1 if a == 0 else 3)):
                    s += bl[c, a] * tmp7[c, b]
                ka[a, b] = s
        for node in range(2):
            for i in range(3):
                th[i] = theta[e, node, i]
            _moment_correction(th, mm[3 * node : 3 * node + 3], kh)
            off = 1 + 3 * node
            for i in range(3):
                for j in range(3):
                    s = 0.0
                    for k in range(3):
                        s += kh[i, k] * ti[node, k, j]
                    ka[off + i, off + j] += s
        # the tangent in element axes, E^T K E: first B^T K_a B
        # with B_a = [b0; P] and P = [I_3 at node 1's rotations; I_3 at node 2's]
        # - [G^T; G^T]: K_a B_a from the sums of K_a's columns of the two nodes' rotations
        for a in range(7):
            s0 = ka[a, 0]
            sg0 = ka[a, 1] + ka[a, 4]
            sg1 = ka[a, 2] + ka[a, 5]
            sg2 = ka[a, 3] + ka[a, 6]
            for c in range(12):
                tmp712[a, c] = -(sg0 * gt[0, c] + sg1 * gt[1, c] + sg2 * gt[2, c])
            tmp712[a, 0] -= s0
            tmp712[a, 6] += s0
            for i in range(3):
                tmp712[a, 3 + i] += ka[a, 1 + i]
                tmp712[a, 9 + i] += ka[a, 4 + i]
        # then B_a^T (K_a B_a), from the sums of the two nodes' rotation rows
        for i in range(3):
            for c in range(12):
                u3[i, c] = tmp712[1 + i, c] + tmp712[4 + i, c]
        for r in range(12):
            g0, g1, g2 = gt[0, r], gt[1, r], gt[2, r]
            for c in range(12):
                kloc[r, c] = -(g0 * u3[0, c] + g1 * u3[1, c] + g2 * u3[2, c])
        for c in range(12):
            kloc[0, c] -= tmp712[0, c]
            kloc[6, c] += tmp712[0, c]
            for i in range(3):
                kloc[3 + i, c] += tmp712[1 + i, c]
                kloc[9 + i, c] += tmp712[4 + i, c]
        # D N: N/l (I - e1 e1^T) on the translations of both nodes
        nl = fl[e, 0] / ln
        for i in range(1, 3):
            kloc[i, i] += nl
            kloc[6 + i, 6 + i] += nl
            kloc[i, 6 + i] -= nl
            kloc[6 + i, i] -= nl
        # - Q G^T with n = P^T mbar
        for c in range(12):
            s = 0.0
            for a in range(6):
                s += p[a, c] * mb[a]
            nvec[c] = s
        for k in range(4):
            n0, n1, n2 = nvec[3 * k], nvec[3 * k + 1], nvec[3 * k + 2]
            for c in range(12):
                g0, g1, g2 = gt[0, c], gt[1, c], gt[2, c]
                cm[3 * k + 0, c] = -n2 * g1 + n1 * g2
                cm[3 * k + 1, c] = n2 * g0 - n0 * g2
                cm[3 * k + 2, c] = -n1 * g0 + n0 * g1
        # + G a r^T and - (eta variation)
        ms0 = mb[0] + mb[3]
        ms1 = mb[1] + mb[4]
        ms2 = mb[2] + mb[5]
        a1 = (eta * ms0 + ms1) / ln
        a2 = ms2 / ln
        for r in range(12):
            ga[r] = gt[1, r] * a1 + gt[2, r] * a2
        # eta variation: d(q_i)_loc = -skew(q_i,loc) P_i; node 1 into jq, node 2 into j2
        for c in range(12):
            p0, p1, p2 = p[0, c], p[1, c], p[2, c]
            jq[0, c] = q1l[2] * p1 - q1l[1] * p2
            jq[1, c] = -q1l[2] * p0 + q1l[0] * p2
            jq[2, c] = q1l[1] * p0 - q1l[0] * p1
            p0, p1, p2 = p[3, c], p[4, c], p[5, c]
            j2[0, c] = q2l[2] * p1 - q2l[1] * p2
            j2[1, c] = -q2l[2] * p0 + q2l[0] * p2
            j2[2, c] = q2l[1] * p0 - q2l[0] * p1
        qy = ql[1]
        qy2 = qy * qy
        for c in range(12):
            j10, j11 = jq[0, c], jq[1, c]
            j20, j21 = j2[0, c], j2[1, c]
            jm0 = 0.5 * (j10 + j20)
            jm1 = 0.5 * (j11 + j21)
            d_eta = (jm0 * qy - ql[0] * jm1) / qy2
            d11 = (j10 * qy - q1l[0] * jm1) / qy2
            d12 = (j11 * qy - q1l[1] * jm1) / qy2
            d21 = (j20 * qy - q2l[0] * jm1) / qy2
            d22 = (j21 * qy - q2l[1] * jm1) / qy2
            for r in range(12):
                kloc[r, c] += -cm[r, c] + ga[r] * bx[0, c]
            kloc[2, c] -= ms0 * d_eta / ln
            kloc[3, c] -= ms0 * d12 / 2.0
            kloc[4, c] += ms0 * d11 / 2.0
            kloc[8, c] += ms0 * d_eta / ln
            kloc[9, c] -= ms0 * d22 / 2.0
            kloc[10, c] += ms0 * d21 / 2.0
        if local_axes:
            for r in range(12):
                for c in range(12):
                    kout[e, r, c] = kloc[r, c]
            continue
        # to global axes, block by block: E K_loc E^T
        for bi in range(4):
            for bj in range(4):
                for i in range(3):
                    for b in range(3):
                        s = 0.0
                        for a in range(3):
                            s += rr[i, a] * kloc[3 * bi + a, 3 * bj + b]
                        w3[i, b] = s
                for i in range(3):
                    for j in range(3):
                        s = 0.0
                        for b in range(3):
                            s += w3[i, b] * rr[j, b]
                        kout[e, 3 * bi + i, 3 * bj + j] = s


@njit(cache=True, fastmath=_FAST, error_model="numpy")
def spring_rotations(rot: Any, nodes: Any, theta: Any, t_inv: Any) -> None:  # pragma: no cover
    """Rotation vectors θ = log(R) of the nodes ``nodes`` and T_s^{-1}(θ), for springs to
    ground (the numpy reference: :func:`floatline.fem.rotations.log_so3` and
    :func:`~floatline.fem.rotations.inverse_tangent_operator`)."""
    for k in range(nodes.size):
        _log3(rot[nodes[k]], theta[k])
        _tinv(theta[k], t_inv[k])


@njit(cache=True, fastmath=_FAST, error_model="numpy")
def spring_terms(pos: Any, rot: Any, nodes0: Any, nodes: Any, k: Any, rotational: bool,
                 tangent: bool, f_int: Any, k_out: Any) -> None:  # pragma: no cover
    """Linear springs to ground of the nodes ``nodes``: ``f_int += k d`` with d the
    translations from the initial positions and θ = log(R) (``rotational``); with
    ``tangent``, their rows of ``k_out`` (n_node, 6, 6, holding the translational
    springs' diagonals) get the moment's k T_s^{-1}(θ) (d θ/d(spin), as the numpy path of
    :meth:`floatline.fem.system.FESystem.evaluate`). ``f_int`` (n_node, 6)."""
    th = np.zeros(3)
    ti = np.empty((3, 3))
    for m in range(nodes.size):
        i = nodes[m]
        for c in range(3):
            f_int[i, c] += k[m, c] * (pos[i, c] - nodes0[i, c])
        if not rotational:
            continue
        _log3(rot[i], th)
        for c in range(3):
            f_int[i, 3 + c] += k[m, 3 + c] * th[c]
        if tangent:
            _tinv(th, ti)
            for a in range(3):
                for b in range(3):
                    k_out[i, 3 + a, 3 + b] = k[m, 3 + a] * ti[a, b]
