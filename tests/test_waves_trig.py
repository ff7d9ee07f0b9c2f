"""The fast paired sin/cos of the phase matrix against numpy's libm-backed sin and cos."""

import math

import numpy as np
import pytest

from floatline.waves._trig import sincos


@pytest.mark.parametrize("scale", [1.0, 10.0, 1e3, 1e5])
def test_matches_numpy(scale: float) -> None:
    rng = np.random.default_rng(0)
    th = rng.uniform(-scale, scale, (300, 77))
    s, c = sincos(th.copy())
    # Taylor truncation < 3e-17 on |r| <= π/4; reduction exact for |θ| < 1.6e6; the rest is
    # rounding of ~20 operations: a few ulps of 1.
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
