"""Compiled (numba) stages of the hydrodynamic hook for lines of circular section.

The same arithmetic as the numpy reference path (:mod:`floatline.loads.strip`,
:class:`floatline.sections.Circle`, :class:`floatline.hydro2d.ImmersionTable`,
:class:`floatline.coupling.SubElementLayout`), written as loops over sub-elements so that
one evaluation is a handful of calls instead of about a thousand numpy operations on short
arrays. The results agree with the reference to round-off (tested in
``tests/test_coupling_compiled.py``); the stages and their equations:

1. :func:`poses` — sub-element centres and velocities on the secant of the deformed element
   (linear in ξ), and their frames: the element frame turned about i1 so that i3 is as near
   vertical as it goes (a circle's loads do not depend on its roll).
2. :func:`circle_immersion` — the circular segment below the local wave surface's tangent
   line t'_2 y + t'_3 z = −Z_rel, t'_j = T_j3 − ∇η·i_j: with s = clip(−Z_rel/(|t'| R), −1, 1),
   α = arccos(−s): A_S = R² (α − sin α cos α), L_W = 2 R α, b_w = 2 R sin α,
   r_B = −(2/3) R³ sin³α / A_S · t'/|t'|.
3. :func:`loads_and_integrals` — the strip loads per unit length (Froude–Krylov
   ρ A_S (g I3 + u̇), long-wave diffraction A u̇ + B u, Morison drag and its tangent, the
   pressure moment, the water-plane stiffness ρ g b_w/|t'|, coefficients from the table's
   cubic pieces) turned from the sub-element frame to the element frame, and the consistent
   sums of the element's displacement functions over the sub-elements:
   S = Σ ∫ N^T f dx, M = Σ ∫ N^T A N dx, C = Σ ∫ N^T B N dx, the drag tangent
   D = Σ ∫ N^T ∂f^D/∂u_r N_s dx (N_s the secant's linear functions of the nodal
   translations, which give the velocity that the drag sees: D is the exact derivative of
   the drag load S^D with respect to the nodal velocities, not symmetric), and
   the buoyancy-spring columns Σ ∫ N^T (T23 e_v + T33 e_w) k_Z N_lin dx, in the element
   frame and turned to global axes.

The element matrices use that every local DOF is moved by one row of N only (u, v, w or θx),
so ∫ N_r^T m_rq N_q dx is m_{r(a) r(b)} P_ab with P_ab = Σ_g N_g[r(a), a] N_g[r(b), b]
precomputed per sub-element.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from floatline.kernel_cache import refresh_kernel_caches

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first

_TINY = float(np.finfo(np.float64).tiny)
_SERIES_ALPHA = 0.1


@njit(cache=True, nogil=True)
def poses(position: Any, velocity: Any, frame_el: Any, twist: Any, conn: Any, element: Any,
          xi: Any, level: bool, centre: Any, sub_velocity: Any, sub_frame: Any,
          turn: Any) -> None:
    """Sub-element centres, velocities, frames and the cosine and sine (``turn``, (n_sub,
    2)) of their turn φ about i1 from the element frame (``level``: i3 nearest vertical,
    tan φ = −i2_Z / i3_Z, where cos φ and sin φ are i3_Z and −i2_Z over their hypotenuse;
    else the interpolated twist of ``twist``)."""
    for s in range(element.size):
        e = element[s]
        n1 = conn[e, 0]
        n2 = conn[e, 1]
        x = xi[s]
        for k in range(3):
            centre[s, k] = (1.0 - x) * position[n1, k] + x * position[n2, k]
            sub_velocity[s, k] = (1.0 - x) * velocity[n1, k] + x * velocity[n2, k]
        h = 0.0
        if level:
            e2z = frame_el[e, 1, 2]
            e3z = frame_el[e, 2, 2]
            h = math.sqrt(e2z * e2z + e3z * e3z)  # frame components: no overflow
        if h > 1e-12:
            c = e3z / h
            sn = -e2z / h
        else:
            a = (1.0 - x) * twist[e, 0] + x * twist[e, 1]
            c, sn = (math.cos(a), math.sin(a)) if a != 0.0 else (1.0, 0.0)  # bars: no twist
        turn[s, 0] = c
        turn[s, 1] = sn
        for k in range(3):
            sub_frame[s, 0, k] = frame_el[e, 0, k]
            sub_frame[s, 1, k] = c * frame_el[e, 1, k] + sn * frame_el[e, 2, k]
            sub_frame[s, 2, k] = -sn * frame_el[e, 1, k] + c * frame_el[e, 2, k]


@njit(cache=True, nogil=True)
def vertical_frames(direction: Any, frame: Any) -> None:
    """Frames (rows i1, i2, i3) of straight elements along the unit vectors ``direction``:
    i3 the part of +Z normal to i1 (of +X for a vertical element), i2 = i3 × i1 (as
    :func:`floatline.coupling.hydro._vertical_frames`)."""
    for e in range(direction.shape[0]):
        e1x, e1y, e1z = direction[e, 0], direction[e, 1], direction[e, 2]
        if abs(e1z) > 1.0 - 1e-10:
            ux, uy, uz = 1.0, 0.0, 0.0
        else:
            ux, uy, uz = 0.0, 0.0, 1.0
        dot = ux * e1x + uy * e1y + uz * e1z
        e3x, e3y, e3z = ux - dot * e1x, uy - dot * e1y, uz - dot * e1z
        n3 = math.sqrt(e3x * e3x + e3y * e3y + e3z * e3z)
        e3x, e3y, e3z = e3x / n3, e3y / n3, e3z / n3
        frame[e, 0, 0], frame[e, 0, 1], frame[e, 0, 2] = e1x, e1y, e1z
        frame[e, 1, 0] = e3y * e1z - e3z * e1y
        frame[e, 1, 1] = e3z * e1x - e3x * e1z
        frame[e, 1, 2] = e3x * e1y - e3y * e1x
        frame[e, 2, 0], frame[e, 2, 1], frame[e, 2, 2] = e3x, e3y, e3z


@njit(cache=True, nogil=True)
def circle_immersion(centre: Any, frame: Any, eta: Any, gx: Any, gy: Any, radius: float,
                     z_rel: Any, up: Any, area: Any, wetted: Any, y_b: Any, z_b: Any,
                     waterline: Any, darea: Any, buoyancy_centre: Any) -> None:
    """The circular segment of every point below its local surface (stage 2)."""
    for i in range(centre.shape[0]):
        immerse_point(i, centre, frame, eta, gx, gy, radius, z_rel, up, area, wetted, y_b,
                      z_b, waterline, darea, buoyancy_centre)


@njit(cache=True, nogil=True, inline="always")
def immerse_point(i: int, centre: Any, frame: Any, eta: Any, gx: Any, gy: Any, radius: float,
                  z_rel: Any, up: Any, area: Any, wetted: Any, y_b: Any, z_b: Any,
                  waterline: Any, darea: Any, buoyancy_centre: Any) -> None:
    """The circular segment of point ``i`` below its local surface (:func:`circle_immersion`
    for one point)."""
    r = radius
    full = math.pi * r * r
    u_scale = -2.0 / 3.0 * r**3
    z = centre[i, 2] - eta[i]
    z_rel[i] = z
    t23 = frame[i, 1, 2] - gx[i] * frame[i, 1, 0] - gy[i] * frame[i, 1, 1]
    t33 = frame[i, 2, 2] - gx[i] * frame[i, 2, 0] - gy[i] * frame[i, 2, 1]
    up[i, 0] = t23
    up[i, 1] = t33
    c2 = t23 * t23 + t33 * t33
    if c2 == 0.0:  # a vertical member: wholly wet below the surface, dry above
        s = 1.0 if z < 0.0 else -1.0
        inv_c = 0.0
    else:
        inv_c = 1.0 / math.sqrt(c2)
        s = z * inv_c
        s /= -r
        s = min(max(s, -1.0), 1.0)
    sin_a = math.sqrt((1.0 - s) * (1.0 + s))
    alpha = math.acos(-s)
    if alpha < _SERIES_ALPHA:
        x = 2.0 * alpha
        x2 = x * x
        factor = x2 * x * (1.0 / 12.0 - x2 * (1.0 / 240.0 - x2 * (
            1.0 / 10080.0 - x2 * (1.0 / 725760.0 - x2 / 79833600.0))))
    else:
        factor = s * sin_a + alpha
    a_s = min(factor * (r * r), full)
    area[i] = a_s
    u_b = sin_a * sin_a * sin_a * u_scale / max(a_s, _TINY) * inv_c
    yb = u_b * t23
    zb = u_b * t33
    y_b[i] = yb
    z_b[i] = zb
    wetted[i] = 2.0 * r * alpha
    bw = 2.0 * r * sin_a
    waterline[i] = bw
    darea[i] = -bw * inv_c
    for k in range(3):
        buoyancy_centre[i, k] = centre[i, k] + yb * frame[i, 1, k] + zb * frame[i, 2, k]


@njit(cache=True, nogil=True)
def _table_row(zt: float, knots: Any, cubics: Any, out: Any, slope: Any) -> None:
    """The coefficients at Z_rel = zt from the table's cubic pieces (dry row above), and
    their slopes d/dZ_rel (zero outside the knots, as
    :meth:`floatline.hydro2d.ImmersionTable.derivative`): one per column of ``cubics``
    (A22, A33, B22, B33 for a circle, which has no roll terms)."""
    n = knots.size
    if zt > knots[n - 1]:
        for k in range(out.size):
            out[k] = 0.0
            slope[k] = 0.0
        return
    flat = max(zt, knots[0])
    lo = 0
    hi = n - 1
    while hi - lo > 1:  # knots[lo] <= flat < knots[hi]
        mid = (lo + hi) // 2
        if knots[mid] <= flat:
            lo = mid
        else:
            hi = mid
    i = min(lo, n - 2)
    h = knots[i + 1] - knots[i]
    t = (flat - knots[i]) / h
    dry = zt >= knots[n - 1]
    below = zt < knots[0]
    for k in range(out.size):
        c0, c1, c2, c3 = cubics[i, 0, k], cubics[i, 1, k], cubics[i, 2, k], cubics[i, 3, k]
        out[k] = 0.0 if dry else c0 + t * (c1 + t * (c2 + t * c3))
        slope[k] = 0.0 if below else (c1 + t * (2.0 * c2 + t * 3.0 * c3)) / h


@njit(cache=True, nogil=True)
def _interp_slope(x: float, knots: Any, values: Any) -> float:
    """Slope of the piecewise-linear interpolant (``np.interp``) at x; zero outside the knots
    (as :meth:`floatline.loads.drag.SubmergenceDrag.slopes`)."""
    n = knots.size
    if not (knots[0] <= x <= knots[n - 1]) or n < 2:
        return 0.0
    i = min(np.searchsorted(knots, x, side="right") - 1, n - 2)
    return (values[i + 1] - values[i]) / (knots[i + 1] - knots[i])


@njit(cache=True, nogil=True)
def loads_and_integrals(
    # per sub-element
    sub_frame: Any, turn: Any, element: Any, xi: Any, sub_velocity: Any, z_rel: Any, up: Any,
    area: Any, wetted: Any, y_b: Any, z_b: Any, darea: Any, wave_velocity: Any,
    wave_acceleration: Any, current: Any, vec_basis: Any, mat_basis: Any, rule: Any,
    dof_row: Any,
    # per element (ends a then b for the end pressures; the structure's acceleration and
    # velocity in element axes, local DOF order)
    frame_el: Any, end_area: Any, end_pressure: Any, acc_local: Any, vel_local: Any,
    # section and model constants
    rho: float, g: float, section_area: float, breadth: float, height: float, cd_x: float,
    cd_y: float, cd_z: float, drag_s: Any, drag_cy: Any, drag_cz: Any, use_table: bool,
    knots: Any, cubics: Any, rho_cm_y: float,
    rho_cm_z: float, axial_fk: bool, with_end_pressure: bool, active: Any, active_el: Any,
    tangent: bool,
    # outputs per element
    s_local: Any, m_local: Any, c_local: Any, d_local: Any, kz_columns: Any, kz_global: Any,
    end_force: Any,
    # outputs per sub-element (sub-element frame, for the results)
    fk_out: Any, diff_out: Any, drag_out: Any, m4_out: Any, b4_out: Any,
) -> None:
    """Strip loads of every sub-element and their consistent integration (stage 3).

    ``kz_columns`` receive the immersion tangent: the derivative, with respect to the two
    nodal Z of each element, of the element's residual terms that depend on the immersion
    Z_rel — minus the integrated strip load, plus the radiation forces A(Z_rel) v̈ and
    B(Z_rel) v̇ on the structure's acceleration and velocity (see
    :meth:`floatline.coupling.HydroCoupling._water_plane`). ``tangent=False`` (a residual
    alone): ``kz_global``, ``kz_columns`` and the drag tangent ``d_local`` are left zero.
    """
    n_sub = element.size
    n_el = s_local.shape[0]
    d = s_local.shape[1]
    half = d // 2
    for e in range(n_el):
        for a in range(d):
            s_local[e, a] = 0.0
            for b in range(d):
                m_local[e, a, b] = 0.0
                c_local[e, a, b] = 0.0
                d_local[e, a, b] = 0.0
            kz_columns[e, a, 0] = 0.0
            kz_columns[e, a, 1] = 0.0
    coef = np.zeros(4)
    dcoef = np.zeros(4)
    f4 = np.zeros(4)
    df4 = np.zeros(4)
    m4 = np.zeros((4, 4))
    b4 = np.zeros((4, 4))
    t4 = np.zeros((4, 4))
    uw = np.zeros(3)
    duw = np.zeros(3)
    uc = np.zeros(3)
    vs = np.zeros(3)
    for s in range(n_sub):
        e = element[s]
        if not active[s]:  # no section (a rigid link): no loads
            for k in range(3):
                fk_out[s, k] = 0.0
                diff_out[s, k] = 0.0
                drag_out[s, k] = 0.0
            for i in range(4):
                for j in range(4):
                    m4_out[s, i, j] = 0.0
                    b4_out[s, i, j] = 0.0
            continue
        for j in range(3):
            acc_w = 0.0
            acc_d = 0.0
            acc_c = 0.0
            acc_v = 0.0
            for k in range(3):
                acc_w += sub_frame[s, j, k] * wave_velocity[s, k]
                acc_d += sub_frame[s, j, k] * wave_acceleration[s, k]
                acc_c += sub_frame[s, j, k] * current[s, k]
                acc_v += sub_frame[s, j, k] * sub_velocity[s, k]
            uw[j] = acc_w
            duw[j] = acc_d
            uc[j] = acc_c
            vs[j] = acc_v
        a_s = area[s]
        # Froude–Krylov with buoyancy: ρ A_S (g I3 + u̇)
        gx_ = g * sub_frame[s, 0, 2] + duw[0]
        gy_ = g * sub_frame[s, 1, 2] + duw[1]
        gz_ = g * sub_frame[s, 2, 2] + duw[2]
        fk_x = rho * a_s * gx_ if axial_fk else 0.0
        fk_y = rho * a_s * gy_
        fk_z = rho * a_s * gz_
        norm = math.sqrt(up[s, 0] * up[s, 0] + up[s, 1] * up[s, 1])  # |t'| <= 1
        # 2D coefficients (roll terms zero for a circle)
        # and their slopes d/dZ_rel (the table read at Z_rel / |t'|)
        da_s = darea[s]
        if use_table:
            zt = z_rel[s] / norm if norm > 0.0 else z_rel[s]
            _table_row(zt, knots, cubics, coef, dcoef)
            a22, a33, b22, b33 = coef[0], coef[1], coef[2], coef[3]
            chain = 1.0 / norm if norm > 0.0 else 1.0
            da22, da33 = dcoef[0] * chain, dcoef[1] * chain
            db22, db33 = dcoef[2] * chain, dcoef[3] * chain
        else:
            a22, a33, b22, b33 = rho_cm_y * a_s, rho_cm_z * a_s, 0.0, 0.0
            da22, da33, db22, db33 = rho_cm_y * da_s, rho_cm_z * da_s, 0.0, 0.0
        diff_y = a22 * duw[1] + b22 * uw[1]
        diff_z = a33 * duw[2] + b33 * uw[2]
        # Morison drag on u_r = u_c + u_w − v̇ and its tangent
        c_x = 0.5 * rho * cd_x * wetted[s]
        if drag_s.size > 0:  # C_D(s) at s = −Z_rel/(|t'| h), on the whole section; none dry
            c_y = 0.0
            c_z = 0.0
            dc_y = 0.0
            dc_z = 0.0
            if a_s > 0.0:  # a level section plane (vertical member) wet: the deepest
                sd = -z_rel[s] / (norm * height) if norm > 0.0 else math.inf
                c_y = 0.5 * rho * np.interp(sd, drag_s, drag_cy) * height
                c_z = 0.5 * rho * np.interp(sd, drag_s, drag_cz) * breadth
                if norm > 0.0:  # ds/dZ_rel = −1/(|t'| h)
                    dc_y = -0.5 * rho * _interp_slope(sd, drag_s, drag_cy) / norm
                    dc_z = -0.5 * rho * _interp_slope(sd, drag_s, drag_cz) * breadth / (
                        norm * height)
        else:  # constant C_D on the submerged fraction's dimensions
            fraction = a_s / section_area
            c_y = 0.5 * rho * cd_y * fraction * height
            c_z = 0.5 * rho * cd_z * fraction * breadth
            dc_y = 0.5 * rho * cd_y * da_s / section_area * height
            dc_z = 0.5 * rho * cd_z * da_s / section_area * breadth
        urx = uc[0] + uw[0] - vs[0]
        ury = uc[1] + uw[1] - vs[1]
        urz = uc[2] + uw[2] - vs[2]
        speed = math.sqrt(ury * ury + urz * urz)
        dr_x = c_x * abs(urx) * urx
        dr_y = c_y * speed * ury
        dr_z = c_z * speed * urz
        inv = 1.0 / speed if speed > 0.0 else 0.0
        # the pressure moment about the centre: ρ (A_S r_B × G − G_t I_w), I_w = −A_S u_B
        inv_n = 1.0 / norm if norm > 0.0 else 0.0
        n_y = up[s, 0] * inv_n
        n_z = up[s, 1] * inv_n
        g_t = gy_ * n_z - gz_ * n_y
        u_b = n_y * y_b[s] + n_z * z_b[s]
        i_w = -a_s * u_b if norm > 0.0 else 0.0
        moment = rho * (a_s * (y_b[s] * gz_ - z_b[s] * gy_) - g_t * i_w)
        f4[0] = fk_x + dr_x
        f4[1] = fk_y + diff_y + dr_y
        f4[2] = fk_z + diff_z + dr_z
        f4[3] = moment
        # d f / dZ_rel: buoyancy with Froude–Krylov, diffraction and cross-flow drag (the
        # moment, zero on a circle, and the axial skin friction are left out)
        df4[0] = rho * da_s * gx_ if axial_fk else 0.0
        df4[1] = rho * da_s * gy_ + da22 * duw[1] + db22 * uw[1] + dc_y * speed * ury
        df4[2] = rho * da_s * gz_ + da33 * duw[2] + db33 * uw[2] + dc_z * speed * urz
        df4[3] = 0.0
        fk_out[s, 0] = fk_x
        fk_out[s, 1] = fk_y
        fk_out[s, 2] = fk_z
        diff_out[s, 0] = 0.0
        diff_out[s, 1] = diff_y
        diff_out[s, 2] = diff_z
        drag_out[s, 0] = dr_x
        drag_out[s, 1] = dr_y
        drag_out[s, 2] = dr_z
        for i in range(4):
            for j in range(4):
                m4[i, j] = 0.0
                b4[i, j] = 0.0
                t4[i, j] = 0.0
        m4[1, 1] = a22
        m4[2, 2] = a33
        b4[1, 1] = b22
        b4[2, 2] = b33
        t4[0, 0] = 2.0 * c_x * abs(urx)
        t4[1, 1] = c_y * (speed + ury * ury * inv)
        t4[1, 2] = c_y * ury * urz * inv
        t4[2, 1] = c_z * ury * urz * inv
        t4[2, 2] = c_z * (speed + urz * urz * inv)
        for i in range(4):
            for j in range(4):
                m4_out[s, i, j] = m4[i, j]
                b4_out[s, i, j] = b4[i, j]
        # from the sub-element frame to the element frame: turn (v, w) by the angle
        cs = turn[s, 0]
        sn = turn[s, 1]
        for vec in (f4, df4):
            v = vec[1]
            w = vec[2]
            vec[1] = cs * v - sn * w
            vec[2] = sn * v + cs * w
        # the slopes of diag(A22, A33) and diag(B22, B33) turned the same way, written out:
        # R diag(a, b) R^T = [[c² a + s² b, c s (a − b)], [c s (a − b), s² a + c² b]]
        cc, ss, cs_ = cs * cs, sn * sn, cs * sn
        dm_vv, dm_ww, dm_vw = cc * da22 + ss * da33, ss * da22 + cc * da33, cs_ * (da22 - da33)
        db_vv, db_ww, db_vw = cc * db22 + ss * db33, ss * db22 + cc * db33, cs_ * (db22 - db33)
        for mat in (m4, b4, t4):
            for j in range(4):
                v = mat[1, j]
                w = mat[2, j]
                mat[1, j] = cs * v - sn * w
                mat[2, j] = sn * v + cs * w
            for i in range(4):
                v = mat[i, 1]
                w = mat[i, 2]
                mat[i, 1] = cs * v - sn * w
                mat[i, 2] = sn * v + cs * w
        # consistent integration with the element's displacement functions; the immersion
        # tangent on the secant's nodal Z ((1 − ξ, ξ) times d/dZ_rel)
        lin0 = 1.0 - xi[s]
        lin1 = xi[s]
        ir = rule[s]  # the sub-element's integration rule (vec_basis, mat_basis)
        for a in range(d):
            ra = dof_row[a]
            if ra < 0:
                continue
            s_local[e, a] += vec_basis[ir, a] * f4[ra]
            if tangent:
                col = -vec_basis[ir, a] * df4[ra]
                kz_columns[e, a, 0] += col * lin0
                kz_columns[e, a, 1] += col * lin1
        # a circle has no roll terms: added mass and damping live on the (v, w) rows only
        for a in range(d):
            ra = dof_row[a]
            if ra < 1 or ra > 2:
                continue
            # the radiation slopes on the structure's acceleration and velocity: on the
            # (v, w) rows, the columns' v and w parts of the turned slopes (a residual
            # alone: the matrices without them)
            dm_v, dm_w = (dm_vv, dm_vw) if ra == 1 else (dm_vw, dm_ww)
            db_v, db_w = (db_vv, db_vw) if ra == 1 else (db_vw, db_ww)
            col = 0.0
            for b in range(d):
                rb = dof_row[b]
                if rb < 1 or rb > 2:
                    continue
                p = mat_basis[ir, a, b]
                m_local[e, a, b] += m4[ra, rb] * p
                c_local[e, a, b] += b4[ra, rb] * p
                if not tangent:
                    continue
                if rb == 1:
                    col += p * (dm_v * acc_local[e, b] + db_v * vel_local[e, b])
                else:
                    col += p * (dm_w * acc_local[e, b] + db_w * vel_local[e, b])
            if tangent:
                kz_columns[e, a, 0] += col * lin0
                kz_columns[e, a, 1] += col * lin1
        if not tangent:
            continue
        # the drag tangent: the load Σ ∫ N^T f^D dx on the secant velocity
        # (1 − ξ) v_1 + ξ v_2 of the nodal translations (what the drag sees), differentiated
        for a in range(d):
            ra = dof_row[a]
            if ra < 0 or ra > 2:
                continue
            va = vec_basis[ir, a]
            for q in range(3):
                tq = t4[ra, q] * va
                d_local[e, a, q] += tq * lin0
                d_local[e, a, half + q] += tq * lin1
    # the buoyancy springs in global axes: T^T on every 3-block of rows of the two columns
    # of the nodal Z (the only non-zero columns)
    for e in range(n_el):
        for a in range(d):
            for b in range(d):
                kz_global[e, a, b] = 0.0
        if not tangent:
            continue
        for blk in range(d // 3):
            for i in range(3):
                for c in range(2):
                    acc = 0.0
                    for j in range(3):
                        acc += frame_el[e, j, i] * kz_columns[e, 3 * blk + j, c]
                    kz_global[e, 3 * blk + i, 2 + c * half] = acc
    for e in range(n_el):
        fa = end_pressure[e] * end_area[e]
        fb = end_pressure[n_el + e] * end_area[n_el + e]
        force = fa - fb if with_end_pressure and active_el[e] else 0.0
        end_force[e] = force
        s_local[e, 0] += 0.5 * force
        s_local[e, half] += 0.5 * force
