"""The exact 2D exciting force from the radiation potentials (Haskind relation).

References outside the integral: the radiation damping of the same solution through the 2D
Haskind–Newman relation B_jj = ω|X_j|²/(ρg²) (energy: the waves a symmetric section
radiates are those it would scatter), the long-wave approximation of the heave force, and
the symmetry of a symmetric section to the wave's direction.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.hydro2d import frank_coefficients
from floatline.hydro2d.excitation import exciting_force
from floatline.sections import Circle, Rectangle

RHO, G = 1025.0, 9.80665
SECTIONS = {"circle": (Circle(0.5), 0.25), "box": (Rectangle(2.0, 1.0), 1.0)}


@pytest.mark.parametrize("which", sorted(SECTIONS))
@pytest.mark.parametrize("z_rel_share", [0.0, 0.4])
def test_haskind_newman_relation(which: str, z_rel_share: float) -> None:
    # sway and heave within 1 % (and 0.3 % of the largest B) across K a = 0.3 … 2, at 80
    # segments: the relation holds in the continuum, and both sides converge with the
    # segments (the box at a 0.1 m draft, sway: 2.3 % off at 40, 0.46 % at 80, 0.35 % at
    # 160)
    section, a = SECTIONS[which]
    z = z_rel_share * a
    ka = np.array([0.3, 0.6, 1.0, 1.5, 2.0])
    omega = np.sqrt(ka * G / a)
    x = exciting_force(section, z, omega, RHO, G, n_segments=80)
    c = frank_coefficients(section, z, omega, RHO, G, n_segments=80)
    for j, b in ((0, c.b22), (1, c.b33)):
        b = np.asarray(b)
        np.testing.assert_allclose(omega * np.abs(x[:, j]) ** 2 / (RHO * G**2), b,
                                   rtol=1e-2, atol=3e-3 * np.max(b))


@pytest.mark.parametrize("which", sorted(SECTIONS))
def test_long_wave_heave_force(which: str) -> None:
    # K a = 0.01: X_3 = ρ g b_w − ω²(ρA_S + A33) − iωB33 + O((K a)²), within 0.3 % of ρgb_w
    section, a = SECTIONS[which]
    omega = math.sqrt(0.01 * G / a)
    x = exciting_force(section, 0.0, omega, RHO, G)[0, 1]
    c = frank_coefficients(section, 0.0, omega, RHO, G)
    imm = section.immersion(0.0)
    long_wave = (RHO * G * float(imm.waterline) - omega**2 * (RHO * float(imm.area)
                 + float(c.a33)) - 1j * omega * float(c.b33))
    assert abs(x - long_wave) < 3e-3 * RHO * G * float(imm.waterline)


def test_symmetric_section_feels_both_directions_alike() -> None:
    section, a = SECTIONS["box"]
    omega = np.sqrt(np.array([0.5, 1.2]) * G / a)
    plus = exciting_force(section, 0.1, omega, RHO, G, direction=1)
    minus = exciting_force(section, 0.1, omega, RHO, G, direction=-1)
    np.testing.assert_allclose(np.abs(plus), np.abs(minus), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(plus[:, 1], minus[:, 1], rtol=1e-9)  # heave: the same
    np.testing.assert_allclose(plus[:, 0], -minus[:, 0], rtol=1e-9)  # sway: opposite


def test_froude_krylov_part_in_long_waves() -> None:
    # the incident pressure alone tends to the hydrostatic ρ g b_w in heave
    section, a = SECTIONS["circle"]
    x = exciting_force(section, 0.0, math.sqrt(1e-4 * G / a), RHO, G, froude_krylov=True)
    assert x[0, 1].real == pytest.approx(RHO * G * 2 * a, rel=1e-3)
