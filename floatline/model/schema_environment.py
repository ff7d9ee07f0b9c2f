"""The model file's `environment` section: water, seabed, waves and current.

Waves are still water, a regular Airy wave, or an irregular sea of random-phase Airy
components from a spectrum: Pierson-Moskowitz or JONSWAP as in DNV-RP-C205 (2010), the
Torsethaugen (1996) two-peak spectrum, or a table, with optional cos^(2s) directional
spreading. The current is uniform or a profile over depth.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from floatline.constants import DEFAULTS
from floatline.model.schema_common import Finite, Integer, NonNegative, Number, Positive, Strict


class Seabed(Strict):
    """Flat seabed at Z = -depth: penalty contact normal to it, Coulomb friction along it."""

    normal_stiffness: Positive = Field(
        1.0e5,
        description="Contact stiffness per unit length of line k_n [N/m/m]: a line pressed "
        "1 m into the seabed feels k_n newton per metre of line.",
    )
    friction: NonNegative = Field(
        0.0, description="Coulomb friction coefficient mu [-]: on the sliding velocity in the time "
        "steps, on the displacement from the laid-out position (slip distance 1 m) in "
        "the static analysis."
    )
    slip_velocity: Positive = Field(
        0.01, description="Velocity [m/s] that regularises the friction law near standstill."
    )


class JonswapSpectrum(Strict):
    """JONSWAP spectrum."""

    type: Literal["jonswap"]
    hs: Positive = Field(description="Significant wave height H_s [m].")
    tp: Positive = Field(description="Peak period T_p [s].")
    gamma: Annotated[Number, Field(ge=1.0, le=10.0)] | None = Field(
        None,
        description="Peak enhancement factor gamma [-]; default from DNV-RP-C205 "
        "(from T_p / sqrt(H_s)).",
    )


class PiersonMoskowitzSpectrum(Strict):
    """Pierson-Moskowitz spectrum (fully developed sea)."""

    type: Literal["pierson_moskowitz"]
    hs: Positive = Field(description="Significant wave height H_s [m].")
    tp: Positive = Field(description="Peak period T_p [s].")


class TorsethaugenSpectrum(Strict):
    """Torsethaugen two-peak spectrum (wind sea and swell)."""

    type: Literal["torsethaugen"]
    hs: Positive = Field(description="Significant wave height H_s [m].")
    tp: Positive = Field(description="Primary peak period T_p [s].")


class TabulatedSpectrumSpec(Strict):
    """A spectrum given as a table S(omega)."""

    type: Literal["tabulated"]
    omega: list[NonNegative] = Field(
        min_length=2, description="Angular frequencies omega [rad/s], increasing."
    )
    density: list[NonNegative] = Field(
        min_length=2, description="Spectral density S(omega) [m^2 s/rad], one per omega."
    )

    @model_validator(mode="after")
    def _same_length(self) -> TabulatedSpectrumSpec:
        if len(self.omega) != len(self.density):
            raise ValueError(
                f"omega has {len(self.omega)} values and density {len(self.density)}: expected "
                "the same number"
            )
        if any(b <= a for a, b in zip(self.omega, self.omega[1:], strict=False)):
            raise ValueError("omega: expected strictly increasing frequencies")
        return self

    @field_validator("density")
    @classmethod
    def _some_energy(cls, density: list[float]) -> list[float]:
        if not any(d > 0.0 for d in density):
            raise ValueError("every value is 0: expected a spectrum with some energy "
                             "(some density > 0)")
        return density


SpectrumSpec = Annotated[
    JonswapSpectrum | PiersonMoskowitzSpectrum | TorsethaugenSpectrum | TabulatedSpectrumSpec,
    Field(discriminator="type"),
]


class Spreading(Strict):
    """Directional spreading cos^(2s)(theta - mean direction)."""

    s: Positive = Field(description="Spreading exponent s [-] (larger is narrower).")
    n_directions: Annotated[Integer, Field(ge=1, le=101)] = Field(
        9, description="Number of discrete directions [-]."
    )


class NoWaves(Strict):
    """Still water."""

    type: Literal["none"]


class RegularWaves(Strict):
    """A regular (Airy) wave."""

    type: Literal["regular"]
    height: NonNegative = Field(description="Wave height H, crest to trough [m].")
    period: Positive = Field(description="Wave period T [s].")
    direction_deg: Finite = Field(
        0.0, description="Direction the waves travel toward, from +X toward +Y [deg]."
    )
    phase_deg: Finite = Field(0.0, description="Phase at X = Y = 0, t = 0 [deg].")


class IrregularWaves(Strict):
    """An irregular sea: random-phase Airy components from a spectrum."""

    type: Literal["irregular"]
    spectrum: SpectrumSpec = Field(description="The wave spectrum.")
    n_components: Annotated[Integer, Field(ge=1, le=10000)] = Field(
        100, description="Frequency components per direction [-]."
    )
    seed: Annotated[Integer, Field(ge=0)] = Field(
        1, description="Seed of the random phases; the same seed gives the same sea."
    )
    direction_deg: Finite = Field(
        0.0, description="Mean direction the waves travel toward, from +X toward +Y [deg]."
    )
    spreading: Spreading | None = Field(
        None, description="Directional spreading; omit for long-crested waves."
    )
    discretisation: Literal["equal_dw", "equal_energy"] = Field(
        "equal_dw", description="Frequency bins of equal width or of equal energy."
    )
    omega_range: list[NonNegative] | None = Field(
        None,
        min_length=2,
        max_length=2,
        description="[omega_min, omega_max] [rad/s]; default: the range holding 99.8 % of the "
        "spectrum's energy.",
    )

    @field_validator("omega_range")
    @classmethod
    def _range(cls, omega_range: list[float] | None) -> list[float] | None:
        if omega_range is not None and not omega_range[0] < omega_range[1]:
            raise ValueError("expected [omega_min, omega_max] with omega_min < omega_max")
        return omega_range


WavesSpec = Annotated[NoWaves | RegularWaves | IrregularWaves, Field(discriminator="type")]


class CurrentLevel(Strict):
    """One level of a current profile."""

    z: Annotated[Number, Field(le=0.0, allow_inf_nan=False)] = Field(
        description="Level Z [m] (<= 0)."
    )
    speed: NonNegative = Field(description="Current speed at this level [m/s].")
    direction_deg: Finite | None = Field(
        None,
        description="Direction the current flows toward at this level [deg]; default "
        "the current's `direction_deg`.",
    )


class CurrentSpec(Strict):
    """Steady current: uniform (`speed`) or a profile over depth (`profile`)."""

    speed: NonNegative | None = Field(
        None, description="Uniform current speed [m/s] (give this or `profile`)."
    )
    direction_deg: Finite = Field(
        0.0, description="Direction the current flows toward, from +X toward +Y [deg]."
    )
    profile: list[CurrentLevel] | None = Field(
        None,
        min_length=1,
        description="Current profile, levels from the seabed up "
        "(give this or `speed`); constant above the top level.",
    )

    @model_validator(mode="after")
    def _one_of(self) -> CurrentSpec:
        if (self.speed is None) == (self.profile is None):
            raise ValueError("expected exactly one of 'speed' (uniform) or 'profile'")
        if self.profile is not None:
            z = [lv.z for lv in self.profile]
            if any(b <= a for a, b in zip(z, z[1:], strict=False)):
                raise ValueError(
                    f"profile levels z = {z}: expected strictly increasing from the seabed up"
                )
        return self


class Environment(Strict):
    """Water, seabed, waves and current."""

    depth: Annotated[Number, Field(gt=0.0)] = Field(
        description="Water depth h [m]; `inf` for deep water (then no seabed)."
    )
    water_density: Positive = Field(
        DEFAULTS.water_density, description="Water density rho [kg/m^3]."
    )
    gravity: Positive = Field(
        DEFAULTS.gravity, description="Acceleration due to gravity g [m/s^2]."
    )
    seabed: Seabed | None = Field(
        default_factory=lambda: Seabed.model_validate({}),
        description="Flat seabed at Z = -depth (default: present with default properties when "
        "the depth is finite; `null` for none).",
    )
    waves: WavesSpec = Field(
        default_factory=lambda: NoWaves.model_validate({"type": "none"}),
        description="Waves (default: still water).",
    )
    wave_zone: Literal["wheeler", "vertical", "extrapolated", "airy"] = Field(
        "wheeler",
        description="Kinematics near and above Z = 0: Wheeler stretching, vertical or linear "
        "extrapolation of the values at Z = 0, or the Airy formulas as they are.",
    )
    current: CurrentSpec | None = Field(None, description="Steady current (default: none).")
