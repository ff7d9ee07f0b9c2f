"""The radiation memory's force and tangent over all sub-elements in one compiled call.

:func:`memory_force` does what :meth:`floatline.coupling.memory.MemoryStates.force` does with
numpy (which stays the reference, ``tests/test_coupling_memory_kernel.py``): the residues at
each sub-element's immersion from their cubic pieces, the states advanced to the iterate's
time, the force −Σ 2 Re(r I) and the tangent Σ 2 Re(r α). This module imports numba.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

from floatline.kernel_cache import refresh_kernel_caches

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first


@njit(cache=True, nogil=True)
def memory_force(z: Any, knots: Any, cubics: Any, states: Any, w_c: Any, w: Any, e: Any,
                 beta: Any, alpha: Any, advance: bool, roll: bool, f_out: Any,
                 d_out: Any) -> None:  # pragma: no cover - compiled
    """Per sub-element s: residues r (4 modes × n_p) at ``z[s]`` (cubic piece of the knot
    interval; zero at or above the dry knot, the deepest knot's below the grid), states
    Ĩ = e I + β w_c + α w (``advance``; else I), force f = −Σ 2 Re(r Ĩ) over (y, z, θx)
    and tangent −∂f/∂w = Σ 2 Re(r α). ``roll``: with the 44 and 24 terms."""
    n = z.size
    n_z = knots.size
    n_p = e.size
    for s in range(n):
        for a in range(3):
            f_out[s, a] = 0.0
            for b in range(3):
                d_out[s, a, b] = 0.0
        zs = z[s]
        if not zs < knots[n_z - 1]:
            continue  # dry (or NaN: no section)
        zc = max(zs, knots[0])
        lo, hi = 0, n_z - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if knots[mid] <= zc:
                lo = mid
            else:
                hi = mid
        t = (zc - knots[lo]) / (knots[lo + 1] - knots[lo])
        n_modes = 4 if roll else 2
        for m in range(n_modes):
            acc_f0 = 0.0  # the mode's force on its own row (22 → y, 33 → z, 44 → θ)
            acc_f1 = 0.0  # the 24 coupling: on θ from I_y, on y from I_θ
            acc_d = 0.0
            for k in range(n_p):
                r = cubics[lo, 0, m, k] + t * (cubics[lo, 1, m, k] + t * (
                    cubics[lo, 2, m, k] + t * cubics[lo, 3, m, k]))
                if m == 3:
                    iy = states[s, 0, k]
                    ith = states[s, 2, k]
                    if advance:
                        iy = e[k] * iy + beta[k] * w_c[s, 0] + alpha[k] * w[s, 0]
                        ith = e[k] * ith + beta[k] * w_c[s, 2] + alpha[k] * w[s, 2]
                    acc_f0 += (r * ith).real  # on y
                    acc_f1 += (r * iy).real  # on θ
                else:
                    j = m if m < 2 else 2
                    ij = states[s, j, k]
                    if advance:
                        ij = e[k] * ij + beta[k] * w_c[s, j] + alpha[k] * w[s, j]
                    acc_f0 += (r * ij).real
                if advance:
                    acc_d += (r * alpha[k]).real
            if m == 3:
                f_out[s, 0] -= 2.0 * acc_f0
                f_out[s, 2] -= 2.0 * acc_f1
                d_out[s, 0, 2] = 2.0 * acc_d
                d_out[s, 2, 0] = 2.0 * acc_d
            else:
                j = m if m < 2 else 2
                f_out[s, j] -= 2.0 * acc_f0
                d_out[s, j, j] = 2.0 * acc_d


@njit(cache=True, nogil=True)
def advance_states(states: Any, w_c: Any, w: Any, e: Any, beta: Any,
                   alpha: Any) -> None:  # pragma: no cover - compiled
    """I ← e I + β w_c + α w in place, per sub-element, velocity component and pole."""
    n, n_w, n_p = states.shape
    for s in range(n):
        for j in range(n_w):
            for k in range(n_p):
                states[s, j, k] = e[k] * states[s, j, k] + beta[k] * w_c[s, j] + alpha[k] * w[s, j]


@njit(cache=True, nogil=True)
def relative_velocity(velocity: Any, conn: Any, element: Any, xi: Any, index: Any,
                      sub_frame: Any, wave_velocity: Any, beam: bool,
                      w_out: Any) -> None:  # pragma: no cover - compiled
    """w = (v_y − u_y, v_z − u_z, θ̇_x) of the sub-elements ``index`` in their frames: the
    secant's translational velocity and the linear roll rate less the wave's velocity
    (:meth:`floatline.coupling.HydroCoupling._memory_velocity`)."""
    for g in range(index.size):
        s = index[g]
        el = element[s]
        n1 = conn[el, 0]
        n2 = conn[el, 1]
        x = xi[s]
        wy = 0.0
        wz = 0.0
        wr = 0.0
        for c in range(3):
            v = (1.0 - x) * velocity[n1, c] + x * velocity[n2, c]
            wy += sub_frame[s, 1, c] * v
            wz += sub_frame[s, 2, c] * v
            if beam:
                om = (1.0 - x) * velocity[n1, 3 + c] + x * velocity[n2, 3 + c]
                wr += sub_frame[s, 0, c] * om
        w_out[g, 0] = wy - wave_velocity[s, 1]
        w_out[g, 1] = wz - wave_velocity[s, 2]
        w_out[g, 2] = wr


@njit(cache=True, nogil=True)
def integrate_memory(f: Any, d: Any, index: Any, element: Any, xi: Any, sub_frame: Any,
                     frame: Any, vec_shape: Any, beam: bool, tangent: bool, load: Any,
                     tangent_out: Any, force_global: Any) -> None:  # pragma: no cover
    """The memory's force f (per sub-element of ``index``, (y, z, θx) in its frame) turned to
    the element frame (Q = T_el T_subᵀ about i1) and integrated, load += Σ ∫ Nᵀ f dx; with
    ``tangent``, tangent_out += Σ ∫ Nᵀ D N_l dx (N_l: the secant's translations and the
    linear roll rate, :meth:`~floatline.coupling.SubElementLayout.integrate_linear_tangent`);
    and the force in global axes per sub-element (for the results)."""
    n_dof = vec_shape.shape[2]
    half = n_dof // 2
    rows = 4 if beam else 3
    f4 = np.zeros(4)
    d4 = np.zeros((4, 4))
    m = np.zeros((n_dof, 4))
    for g in range(index.size):
        s = index[g]
        el = element[s]
        q11 = q12 = q21 = q22 = 0.0
        for c in range(3):
            q11 += frame[el, 1, c] * sub_frame[s, 1, c]
            q12 += frame[el, 1, c] * sub_frame[s, 2, c]
            q21 += frame[el, 2, c] * sub_frame[s, 1, c]
            q22 += frame[el, 2, c] * sub_frame[s, 2, c]
        fy = f[g, 0]
        fz = f[g, 1]
        f4[0] = 0.0
        f4[1] = q11 * fy + q12 * fz
        f4[2] = q21 * fy + q22 * fz
        f4[3] = f[g, 2] if beam else 0.0
        for c in range(3):
            force_global[s, c] = sub_frame[s, 1, c] * fy + sub_frame[s, 2, c] * fz
        for a in range(n_dof):
            acc = 0.0
            for r in range(1, rows):
                acc += vec_shape[s, r, a] * f4[r]
            load[el, a] += acc
        if not tangent:
            continue
        # D in the element frame over (u, v, w, θx): Q D Qᵀ on (v, w), Q on the couplings
        dyy, dyz, dzy, dzz = d[g, 0, 0], d[g, 0, 1], d[g, 1, 0], d[g, 1, 1]
        a11 = q11 * dyy + q12 * dzy
        a12 = q11 * dyz + q12 * dzz
        a21 = q21 * dyy + q22 * dzy
        a22 = q21 * dyz + q22 * dzz
        for i in range(4):
            for j in range(4):
                d4[i, j] = 0.0
        d4[1, 1] = a11 * q11 + a12 * q12
        d4[1, 2] = a11 * q21 + a12 * q22
        d4[2, 1] = a21 * q11 + a22 * q12
        d4[2, 2] = a21 * q21 + a22 * q22
        if beam:
            d4[1, 3] = q11 * d[g, 0, 2] + q12 * d[g, 1, 2]
            d4[2, 3] = q21 * d[g, 0, 2] + q22 * d[g, 1, 2]
            d4[3, 1] = d[g, 2, 0] * q11 + d[g, 2, 1] * q12
            d4[3, 2] = d[g, 2, 0] * q21 + d[g, 2, 1] * q22
            d4[3, 3] = d[g, 2, 2]
        for a in range(n_dof):
            for qq in range(rows):
                acc = 0.0
                for r in range(1, rows):
                    acc += vec_shape[s, r, a] * d4[r, qq]
                m[a, qq] = acc
        x = xi[s]
        for a in range(n_dof):
            for qq in range(1, rows):
                tangent_out[el, a, qq] += (1.0 - x) * m[a, qq]
                tangent_out[el, a, half + qq] += x * m[a, qq]
