"""One compiled call for the hook's stages on a line of circular sections.

:func:`circle_line_terms` runs, in a single numba function, the stages of the hook that the
numpy path (:meth:`floatline.coupling.HydroCoupling._numpy_terms` with
:meth:`floatline.waves.Sea.kinematics` and :meth:`~floatline.waves.Sea.elevation_slope`)
runs one after the other:

1. poses of the sub-elements on the deformed secants (:func:`~._circle_kernels.poses`);
2. the wave surface η, ∂η/∂X, ∂η/∂Y at the sub-element centres and at the line's nodes
   (the sums of :func:`floatline.waves._wave_numba.elevation_slope`);
3. the immersion of the sub-elements and of the element ends below the local surface
   (:func:`~._circle_kernels.circle_immersion`);
4. the wave kinematics at the wet buoyancy centres (the sums of
   :func:`floatline.waves._wave_numba.kinematics`, with the start-up ramp and a zero field
   above the surface as :meth:`floatline.waves.Sea.kinematics` applies them), the current
   (linear in Z between the levels of its table, as :class:`floatline.waves.Current`) and
   the end pressures;
5. the strip loads and their integration (:func:`~._circle_kernels.loads_and_integrals`);
   with ``tangent`` False (a residual alone) without the drag tangent and without the
   immersion tangent's turn to global axes.

At a time met for the first time, stages 2–4 run element by element
(:func:`_fresh_waves`): the phases of the wave components are carried from the nodes to
the sub-element centres and from those to the buoyancy centres by products of unit complex
numbers, which costs less than reducing every phase afresh (on a state of ``hose-200``, 400
sub-elements and 200 components: 625–634 µs for stages 2–4 against 670–714 µs point by
point, two alternating runs).
Within a time step the wave sums are then reused point by point: a point whose position has
moved by at most ``tolerance`` (in each coordinate) since its value was computed at the
same time keeps that value, the bound of :mod:`floatline.coupling.sea_cache` applied to
each point rather than to all of them at once; the points that moved further are summed
afresh. The results agree with the numpy path to round-off
(``tests/test_coupling_compiled.py``).

This module imports numba; :mod:`floatline.coupling.compiled` imports it on first use only.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from floatline.coupling._circle_kernels import (
    circle_immersion,
    immerse_point,
    loads_and_integrals,
    poses,
)
from floatline.kernel_cache import refresh_kernel_caches
from floatline.waves._wave_numba import (
    _sincos,
    elevation_slope,
    kinematics,
    point_kinematics,
    point_pressure,
    shifted_cos,
    shifted_sincos,
    surface_from_phase,
    turned,
)

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first


@njit(cache=True, nogil=True)
def _moved(old: Any, new: Any, i: int, dims: int, tol: float) -> bool:
    """Point i has moved by more than ``tol`` in a coordinate (or to NaN)."""
    for k in range(dims):
        if not abs(new[i, k] - old[i, k]) <= tol:
            return True
    return False


@njit(cache=True, nogil=True)
def _surface(x: Any, y: Any, t: float, tol: float, kx: Any, ky: Any, base: Any, a: Any,
             akx: Any, aky: Any, r: float, cache_t: Any, cache_xy: Any, cache_val: Any,
             cache_ok: Any, stats: Any, eta: Any, gx: Any, gy: Any) -> None:
    """η, ∂η/∂X, ∂η/∂Y at (x, y): kept values where a point has not moved, else summed."""
    n = x.size
    if cache_t[0] != t:
        cache_ok[:] = False
        cache_t[0] = t
    xy = np.empty((n, 2))
    for i in range(n):
        xy[i, 0] = x[i]
        xy[i, 1] = y[i]
    todo = np.empty(n, dtype=np.int64)
    m = 0
    for i in range(n):
        if not cache_ok[i] or _moved(cache_xy, xy, i, 2, tol):
            todo[m] = i
            m += 1
    if m > 0:
        xs = np.empty(m)
        ys = np.empty(m)
        for j in range(m):
            xs[j] = x[todo[j]]
            ys[j] = y[todo[j]]
        e = np.empty(m)
        sx = np.empty(m)
        sy = np.empty(m)
        elevation_slope(xs, ys, kx, ky, base, a, akx, aky, r, e, sx, sy)
        for j in range(m):
            i = todo[j]
            cache_xy[i, 0] = xs[j]
            cache_xy[i, 1] = ys[j]
            cache_val[i, 0] = e[j]
            cache_val[i, 1] = sx[j]
            cache_val[i, 2] = sy[j]
            cache_ok[i] = True
    stats[0] += n - m
    stats[1] += m
    for i in range(n):
        eta[i] = cache_val[i, 0]
        gx[i] = cache_val[i, 1]
        gy[i] = cache_val[i, 2]


@njit(cache=True, nogil=True)
def _wet_kinematics(points: Any, wet: Any, eta_centre: Any, t: float, tol: float, kx: Any,
                    ky: Any, base: Any, k: Any, a: Any, q: Any, w: Any, depth: float,
                    deep: bool, mode: int, r: float, rdot: float, cache_t: Any,
                    cache_p: Any, cache_val: Any, cache_ok: Any, stats: Any, vel: Any,
                    acc: Any, pdyn: Any) -> None:
    """u, ∂u/∂t, p_dyn at the wet points (zero at the dry ones, whose buoyancy centre is
    their centre above the surface), as :func:`floatline.loads.strip._wetted_kinematics`
    with :meth:`floatline.waves.Sea.kinematics`; values kept point by point."""
    n = points.shape[0]
    if cache_t[0] != t:
        cache_ok[:] = False
        cache_t[0] = t
    todo = np.empty(n, dtype=np.int64)
    m = 0
    hits = 0
    for i in range(n):
        if not wet[i]:
            continue
        if not cache_ok[i] or _moved(cache_p, points, i, 3, tol):
            todo[m] = i
            m += 1
        else:
            hits += 1
    if m > 0:
        xs = np.empty(m)
        ys = np.empty(m)
        zs = np.empty(m)
        for j in range(m):
            xs[j] = points[todo[j], 0]
            ys[j] = points[todo[j], 1]
            zs[j] = points[todo[j], 2]
        e = np.empty(m)
        v = np.empty((m, 3))
        ac = np.empty((m, 3))
        pd = np.empty(m)
        kinematics(xs, ys, zs, kx, ky, base, k, a, q, w, depth, deep, mode, r, e, v, ac, pd)
        for j in range(m):
            i = todo[j]
            # the ramp as Sea.kinematics: a_r = r a + ṙ u, u_r = r u, p_r = r p (the sums
            # come unramped); and no field above the surface
            above = zs[j] > e[j]
            for c in range(3):
                uj = v[j, c]
                aj = ac[j, c]
                cache_val[i, c] = 0.0 if above else r * uj
                cache_val[i, 3 + c] = 0.0 if above else r * aj + rdot * uj
            cache_val[i, 6] = 0.0 if above else r * pd[j]
            for c in range(3):
                cache_p[i, c] = points[i, c]
            cache_ok[i] = True
    stats[2] += hits
    stats[3] += m
    for i in range(n):
        if wet[i]:
            for c in range(3):
                vel[i, c] = cache_val[i, c]
                acc[i, c] = cache_val[i, 3 + c]
            pdyn[i] = cache_val[i, 6]
        else:
            for c in range(3):
                vel[i, c] = 0.0
                acc[i, c] = 0.0
            pdyn[i] = 0.0


@njit(cache=True, nogil=True, inline="always")
def _keep_surface(p: int, x: float, y: float, values: tuple[float, float, float],
                  surf_xy: Any, surf_val: Any, surf_ok: Any, eta_at: Any, gx_at: Any,
                  gy_at: Any) -> None:
    """Surface point ``p`` at (x, y): its η, ∂η/∂X, ∂η/∂Y (``values``) handed out and kept
    in the reuse buffer."""
    surf_xy[p, 0] = x
    surf_xy[p, 1] = y
    surf_ok[p] = True
    for q in range(3):
        surf_val[p, q] = values[q]
    eta_at[p], gx_at[p], gy_at[p] = values


@njit(cache=True, nogil=True)
def _fresh_waves(
    position: Any, centre: Any, conn: Any, element: Any, end_nodes: Any, surface_index: Any,
    points: Any, frames: Any, t: float, kx: Any, ky: Any, base: Any, k: Any, a: Any,
    akx: Any, aky: Any, q: Any, w: Any, depth: float, deep: bool, mode: int, r: float,
    rdot: float, radius: float, surf_t: Any, surf_xy: Any, surf_val: Any, surf_ok: Any,
    kin_t: Any, kin_p: Any, kin_val: Any, kin_ok: Any, stats: Any,
    eta_at: Any, gx_at: Any, gy_at: Any, eta: Any, gx: Any, gy: Any,
    z_rel: Any, up: Any, area: Any, wetted: Any, y_b: Any, z_b: Any, waterline: Any,
    darea: Any, bc: Any, vel: Any, acc: Any, pdyn: Any,
) -> None:
    """Stages 2–4 (up to the wave kinematics) at a time met for the first time: every
    surface point and every wet point summed, element by element, with the phases
    θ_j = base_j − k_x,j X − k_y,j Y carried from point to point instead of reduced afresh:

    * at each node, sin θ_j and cos θ_j as :func:`~floatline.waves._wave_numba._sincos`;
    * at the sub-element centres, which lie on the chord at ξ = (i + ½)/n, where θ_j falls
      by ξ (k_j · Δ) from the start node's: e^{iθ_j} of the first centre is the start
      node's times e^{iψ_j}, ψ_j = −k_j · Δ / (2n), and each next centre's the last one's
      times e^{2iψ_j};
    * at the buoyancy centres of the wet sub-elements and element ends, a small horizontal
      step from the centre or node (:func:`~floatline.waves._wave_numba.shifted_sincos`);
      at the element ends only p_dyn is summed (all the end pressures read; their velocity
      and acceleration are left zero).

    The same sums as the point-by-point path at every point, by products of unit complex
    numbers instead of the reduction of each phase: they agree to round-off. The reuse
    buffers are filled as that path fills them.
    """
    n_sub = element.size
    n_el = conn.shape[0]
    n_end = end_nodes.size
    m = k.size
    k_max = np.max(k) if m > 0 else 0.0
    surf_t[0] = t
    kin_t[0] = t
    surf_ok[:] = False
    kin_ok[:] = False
    node_s = np.empty((n_end, m))
    node_c = np.empty((n_end, m))
    zero = np.zeros(m)
    for j in range(n_end):
        x = position[end_nodes[j], 0]
        y = position[end_nodes[j], 1]
        _sincos(x, y, kx, ky, base, node_s[j], node_c[j])
        _keep_surface(n_sub + j, x, y, surface_from_phase(node_s[j], node_c[j], a, akx, aky, r),
                      surf_xy, surf_val, surf_ok, eta_at, gx_at, gy_at)
    stats[1] += n_sub + n_end
    most = 0  # the most sub-elements of an element
    run = 0
    for i in range(n_sub):
        run = run + 1 if i > 0 and element[i] == element[i - 1] else 1
        most = max(most, run)
    cen_s = np.empty((most, m))
    cen_c = np.empty((most, m))
    ws = np.empty(m)
    wc = np.empty(m)
    w2s = np.empty(m)
    w2c = np.empty(m)
    ps = np.empty(m)
    pc = np.empty(m)
    ch = np.empty(m)
    sh = np.empty(m)
    bits = np.empty(m, dtype=np.int64)
    wet_count = 0
    first = 0
    for el in range(n_el):
        last = first
        while last < n_sub and element[last] == el:
            last += 1
        n_in = last - first
        start_slot = surface_index[n_sub + el] - n_sub
        end_slot = surface_index[n_sub + n_el + el] - n_sub
        if n_in > 0:
            n1 = conn[el, 0]
            n2 = conn[el, 1]
            half = 0.5 / n_in
            _sincos((position[n2, 0] - position[n1, 0]) * half,
                    (position[n2, 1] - position[n1, 1]) * half, kx, ky, zero, ws, wc)
            turned(ws, wc, ws, wc, w2s, w2c)
        for c in range(n_in):
            i = first + c
            if c == 0:
                turned(node_s[start_slot], node_c[start_slot], ws, wc, cen_s[0], cen_c[0])
            else:
                turned(cen_s[c - 1], cen_c[c - 1], w2s, w2c, cen_s[c], cen_c[c])
            _keep_surface(i, centre[i, 0], centre[i, 1],
                          surface_from_phase(cen_s[c], cen_c[c], a, akx, aky, r), surf_xy,
                          surf_val, surf_ok, eta_at, gx_at, gy_at)
        # the immersion of the sub-elements and of the two ends, then their kinematics
        for c in range(n_in + 2):
            i = first + c if c < n_in else n_sub + el + (c - n_in) * n_el
            p = surface_index[i]
            eta[i] = eta_at[p]
            gx[i] = gx_at[p]
            gy[i] = gy_at[p]
            immerse_point(i, points, frames, eta, gx, gy, radius, z_rel, up, area, wetted,
                          y_b, z_b, waterline, darea, bc)
            for d in range(3):
                vel[i, d] = 0.0
                acc[i, d] = 0.0
            pdyn[i] = 0.0
            if not area[i] > 0.0:
                continue
            wet_count += 1
            zb = bc[i, 2]
            if c < n_in:
                shifted_sincos(cen_s[c], cen_c[c], bc[i, 0] - centre[i, 0],
                               bc[i, 1] - centre[i, 1], kx, ky, k_max, ps, pc)
                e, ux, uy, uz, ax, ay, az, pp = point_kinematics(
                    ps, pc, zb, k, k_max, a, q, w, depth, deep, mode, r, ch, sh, bits)
                if not zb > e:  # the ramp as Sea.kinematics; no field above the surface
                    vel[i, 0] = r * ux
                    vel[i, 1] = r * uy
                    vel[i, 2] = r * uz
                    acc[i, 0] = r * ax + rdot * ux
                    acc[i, 1] = r * ay + rdot * uy
                    acc[i, 2] = r * az + rdot * uz
                    pdyn[i] = r * pp
            else:  # the velocity and acceleration stay zero in the reuse buffer: unread
                slot = start_slot if c == n_in else end_slot
                node = end_nodes[slot]
                shifted_cos(node_s[slot], node_c[slot], bc[i, 0] - position[node, 0],
                            bc[i, 1] - position[node, 1], kx, ky, k_max, pc)
                e, pp = point_pressure(pc, zb, k, k_max, a, q, w, depth, deep, mode, r, ch,
                                       sh, bits)
                if not zb > e:
                    pdyn[i] = r * pp
            for d in range(3):
                kin_val[i, d] = vel[i, d]
                kin_val[i, 3 + d] = acc[i, d]
                kin_p[i, d] = bc[i, d]
            kin_val[i, 6] = pdyn[i]
            kin_ok[i] = True
        first = last
    stats[3] += wet_count


@njit(cache=True, nogil=True)
def _current(z: Any, levels: Any, speed: Any, direction: Any, out: Any) -> None:
    """The current at heights ``z``: speed and direction linear in Z between the table's
    levels, constant beyond them, Z clipped at the mean surface (:class:`~floatline.waves.
    Current`); no levels: no current."""
    n_lev = levels.size
    # one level: the same current everywhere, its components once
    ux = speed[0] * np.cos(direction[0]) if n_lev == 1 else 0.0
    uy = speed[0] * np.sin(direction[0]) if n_lev == 1 else 0.0
    for i in range(z.size):
        out[i, 2] = 0.0
        if n_lev <= 1:
            out[i, 0] = ux
            out[i, 1] = uy
            continue
        zq = min(z[i], 0.0)
        u = np.interp(zq, levels, speed)
        d = np.interp(zq, levels, direction)
        out[i, 0] = u * np.cos(d)
        out[i, 1] = u * np.sin(d)


@njit(cache=True, nogil=True)
def _element_local(nodal: Any, frame: Any, conn: Any, out: Any) -> None:
    """Nodal (n_node, 6) values in element axes, local DOF order (n_el, d): T applied to
    every 3-block (translations, then rotations of each node for d = 12; the translations
    for d = 6)."""
    per_node = out.shape[1] // 6  # 3-blocks per node: 2 (beam), 1 (bar)
    for e in range(conn.shape[0]):
        for end in range(2):
            node = conn[e, end]
            for part in range(per_node):
                x0 = nodal[node, 3 * part]
                x1 = nodal[node, 3 * part + 1]
                x2 = nodal[node, 3 * part + 2]
                col = 3 * (end * per_node + part)
                for i in range(3):
                    out[e, col + i] = (frame[e, i, 0] * x0 + frame[e, i, 1] * x1
                                       + frame[e, i, 2] * x2)


@njit(cache=True, nogil=True)
def circle_line_terms(
    # the state and the element frames
    position: Any, velocity: Any, acceleration: Any, frame: Any, twist: Any, level: bool,
    # the layout
    conn: Any, element: Any, xi: Any, end_nodes: Any, surface_index: Any,
    vec_basis: Any, mat_basis: Any, rule: Any, dof_row: Any,
    # the sea: wave sums, ramp, reuse tolerance and the current's table
    t: float, tol: float, kx: Any, ky: Any, base: Any, k: Any, a: Any, akx: Any, aky: Any,
    q: Any, w: Any, depth: float, deep: bool, mode: int, r: float, rdot: float,
    current_levels: Any, current_speed: Any, current_direction: Any,
    # the section and the model's constants
    radius: float, rho: float, g: float, section_area: float, breadth: float,
    height: float, cd_x: float, cd_y: float, cd_z: float, drag_s: Any, drag_cy: Any,
    drag_cz: Any, use_table: bool, knots: Any, cubics: Any, rho_cm_y: float,
    rho_cm_z: float, with_end_pressure: bool, active: Any, active_el: Any, tangent: bool,
    # the reuse buffers: surface (time, points, values, valid), kinematics (the same), counts
    surf_t: Any, surf_xy: Any, surf_val: Any, surf_ok: Any, kin_t: Any, kin_p: Any,
    kin_val: Any, kin_ok: Any, stats: Any,
    # outputs per sub-element and element end (centres first, then starts, then ends)
    z_rel: Any, area: Any, sub_frame: Any,
    # outputs per element
    s_local: Any, m_local: Any, c_local: Any, d_local: Any, kz_columns: Any,
    kz_global: Any, end_force: Any,
    # outputs per sub-element (sub-element frame, for the results)
    fk_out: Any, diff_out: Any, drag_out: Any, m4_out: Any, b4_out: Any,
    # the immersion the table is read at (Z_rel / |t'|) and the wave's velocity at the
    # buoyancy centre (global axes), per sub-element: what the radiation memory needs
    table_z_out: Any, wave_vel_out: Any,
    # the surface slope (∂η/∂X, ∂η/∂Y) at the sub-element centres: the validity check's
    slope_out: Any,
) -> None:  # pragma: no cover - compiled
    """The stages 1–5 of the module notes, for one element set of one circular section."""
    n_sub = element.size
    n_el = conn.shape[0]
    n_end = end_nodes.size
    n = n_sub + 2 * n_el
    # 1. poses
    centre = np.empty((n_sub, 3))
    sub_velocity = np.empty((n_sub, 3))
    turn = np.empty((n_sub, 2))
    poses(position, velocity, frame, twist, conn, element, xi, level, centre, sub_velocity,
          sub_frame, turn)
    # the points: sub-element centres, then element starts and ends, with their frames
    points = np.empty((n, 3))
    frames = np.empty((n, 3, 3))
    for i in range(n):
        if i < n_sub:
            for c in range(3):
                points[i, c] = centre[i, c]
                for d in range(3):
                    frames[i, c, d] = sub_frame[i, c, d]
        else:
            e = (i - n_sub) % n_el
            node = conn[e, 0] if i < n_sub + n_el else conn[e, 1]
            for c in range(3):
                points[i, c] = position[node, c]
                for d in range(3):
                    frames[i, c, d] = frame[e, c, d]
    eta_at = np.empty(n_sub + n_end)
    gx_at = np.empty(n_sub + n_end)
    gy_at = np.empty(n_sub + n_end)
    eta = np.empty(n)
    gx = np.empty(n)
    gy = np.empty(n)
    up = np.empty((n, 2))
    wetted = np.empty(n)
    y_b = np.empty(n)
    z_b = np.empty(n)
    waterline = np.empty(n)
    darea = np.empty(n)
    bc = np.empty((n, 3))
    vel = np.empty((n, 3))
    acc = np.empty((n, 3))
    pdyn = np.empty(n)
    if surf_t[0] != t or kin_t[0] != t:
        # 2–4 at a new time: everything summed, element by element
        _fresh_waves(position, centre, conn, element, end_nodes, surface_index, points,
                     frames, t, kx, ky, base, k, a, akx, aky, q, w, depth, deep, mode, r,
                     rdot, radius, surf_t, surf_xy, surf_val, surf_ok, kin_t, kin_p, kin_val,
                     kin_ok, stats, eta_at, gx_at, gy_at, eta, gx, gy, z_rel, up, area,
                     wetted, y_b, z_b, waterline, darea, bc, vel, acc, pdyn)
    else:
        # 2. the surface at the centres and at each node once, kept where a point has not
        # moved
        sx = np.empty(n_sub + n_end)
        sy = np.empty(n_sub + n_end)
        for i in range(n_sub):
            sx[i] = centre[i, 0]
            sy[i] = centre[i, 1]
        for j in range(n_end):
            sx[n_sub + j] = position[end_nodes[j], 0]
            sy[n_sub + j] = position[end_nodes[j], 1]
        _surface(sx, sy, t, tol, kx, ky, base, a, akx, aky, r, surf_t, surf_xy, surf_val,
                 surf_ok, stats, eta_at, gx_at, gy_at)
        # 3. immersion of the sub-elements and of the element starts and ends
        for i in range(n):
            p = surface_index[i]
            eta[i] = eta_at[p]
            gx[i] = gx_at[p]
            gy[i] = gy_at[p]
        circle_immersion(points, frames, eta, gx, gy, radius, z_rel, up, area, wetted, y_b,
                         z_b, waterline, darea, bc)
        # 4. kinematics at the wet buoyancy centres
        wet = np.empty(n, dtype=np.bool_)
        for i in range(n):
            wet[i] = area[i] > 0.0
        _wet_kinematics(bc, wet, eta, t, tol, kx, ky, base, k, a, q, w, depth, deep, mode, r,
                        rdot, kin_t, kin_p, kin_val, kin_ok, stats, vel, acc, pdyn)
    # 4. the current and the end pressures
    current = np.empty((n_sub, 3))
    _current(bc[:n_sub, 2], current_levels, current_speed, current_direction, current)
    end_area = area[n_sub:].copy()
    pressure = np.empty(2 * n_el)
    for j in range(2 * n_el):
        pressure[j] = pdyn[n_sub + j] - rho * g * bc[n_sub + j, 2] if end_area[j] > 0.0 else 0.0
    for i in range(n_sub):
        norm = math.sqrt(up[i, 0] * up[i, 0] + up[i, 1] * up[i, 1])  # |t'| <= 1
        table_z_out[i] = z_rel[i] / norm if norm > 0.0 else z_rel[i]
        for c in range(3):
            wave_vel_out[i, c] = vel[i, c]
        slope_out[i, 0] = gx_at[i]
        slope_out[i, 1] = gy_at[i]
    # 5. strip loads and their integration, with the structure's acceleration and velocity
    # in element axes for the immersion tangent of the radiation forces
    d = dof_row.size
    acc_local = np.empty((n_el, d))
    vel_local = np.empty((n_el, d))
    if tangent:
        _element_local(acceleration, frame, conn, acc_local)
        _element_local(velocity, frame, conn, vel_local)
    else:  # what only the immersion tangent reads
        acc_local[:] = 0.0
        vel_local[:] = 0.0
    loads_and_integrals(
        sub_frame, turn, element, xi, sub_velocity, z_rel[:n_sub], up[:n_sub], area[:n_sub],
        wetted[:n_sub], y_b[:n_sub], z_b[:n_sub], darea[:n_sub], vel[:n_sub], acc[:n_sub],
        current, vec_basis, mat_basis, rule, dof_row, frame, end_area, pressure, acc_local,
        vel_local, rho, g,
        section_area, breadth, height, cd_x, cd_y, cd_z, drag_s, drag_cy, drag_cz, use_table,
        knots, cubics, rho_cm_y,
        rho_cm_z, not with_end_pressure, with_end_pressure, active, active_el, tangent,
        s_local,
        m_local, c_local, d_local, kz_columns, kz_global, end_force, fk_out, diff_out,
        drag_out, m4_out, b4_out,
    )
