"""The radiation memory of the sub-elements: Cummins' convolution, advanced step by step.

For a sub-element whose section has :class:`~floatline.loads.MemoryRadiation`, the part of
the radiation force beyond A∞ is, per unit length and in the sub-element's frame,

    f_i(t) = −Σ_j ∫_0^∞ K_ij(τ, Z_rel(t)) w_j(t − τ) dτ = −Σ_j Σ_k 2 Re(r_ijk(Z_rel) I_jk(t)),

on the velocity of the section relative to the wave, w = (v_y − u_y, v_z − u_z, θ̇_x) (v the
section centre's velocity, u the wave's at the buoyancy centre, as the long-wave diffraction
takes it; θ̇_x the roll rate), with the states I_jk = ∫_0^∞ e^{p_k τ} w_j(t − τ) dτ of the
poles p_k of :class:`floatline.hydro2d.memory.RadiationMemory`. Over a time step of length h
the velocity is linear (Newmark's trapezoid), and the states advance exactly:

    I(t_n + h) = e^{p h} I(t_n) + β w(t_n) + α w(t_n + h)
    (:func:`floatline.hydro2d.memory.recursion_weights`).

So within a step the force is an affine function of the iterate's w, and its tangent
−∂f/∂w = Σ_k 2 Re(r_ijk α_k) is a damping matrix (of the tangent only: the force is in
the external load). The states belong to the last accepted step: an evaluation never moves
them; :meth:`MemoryStates.commit` does, once the time integration has accepted a (sub)step,
with the accepted state's velocities. A static analysis, or any evaluation before a dynamic
run started them, sees no memory.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from floatline.coupling.compiled import compiled_hook_enabled
from floatline.fem.engine import kernel
from floatline.hydro2d.memory import RadiationMemory, recursion_weights

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]


class MemoryStates:
    """The memory of the sub-elements ``index`` of one element set with one section type.

    Parameters
    ----------
    memory : RadiationMemory
    index : int array or slice
        The sub-elements of the set that carry the section.
    axisymmetric : bool
        Leave out the roll terms 44 and 24 (a circle's are zero but for noise).
    """

    def __init__(self, memory: RadiationMemory, index: NDArray[np.bool_] | slice,
                 n_sub: int, axisymmetric: bool) -> None:
        self.memory = memory
        self.index = index
        self.axisymmetric = axisymmetric
        n = n_sub if isinstance(index, slice) else int(np.count_nonzero(index))
        self.n = n
        #: the sub-elements' numbers in the set, in the order of the states' rows
        self.rows = (np.arange(n_sub, dtype=np.int64) if isinstance(index, slice)
                     else np.flatnonzero(index).astype(np.int64))
        self.poles = memory.poles
        self.states = np.zeros((n, 3, self.poles.size), dtype=complex)
        self.velocity: FloatArray | None = None  # w at the committed time
        self.time: float | None = None  # the committed time; None: no dynamic run yet
        self._weights: tuple[float, tuple[ComplexArray, ComplexArray, ComplexArray]] | None = None
        #: the compiled kernel (floatline.coupling._memory_kernel), unless numba is missing
        #: or FLOATLINE_COMPILED_HOOK=0; the numpy lines below stay the reference
        self.compiled = compiled_hook_enabled()
        self._cubics = np.ascontiguousarray(memory.residue_cubics)
        self._zeros = np.zeros(self.poles.size, dtype=complex)

    # ------------------------------------------------------------------ the run
    def start(self, t: float) -> None:
        """A dynamic run starts at ``t`` from rest of the history: no past velocities."""
        self.states[:] = 0.0
        self.velocity = None
        self.time = float(t)

    def weights(self, h: float) -> tuple[ComplexArray, ComplexArray, ComplexArray]:
        if self._weights is None or self._weights[0] != h:
            self._weights = (h, recursion_weights(self.poles, h))
        return self._weights[1]

    def _step(self, t: float) -> float:
        """t less the last accepted time: the step the states are advanced over [s]."""
        assert self.time is not None
        h = t - self.time
        if h < -1e-12 * max(1.0, abs(t)):
            raise ValueError(f"memory evaluated at t = {t!r} s before its last accepted time "
                             f"{self.time!r} s")
        return h

    def advanced(self, w: FloatArray, t: float) -> ComplexArray:
        """The states at ``t`` for the velocity ``w`` (n, 3) there (the committed ones
        unchanged)."""
        h = self._step(t)
        w_c = w if self.velocity is None else self.velocity
        if h <= 0.0:
            return self.states
        e, beta, alpha = self.weights(h)
        return (e * self.states + beta * w_c[:, :, None] + alpha * w[:, :, None])

    def force(self, z_table: FloatArray, w: FloatArray, t: float
              ) -> tuple[FloatArray, FloatArray]:
        """The memory force f (n, 3) over (y, z, θx) [N/m, N m/m] and its damping tangent
        −∂f/∂w (n, 3, 3) at immersions ``z_table`` (section plane) for velocities ``w``."""
        n = self.n
        if self.time is None:
            return np.zeros((n, 3)), np.zeros((n, 3, 3))
        if self.velocity is None and t <= self.time:
            self.velocity = np.array(w, dtype=float)  # the run's first evaluation
        if self.compiled:
            return self._compiled_force(z_table, w, t)
        states = self.advanced(w, t)
        r = self.memory.residues_at(z_table)  # (n, 4, n_p): 22, 33, 44, 24
        if self.axisymmetric:
            r = r.copy()
            r[:, 2:] = 0.0
        f = np.empty((n, 3))
        f[:, 0] = -2.0 * np.sum((r[:, 0] * states[:, 0] + r[:, 3] * states[:, 2]).real, axis=1)
        f[:, 1] = -2.0 * np.sum((r[:, 1] * states[:, 1]).real, axis=1)
        f[:, 2] = -2.0 * np.sum((r[:, 3] * states[:, 0] + r[:, 2] * states[:, 2]).real, axis=1)
        d = np.zeros((n, 3, 3))
        h = t - self.time
        if h > 0.0:
            alpha = self.weights(h)[2]
            ra = 2.0 * np.sum((r * alpha).real, axis=2)  # (n, 4)
            d[:, 0, 0] = ra[:, 0]
            d[:, 1, 1] = ra[:, 1]
            d[:, 2, 2] = ra[:, 2]
            d[:, 0, 2] = ra[:, 3]
            d[:, 2, 0] = ra[:, 3]
        return f, d

    def _compiled_force(self, z_table: FloatArray, w: FloatArray, t: float
                        ) -> tuple[FloatArray, FloatArray]:
        """:meth:`force` by :func:`floatline.coupling._memory_kernel.memory_force`."""
        memory_force = kernel("floatline.coupling._memory_kernel", "memory_force")

        h = self._step(t)
        w = np.ascontiguousarray(w, dtype=float)
        w_c = w if self.velocity is None else self.velocity
        advance = h > 0.0
        e, beta, alpha = self.weights(h) if advance else (self._zeros,) * 3
        f = np.empty((self.n, 3))
        d = np.empty((self.n, 3, 3))
        memory_force(np.ascontiguousarray(z_table, dtype=float), self.memory.z_rel,
                     self._cubics, self.states, w_c, w, e, beta, alpha, advance,
                     not self.axisymmetric, f, d)
        return f, d

    def commit(self, w: FloatArray, t: float) -> None:
        """Advance the states to the accepted time ``t`` with the accepted velocities ``w``."""
        if self.time is None:
            return
        if self.velocity is None:
            self.velocity = np.array(w, dtype=float)
        self.states = np.array(self.advanced(w, t))
        self.velocity = np.array(w, dtype=float)
        self.time = float(t)
