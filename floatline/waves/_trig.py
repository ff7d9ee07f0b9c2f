"""sin and cos of a large float64 array together, faster than ``np.sin`` + ``np.cos``.

On CPUs without AVX-512 numpy evaluates float64 sin and cos one element at a time through the
C library (about 20 ns each); the phase matrix of the kinematics needs both on every call.
Here both come from one range reduction and two short polynomials, as vectorised numpy
operations in place:

    θ = r + q π/2,  q = rint(2θ/π),  |r| <= π/4   (Cody–Waite: π/2 split in two parts)
    sin r = r + r³ S(r²), cos r = 1 − r²/2 + r⁴ C(r²), S and C of degree 5: the minimax
    coefficients of fdlibm's __kernel_sin and __kernel_cos (error < 3e-18 on |r| <= π/4,
    checked in the tests against a long-double sin and cos)
    sin θ = sin r · c_q + cos r · s_q,  cos θ = cos r · c_q − sin r · s_q,
    c_q = cos(qπ/2) = |q mod 4 − 2| − 1,  s_q = sin(qπ/2) = 1 − |q mod 4 − 1|.

Accuracy: a few units in the last place for |θ| up to about 1e6 (q π/2 is then exact in the
two-part split); tests compare with ``np.sin``/``np.cos``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

_TWO_OVER_PI = 2.0 / math.pi
# π/2 = _PIO2_HI + _PIO2_LO (+ 2e-21): the high part has 33 significant bits so q * _PIO2_HI
# is exact for |q| < 2^20; the low part carries the next 32 bits.
_PIO2_HI = 1.5707963267341256
_PIO2_LO = 6.077100506303966e-11
# Minimax coefficients (fdlibm k_sin.c and k_cos.c), highest order first:
# sin r = r + r³ Σ s_i r^(2i),  cos r = 1 + r² Σ c_i r^(2i) (the last c_i is −1/2).
_SIN = [1.58969099521155010221e-10, -2.50507602534068634195e-08, 2.75573137070700676789e-06,
        -1.98412698298579493134e-04, 8.33333333332248946124e-03, -1.66666666666666324348e-01]
_COS = [-1.13596475577881948265e-11, 2.08757232129817482790e-09, -2.75573143513906633035e-07,
        2.48015872894767294178e-05, -1.38888888888741095749e-03, 4.16666666666666019037e-02,
        -0.5]


def sincos(theta: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """(sin θ, cos θ) of a float64 array. ``theta`` is overwritten (it becomes sin θ)."""
    q = np.multiply(theta, _TWO_OVER_PI)
    np.rint(q, out=q)
    w = np.multiply(q, _PIO2_HI)
    theta -= w
    np.multiply(q, _PIO2_LO, out=w)
    theta -= w
    r = theta
    r2 = np.multiply(r, r, out=w)

    c = np.multiply(r2, _COS[0])
    for coef in _COS[1:]:
        c += coef
        c *= r2
    c += 1.0

    s = np.multiply(r2, _SIN[0])
    for coef in _SIN[1:]:
        s += coef
        s *= r2
    s *= r
    s += r  # sin r; r (theta) is free from here on

    # q mod 4 in {0, 1, 2, 3}, then c_q and s_q (values 0, ±1) by the formulas above.
    qm = np.multiply(q, 0.25, out=r)
    np.floor(qm, out=qm)
    qm *= -4.0
    qm += q
    cq = np.subtract(qm, 2.0, out=q)
    np.abs(cq, out=cq)
    cq -= 1.0
    sq = np.subtract(qm, 1.0, out=qm)
    np.abs(sq, out=sq)
    np.subtract(1.0, sq, out=sq)

    # sin θ = s c_q + c s_q ;  cos θ = c c_q − s s_q
    sin_t = np.multiply(c, sq, out=w)
    c *= cq
    sq *= s
    c -= sq  # cos θ
    s *= cq
    s += sin_t  # sin θ
    return s, c
