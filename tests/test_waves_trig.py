"""The fast paired sin/cos of the phase matrix against numpy's libm-backed sin and cos."""

import math

import numpy as np
import pytest

from floatline.waves._trig import _COS, _SIN, sincos


@pytest.mark.parametrize("scale", [1.0, 10.0, 1e3, 1e5])
def test_matches_numpy(scale: float) -> None:
    rng = np.random.default_rng(0)
    th = rng.uniform(-scale, scale, (300, 77))
    s, c = sincos(th.copy())
    # polynomial error < 3e-18 on |r| <= π/4 (test below); reduction exact for |θ| < 1.6e6;
    # the rest is rounding of ~20 operations: a few ulps of 1.
    np.testing.assert_allclose(s, np.sin(th), rtol=0, atol=5e-16)
    np.testing.assert_allclose(c, np.cos(th), rtol=0, atol=5e-16)


def test_quadrant_boundaries_and_special_values() -> None:
    k = np.arange(-40, 41)
    th = np.concatenate([k * math.pi / 4, k * math.pi / 2 + 1e-12, k * math.pi / 2 - 1e-12,
                         [0.0, -0.0, 1e-300]])
    s, c = sincos(th.copy())
    np.testing.assert_allclose(s, np.sin(th), rtol=0, atol=5e-16)
    np.testing.assert_allclose(c, np.cos(th), rtol=0, atol=5e-16)
    # Pythagoras to rounding
    np.testing.assert_allclose(s * s + c * c, 1.0, atol=1e-15)


def test_polynomials_against_long_double() -> None:
    """The minimax polynomials on |r| <= π/4, evaluated in long double, against long-double sin
    and cos: the polynomial error alone, well below the float64 ulp of 1 (1.1e-16)."""
    if np.finfo(np.longdouble).eps > 1e-18:
        pytest.skip("long double is float64 here")
    r = np.linspace(-math.pi / 4, math.pi / 4, 100_001).astype(np.longdouble)
    r2 = r * r
    s = np.zeros_like(r)
    for coef in _SIN:
        s = s * r2 + coef
    c = np.zeros_like(r)
    for coef in _COS:
        c = c * r2 + coef
    assert float(np.max(np.abs(r + r * r2 * s - np.sin(r)))) < 1e-17
    assert float(np.max(np.abs(1.0 + r2 * c - np.cos(r)))) < 1e-17
