"""Optional compiled kernel of the wave kinematics (numba), fused over points × components.

This is the same computation as the numpy path of :meth:`floatline.waves.Sea.kinematics`
(which stays the reference, and the fallback when numba is not installed): per point, the
phase θ_j, sin/cos by the range reduction and polynomials of :mod:`floatline.waves._trig`,
η = r Σ a_j cos θ_j, the wave-zone height, the depth ratios and the weighted sums. Nothing
of size (n, n_components) is stored. Tests compare it with the numpy path.
"""

from __future__ import annotations

import importlib.util
import math
from typing import Any

import numpy as np

from floatline.waves._trig import _COS, _PIO2_HI, _PIO2_LO, _SIN

#: numba is optional (not a declared dependency of floatline). It is imported, and the kernel
#: compiled (or loaded from numba's on-disk cache), on the first call only, so that importing
#: floatline stays fast.
AVAILABLE = importlib.util.find_spec("numba") is not None

#: Wave-zone codes of the kernel (same meaning as floatline.waves.WaveZone).
WHEELER, VERTICAL, EXTRAPOLATED, AIRY = 0, 1, 2, 3

_S7, _S6, _S5, _S4, _S3, _S2, _S1 = _SIN
_C8, _C7, _C6, _C5, _C4, _C3, _C2, _C1 = _COS
_TWO_OVER_PI = 2.0 / math.pi
_TINY = 1e-300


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
    for i in range(n):
        xi = x[i]
        yi = y[i]
        # phase, then sin/cos by reduction to |r| <= π/4 and Taylor polynomials
        for j in range(m):
            t = base[j] - kx[j] * xi - ky[j] * yi
            qq = np.rint(t * _TWO_OVER_PI)
            rr = t - qq * _PIO2_HI
            rr = rr - qq * _PIO2_LO
            r2 = rr * rr
            ss = rr + rr * r2 * (_S1 + r2 * (_S2 + r2 * (_S3 + r2 * (_S4 + r2 * (
                _S5 + r2 * (_S6 + r2 * _S7))))))
            cc = 1.0 + r2 * (_C1 + r2 * (_C2 + r2 * (_C3 + r2 * (_C4 + r2 * (
                _C5 + r2 * (_C6 + r2 * (_C7 + r2 * _C8)))))))
            qm = qq - 4.0 * math.floor(qq * 0.25)
            cq = abs(qm - 2.0) - 1.0
            sq = 1.0 - abs(qm - 1.0)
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

        ux = 0.0
        uy = 0.0
        uz = 0.0
        ax = 0.0
        ay = 0.0
        az = 0.0
        pp = 0.0
        for j in range(m):
            e1 = math.exp(k[j] * ze)
            if deep:
                ch = e1 * (1.0 + dz * k[j])
                sh = ch
            else:
                e3 = q[j] / max(e1, _TINY)
                ch = e1 + e3
                sh = e1 - e3
                if dz > 0.0:
                    dzk = dz * k[j]
                    ch, sh = ch + dzk * sh, sh + dzk * ch
            cch = c[j] * ch
            sch = s[j] * ch
            ux += cch * wc[j, 0]
            uy += cch * wc[j, 1]
            pp += cch * wc[j, 2]
            ax += sch * ws[j, 0]
            ay += sch * ws[j, 1]
            uz += s[j] * sh * wss[j]
            az += c[j] * sh * wcs[j]
        vel[i, 0] = ux
        vel[i, 1] = uy
        vel[i, 2] = uz
        acc[i, 0] = ax
        acc[i, 1] = ay
        acc[i, 2] = az
        pdyn[i] = pp


_compiled: Any = None


def kinematics_kernel(*args: Any) -> None:
    """Run the compiled kernel (compiling it on first use); arguments as ``_kinematics_py``."""
    global _compiled
    if _compiled is None:
        import numba

        _compiled = numba.njit(cache=True, fastmath=False, nogil=True)(_kinematics_py)
    _compiled(*args)
