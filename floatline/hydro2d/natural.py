"""The heave natural frequency of a freely floating section, from its own added mass.

A section of mass m per unit length floating freely at rest sits at the immersion Z_eq
where its buoyancy carries its weight, ρ A_S(Z_eq) = m. Its water line of breadth b_w is a
spring ρ g b_w per unit length, so its undamped heave natural frequency solves

    ω_n² (m + A33(ω_n, Z_eq)) = ρ g b_w(Z_eq),

with the frequency-dependent 2D added mass A33 of the Frank close-fit solution (Frank
1967). The equation is implicit in ω_n; it is solved here by bracketing the root of
ω² (m + A33(ω)) − ρ g b_w, which is negative at low frequency and positive at high
frequency for any section with a water line.

This is the frequency a one-frequency table should be computed at in still water: there
the heave oscillation at ω_n is what the added mass and potential damping act on. For a
half-immersed circle ω_n²R/g = 0.798 (Ursell 1949 added mass), not the ω²R/g = 1 of the
estimate √(2g/b) that leaves out the added mass.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq

from floatline.constants import DEFAULTS
from floatline.hydro2d.solver import _check_positive, frank_coefficients


@dataclass(frozen=True)
class HeaveResonance:
    """The free heave resonance of a floating section.

    Attributes
    ----------
    omega : float
        Undamped heave natural frequency ω_n [rad/s].
    z_rel : float
        Equilibrium immersion Z_eq: height of the section centre above the water line [m].
    waterline : float
        Water-line breadth b_w at Z_eq [m].
    stiffness : float
        Hydrostatic heave stiffness ρ g b_w [N/m per m].
    added_mass : float
        A33(ω_n, Z_eq) [kg/m].
    damping : float
        B33(ω_n, Z_eq) [kg/(m s)].
    """

    omega: float
    z_rel: float
    waterline: float
    stiffness: float
    added_mass: float
    damping: float

    @property
    def damping_ratio(self) -> float:
        """ζ = B33 / (2 ω_n (m + A33)) = B33 ω_n / (2 ρ g b_w) [-] at the resonance."""
        return self.damping * self.omega / (2.0 * self.stiffness)


def floating_immersion(section: Any, mass_per_length: float, rho: float) -> float | None:
    """Z_rel [m] at which an upright ``section`` of ``mass_per_length`` [kg/m] floats at rest
    (ρ A_S(Z_rel) = m), or None when it does not float (m >= ρ A, or m <= 0)."""
    area = float(section.area)
    if not (0.0 < mass_per_length < rho * area):
        return None
    outline = np.asarray(section.half_outline(), dtype=float)
    z_dry, z_sub = -float(outline[:, 1].min()), -float(outline[:, 1].max())

    def excess(z: float) -> float:
        return float(section.immersion(z).area) - mass_per_length / rho

    return float(brentq(excess, z_sub, z_dry, xtol=1e-12 * max(1.0, z_dry - z_sub)))


def heave_natural_frequency(
    section: Any,
    mass_per_length: float,
    rho: float = DEFAULTS.water_density,
    g: float = DEFAULTS.gravity,
    n_segments: int = 40,
    rtol: float = 1e-6,
) -> HeaveResonance | None:
    """The undamped heave natural frequency of ``section`` floating freely (module docstring).

    Parameters
    ----------
    section : Section
        Anything with ``half_outline()``, ``area`` and ``immersion(z_rel)``
        (floatline.sections).
    mass_per_length : float
        m [kg/m], structure and contents.
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].
    n_segments : int
        Segments of the Frank solution on the wetted contour.
    rtol : float
        Relative tolerance on ω_n.

    Returns
    -------
    HeaveResonance, or None when the section does not float by itself (no water line to
    give a hydrostatic spring: m >= ρ A).
    """
    rho = _check_positive("rho", rho, "kg/m^3")
    g = _check_positive("g", g, "m/s^2")
    m = float(mass_per_length)
    z_eq = floating_immersion(section, m, rho)
    if z_eq is None:
        return None
    b_w = float(section.immersion(z_eq).waterline)
    spring = rho * g * b_w
    if not spring > 0.0:
        return None

    def a33(omega: float) -> float:
        return float(frank_coefficients(section, z_eq, omega, rho, g, n_segments).a33)

    def excess(omega: float) -> float:
        return omega * omega * (m + a33(omega)) - spring

    # the estimate without added mass is an upper bound when A33 > 0; widen until bracketed
    w0 = math.sqrt(spring / m)
    lo, hi = 0.5 * w0, w0
    for _ in range(40):
        if excess(lo) < 0.0:
            break
        lo *= 0.5
    for _ in range(40):
        if excess(hi) > 0.0:
            break
        hi *= 2.0
    omega = float(brentq(excess, lo, hi, rtol=rtol))
    c = frank_coefficients(section, z_eq, omega, rho, g, n_segments)
    return HeaveResonance(omega, z_eq, b_w, spring, float(c.a33), float(c.b33))
