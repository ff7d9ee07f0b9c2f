"""Current profiles: interpolation, held constant above Z = 0 and below the table."""

import math

import numpy as np
import pytest

from floatline.waves import Current, Sea


def test_uniform_current() -> None:
    cur = Current.uniform(1.2, math.radians(30.0))
    v = cur.velocity([-50.0, -1.0, 0.0, 2.0])
    expected = [1.2 * math.cos(math.radians(30)), 1.2 * math.sin(math.radians(30)), 0.0]
    np.testing.assert_allclose(v, np.tile(expected, (4, 1)), rtol=1e-15, atol=1e-16)


def test_profile_is_linear_between_levels_and_constant_outside() -> None:
    cur = Current.profile([-100.0, -20.0, 0.0], [0.2, 0.6, 1.0], 0.0)
    v = cur.velocity([-150.0, -100.0, -60.0, -10.0, 0.0, 3.0])[:, 0]
    # linear interpolation by hand: −60 is halfway from −100 to −20, −10 halfway −20 to 0
    np.testing.assert_allclose(v, [0.2, 0.2, 0.4, 0.8, 1.0, 1.0], rtol=1e-15)


def test_profile_held_constant_above_still_water_even_if_table_stops_below() -> None:
    cur = Current.profile([-30.0, -5.0], [0.1, 0.5], math.pi / 2)
    v = cur.velocity([-5.0, -1.0, 0.0, 1.5])
    np.testing.assert_allclose(v[:, 1], 0.5, rtol=1e-15)
    np.testing.assert_allclose(v[:, [0, 2]], 0.0, atol=1e-16)


def test_direction_is_interpolated_along_the_short_arc() -> None:
    # 350° at depth and 10° at the surface: halfway is 0°, not 180°.
    cur = Current.profile([-10.0, 0.0], [1.0, 1.0], np.radians([350.0, 10.0]))
    v = cur.velocity([-5.0])[0]
    np.testing.assert_allclose(v, [1.0, 0.0, 0.0], atol=1e-15)


def test_sea_returns_current_separately() -> None:
    sea = Sea.regular(1.0, 8.0, current=Current.uniform(0.5))
    kin = sea.kinematics(np.array([[0.0, 0.0, -30.0]]), 0.0)
    np.testing.assert_allclose(sea.current_velocity([-30.0]), [[0.5, 0.0, 0.0]])
    # wave velocity at 30 m depth under the crest (η = 0.5 m) of an 8 s deep-water wave,
    # Wheeler-stretched (the default): a ω e^{k(Z − η)} ≈ 0.06 m/s, and no current in it
    k = (2 * math.pi / 8) ** 2 / 9.80665
    expected = 0.5 * 2 * math.pi / 8 * math.exp(k * (-30.0 - 0.5))
    assert kin.velocity[0, 0] == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize(
    "z, speed, direction, match",
    [
        ([-10.0, -20.0, 0.0], [1.0, 1.0, 1.0], 0.0, "sorted"),
        ([-10.0, -10.0], [1.0, 1.0], 0.0, "sorted"),
        ([-10.0, 5.0], [1.0, 1.0], 0.0, "<= 0"),
        ([-10.0, 0.0], [1.0, -1.0], 0.0, "speed"),
        ([-10.0, 0.0], [1.0], 0.0, "common length"),
        ([-10.0, 0.0], [1.0, 1.0], [0.0, float("nan")], "direction"),
    ],
)
def test_bad_profiles_are_rejected(z, speed, direction, match) -> None:
    with pytest.raises(ValueError, match=match):
        Current.profile(z, speed, direction)
