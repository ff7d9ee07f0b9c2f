"""Reuse of wave kinematics across the Newton iterations of one time step.

Within a time step the equilibrium iterations move the structure by a small fraction of the
step's motion, but a fresh evaluation of an irregular sea (all points × all components) costs
more than the rest of the iteration. :class:`StepCachedSea` wraps a sea and returns the
previous result for a call at the same time ``t`` whose points have all moved less than
``tolerance`` since that result was computed; otherwise it evaluates afresh.

The error this admits is bounded by the tolerance: the wave phase changes by at most
``k_max · tolerance`` rad. The default tolerance, a thousandth of the shortest wave length,
keeps it below 0.63 % of a component's amplitude — well inside the time discretisation error
of a step that resolves the shortest period. The relative immersion stays exact in Z: the
load model subtracts the (reused) elevation from the *current* height of each section.
Static analyses call at a fixed time but move the structure far, so they re-evaluate by
the same test.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from floatline.loads.strip import Kinematics, SeaState, surface_slope

FloatArray = NDArray[np.float64]

#: Results kept per kind and point count within one time (one per section-type group).
_MAX_ENTRIES = 16


def default_tolerance(sea: Any) -> float:
    """A thousandth of the shortest wave length of the sea [m] (inf for still water)."""
    k = np.asarray(getattr(sea, "wave_numbers", np.zeros(0)), dtype=float)
    if k.size == 0 or not np.any(k > 0):
        return math.inf
    return float(2.0 * math.pi / k.max() / 1000.0)


class StepCachedSea:
    """A :class:`~floatline.loads.strip.SeaState` that reuses results within a time step.

    Parameters
    ----------
    sea : SeaState
        The sea to evaluate.
    tolerance : float or None
        Largest displacement of any point [m] for which a result is reused; None takes
        :func:`default_tolerance`, 0 disables reuse.
    """

    def __init__(self, sea: SeaState, tolerance: float | None = None) -> None:
        self.sea = sea
        self.tolerance = default_tolerance(sea) if tolerance is None else float(tolerance)
        if not self.tolerance >= 0.0:
            raise ValueError(f"tolerance = {tolerance!r}: expected a distance >= 0 [m]")
        self._entries: dict[tuple[str, int], list[tuple[FloatArray, Any]]] = {}
        self._time: float | None = None
        self.hits = 0
        self.misses = 0

    def __getattr__(self, name: str) -> Any:  # wave_numbers, components, depth ...
        return getattr(self.sea, name)

    def _lookup(self, kind: str, t: float, points: FloatArray) -> Any | None:
        if self._time != t:
            self._entries.clear()
            self._time = t
        if self.tolerance == 0.0:
            return None
        for old, value in self._entries.get((kind, points.shape[0]), []):
            if np.max(np.abs(points - old), initial=0.0) <= self.tolerance:
                self.hits += 1
                return value
        return None

    def _store(self, kind: str, points: FloatArray, value: Any, own: bool = False) -> Any:
        """Keep ``value`` for ``points`` (a copy of them, unless ``own``: made here)."""
        self.misses += 1
        entries = self._entries.setdefault((kind, points.shape[0]), [])
        entries.append((points if own else points.copy(), value))
        del entries[:-_MAX_ENTRIES]
        return value

    def _cached(self, kind: str, t: float, points: FloatArray, compute: Any,
                own: bool = False) -> Any:
        """The stored result of ``kind`` near ``points`` at ``t``, or ``compute()`` stored
        (``own``: ``points`` were made for this call, no copy is kept)."""
        hit = self._lookup(kind, t, points)
        return hit if hit is not None else self._store(kind, points, compute(), own)

    def elevation(self, x: FloatArray, y: FloatArray, t: float) -> FloatArray:
        """η(X, Y, t) [m], reused within the tolerance."""
        points = np.column_stack([np.ravel(x), np.ravel(y)])
        return self._cached("elevation", t, points, lambda: self.sea.elevation(x, y, t), own=True)  # type: ignore[no-any-return]

    def elevation_slope(
        self, x: FloatArray, y: FloatArray, t: float
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """η(X, Y, t) and its slopes ∂η/∂X, ∂η/∂Y, reused within the tolerance."""
        points = np.column_stack([np.ravel(x), np.ravel(y)])
        return self._cached("slope", t, points, lambda: surface_slope(self.sea, x, y, t), own=True)  # type: ignore[no-any-return]

    def kinematics(self, points: FloatArray, t: float) -> Kinematics:
        """Wave kinematics at ``points`` (n, 3), reused within the tolerance."""
        p = np.asarray(points, dtype=float)
        return self._cached("kinematics", t, p, lambda: self.sea.kinematics(p, t))  # type: ignore[no-any-return]

    def current_velocity(self, z: FloatArray) -> FloatArray:
        """Current velocity (n, 3) [m/s] (cheap: not cached)."""
        return self.sea.current_velocity(z)
