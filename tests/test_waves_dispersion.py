"""Linear dispersion relation ω² = g k tanh(k h): residual, limits, independent root finder."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from floatline.waves import angular_frequency, wave_length, wave_number

G = 9.80665


def test_residual_is_at_rounding_level_for_any_depth() -> None:
    omega = np.geomspace(1e-3, 30.0, 200)
    for depth in [0.01, 0.5, 5.0, 50.0, 500.0, 1e5]:
        k = wave_number(omega, depth, G)
        rel = np.abs(omega**2 - G * k * np.tanh(k * depth)) / omega**2
        # Newton is iterated to a step of a few ulps; the residual is then a few ulps of ω².
        assert np.max(rel) < 4e-15, depth


def test_agrees_with_an_independent_bracketing_root_finder() -> None:
    rng = np.random.default_rng(3)
    for _ in range(40):
        omega = rng.uniform(0.05, 6.0)
        depth = 10 ** rng.uniform(-1.0, 3.0)

        def f(k: float, omega: float = omega, depth: float = depth) -> float:
            return G * k * math.tanh(k * depth) - omega**2

        k_ref = brentq(f, 1e-12, 10.0 * omega**2 / G + 10.0 * omega / math.sqrt(G * depth),
                       xtol=1e-300, rtol=4 * np.finfo(float).eps)
        # Both are converged to machine precision; allow a few ulps of k.
        assert wave_number(omega, depth, G) == pytest.approx(k_ref, rel=1e-14)


def test_deep_water_limit() -> None:
    omega = np.linspace(0.3, 5.0, 30)
    k_deep = omega**2 / G
    # h = inf is the exact deep-water relation.
    np.testing.assert_allclose(wave_number(omega, math.inf, G), k_deep, rtol=0, atol=0)
    # kh >= 20: tanh(kh) = 1 − 8e-18, equal to 1 in double precision.
    depth = 20.0 / k_deep.min()
    np.testing.assert_allclose(wave_number(omega, depth, G), k_deep, rtol=2e-16)


def test_shallow_water_limit() -> None:
    depth = 2.0
    omega = np.array([1e-4, 1e-3, 1e-2])
    k = wave_number(omega, depth, G)
    k_shallow = omega / math.sqrt(G * depth)
    # x tanh x = y gives x = √y (1 + y/6 + O(y²)), y = ω² h / g; the O(y²) term is < 1e-10.
    y = omega**2 * depth / G
    np.testing.assert_allclose(k, k_shallow * (1.0 + y / 6.0), rtol=1e-10)
    # and the phase speed tends to √(g h): it differs by the factor 1/(1 + y/6), y <= 2e-5.
    np.testing.assert_allclose(omega / k, math.sqrt(G * depth), rtol=4e-6)


def test_round_trip_with_angular_frequency_and_wave_length() -> None:
    omega = np.linspace(0.2, 3.0, 15)
    k = wave_number(omega, 30.0, G)
    np.testing.assert_allclose(angular_frequency(k, 30.0, G), omega, rtol=1e-15)
    np.testing.assert_allclose(wave_length(omega, 30.0, G), 2 * np.pi / k, rtol=1e-15)


@settings(max_examples=200, deadline=None)
@given(
    omega=st.floats(1e-3, 50.0),
    depth=st.floats(1e-3, 1e4),
)
def test_property_residual(omega: float, depth: float) -> None:
    k = float(wave_number(omega, depth, G))
    # relative residual of the dispersion relation at rounding level
    assert abs(G * k * math.tanh(k * depth) - omega**2) <= 4e-15 * omega**2


def test_zero_frequency_has_zero_wave_number() -> None:
    assert wave_number(0.0, 10.0) == 0.0


@pytest.mark.parametrize("depth", [0.0, -1.0, float("nan")])
def test_bad_depth_is_rejected(depth: float) -> None:
    with pytest.raises(ValueError, match="depth"):
        wave_number(1.0, depth)


def test_negative_frequency_is_rejected() -> None:
    with pytest.raises(ValueError, match="omega"):
        wave_number([-1.0, 1.0], 10.0)
