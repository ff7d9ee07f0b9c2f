"""The added mass whose rate of change gives the water-entry (slamming) force.

Momentum theory writes the vertical force on a section entering the water with velocity
v as the rate of change of the fluid's momentum, −d(A33(h) v)/dt = −A33 v̇ − (dA33/dh) v²
(von Kármán 1929): the first term is the added-mass force that the load model has already,
the second the slamming force, ½ ρ C_s b v² per unit length for a section of breadth b.
Two added masses are tabulated here against Z_rel on the knots of an immersion table:

* ``"von_karman"`` — von Kármán's: the wetted part as a flat plate of the water line's
  breadth b_w in unbounded fluid, halved: A33 = π ρ b_w² / 8. For a circle b_w² = 4(2Rh − h²)
  at the immersion h of its keel, so the slamming force is ρ π (R − h) v², ½ ρ π D v² at the
  first contact: C_s = π.
* ``"momentum"`` — the infinite-frequency added mass A∞ of the actual wetted section (all
  modes; :func:`~floatline.hydro2d.solver.infinite_frequency_coefficients`), the added mass
  of the impulsive flow with φ = 0 on the free surface. It tends to von Kármán's as h → 0
  and falls below it as the section goes in (for the circle, A∞/(π ρ b_w²/8) = 0.982, 0.974
  and 0.962 at h/R = 0.005, 0.01 and 0.02).

Neither includes the water's pile-up at the edges (Wagner 1932), which raises C_s at the
first contact to 2π.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from floatline.hydro2d.solver import _outline_of, infinite_frequency_coefficients
from floatline.hydro2d.table import ImmersionTable, immersion_grid

MODELS = ("von_karman", "momentum")


def entry_added_mass(section: Any, model: str, rho: float, n_segments: int = 40,
                     n_immersions: int = 161, k_min: float = 1.0) -> ImmersionTable:
    """A(Z_rel) of the water-entry force (module notes) as an :class:`ImmersionTable`
    (B = 0) on the knots of :func:`~floatline.hydro2d.table.immersion_grid`; ``k_min``
    [1/m] sets how deep that grid reaches (it does not matter here: the entry force acts
    where A changes, near the surface)."""
    if model not in MODELS:
        raise ValueError(f"model = {model!r}: expected one of {MODELS}")
    outline = _outline_of(section)
    z, depth = immersion_grid(outline, k_min, n_immersions)
    values = np.zeros((1, z.size, 8))
    for i, zk in enumerate(z):
        if model == "von_karman":
            b_w = float(section.immersion(float(zk)).waterline)
            values[0, i, 1] = math.pi * rho * b_w * b_w / 8.0
        else:
            c = infinite_frequency_coefficients(outline, float(zk), rho, n_segments)
            values[0, i, :4] = [float(c.a22), float(c.a33), float(c.a44), float(c.a24)]
    if model == "von_karman":
        # the plate is defined while the section pierces the surface; below, its added mass
        # stays that of the last water line (no entry force once submerged)
        piercing = np.array([float(section.immersion(float(zk)).waterline) > 0.0 for zk in z])
        if piercing.any():
            first = int(np.argmax(piercing))
            values[0, :first, 1] = values[0, first, 1]
    return ImmersionTable(z, np.array([np.inf]), values, outline, rho, 9.80665, n_segments,
                          False, f"entry-{model}", depth)
