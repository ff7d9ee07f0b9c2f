"""The validity limits of the load model, checked and reported once.

* Frank close-fit coefficients are computed for a horizontal member; the floating-element
  model (Ormberg 1991) keeps the instantaneous pitch and roll relative to the surface
  within ±30°.
* The long-wave approximation normally needs wave length / breadth > 5.

:class:`ValidityMonitor` warns once per run and element (not per step), with the numbers.
"""

from __future__ import annotations

import logging
import math
import warnings
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from floatline.loads.strip import SeaState, surface_slope

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int_]

logger = logging.getLogger(__name__)

#: The practical limit on pitch and roll relative to the surface (Ormberg 1991) [deg].
MAX_INCLINATION_DEG = 30.0
#: The long-wave approximation: wave length over section breadth at least this [-].
MIN_WAVELENGTH_RATIO = 5.0


class ValidityWarning(UserWarning):
    """A sub-element or a sea state is outside the load model's validity."""


def _report(message: str) -> None:
    """A validity limit passed: a ValidityWarning for the caller, and the log."""
    warnings.warn(message, ValidityWarning, stacklevel=3)
    logger.warning(message)


def surface_normal(sea: SeaState, x: FloatArray, y: FloatArray, t: float) -> FloatArray:
    """Unit normal of the wave surface at (x, y) [-], (n, 3), from its slope ∇η."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    _, deta_dx, deta_dy = surface_slope(sea, x, y, t)
    return normal_from_slope(np.asarray(deta_dx), np.asarray(deta_dy))


def normal_from_slope(deta_dx: FloatArray, deta_dy: FloatArray) -> FloatArray:
    """Unit normal (−∂η/∂X, −∂η/∂Y, 1)/|·| of a surface with slope ∇η [-], (n, 3)."""
    gx = np.asarray(deta_dx, dtype=float)
    gy = np.asarray(deta_dy, dtype=float)
    inv = 1.0 / np.sqrt(1.0 + gx * gx + gy * gy)
    normal = np.empty(gx.shape + (3,))
    normal[..., 0] = -gx * inv
    normal[..., 1] = -gy * inv
    normal[..., 2] = inv
    return normal


def inclination_to_surface(frame: FloatArray, normal: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Pitch and roll of local frames relative to the surface with unit normals ``normal``.

    pitch = asin(i1 · n), roll = atan2(i2 · n, i3 · n) [rad]: zero for a member lying in the
    surface with its i3 axis along the surface normal.
    """
    n1 = np.einsum("ni,ni->n", frame[:, 0, :], normal)
    n2 = np.einsum("ni,ni->n", frame[:, 1, :], normal)
    n3 = np.einsum("ni,ni->n", frame[:, 2, :], normal)
    return np.arcsin(np.clip(n1, -1.0, 1.0)), np.arctan2(n2, n3)


@dataclass
class ValidityMonitor:
    """Reports each element outside the ±30° limit once per run, with its angles.

    Call :meth:`check_inclination` at output steps (it evaluates the surface slope).
    """

    max_inclination_deg: float = MAX_INCLINATION_DEG
    warned_elements: set[int] = field(default_factory=set)

    def check_inclination(
        self,
        element: IntArray,
        frame: FloatArray,
        centre: FloatArray | None,
        wet: NDArray[np.bool_],
        sea: SeaState,
        t: float,
        roll_matters: NDArray[np.bool_] | None = None,
        normal: FloatArray | None = None,
    ) -> list[int]:
        """Warn for wet sub-elements inclined more than the limit; returns newly warned ids.

        Pitch and roll are measured against the local wave surface: its unit ``normal`` at
        the sub-elements (n, 3) when the caller has it, else the sea's at ``centre``.
        ``roll_matters`` (per sub-element, default all True) is False for sections whose
        immersion and coefficients do not depend on their roll (circles): only their pitch
        is checked.
        """
        if not wet.any():
            return []
        if normal is None:
            assert centre is not None
            normal = surface_normal(sea, centre[:, 0], centre[:, 1], t)
        limit = np.deg2rad(self.max_inclination_deg)
        if roll_matters is not None and not roll_matters.any():
            # pitch only (round sections): |i1 · n| against sin(limit), the angles for the
            # elements found alone
            i1 = frame[:, 0, :]
            i1n = i1[:, 0] * normal[:, 0] + i1[:, 1] * normal[:, 1] + i1[:, 2] * normal[:, 2]
            if not (wet & (np.abs(i1n) > math.sin(limit))).any():
                return []
        pitch, roll = inclination_to_surface(frame, normal)
        # A roll of 180° is a section upside down: fold roll to the nearest of 0 and ±180° only
        # for symmetric use would hide it, so the plain angle is kept.
        rolled = np.abs(roll) > limit
        if roll_matters is not None:
            rolled &= roll_matters
        bad = wet & ((np.abs(pitch) > limit) | rolled)
        new: list[int] = []
        for idx in np.flatnonzero(bad):
            el = int(element[idx])
            if el in self.warned_elements:
                continue
            self.warned_elements.add(el)
            new.append(el)
            message = (
                f"element {el} at t = {t:.3f} s: pitch {np.rad2deg(pitch[idx]):.1f} deg, "
                f"roll {np.rad2deg(roll[idx]):.1f} deg relative to the wave surface, beyond the "
                f"±{self.max_inclination_deg:g} deg limit of the Frank coefficients "
                f"(computed for a section upright in the surface)"
            )
            _report(message)
        return new


def shortest_significant_wavelength(
    wave_numbers: FloatArray, amplitudes: FloatArray, significant: float = 0.05
) -> float:
    """Shortest wave length 2π/k among components whose amplitude is at least ``significant``
    times the largest one [m] (inf when there are no waves)."""
    k = np.asarray(wave_numbers, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    if k.size == 0 or not np.any(a > 0):
        return float("inf")
    keep = a >= significant * a.max()
    return float(np.min(2.0 * np.pi / k[keep]))


def check_long_wave(
    breadth: float, wave_numbers: FloatArray, amplitudes: FloatArray, name: str = "section",
    significant: float = 0.05,
) -> float:
    """Warn when waves shorter than 5 × breadth carry significant amplitude.

    Returns the shortest wave length among components whose amplitude is at least
    ``significant`` times the largest one [m] (inf when there are no waves).
    """
    shortest = shortest_significant_wavelength(wave_numbers, amplitudes, significant)
    if not math.isfinite(shortest):
        return shortest
    ratio = shortest / breadth
    if ratio < MIN_WAVELENGTH_RATIO:
        message = (
            f"{name}: shortest significant wave length {shortest:.2f} m is {ratio:.2f} times the "
            f"breadth {breadth:.3g} m; the long-wave approximation needs at least "
            f"{MIN_WAVELENGTH_RATIO:g} (Ormberg 1991)"
        )
        _report(message)
    return shortest


#: Largest acceptable estimate of the secant placement error (see check_element_length).
MAX_SECANT_ERROR = 0.05


def check_element_length(
    elements: FloatArray, wave_numbers: FloatArray, directions: FloatArray,
    amplitudes: FloatArray, name: str = "line", max_error: float = MAX_SECANT_ERROR,
) -> float:
    """Warn when elements are long against the waves they follow.

    The sub-elements sit on the secant of the deformed element, which misses the bow of an
    element following a wave by (k L)²/8 of the wave's amplitude at a crest, with k L the
    phase change of the wave along the element (2.6 % for 1 m elements along a 14 m wave,
    measured; see docs/coupling.md). For element ``e`` (vector d_e, ``elements`` (n, 3) [m])
    in a sea of components (k_j, β_j, a_j) the estimate takes the energy-weighted mean phase
    change φ_e = Σ a_j² |k_j (d_x cos β_j + d_y sin β_j)| / Σ a_j²: the waves the line mostly
    follows, along it (an element across the waves sees no phase change; the short tail of a
    spectrum, which no element follows, is left to the mean). Returns max_e φ_e²/8 and warns
    when it exceeds ``max_error``.
    """
    d = np.atleast_2d(np.asarray(elements, dtype=float))
    k = np.asarray(wave_numbers, dtype=float)
    beta = np.asarray(directions, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    if k.size == 0 or not np.any(a > 0.0) or d.shape[0] == 0:
        return 0.0
    phase = np.abs(np.outer(d[:, 0], k * np.cos(beta)) + np.outer(d[:, 1], k * np.sin(beta)))
    mean_phase = phase @ (a * a) / np.sum(a * a)
    worst = int(np.argmax(mean_phase))
    error = float(mean_phase[worst] ** 2 / 8.0)
    if error > max_error:
        length = float(np.linalg.norm(d[worst]))
        advice = length * math.sqrt(max_error / error)  # the estimate grows as L²
        message = (
            f"{name}: element {worst} is {length:.3g} m long and the waves change phase by "
            f"{mean_phase[worst]:.2f} rad along it (energy-weighted mean); the sub-elements on "
            f"the element secant miss the bow of an element following them by about "
            f"{100.0 * error:.1f} % of the wave amplitude. Elements of at most "
            f"{advice:.3g} m along the waves keep it below {100.0 * max_error:g} %"
        )
        _report(message)
    return error
