"""Compiled (numba) wave kinematics, fused over points × components.

The same computation as the numpy path of :meth:`floatline.waves.Sea.kinematics` (which stays
the reference, and the fallback when numba is not installed): per point, the phase
θ_j = base_j − k_x,j X − k_y,j Y, sin θ_j and cos θ_j by the range reduction and polynomials
of :mod:`floatline.waves._trig`, η = r Σ a_j cos θ_j, the wave-zone height Z_e, the depth
functions e^{k_j Z_e} (+ e^{−k_j (Z_e + 2h)}), and the weighted sums that give u, ∂u/∂t and
p_dyn. Nothing of size (n, n_components) is stored.

This module imports numba; :mod:`floatline.waves._kernel` imports it on first use only.

How it is made fast, and why the arithmetic stays that of the reference:

* The loops over components are branch-free float arithmetic (rint by adding and subtracting
  1.5·2^52, 2^n assembled from its exponent bits), so that LLVM vectorises them with AVX2;
  libm's scalar sin, cos and exp would cost several times more.
* Each loop is its own compiled function with its own floating-point flags. The polynomial
  loops may contract a·b + c into one FMA (``contract``: one rounding instead of two) but may
  not reassociate, which would cancel the rint trick. The sums over components may
  reassociate (``reassoc``), which is what lets them vectorise; they differ from the
  reference's order only by rounding. No flag assumes away NaN or infinity.
* The kernels release the GIL: :mod:`floatline.waves._kernel` shares the points of one call
  among a few threads.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from floatline.kernel_cache import refresh_kernel_caches
from floatline.waves._kernel import AIRY, EXTRAPOLATED, WHEELER
from floatline.waves._trig import _COS, _PIO2_HI, _PIO2_LO, _SIN

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first

_S6, _S5, _S4, _S3, _S2, _S1 = _SIN
_C7, _C6, _C5, _C4, _C3, _C2, _C1 = _COS
_TWO_OVER_PI = 2.0 / math.pi
_TINY = 1e-300
# exp x = 2^n e^r, n = rint(x / ln 2), |r| <= ln2 / 2; ln 2 split so that n ln2_hi is exact, and
# e^r by its Taylor series to r^13 (truncation < 5e-18 relative).
_INV_LN2 = 1.0 / math.log(2.0)
_HALF_LN2 = 0.5 * 6.93147180369123816490e-01  # a hair below ln 2 / 2: |n| = 0 is then sure
_LN2_HI = 6.93147180369123816490e-01
_LN2_LO = 1.90821492927058770002e-10
(_E0, _E1, _E2, _E3, _E4, _E5, _E6, _E7, _E8, _E9, _E10, _E11, _E12, _E13) = (
    1.0 / math.factorial(i) for i in range(14)
)
#: 1.5 · 2^52: (x + _ROUND) − _ROUND rounds x to the nearest integer for |x| < 2^51.
_ROUND = 6755399441055744.0
_ROUND_BITS = int(np.array(_ROUND).view(np.int64))



#: |p| below which :func:`shifted_sincos` takes sin p and cos p by their Taylor series
_SMALL_SHIFT = 1.0 / 16.0
_T3, _T5, _T7, _T9 = -1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362880.0
_T2, _T4, _T6, _T8 = -0.5, 1.0 / 24.0, -1.0 / 720.0, 1.0 / 40320.0

_POLY = {"contract"}  # FMA allowed, no reassociation (the rint trick must survive)
_SUM = {"reassoc", "contract", "nsz"}  # sums over components: any order


@njit(inline="always")
def _reduced(t: float) -> tuple[float, float, float, float]:
    """sin r, cos r and cos(qπ/2), sin(qπ/2) for θ = r + q π/2, |r| <= π/4 (:mod:`_trig`).

    Inlined into the loops below, so it takes their floating-point flags (FMA, no
    reassociation)."""
    qq = (t * _TWO_OVER_PI + _ROUND) - _ROUND  # rint(2θ/π), branch-free
    rr = t - qq * _PIO2_HI
    rr = rr - qq * _PIO2_LO  # |rr| <= π/4
    r2 = rr * rr
    ss = rr + rr * r2 * (_S1 + r2 * (_S2 + r2 * (_S3 + r2 * (_S4 + r2 * (_S5 + r2 * _S6)))))
    cc = 1.0 + r2 * (_C1 + r2 * (_C2 + r2 * (_C3 + r2 * (_C4 + r2 * (
        _C5 + r2 * (_C6 + r2 * _C7))))))
    # q − 4 rint(q/4) in {−2, …, 2}; cos(qπ/2) = 1 − |qm|, sin(qπ/2) = qm (2 − |qm|)
    # (float arithmetic only: AVX2 has no vector float -> int64 conversion)
    qm = qq - 4.0 * ((qq * 0.25 + _ROUND) - _ROUND)
    aq = abs(qm)
    return ss, cc, 1.0 - aq, qm * (2.0 - aq)


@njit(fastmath=_POLY, cache=True, nogil=True)
def _sincos(x: float, y: float, kx: Any, ky: Any, base: Any, s: Any, c: Any) -> None:
    """s_j, c_j = sin θ_j, cos θ_j at the point (x, y), θ_j = base_j − kx_j x − ky_j y."""
    for j in range(kx.size):
        ss, cc, cq, sq = _reduced(base[j] - kx[j] * x - ky[j] * y)
        s[j] = ss * cq + cc * sq
        c[j] = cc * cq - ss * sq


@njit(fastmath=_POLY, cache=True, nogil=True)
def _cos(x: float, y: float, kx: Any, ky: Any, base: Any, c: Any) -> None:
    """c_j = cos θ_j at the point (x, y), as in :func:`_sincos`."""
    for j in range(kx.size):
        ss, cc, cq, sq = _reduced(base[j] - kx[j] * x - ky[j] * y)
        c[j] = cc * cq - ss * sq


@njit(inline="always")
def _step_sincos(p: float, small: bool) -> tuple[float, float]:
    """sin p and cos p of a phase step: their Taylor series to p⁹ and p⁸ where ``small``
    (|p| <= 1/16: the first terms left out are below 3e-19), else the reduced polynomials.
    Inlined, so it takes the caller's floating-point flags."""
    if small:
        p2 = p * p
        return (p + p * p2 * (_T3 + p2 * (_T5 + p2 * (_T7 + p2 * _T9))),
                1.0 + p2 * (_T2 + p2 * (_T4 + p2 * (_T6 + p2 * _T8))))
    ss, cc, cq, sq = _reduced(p)
    return ss * cq + cc * sq, cc * cq - ss * sq


@njit(fastmath=_POLY, cache=True, nogil=True)
def shifted_sincos(s_ref: Any, c_ref: Any, dx: float, dy: float, kx: Any, ky: Any,
                   k_max: float, s: Any, c: Any) -> None:
    """s_j, c_j = sin θ_j, cos θ_j at (x + dx, y + dy) from ``s_ref``, ``c_ref`` at (x, y):
    θ_j changes by p_j = −(k_x,j dx + k_y,j dy), and by the angle-addition formulas
    sin(θ + p) = sin θ cos p + cos θ sin p, cos(θ + p) = cos θ cos p − sin θ sin p.

    Where every |p_j| <= 1/16 (k_max (|dx| + |dy|) bounds them), sin p and cos p are their
    Taylor series (:func:`_step_sincos`); otherwise the reduced polynomials of
    :func:`_sincos`.
    """
    small = k_max * (abs(dx) + abs(dy)) <= _SMALL_SHIFT
    for j in range(kx.size):
        sp, cp = _step_sincos(-(kx[j] * dx + ky[j] * dy), small)
        sr = s_ref[j]
        cr = c_ref[j]
        s[j] = sr * cp + cr * sp
        c[j] = cr * cp - sr * sp


@njit(fastmath=_POLY, cache=True, nogil=True)
def shifted_cos(s_ref: Any, c_ref: Any, dx: float, dy: float, kx: Any, ky: Any,
                k_max: float, c: Any) -> None:
    """c_j = cos θ_j at (x + dx, y + dy) alone, as :func:`shifted_sincos`."""
    small = k_max * (abs(dx) + abs(dy)) <= _SMALL_SHIFT
    for j in range(kx.size):
        sp, cp = _step_sincos(-(kx[j] * dx + ky[j] * dy), small)
        c[j] = c_ref[j] * cp - s_ref[j] * sp


@njit(fastmath=_POLY, cache=True, nogil=True)
def turned(s_ref: Any, c_ref: Any, ws: Any, wc: Any, s: Any, c: Any) -> None:
    """s_j, c_j = sin, cos of θ_j + ψ_j from those of θ_j and of ψ_j (``ws``, ``wc``): the
    product of the unit complex numbers e^{iθ_j} e^{iψ_j}."""
    for j in range(ws.size):
        sr = s_ref[j]
        cr = c_ref[j]
        s[j] = sr * wc[j] + cr * ws[j]
        c[j] = cr * wc[j] - sr * ws[j]


@njit(fastmath=_SUM, cache=True, nogil=True)
def _dot(a: Any, b: Any) -> float:
    """Σ_j a_j b_j."""
    acc = 0.0
    for j in range(a.size):
        acc += a[j] * b[j]
    return acc


@njit(fastmath=_POLY, cache=True, nogil=True)
def _exp_kz(k: Any, k_max: float, ze: float, e: Any, bits: Any) -> None:
    """e_j = e^{k_j Z_e}: 2^n times the Taylor polynomial of e^r, |r| <= ln 2 / 2.

    Near the surface, where every |k_j Z_e| <= ln 2 / 2 already (k_max = max k_j), the
    polynomial is taken directly at k_j Z_e (n = 0): the same value without the reduction.
    """
    if k_max * abs(ze) <= _HALF_LN2:
        for j in range(k.size):
            rr = k[j] * ze
            e[j] = _E0 + rr * (_E1 + rr * (_E2 + rr * (_E3 + rr * (_E4 + rr * (_E5 + rr * (
                _E6 + rr * (_E7 + rr * (_E8 + rr * (_E9 + rr * (_E10 + rr * (_E11 + rr * (
                    _E12 + rr * _E13))))))))))))
        return
    two_n = bits.view(np.float64)
    for j in range(k.size):
        xx = min(max(k[j] * ze, -708.0), 709.0)
        nn = (xx * _INV_LN2 + _ROUND) - _ROUND
        rr = xx - nn * _LN2_HI
        rr = rr - nn * _LN2_LO
        e[j] = _E0 + rr * (_E1 + rr * (_E2 + rr * (_E3 + rr * (_E4 + rr * (_E5 + rr * (
            _E6 + rr * (_E7 + rr * (_E8 + rr * (_E9 + rr * (_E10 + rr * (_E11 + rr * (
                _E12 + rr * _E13))))))))))))
        two_n[j] = nn + _ROUND  # the bit pattern is that of _ROUND plus n
    for j in range(k.size):
        bits[j] = (bits[j] - _ROUND_BITS + 1023) << 52  # now the double 2^n
    for j in range(k.size):
        e[j] *= two_n[j]


@njit(fastmath=_POLY, cache=True, nogil=True)
def _depth_functions(
    k: Any, q: Any, deep: bool, dz: float, ch: Any, sh: Any
) -> None:
    """ch, sh from e^{kZ_e} (in ch on entry): e ± q/e (finite depth), then the extrapolation
    above the mean level by dz (Taylor to first order, as the reference). In deep water
    ch = sh and only ch is filled."""
    m = k.size
    if deep:  # ch = sh = e^{kZ}: the caller passes ch for sh
        if dz > 0.0:
            for j in range(m):
                ch[j] *= 1.0 + dz * k[j]
        return
    for j in range(m):
        e1 = ch[j]
        e3 = q[j] / max(e1, _TINY)
        ch[j] = e1 + e3
        sh[j] = e1 - e3
    if dz > 0.0:
        for j in range(m):
            dzk = dz * k[j]
            chj = ch[j]
            ch[j] = chj + dzk * sh[j]
            sh[j] = sh[j] + dzk * chj


@njit(fastmath=_SUM, cache=True, nogil=True)
def _weighted_sums(
    c: Any, s: Any, ch: Any, sh: Any, w: Any
) -> tuple[float, float, float, float, float, float, float]:
    """u_x, u_y, u_z, a_x, a_y, a_z, p_dyn as weighted sums over components.

    ``w`` (7, m) holds, row by row, the weights of c·ch for u_x, u_y, p_dyn, of s·ch for a_x,
    a_y, of s·sh for u_z and of c·sh for a_z.
    """
    ux = uy = uz = ax = ay = az = pp = 0.0
    for j in range(c.size):
        cch = c[j] * ch[j]
        sch = s[j] * ch[j]
        ux += cch * w[0, j]
        uy += cch * w[1, j]
        pp += cch * w[2, j]
        ax += sch * w[3, j]
        ay += sch * w[4, j]
        uz += s[j] * sh[j] * w[5, j]
        az += c[j] * sh[j] * w[6, j]
    return ux, uy, uz, ax, ay, az, pp


@njit(inline="always")
def _exp_series(rr: float) -> float:
    """e^rr by its Taylor series to rr^13, for |rr| <= ln 2 / 2 (truncation < 5e-18
    relative): the polynomial of :func:`_exp_kz` without the reduction. Inlined, so it
    takes the caller's floating-point flags."""
    return _E0 + rr * (_E1 + rr * (_E2 + rr * (_E3 + rr * (_E4 + rr * (_E5 + rr * (
        _E6 + rr * (_E7 + rr * (_E8 + rr * (_E9 + rr * (_E10 + rr * (_E11 + rr * (
            _E12 + rr * _E13))))))))))))


@njit(fastmath=_SUM, cache=True, nogil=True)
def _near_surface_sums(
    c: Any, s: Any, k: Any, ze: float, w: Any
) -> tuple[float, float, float, float, float, float, float]:
    """The sums of :func:`_weighted_sums` in deep water (ch = sh = e^{k_j Z_e}) where every
    |k_j Z_e| <= ln 2 / 2, with e^{k_j Z_e} by its series in the same loop: one pass over
    the components instead of three, and no array of the depth functions. (The series needs
    no rounding trick, so the loop may reassociate as the sums do.)"""
    ux = uy = uz = ax = ay = az = pp = 0.0
    for j in range(c.size):
        e = _exp_series(k[j] * ze)
        cch = c[j] * e
        sch = s[j] * e
        ux += cch * w[0, j]
        uy += cch * w[1, j]
        pp += cch * w[2, j]
        ax += sch * w[3, j]
        ay += sch * w[4, j]
        uz += sch * w[5, j]
        az += cch * w[6, j]
    return ux, uy, uz, ax, ay, az, pp


@njit(fastmath=_SUM, cache=True, nogil=True)
def _near_surface_pressure(c: Any, k: Any, ze: float, wp: Any) -> float:
    """p_dyn alone, as :func:`_near_surface_sums` (``wp``: its weights)."""
    pp = 0.0
    for j in range(c.size):
        pp += wp[j] * c[j] * _exp_series(k[j] * ze)
    return pp


@njit(cache=True, nogil=True)
def _wave_zone_height(zi: float, e: float, depth: float, deep: bool, mode: int
                      ) -> tuple[float, float]:
    """Z_e at which the depth functions are evaluated, and the extrapolation height dz."""
    if not deep and zi < -depth:
        zi = -depth
    dz = 0.0
    if mode == WHEELER:
        if deep:
            ze = zi - e
        else:
            ze = (zi - e) * (depth / max(depth + e, 1e-9 * depth))
        ze = min(ze, 0.0)
    elif mode == AIRY:
        ze = min(zi, e)
    else:
        ze = min(zi, 0.0)
        if mode == EXTRAPOLATED:
            dz = max(min(zi, e), 0.0)
    return ze, dz


@njit(cache=True, nogil=True)
def point_kinematics(
    s: Any, c: Any, zi: float, k: Any, k_max: float, a: Any, q: Any, w: Any, depth: float,
    deep: bool, mode: int, r: float, ch: Any, sh: Any, bits: Any,
) -> tuple[float, float, float, float, float, float, float, float]:
    """η (ramped), u_x, u_y, u_z, a_x, a_y, a_z, p_dyn (unramped) at one point of height
    ``zi`` from s_j, c_j = sin θ_j, cos θ_j there (``ch``, ``sh``, ``bits``: scratch of the
    components' size)."""
    e = r * _dot(a, c)
    ze, dz = _wave_zone_height(zi, e, depth, deep, mode)
    if deep and dz == 0.0 and k_max * abs(ze) <= _HALF_LN2:  # near the surface, deep water
        ux, uy, uz, ax, ay, az, pp = _near_surface_sums(c, s, k, ze, w)
        return e, ux, uy, uz, ax, ay, az, pp
    _exp_kz(k, k_max, ze, ch, bits)
    _depth_functions(k, q, deep, dz, ch, sh)
    ux, uy, uz, ax, ay, az, pp = _weighted_sums(c, s, ch, ch if deep else sh, w)
    return e, ux, uy, uz, ax, ay, az, pp


@njit(cache=True, nogil=True)
def point_pressure(
    c: Any, zi: float, k: Any, k_max: float, a: Any, q: Any, w: Any, depth: float,
    deep: bool, mode: int, r: float, ch: Any, sh: Any, bits: Any,
) -> tuple[float, float]:
    """η (ramped) and p_dyn (unramped) alone at one point, from c_j = cos θ_j there (the
    p_dyn of :func:`point_kinematics`, without the velocity and acceleration sums)."""
    e = r * _dot(a, c)
    ze, dz = _wave_zone_height(zi, e, depth, deep, mode)
    if deep and dz == 0.0 and k_max * abs(ze) <= _HALF_LN2:
        return e, _near_surface_pressure(c, k, ze, w[2])
    _exp_kz(k, k_max, ze, ch, bits)
    _depth_functions(k, q, deep, dz, ch, sh)
    return e, _dot3(w[2], c, ch)


@njit(fastmath=_SUM, cache=True, nogil=True)
def _dot3(a: Any, b: Any, c: Any) -> float:
    """Σ_j a_j b_j c_j."""
    acc = 0.0
    for j in range(a.size):
        acc += a[j] * b[j] * c[j]
    return acc


@njit(cache=True, nogil=True)
def kinematics(
    x: Any, y: Any, z: Any, kx: Any, ky: Any, base: Any, k: Any, a: Any, q: Any, w: Any,
    depth: float, deep: bool, mode: int, r: float,
    eta: Any, vel: Any, acc: Any, pdyn: Any,
) -> None:
    """Fill eta (ramped), vel, acc, pdyn (unramped) at every point (X, Y, Z) = (x, y, z).

    kx, ky, k, a: wave-number components, wave numbers and amplitudes; base: ω t + φ reduced
    modulo 2π; q: e^{−2kh} (zeros in deep water); w: the weights (7, m) of
    :func:`_weighted_sums`; mode: the wave-zone code; r: the ramp factor.
    """
    m = k.size
    k_max = np.max(k) if m > 0 else 0.0
    s = np.empty(m)
    c = np.empty(m)
    ch = np.empty(m)
    sh = np.empty(m)
    bits = np.empty(m, dtype=np.int64)
    for i in range(x.size):
        _sincos(x[i], y[i], kx, ky, base, s, c)
        e, ux, uy, uz, ax, ay, az, pp = point_kinematics(s, c, z[i], k, k_max, a, q, w, depth,
                                                         deep, mode, r, ch, sh, bits)
        eta[i] = e
        vel[i, 0] = ux
        vel[i, 1] = uy
        vel[i, 2] = uz
        acc[i, 0] = ax
        acc[i, 1] = ay
        acc[i, 2] = az
        pdyn[i] = pp


@njit(cache=True, nogil=True)
def elevation(x: Any, y: Any, kx: Any, ky: Any, base: Any, a: Any, r: float, eta: Any) -> None:
    """η_i = r Σ_j a_j cos θ_ij at the points (x_i, y_i)."""
    c = np.empty(a.size)
    for i in range(x.size):
        _cos(x[i], y[i], kx, ky, base, c)
        eta[i] = r * _dot(a, c)


@njit(fastmath=_SUM, cache=True, nogil=True)
def _surface_sums(s: Any, c: Any, a: Any, akx: Any, aky: Any) -> tuple[float, float, float]:
    """Σ_j a_j c_j, Σ_j akx_j s_j, Σ_j aky_j s_j."""
    e = gx = gy = 0.0
    for j in range(a.size):
        e += a[j] * c[j]
        gx += akx[j] * s[j]
        gy += aky[j] * s[j]
    return e, gx, gy


@njit(cache=True, nogil=True)
def surface_from_phase(s: Any, c: Any, a: Any, akx: Any, aky: Any,
                       r: float) -> tuple[float, float, float]:
    """η = r Σ_j a_j cos θ_j and its slopes ∂η/∂X = r Σ_j a_j k_x,j sin θ_j, ∂η/∂Y alike,
    from s_j, c_j = sin θ_j, cos θ_j at a point (the three sums in one pass)."""
    e, gx, gy = _surface_sums(s, c, a, akx, aky)
    return r * e, r * gx, r * gy


@njit(cache=True, nogil=True)
def elevation_slope(x: Any, y: Any, kx: Any, ky: Any, base: Any, a: Any, akx: Any, aky: Any,
                    r: float, eta: Any, gx: Any, gy: Any) -> None:
    """η_i = r Σ_j a_j cos θ_ij and its slope ∂η/∂X = r Σ_j a_j k_x,j sin θ_ij (and the same
    in Y) at the points (x_i, y_i); ``akx``, ``aky`` are a_j k_x,j and a_j k_y,j."""
    s = np.empty(a.size)
    c = np.empty(a.size)
    for i in range(x.size):
        _sincos(x[i], y[i], kx, ky, base, s, c)
        eta[i], gx[i], gy[i] = surface_from_phase(s, c, a, akx, aky, r)
