"""Optional compiled kernel of the wave kinematics (numba), fused over points × components.

This is the same computation as the numpy path of :meth:`floatline.waves.Sea.kinematics`
(which stays the reference, and the fallback when numba is not installed): per point, the
phase θ_j, sin/cos by the range reduction and polynomials of :mod:`floatline.waves._trig`,
η = r Σ a_j cos θ_j, the wave-zone height, the depth ratios and the weighted sums. Nothing
of size (n, n_components) is stored. Tests compare it with the numpy path.

The inner loops over components are written branch-free, with float arithmetic only (the
rounding to an integer by adding and subtracting 1.5·2^52, e^x as 2^n times a Taylor
polynomial with 2^n assembled from its exponent bits), so that LLVM vectorises them with AVX2;
libm's scalar sin, cos and exp would cost several times more.
"""

from __future__ import annotations

import importlib.util
import math
from typing import Any

import numpy as np

from floatline.waves._trig import _COS, _PIO2_HI, _PIO2_LO, _SIN


def _numba_available() -> bool:
    try:
        return importlib.util.find_spec("numba") is not None
    except (ImportError, ValueError):  # e.g. numba blocked by sys.modules["numba"] = None
        return False


#: numba is optional (not a declared dependency of floatline). It is imported, and the kernel
#: compiled (or loaded from numba's on-disk cache), on the first call only, so that importing
#: floatline stays fast.
AVAILABLE = _numba_available()

#: Wave-zone codes of the kernel (same meaning as floatline.waves.WaveZone).
WHEELER, VERTICAL, EXTRAPOLATED, AIRY = 0, 1, 2, 3

_S7, _S6, _S5, _S4, _S3, _S2, _S1 = _SIN
_C8, _C7, _C6, _C5, _C4, _C3, _C2, _C1 = _COS
_TWO_OVER_PI = 2.0 / math.pi
_TINY = 1e-300
# exp x = 2^n e^r, n = rint(x / ln 2), |r| <= ln2 / 2; ln 2 split so that n ln2_hi is exact, and
# e^r by its Taylor series to r^13 (truncation < 5e-18 relative).
_INV_LN2 = 1.0 / math.log(2.0)
_LN2_HI = 6.93147180369123816490e-01
_LN2_LO = 1.90821492927058770002e-10
(_E0, _E1, _E2, _E3, _E4, _E5, _E6, _E7, _E8, _E9, _E10, _E11, _E12, _E13) = (
    1.0 / math.factorial(i) for i in range(14)
)
#: 1.5 · 2^52: (x + _ROUND) − _ROUND rounds x to the nearest integer for |x| < 2^51.
_ROUND = 6755399441055744.0
_ROUND_BITS = int(np.array(_ROUND).view(np.int64))


def _kinematics_py(
    x: Any, y: Any, z: Any, kx: Any, ky: Any, base: Any, k: Any, a: Any, q: Any,
    wc: Any, ws: Any, wss: Any, wcs: Any,
    depth: float, deep: bool, mode: int, r: float,
    eta: Any, vel: Any, acc: Any, pdyn: Any,
) -> None:  # pragma: no cover - compiled by numba; the numpy path is the reference
    """Fill eta, vel, acc, pdyn (unramped but η) for every point; see the module docstring."""
    n = x.size
    m = k.size
    s = np.empty(m)
    c = np.empty(m)
    ch = np.empty(m)
    sh = np.empty(m)
    bits = np.empty(m, dtype=np.int64)
    two_n = bits.view(np.float64)
    for i in range(n):
        xi = x[i]
        yi = y[i]
        # phase, then sin/cos by reduction to |r| <= π/4 and Taylor polynomials
        for j in range(m):
            t = base[j] - kx[j] * xi - ky[j] * yi
            qq = (t * _TWO_OVER_PI + _ROUND) - _ROUND  # rint, branch-free (vectorises)
            rr = t - qq * _PIO2_HI
            rr = rr - qq * _PIO2_LO
            r2 = rr * rr
            ss = rr + rr * r2 * (_S1 + r2 * (_S2 + r2 * (_S3 + r2 * (_S4 + r2 * (
                _S5 + r2 * (_S6 + r2 * _S7))))))
            cc = 1.0 + r2 * (_C1 + r2 * (_C2 + r2 * (_C3 + r2 * (_C4 + r2 * (
                _C5 + r2 * (_C6 + r2 * (_C7 + r2 * _C8)))))))
            # q − 4 rint(q/4) in {−2, …, 2}; cos(qπ/2) = 1 − |qm|, sin(qπ/2) = qm (2 − |qm|)
            # (float arithmetic only: AVX2 has no vector float -> int64 conversion)
            qm = qq - 4.0 * ((qq * 0.25 + _ROUND) - _ROUND)
            aq = abs(qm)
            cq = 1.0 - aq
            sq = qm * (2.0 - aq)
            s[j] = ss * cq + cc * sq
            c[j] = cc * cq - ss * sq
        e = 0.0
        for j in range(m):
            e += a[j] * c[j]
        e *= r
        eta[i] = e

        zi = z[i]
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

        # depth ratios (scaled as in the numpy path): e^{kZ} by a branch-free polynomial so
        # that the loop vectorises; 2^n is assembled from its exponent bits.
        for j in range(m):
            xx = min(max(k[j] * ze, -708.0), 709.0)
            nn = (xx * _INV_LN2 + _ROUND) - _ROUND
            rr = xx - nn * _LN2_HI
            rr = rr - nn * _LN2_LO
            ch[j] = _E0 + rr * (_E1 + rr * (_E2 + rr * (_E3 + rr * (_E4 + rr * (_E5 + rr * (
                _E6 + rr * (_E7 + rr * (_E8 + rr * (_E9 + rr * (_E10 + rr * (_E11 + rr * (
                    _E12 + rr * _E13))))))))))))
            two_n[j] = nn + _ROUND  # the bit pattern is that of _ROUND plus n
        for j in range(m):
            bits[j] = (bits[j] - _ROUND_BITS + 1023) << 52  # now the double 2^n
        for j in range(m):
            ch[j] *= two_n[j]  # e^{kZ}
        if deep:
            for j in range(m):
                ch[j] *= 1.0 + dz * k[j]
                sh[j] = ch[j]
        else:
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
        ux = 0.0
        uy = 0.0
        uz = 0.0
        ax = 0.0
        ay = 0.0
        az = 0.0
        pp = 0.0
        for j in range(m):
            cch = c[j] * ch[j]
            sch = s[j] * ch[j]
            ux += cch * wc[j, 0]
            uy += cch * wc[j, 1]
            pp += cch * wc[j, 2]
            ax += sch * ws[j, 0]
            ay += sch * ws[j, 1]
            uz += s[j] * sh[j] * wss[j]
            az += c[j] * sh[j] * wcs[j]
        vel[i, 0] = ux
        vel[i, 1] = uy
        vel[i, 2] = uz
        acc[i, 0] = ax
        acc[i, 1] = ay
        acc[i, 2] = az
        pdyn[i] = pp


def _elevation_py(
    x: Any, y: Any, kx: Any, ky: Any, base: Any, a: Any, r: float, eta: Any
) -> None:  # pragma: no cover - compiled by numba; the numpy path is the reference
    """η_i = r Σ_j a_j cos θ_ij, cos by the same reduction and polynomials as above."""
    n = x.size
    m = a.size
    cos_t = np.empty(m)
    for i in range(n):
        xi = x[i]
        yi = y[i]
        for j in range(m):
            t = base[j] - kx[j] * xi - ky[j] * yi
            qq = (t * _TWO_OVER_PI + _ROUND) - _ROUND  # rint, branch-free (vectorises)
            rr = t - qq * _PIO2_HI
            rr = rr - qq * _PIO2_LO
            r2 = rr * rr
            ss = rr + rr * r2 * (_S1 + r2 * (_S2 + r2 * (_S3 + r2 * (_S4 + r2 * (
                _S5 + r2 * (_S6 + r2 * _S7))))))
            cc = 1.0 + r2 * (_C1 + r2 * (_C2 + r2 * (_C3 + r2 * (_C4 + r2 * (
                _C5 + r2 * (_C6 + r2 * (_C7 + r2 * _C8)))))))
            # q − 4 rint(q/4) in {−2, …, 2}; cos(qπ/2) = 1 − |qm|, sin(qπ/2) = qm (2 − |qm|)
            # (float arithmetic only: AVX2 has no vector float -> int64 conversion)
            qm = qq - 4.0 * ((qq * 0.25 + _ROUND) - _ROUND)
            aq = abs(qm)
            cq = 1.0 - aq
            sq = qm * (2.0 - aq)
            cos_t[j] = cc * cq - ss * sq
        e = 0.0
        for j in range(m):
            e += a[j] * cos_t[j]
        eta[i] = r * e


_compiled: Any = None
_compiled_elevation: Any = None


def kinematics_kernel(*args: Any) -> None:
    """Run the compiled kernel (compiling it on first use); arguments as ``_kinematics_py``."""
    global _compiled
    if _compiled is None:
        import numba

        _compiled = numba.njit(cache=True, fastmath=False, nogil=True)(_kinematics_py)
    _compiled(*args)



def elevation_kernel(*args: Any) -> None:
    """Run the compiled elevation kernel (compiling it on first use)."""
    global _compiled_elevation
    if _compiled_elevation is None:
        import numba

        _compiled_elevation = numba.njit(cache=True, fastmath=False, nogil=True)(_elevation_py)
    _compiled_elevation(*args)
