"""Sets of linear (Airy) wave components and the regular wave.

Each component j contributes to the elevation

    η_j = a_j cos(ω_j t − k_j (X cos β_j + Y sin β_j) + φ_j)

with β_j the direction the component travels toward, from +X toward +Y [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray


def _as_1d(name: str, value: ArrayLike) -> NDArray[np.float64]:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.ndim != 1:
        raise ValueError(f"{name} has shape {arr.shape}: expected a 1-D array (n_components,)")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} = {arr!r}: expected finite values")
    return arr


@dataclass(frozen=True, eq=False)
class WaveComponents:
    """Amplitudes, frequencies, directions and phases of a sum of Airy waves.

    The wave numbers are not stored here: the :class:`~floatline.waves.Sea` computes them for
    its depth from the dispersion relation.

    Attributes
    ----------
    amplitude : ndarray (n_components,)
        a_j [m], >= 0.
    omega : ndarray (n_components,)
        Angular frequency ω_j [rad/s], > 0.
    direction : ndarray (n_components,)
        β_j, direction of travel from +X toward +Y [rad].
    phase : ndarray (n_components,)
        φ_j [rad].
    """

    amplitude: NDArray[np.float64]
    omega: NDArray[np.float64]
    direction: NDArray[np.float64]
    phase: NDArray[np.float64]

    def __post_init__(self) -> None:
        a = _as_1d("amplitude", self.amplitude)
        n = a.size
        if n < 1:
            raise ValueError("amplitude is empty: expected at least one wave component")
        arrays = {"amplitude": a}
        for name in ("omega", "direction", "phase"):
            arr = _as_1d(name, getattr(self, name))
            if arr.size == 1 and n > 1:
                arr = np.full(n, arr[0])
            if arr.size != n:
                raise ValueError(
                    f"{name} has {arr.size} values: expected {n}, one per component "
                    "(the length of amplitude)"
                )
            arrays[name] = arr
        if np.any(a < 0.0):
            raise ValueError(f"amplitude = {a!r}: expected amplitudes >= 0 [m]")
        if np.any(arrays["omega"] <= 0.0):
            raise ValueError(f"omega = {arrays['omega']!r}: expected frequencies > 0 [rad/s]")
        for name, arr in arrays.items():
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    def __len__(self) -> int:
        return int(self.amplitude.size)

    @property
    def m0(self) -> float:
        """Variance of the elevation Σ a_j²/2 [m²] (the zeroth spectral moment)."""
        return float(0.5 * np.sum(self.amplitude**2))

    @property
    def hs(self) -> float:
        """Significant wave height 4 √m0 [m] of the components."""
        return 4.0 * math.sqrt(self.m0)

    def concatenate(self, other: WaveComponents) -> WaveComponents:
        """The components of both sets together (e.g. a wind sea and a swell)."""
        return WaveComponents(
            np.concatenate([self.amplitude, other.amplitude]),
            np.concatenate([self.omega, other.omega]),
            np.concatenate([self.direction, other.direction]),
            np.concatenate([self.phase, other.phase]),
        )


def regular_wave(
    height: float, period: float, direction: float = 0.0, phase: float = 0.0
) -> WaveComponents:
    """One Airy wave of height H = 2a [m] and period T [s].

    Parameters
    ----------
    height : float
        Wave height H [m] (crest to trough), >= 0.
    period : float
        Wave period T [s], > 0; ω = 2π/T.
    direction : float
        Direction of travel β [rad], from +X toward +Y.
    phase : float
        Phase φ [rad]; η(0, 0, 0) = (H/2) cos φ.
    """
    if not (math.isfinite(height) and height >= 0.0):
        raise ValueError(f"height = {height!r}: expected a finite wave height >= 0 [m]")
    if not (math.isfinite(period) and period > 0.0):
        raise ValueError(f"period = {period!r}: expected a finite wave period > 0 [s]")
    if not math.isfinite(direction):
        raise ValueError(f"direction = {direction!r}: expected a finite angle [rad]")
    if not math.isfinite(phase):
        raise ValueError(f"phase = {phase!r}: expected a finite angle [rad]")
    return WaveComponents(
        np.array([0.5 * height]),
        np.array([2.0 * math.pi / period]),
        np.array([direction]),
        np.array([phase]),
    )
