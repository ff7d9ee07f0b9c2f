"""The infinite-frequency added mass A∞ (free surface a node of the potential, φ = 0).

References from outside the solver: the double-body values of the half-immersed circle
(ρπR²/2) and of the B/T = 2 rectangle (half the square's, Wendel 1956 C_A = 1.51 as in
DNV-RP-C205 Table A-1), the image-dipole correction of a deep circle, the finite-frequency
solution (wave parts and lid included) extrapolated to K → ∞, and the flat-plate limit of
water entry (von Kármán 1929: dA33/dh → ρπR as the immersion h → 0).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.hydro2d import frank_coefficients
from floatline.hydro2d.solver import infinite_frequency_coefficients
from floatline.sections import Circle, Rectangle

RHO = 1025.0
G = 9.80665
R = 0.5
CIRCLE = Circle(2 * R)


def test_half_immersed_circle_heave_is_half_the_circle_in_unbounded_fluid() -> None:
    # φ = 0 on z = 0 reflects the half circle into a whole circle translating: ρπR²/2.
    # 40 segments on the half contour give 5e-4 (second order in the chords).
    a = infinite_frequency_coefficients(CIRCLE, 0.0, RHO)
    assert a.a33 == pytest.approx(RHO * math.pi * R**2 / 2, rel=1e-3)
    assert a.b33 == 0.0 and a.b22 == 0.0
    assert abs(a.a44) < 1e-9 * RHO * R**4  # the circle's normals pass through its centre


@pytest.mark.parametrize("depth", [5.0, 10.0])
def test_deep_circle_has_the_image_dipole_correction(depth: float) -> None:
    # The image of the body's dipole in φ = 0 at distance 2h induces a stream R²·μ/(2h)²:
    # A = ρπR² (1 − 2 (R/2h)²) to first order in (R/2h)², in heave and in sway alike. The
    # next term, (R/2h)⁴, is 1e-4 at h = 5R; 1.5e-3 covers it and the chords' 3e-4.
    a = infinite_frequency_coefficients(CIRCLE, -depth * R, RHO, n_segments=80)
    ref = RHO * math.pi * R**2 * (1.0 - 2.0 * (1.0 / (2.0 * depth)) ** 2)
    assert a.a33 == pytest.approx(ref, rel=1.5e-3)
    assert a.a22 == pytest.approx(ref, rel=1.5e-3)


def test_rectangle_heave_is_half_the_square() -> None:
    # B/T = 2 floating at T: the double body is a B × B square moving broadside, C_A = 1.51
    # on ρπ(B/2)² (three digits: 0.5 %).
    box = Rectangle(2.0, 2.0)
    a = infinite_frequency_coefficients(box, 0.0, RHO, n_segments=80)
    assert a.a33 == pytest.approx(0.5 * 1.51 * RHO * math.pi * 1.0**2, rel=5e-3)


@pytest.mark.parametrize("z_rel", [0.0, -0.2, 0.25])
def test_finite_frequency_solution_tends_to_it(z_rel: float) -> None:
    # A(ω) − A∞ falls like 1/K; Richardson on K R = 30 and 100 removes that term. The
    # finite-frequency path (wave Green function, impedance lid) is independent of the
    # Rankine-only solve; 0.5 % of ρπR² bounds the remaining 1/K² term.
    ks = np.array([30.0, 100.0]) / R
    vals = []
    for k in ks:
        c = frank_coefficients(CIRCLE, z_rel, math.sqrt(k * G), RHO, G, n_segments=80)
        vals.append([float(c.a22), float(c.a33)])
    a30, a100 = np.array(vals)
    extrapolated = (ks[1] * a100 - ks[0] * a30) / (ks[1] - ks[0])
    a = infinite_frequency_coefficients(CIRCLE, z_rel, RHO, n_segments=80)
    scale = RHO * math.pi * R**2
    assert abs(extrapolated[0] - a.a22) < 5e-3 * scale
    assert abs(extrapolated[1] - a.a33) < 5e-3 * scale


def test_just_wetted_circle_tends_to_the_flat_plate() -> None:
    # von Kármán: a just-wetted circle is a plate of half-width c, c² = 2Rh − h² at the
    # immersion h, with A = ρπc²/2; so dA/dh → ρπR and the slamming force (dA/dh) v² →
    # ½ρπD v² (C_s = π). The circular segment is not a plate (its thickness over its width
    # is about √(h/8R)): A/(ρπc²/2) = 1 − a √(h/R) + …, below 1 and more so deeper.
    # Extrapolated linearly in √h to h = 0 it must give 1 within 1 % (at 160 segments
    # the discretisation moves the ratio by 0.3 % from 80).
    hs = np.array([0.005, 0.01, 0.02]) * R
    ratio = np.array([
        infinite_frequency_coefficients(CIRCLE, R - h, RHO, n_segments=160).a33
        / (RHO * math.pi * (2 * R * h - h * h) / 2) for h in hs])
    fit = np.polyfit(np.sqrt(hs / R), ratio, 1)
    assert fit[1] == pytest.approx(1.0, abs=0.01)
    assert np.all(ratio < 1.0) and np.all(np.diff(ratio) < 0.0)


def test_dry_section_has_none() -> None:
    a = infinite_frequency_coefficients(CIRCLE, 1.01 * R, RHO)
    assert a.a33 == 0.0 and a.a22 == 0.0
