"""Structural loads: gravity and nodal (point) loads.

Gravity on a beam element of mass ``m l0`` is the work-equivalent load of a uniform line
load ``q = m g`` on the current secant: ``q l0/2`` at each end plus end moments
``+-(l0^2/12) i1 x q`` (the cubic Hermite functions of the element). Bars and point masses
carry their weight at the nodes. The end moments turn with the element; their
load-correction stiffness is added to the tangent by ``FESystem``.

"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.constants import STANDARD_GRAVITY

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Gravity:
    """Weight of the structure.

    Attributes
    ----------
    g : float
        Acceleration due to gravity [m/s^2].
    direction : (3,)
        Unit direction of gravity, default ``-Z``.
    consistent_moments : bool
        Include the end moments of the consistent beam load.
    """

    g: float = STANDARD_GRAVITY
    direction: FloatArray = field(default_factory=lambda: np.array([0.0, 0.0, -1.0]))
    consistent_moments: bool = True

    def __post_init__(self) -> None:
        if not (np.isfinite(self.g) and self.g >= 0.0):
            raise ValueError(f"g = {self.g!r}: expected a non-negative number [m/s^2]")
        d = np.asarray(self.direction, dtype=float)
        nd = np.linalg.norm(d)
        if d.shape != (3,) or nd == 0.0:
            raise ValueError(f"direction = {self.direction!r}: expected a non-zero 3-vector")
        object.__setattr__(self, "direction", d / nd)

    @property
    def vector(self) -> FloatArray:
        """Gravity acceleration vector [m/s^2]."""
        return self.g * np.asarray(self.direction)


@dataclass(frozen=True)
class NodalLoads:
    """Point loads on nodes: forces [N] and moments [N m] in global axes.

    Attributes
    ----------
    nodes : (k,) int
    values : (k, 6)
        ``Fx, Fy, Fz, Mx, My, Mz``.
    time_function : callable or None
        Scale factor ``s(t)``; None means constant.
    """

    nodes: NDArray[np.int64]
    values: FloatArray
    time_function: Callable[[float], float] | None = None

    def __post_init__(self) -> None:
        n = np.atleast_1d(np.asarray(self.nodes, dtype=np.int64))
        v = np.asarray(self.values, dtype=float).reshape(-1, 6) if np.size(self.values) else None
        if v is None or v.shape[0] != n.shape[0]:
            raise ValueError(
                f"values with {np.size(self.values)} numbers for {n.shape[0]} nodes: expected "
                "(k, 6)"
            )
        object.__setattr__(self, "nodes", n)
        object.__setattr__(self, "values", v)

    @classmethod
    def single(
        cls,
        node: int,
        force: ArrayLike = (0, 0, 0),
        moment: ArrayLike = (0, 0, 0),
        time_function: Callable[[float], float] | None = None,
    ) -> NodalLoads:
        """One point load on one node."""
        v = np.concatenate([np.asarray(force, float), np.asarray(moment, float)])
        return cls(np.array([node]), v[None, :], time_function)

    def vector(self, n_dof: int, t: float) -> FloatArray:
        """Global load vector (n_dof,) at time t (a new array)."""
        unit = self._unit_vector(n_dof)
        if self.time_function is None:
            return unit.copy()
        return float(self.time_function(t)) * unit

    def _unit_vector(self, n_dof: int) -> FloatArray:
        """The loads at scale 1 as a global vector, made once per size (read-only)."""
        cache: dict[int, FloatArray] = self.__dict__.setdefault("_unit", {})
        unit = cache.get(n_dof)
        if unit is None:
            unit = np.zeros(n_dof)
            idx = (6 * self.nodes[:, None] + np.arange(6)).ravel()
            np.add.at(unit, idx, self.values.ravel())
            unit.setflags(write=False)
            cache[n_dof] = unit
        return unit
