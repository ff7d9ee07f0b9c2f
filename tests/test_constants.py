"""Physical constants and their validation."""

import pytest

from floatline.constants import DEFAULTS, PhysicalDefaults


def test_defaults_are_standard_values() -> None:
    # ISO 80000-3 standard gravity, and the usual sea-water density.
    assert DEFAULTS.gravity == 9.80665
    assert DEFAULTS.water_density == 1025.0


def test_defaults_can_be_overridden_per_model() -> None:
    fresh = PhysicalDefaults(water_density=1000.0)
    assert fresh.water_density == 1000.0
    assert fresh.gravity == DEFAULTS.gravity


@pytest.mark.parametrize("key", ["gravity", "water_density"])
def test_non_positive_constant_is_rejected_with_its_name(key: str) -> None:
    with pytest.raises(ValueError, match=key):
        PhysicalDefaults(**{key: -1.0})
