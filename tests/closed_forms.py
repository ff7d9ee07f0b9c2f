"""Closed-form references shared by the physics tests (written here, not in floatline)."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.optimize import fsolve


def segment_area(radius: float, draft: float) -> float:
    """Textbook area of a circular segment of height ``draft`` [m^2]."""
    return radius**2 * math.acos((radius - draft) / radius) - (radius - draft) * math.sqrt(
        max(2 * radius * draft - draft**2, 0.0)
    )


Shape = Callable[[float, float, np.ndarray], tuple[np.ndarray, np.ndarray]]


def elastic_catenary(span: float, rise: float, length: float, w: float, ea: float
                     ) -> tuple[float, float, Shape]:
    """Irvine's elastic catenary through (0, 0) and (span, rise), no seabed contact.

    Returns the horizontal tension H, the vertical tension V0 at the lower end and the shape
    ``(H, V0, s) -> (x(s), z(s))`` in the unstretched arc length s. ``w`` is the weight per
    unstretched length [N/m], ``ea`` the axial stiffness [N].
    """

    def shape(h: float, v0: float, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        v = v0 + w * s
        x = h * s / ea + h / w * (np.arcsinh(v / h) - np.arcsinh(v0 / h))
        z = (v0 * s + 0.5 * w * s**2) / ea + h / w * (np.hypot(1, v / h) - np.hypot(1, v0 / h))
        return x, z

    def residual(p: np.ndarray) -> list[float]:
        x, z = shape(p[0], p[1], np.array([length]))
        return [x[0] - span, z[0] - rise]

    h, v0 = fsolve(residual, [0.3 * w * length, -0.2 * w * length], xtol=1e-13)
    return float(h), float(v0), shape
