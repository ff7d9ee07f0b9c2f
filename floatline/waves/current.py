"""Steady current: uniform, or a profile table over Z, held constant above Z = 0."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


@dataclass(frozen=True, eq=False)
class Current:
    """Horizontal current speed and direction as functions of Z.

    Between table levels the speed and the (unwrapped) direction are interpolated linearly;
    below the deepest level the deepest value holds, above the top level (and above Z = 0)
    the top value, so the current is constant through the wave zone.

    Attributes
    ----------
    z : ndarray (n,)
        Levels Z [m], strictly increasing, <= 0.
    speed : ndarray (n,)
        Current speed [m/s], >= 0.
    direction : ndarray (n,)
        Direction the current flows toward, from +X toward +Y [rad].
    """

    z: NDArray[np.float64]
    speed: NDArray[np.float64]
    direction: NDArray[np.float64]

    def __post_init__(self) -> None:
        z = np.atleast_1d(np.asarray(self.z, dtype=float))
        u = np.atleast_1d(np.asarray(self.speed, dtype=float))
        d = np.atleast_1d(np.asarray(self.direction, dtype=float))
        if d.size == 1 and z.size > 1:
            d = np.full(z.size, d[0])
        if z.ndim != 1 or z.size < 1 or u.shape != z.shape or d.shape != z.shape:
            raise ValueError(
                f"current profile z {z.shape}, speed {u.shape}, direction {d.shape}: expected "
                "1-D arrays of one common length >= 1"
            )
        for name, arr in (("z", z), ("speed", u), ("direction", d)):
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"current {name} = {arr!r}: expected finite values")
        if np.any(u < 0.0):
            raise ValueError(f"current speed = {u!r}: expected speeds >= 0 [m/s]")
        if np.any(z > 0.0):
            raise ValueError(f"current z = {z!r}: expected levels <= 0 (Z = 0 is still water)")
        if z.size > 1 and np.any(np.diff(z) <= 0.0):
            raise ValueError(
                f"current z = {z!r}: expected levels sorted strictly increasing in Z "
                "(from the seabed up to the surface)"
            )
        d = np.unwrap(d)
        for name, arr in (("z", z), ("speed", u), ("direction", d)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @classmethod
    def uniform(cls, speed: float, direction: float = 0.0) -> Current:
        """The same current at every depth: ``speed`` [m/s] toward ``direction`` [rad]."""
        return cls(np.array([0.0]), np.array([speed], dtype=float), np.array([direction], float))

    @classmethod
    def profile(cls, z: ArrayLike, speed: ArrayLike, direction: ArrayLike) -> Current:
        """A profile table: levels ``z`` [m] (increasing, <= 0), ``speed`` [m/s], ``direction``
        [rad] (one value, or one per level)."""
        return cls(
            np.asarray(z, dtype=float), np.asarray(speed, dtype=float),
            np.asarray(direction, dtype=float),
        )

    def velocity(self, z: ArrayLike) -> NDArray[np.float64]:
        """Current velocity (n, 3) [m/s] at heights ``z`` (n,) [m]; the Z component is zero."""
        zq = np.minimum(np.atleast_1d(np.asarray(z, dtype=float)), 0.0)
        out = np.zeros((*zq.shape, 3))
        if self.z.size == 1:  # uniform: one vector for all points
            d = float(self.direction[0])
            out[..., 0] = self.speed[0] * math.cos(d)
            out[..., 1] = self.speed[0] * math.sin(d)
            return out
        u = np.interp(zq, self.z, self.speed)
        d = np.interp(zq, self.z, self.direction)
        out[..., 0] = u * np.cos(d)
        out[..., 1] = u * np.sin(d)
        return out

    @property
    def surface_speed(self) -> float:
        """Speed at the top level [m/s]."""
        return float(self.speed[-1])

    def __repr__(self) -> str:
        if self.z.size == 1:
            return (
                f"Current.uniform(speed={self.speed[0]!r}, "
                f"direction={math.degrees(self.direction[0]):.1f} deg)"
            )
        return f"Current.profile({self.z.size} levels, z from {self.z[0]} to {self.z[-1]} m)"
