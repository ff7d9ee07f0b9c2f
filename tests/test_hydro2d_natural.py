"""The heave natural frequency of a freely floating section (floatline.hydro2d.natural).

Checked against independent references: the circular segment's area in closed form for
the draft, and Ursell's (1949) multipole solution of the half-immersed circle (written
separately in tests/test_hydro2d_ursell.py) for the added mass that sets the frequency.
"""

from __future__ import annotations

import math

import pytest
from scipy.optimize import brentq

from floatline.hydro2d.natural import floating_immersion, heave_natural_frequency
from floatline.model import loads_model
from floatline.sections import Circle, Rectangle
from tests.closed_forms import segment_area
from tests.test_hydro2d_ursell import RHO, G, R, ursell


def test_half_immersed_circle_matches_ursell_resonance() -> None:
    # ξ = ω²R/g solves ξ (π/2)(1 + a(ξ)) = 2 with a = A33/(ρπR²/2) from Ursell's solution.
    # Frank at 40 segments is within 0.3 % of Ursell in A33 here (test_hydro2d_ursell), and
    # ξ moves by a/(1 + a) ≈ 0.37 of that: 0.2 % bounds it.
    def excess(xi: float) -> float:
        return xi * math.pi / 2 * (1.0 + ursell(xi, "heave")[0]) - 2.0

    xi_ref = brentq(excess, 0.3, 1.5, xtol=1e-8)
    res = heave_natural_frequency(Circle(2 * R), RHO * math.pi * R**2 / 2, RHO, G)
    assert res is not None
    assert res.z_rel == pytest.approx(0.0, abs=1e-9)
    assert res.waterline == pytest.approx(2 * R, rel=1e-9)
    assert res.omega**2 * R / G == pytest.approx(xi_ref, rel=2e-3)
    assert xi_ref == pytest.approx(0.798, abs=1e-3)  # well away from the estimate ξ = 1
    # the damping ratio at the resonance from Ursell's damping at ξ_ref
    b = ursell(xi_ref, "heave")[1]  # B33/(ρ ω π R²/2)
    zeta_ref = b * (math.pi / 2) * xi_ref / 4  # B ω / (2 ρ g 2R) with B = b ρ ω π R²/2
    assert res.damping_ratio == pytest.approx(zeta_ref, rel=0.02)


@pytest.mark.parametrize("fill", [0.2, 0.55, 0.9])
def test_draft_from_the_segment_area(fill: float) -> None:
    # ρ A_S(Z) = m with A_S the closed-form circular segment of draft d = R − Z
    circle = Circle(2 * R)
    m = fill * RHO * math.pi * R**2
    z = floating_immersion(circle, m, RHO)
    assert z is not None
    assert segment_area(R, R - z) == pytest.approx(m / RHO, rel=1e-6)


def test_a_section_that_does_not_float_has_no_resonance() -> None:
    circle = Circle(2 * R)
    assert heave_natural_frequency(circle, 1.01 * RHO * math.pi * R**2, RHO, G) is None
    assert floating_immersion(circle, 0.0, RHO) is None


def test_box_resonance_below_the_estimate_without_added_mass() -> None:
    # A box of breadth B, draft T: ω² (m + A33) = ρ g B, with m = ρ B T; A33 > 0 makes ω_n
    # lower than sqrt(g/T), and the returned frequency solves the equation it states.
    box = Rectangle(2.0, 1.0)
    m = RHO * 2.0 * 0.4
    res = heave_natural_frequency(box, m, RHO, G)
    assert res is not None
    assert res.z_rel == pytest.approx(0.5 - 0.4, abs=1e-9)
    assert res.omega < math.sqrt(G / 0.4)
    assert res.omega**2 * (m + res.added_mass) == pytest.approx(RHO * G * 2.0, rel=1e-5)


def test_still_water_model_takes_the_natural_frequency() -> None:
    text = """
name: still
environment: {depth: 50}
section_types:
  pipe:
    structure: {type: given, mass_per_length: 100.6, ea: 6.4e7, ei: 1.7e6, gj: 1.3e6}
    hydrodynamics: {shape: {type: circle, diameter: 0.5}}
lines:
  - {name: pipe, section: pipe, geometry: {type: straight, start: [0, 0, 0], end: [20, 0, 0]},
     elements: 4}
springs:
  - {node: pipe.start, ux: 1.0e4, uy: 1.0e4}
  - {node: pipe.end, ux: 1.0e4, uy: 1.0e4}
analysis:
  static: {}
"""
    built = loads_model(text, "still.yaml").build()
    rho, g = 1025.0, 9.80665
    res = heave_natural_frequency(Circle(0.5), 100.6, rho, g)
    assert res is not None
    assert built.frank_omega["pipe"] == pytest.approx(res.omega, rel=1e-9)
    assert built.frank_omega["pipe"] < 0.95 * math.sqrt(2 * g / 0.5)
