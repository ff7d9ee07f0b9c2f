"""Supports and attachments: fixed DOF, linear springs to ground, prescribed node motion.

A prescribed motion (forced vessel motion) gives the six displacements of a node as a
function of time: translations [m] from the node's initial position and a rotation vector
[rad] (the node's rotation is ``exp(skew(theta(t)))``). Its velocity and acceleration come
from the same definition, analytically.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: DOF names in node order.
DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")


def _dof_mask(dofs: str | ArrayLike) -> NDArray[np.bool_]:
    mask = np.zeros(6, dtype=bool)
    if isinstance(dofs, str):
        if dofs == "all":
            mask[:] = True
            return mask
        if dofs == "translations":
            mask[:3] = True
            return mask
        if dofs == "rotations":
            mask[3:] = True
            return mask
        raise ValueError(
            f"dofs = {dofs!r}: expected 'all', 'translations', 'rotations' or a list of "
            f"names from {DOF_NAMES} / indices 0-5"
        )
    for d in np.atleast_1d(np.asarray(dofs, dtype=object)):
        if isinstance(d, str):
            if d not in DOF_NAMES:
                raise ValueError(f"dof {d!r}: expected one of {DOF_NAMES}")
            mask[DOF_NAMES.index(d)] = True
        else:
            i = int(d)
            if not 0 <= i < 6:
                raise ValueError(f"dof {d!r}: expected an index 0-5")
            mask[i] = True
    return mask


@runtime_checkable
class Motion(Protocol):
    """Six-DOF motion of a node as a function of time [s]; each method returns (6,)."""

    def displacement(self, t: float) -> FloatArray: ...

    def velocity(self, t: float) -> FloatArray: ...

    def acceleration(self, t: float) -> FloatArray: ...


def motion_kinematics(motion: Motion, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Displacement, velocity and acceleration (6,) of ``motion`` at ``t``: from its
    ``kinematics(t)`` where it has one (the three together, as the time stepping needs
    them once a step), else from its three methods."""
    both = getattr(motion, "kinematics", None)
    if both is not None:
        d, v, a = both(t)
    else:
        d, v, a = motion.displacement(t), motion.velocity(t), motion.acceleration(t)
    return (np.asarray(d, dtype=float), np.asarray(v, dtype=float),
            np.asarray(a, dtype=float))


@dataclass(frozen=True)
class HarmonicMotion:
    """``x_k(t) = offset_k + amplitude_k cos(omega_k t + phase_k)`` for the six DOF.

    Attributes
    ----------
    amplitude : (6,)
        [m, rad].
    omega : (6,) or float
        Angular frequency [rad/s].
    phase : (6,)
        [rad].
    offset : (6,)
        Static offset [m, rad].
    """

    amplitude: FloatArray
    omega: FloatArray
    phase: FloatArray = field(default_factory=lambda: np.zeros(6))
    offset: FloatArray = field(default_factory=lambda: np.zeros(6))

    def __post_init__(self) -> None:
        for name in ("amplitude", "omega", "phase", "offset"):
            v = np.broadcast_to(np.asarray(getattr(self, name), dtype=float), (6,)).copy()
            if not np.all(np.isfinite(v)):
                raise ValueError(f"{name} = {getattr(self, name)!r}: expected finite numbers")
            object.__setattr__(self, name, v)

    def displacement(self, t: float) -> FloatArray:
        return self.offset + self.amplitude * np.cos(self.omega * t + self.phase)

    def velocity(self, t: float) -> FloatArray:
        return -self.amplitude * self.omega * np.sin(self.omega * t + self.phase)

    def acceleration(self, t: float) -> FloatArray:
        return -self.amplitude * self.omega**2 * np.cos(self.omega * t + self.phase)

    def kinematics(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """:meth:`displacement`, :meth:`velocity`, :meth:`acceleration` together."""
        arg = self.omega * t + self.phase
        ac = self.amplitude * np.cos(arg)
        return self.offset + ac, -self.amplitude * self.omega * np.sin(arg), -self.omega**2 * ac


class TabulatedMotion:
    """Motion from a time-series table (n_t, 6), interpolated by a cubic spline.

    Parameters
    ----------
    time : (n_t,)
        Strictly increasing times [s].
    values : (n_t, 6)
        Displacements [m] and rotation vector components [rad].
    """

    def __init__(self, time: ArrayLike, values: ArrayLike) -> None:
        t = np.asarray(time, dtype=float)
        v = np.asarray(values, dtype=float)
        if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0.0):
            raise ValueError("time: expected a strictly increasing 1-D array of >= 2 times")
        if v.shape != (t.size, 6):
            raise ValueError(f"values has shape {v.shape}: expected ({t.size}, 6)")
        from scipy.interpolate import CubicSpline  # 0.7 s to import: only for tables

        self._spline = CubicSpline(t, v, axis=0, bc_type="natural")
        self._d1 = self._spline.derivative(1)
        self._d2 = self._spline.derivative(2)
        self.t_range = (float(t[0]), float(t[-1]))

    def _check(self, t: float) -> float:
        if not self.t_range[0] - 1e-9 <= t <= self.t_range[1] + 1e-9:
            raise ValueError(f"t = {t!r}: outside the motion table {self.t_range}")
        return t

    def displacement(self, t: float) -> FloatArray:
        return np.asarray(self._spline(self._check(t)), dtype=float)

    def velocity(self, t: float) -> FloatArray:
        return np.asarray(self._d1(self._check(t)), dtype=float)

    def acceleration(self, t: float) -> FloatArray:
        return np.asarray(self._d2(self._check(t)), dtype=float)


@dataclass(frozen=True)
class PrescribedMotion:
    """Node ``node`` follows ``motion`` in the DOF of ``mask`` (n=6 bools)."""

    node: int
    motion: Motion
    mask: NDArray[np.bool_] = field(default_factory=lambda: np.ones(6, dtype=bool))

    @cached_property
    def rotates(self) -> bool:
        """All three rotations are prescribed (the node's rotation follows the motion)."""
        return bool(np.all(self.mask[3:]))


@dataclass(frozen=True)
class Supports:
    """Boundary conditions of a structure with ``n_node`` nodes (immutable; methods return new).

    Attributes
    ----------
    fixed : (n_node, 6) bool
        DOF held at zero displacement.
    springs : (n_node, 6)
        Linear springs to ground on each DOF [N/m, N m/rad].
    prescribed : tuple of PrescribedMotion
    """

    n_node: int
    fixed: NDArray[np.bool_] = field(default_factory=lambda: np.zeros((0, 6), dtype=bool))
    springs: FloatArray = field(default_factory=lambda: np.zeros((0, 6)))
    prescribed: tuple[PrescribedMotion, ...] = ()

    def __post_init__(self) -> None:
        if self.fixed.size == 0:
            object.__setattr__(self, "fixed", np.zeros((self.n_node, 6), dtype=bool))
        if self.springs.size == 0:
            object.__setattr__(self, "springs", np.zeros((self.n_node, 6)))

    def _node(self, node: int) -> int:
        if not -self.n_node <= node < self.n_node:
            raise ValueError(f"node = {node!r}: expected a node number in [0, {self.n_node - 1}]")
        return node % self.n_node

    def fix(self, node: int, dofs: str | ArrayLike = "all") -> Supports:
        """Fix the given DOF of a node (names ux..rz, indices, 'all', 'translations')."""
        f = self.fixed.copy()
        f[self._node(node)] |= _dof_mask(dofs)
        return replace(self, fixed=f)

    def spring(self, node: int, stiffness: ArrayLike) -> Supports:
        """Add linear springs to ground, stiffness (6,) [N/m, N m/rad]."""
        k = np.broadcast_to(np.asarray(stiffness, dtype=float), (6,))
        if np.any(k < 0.0):
            raise ValueError(f"stiffness = {stiffness!r}: expected non-negative values")
        s = self.springs.copy()
        s[self._node(node)] += k
        return replace(self, springs=s)

    def prescribe(self, node: int, motion: Motion, dofs: str | ArrayLike = "all") -> Supports:
        """Prescribe the motion of a node (e.g. the vessel end of a hose)."""
        if not isinstance(motion, Motion):
            raise ValueError(
                f"motion = {motion!r}: expected an object with displacement(t), "
                "velocity(t), acceleration(t)"
            )
        mask = _dof_mask(dofs)
        if 0 < mask[3:].sum() < 3:
            raise ValueError(
                f"dofs = {dofs!r}: a prescribed rotation needs all three rotation DOF (rx, ry, "
                "rz) or none, since the node rotation is exp(skew(theta(t)))"
            )
        return replace(
            self,
            prescribed=self.prescribed + (PrescribedMotion(self._node(node), motion, mask),),
        )

    def constrained_dofs(self) -> NDArray[np.bool_]:
        """(n_node * 6,) True for fixed and prescribed DOF."""
        c = self.fixed.copy()
        for p in self.prescribed:
            c[p.node] |= p.mask
        return c.reshape(-1)

    def prescribed_values(
        self, t: float, kind: str = "displacement"
    ) -> tuple[NDArray[np.int64], FloatArray]:
        """Global DOF indices and their prescribed values at time ``t``.

        ``kind`` is ``'displacement'``, ``'velocity'`` or ``'acceleration'``.
        """
        idx: list[NDArray[np.int64]] = []
        val: list[FloatArray] = []
        for p in self.prescribed:
            v = np.asarray(getattr(p.motion, kind)(t), dtype=float)
            d = np.flatnonzero(p.mask)
            idx.append(6 * p.node + d)
            val.append(v[d])
        if not idx:
            return np.zeros(0, dtype=np.int64), np.zeros(0)
        return np.concatenate(idx), np.concatenate(val)
