"""Physical constants and defaults, in one place.

Every default here can be overridden per model (the model file's ``environment`` section);
code that needs g or rho takes them as arguments and falls back to :data:`DEFAULTS`.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

#: Standard acceleration due to gravity [m/s^2] (ISO 80000-3).
STANDARD_GRAVITY: float = 9.80665

#: Density of sea water [kg/m^3].
SEA_WATER_DENSITY: float = 1025.0

#: Density of fresh water at 15 degC [kg/m^3].
FRESH_WATER_DENSITY: float = 999.1


@dataclass(frozen=True)
class PhysicalDefaults:
    """The constants a model uses unless its file says otherwise.

    Attributes
    ----------
    gravity : float
        Acceleration due to gravity g [m/s^2].
    water_density : float
        Density of the surrounding water rho [kg/m^3].
    """

    gravity: float = STANDARD_GRAVITY
    water_density: float = SEA_WATER_DENSITY

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not (value > 0.0):
                raise ValueError(f"{f.name} = {value!r}: expected a positive number")

    def as_dict(self) -> dict[str, float]:
        """The defaults as a plain mapping (name -> value)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


#: The defaults in force when a model does not override them.
DEFAULTS = PhysicalDefaults()
