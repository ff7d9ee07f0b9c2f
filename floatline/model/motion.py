"""A forced motion faded in by the same half-cosine ramp as the waves.

``x_r(t) = r(t) x(t)`` with ``r = (1 - cos(pi t / T_r)) / 2`` for ``0 <= t < T_r`` (0 before,
1 after); velocity and acceleration follow by the product rule,
``v_r = r v + r' x`` and ``a_r = r a + 2 r' v + r'' x``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RampedMotion:
    """``motion`` multiplied by the start-up ramp of duration ``duration`` [s]."""

    motion: Any
    duration: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.duration) and self.duration > 0.0):
            raise ValueError(f"duration = {self.duration!r}: expected a positive time [s]")

    def _ramp(self, t: float) -> tuple[float, float, float]:
        tr = self.duration
        if t <= 0.0:
            return 0.0, 0.0, 0.0
        if t >= tr:
            return 1.0, 0.0, 0.0
        x = math.pi * t / tr
        w = math.pi / tr
        return 0.5 * (1.0 - math.cos(x)), 0.5 * w * math.sin(x), 0.5 * w * w * math.cos(x)

    def displacement(self, t: float) -> FloatArray:
        r, _, _ = self._ramp(t)
        return r * np.asarray(self.motion.displacement(t), dtype=float)

    def velocity(self, t: float) -> FloatArray:
        r, r1, _ = self._ramp(t)
        return r * np.asarray(self.motion.velocity(t), dtype=float) + r1 * np.asarray(
            self.motion.displacement(t), dtype=float)

    def acceleration(self, t: float) -> FloatArray:
        r, r1, r2 = self._ramp(t)
        m = self.motion
        return (r * np.asarray(m.acceleration(t), dtype=float)
                + 2.0 * r1 * np.asarray(m.velocity(t), dtype=float)
                + r2 * np.asarray(m.displacement(t), dtype=float))

    def kinematics(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """:meth:`displacement`, :meth:`velocity`, :meth:`acceleration` together, from
        one evaluation of the motion's three."""
        from floatline.fem.supports import motion_kinematics

        r, r1, r2 = self._ramp(t)
        x, v, a = motion_kinematics(self.motion, t)
        if r1 == 0.0 and r2 == 0.0:  # before or after the ramp
            return r * x, r * v, r * a
        return r * x, r * v + r1 * x, r * a + 2.0 * r1 * v + r2 * x
