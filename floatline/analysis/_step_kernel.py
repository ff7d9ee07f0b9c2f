"""Compiled (numba) arithmetic of one Newton iteration of a time step.

The vector operations of :meth:`floatline.analysis.dynamic._Stepper._iterate` between the
evaluation and the solve, each a single loop over the DOF instead of a dozen numpy calls on
short vectors; :mod:`floatline.analysis.step_arithmetic` holds the numpy reference and
chooses. This module imports numba.
"""

from __future__ import annotations

import math
from typing import Any

from numba import njit

from floatline.kernel_cache import refresh_kernel_caches

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first


@njit(cache=True, error_model="numpy")
def iterate_motion(acc0: Any, vel0: Any, dd: Any, c_m: float, dt_gamma: float, free: Any,
                   acc: Any, vel: Any) -> None:  # pragma: no cover - compiled
    """``a = a0 + c_m dd``, ``v = v0 + dt γ a`` at the free DOF (in place)."""
    for i in range(dd.shape[0]):
        if free[i]:
            a = acc0[i] + c_m * dd[i]
            acc[i] = a
            vel[i] = vel0[i] + dt_gamma * a


@njit(cache=True, error_model="numpy")
def step_residual(inertia: Any, f_int: Any, f_ext: Any, cv: Any, g_n: Any, alpha: float,
                  freef: Any, g: Any, r: Any) -> tuple[float, float]:  # pragma: no cover
    """``g = f_int - f_ext + C v``, ``r = -(M a + (1 + α) g - α g_n)`` at the free DOF;
    returns (the largest of |f_ext|, |f_int|, |M a|; |r|)."""
    se = si = sm = sr = 0.0
    for i in range(g.shape[0]):
        gi = f_int[i] - f_ext[i] + cv[i]
        g[i] = gi
        ri = -(inertia[i] + (1.0 + alpha) * gi - alpha * g_n[i]) * freef[i]
        r[i] = ri
        se += f_ext[i] * f_ext[i]
        si += f_int[i] * f_int[i]
        sm += inertia[i] * inertia[i]
        sr += ri * ri
    return math.sqrt(max(se, si, sm)), math.sqrt(sr)


@njit(cache=True, error_model="numpy")
def masked_correction(x: Any, freef: Any, delta: Any) -> tuple[float, float]:
    """``δ = x`` at the free DOF (0 elsewhere); returns the norms of its translations and
    rotations (6 DOF per node)."""  # pragma: no cover - compiled
    st = sr = 0.0
    for i in range(x.shape[0]):
        d = x[i] * freef[i]
        delta[i] = d
        if i % 6 < 3:
            st += d * d
        else:
            sr += d * d
    return math.sqrt(st), math.sqrt(sr)
