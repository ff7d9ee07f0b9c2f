"""The vector arithmetic of one Newton iteration of a time step, compiled or numpy.

With the Newmark relations of the step (docs/fem.md, "Time integration"): the iterate's
motion from its displacement increment ``dd``, ``a = a0 + dd / (β Δt²)``, ``v = v0 + γ Δt a``;
the out-of-balance force of the generalized-α step equation,
``r = -((1 - α_m) M a + α_m M a_n + (1 + α) g - α g_n)`` with ``g = f_int - f_ext + C v``; and
the correction at the free DOF with its norms. The numpy functions are the reference; where
numba is installed the loops of :mod:`floatline.analysis._step_kernel` do the same in one
call each (tests compare the two).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from floatline.analysis.newton import correction_norms, norm
from floatline.fem.engine import NUMBA_AVAILABLE, kernel

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

_MODULE = "floatline.analysis._step_kernel"


def iterate_motion(acc0: FloatArray, vel0: FloatArray, dd: FloatArray, c_m: float,
                   dt_gamma: float, free: BoolArray, acc: FloatArray, vel: FloatArray,
                   compiled: bool = NUMBA_AVAILABLE) -> None:
    """``acc = acc0 + c_m dd`` and ``vel = vel0 + dt_gamma acc`` at the free DOF, in place
    (``c_m = 1/(β Δt²)``, ``dt_gamma = γ Δt``)."""
    if compiled:
        kernel(_MODULE, "iterate_motion")(acc0, vel0, dd, c_m, dt_gamma, free, acc, vel)
        return
    a = acc0 + c_m * dd
    np.copyto(acc, a, where=free)
    np.copyto(vel, vel0 + dt_gamma * a, where=free)


def step_residual(inertia: FloatArray, f_int: FloatArray, f_ext: FloatArray, cv: FloatArray,
                  g_n: FloatArray, alpha: float, freef: FloatArray,
                  compiled: bool = NUMBA_AVAILABLE
                  ) -> tuple[FloatArray, FloatArray, float, float]:
    """``g = f_int - f_ext + C v`` and the residual ``r = -(inertia + (1 + α) g - α g_n)``
    at the free DOF (``freef`` 1.0 there, 0.0 elsewhere); also the largest of the norms of
    ``f_ext``, ``f_int`` and ``inertia`` (a force scale) and ``|r|``."""
    if compiled:
        g, r = np.empty_like(f_int), np.empty_like(f_int)
        scale, res = kernel(_MODULE, "step_residual")(inertia, f_int, f_ext, cv, g_n, alpha,
                                                      freef, g, r)
        return g, r, scale, res
    g = f_int - f_ext + cv
    r = (inertia + (1.0 + alpha) * g - alpha * g_n) * (-freef)
    scale = max(norm(f_ext), norm(f_int), norm(inertia))
    return g, r, scale, norm(r)


def masked_correction(x: FloatArray, freef: FloatArray, compiled: bool = NUMBA_AVAILABLE
                      ) -> tuple[FloatArray, float, float]:
    """The correction ``x`` at the free DOF (zero elsewhere), and the norms of its
    translations and rotations."""
    if compiled:
        delta = np.empty_like(x)
        du_t, du_r = kernel(_MODULE, "masked_correction")(x, freef, delta)
        return delta, du_t, du_r
    delta = x * freef
    return (delta, *correction_norms(delta, freef > 0.0))
