"""The model file's `analysis` section: static, dynamic and eigen settings, the time
integrators and the structural (Rayleigh) damping.

The integrators are HHT-alpha (Hilber, Hughes & Taylor 1977), generalized-alpha (Chung &
Hulbert 1993) and Newmark's (1959) average-acceleration rule.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from floatline.model.schema_common import Integer, NonNegative, Number, Positive, Strict


class Hht(Strict):
    """HHT-alpha integrator (numerical damping of high frequencies)."""

    type: Literal["hht"]
    alpha: Annotated[Number, Field(ge=-1.0 / 3.0, le=0.0)] = Field(
        -0.05, description="alpha in [-1/3, 0]; 0 is Newmark's average acceleration. "
        "`{type: hht}` without `alpha` gives the default integrator (generalized-alpha, "
        "rho_inf = 0.15)."
    )


class GeneralizedAlpha(Strict):
    """Generalized-alpha integrator (Chung and Hulbert 1993): second-order accurate, with
    numerical damping of high frequencies set by the spectral radius rho_inf."""

    type: Literal["generalized_alpha"]
    rho_inf: Annotated[Number, Field(ge=0.0, le=1.0)] = Field(
        0.15, description="Spectral radius at infinite frequency in [0, 1]: 1 is no "
        "numerical damping, 0 the most [-]."
    )


class Newmark(Strict):
    """Newmark's average-acceleration rule (no numerical damping)."""

    type: Literal["newmark"]


IntegratorSpec = Annotated[Hht | GeneralizedAlpha | Newmark, Field(discriminator="type")]


class StaticSettings(Strict):
    """Static equilibrium (always computed first)."""

    load_steps: Annotated[Integer, Field(ge=1, le=10000)] = Field(
        10, description="Initial number of load increments [-]."
    )
    max_iterations: Annotated[Integer, Field(ge=1, le=1000)] = Field(
        25, description="Newton iterations per load step [-]."
    )
    tolerance: Positive = Field(1e-7, description="Relative force tolerance [-].")


class DynamicSettings(Strict):
    """Time-domain analysis after the static equilibrium."""

    duration: Positive = Field(description="Simulated time [s].")
    time_step: Positive = Field(description="Time step dt [s].")
    integrator: IntegratorSpec = Field(
        default_factory=lambda: Hht.model_validate({"type": "hht"}),
        description="Time integrator; left out, generalized-alpha with rho_inf = 0.15 "
        "(docs/fem.md, 'Time integration').",
    )
    ramp_duration: NonNegative | None = Field(
        None,
        description="Start-up ramp of waves and forced motion [s]; default two wave "
        "(peak) periods, or two periods of the slowest forced motion, 0 without either.",
    )
    output_interval: Positive | None = Field(
        None,
        description="Time between output steps [s] (a multiple of `time_step`; "
        "default every step).",
    )
    max_iterations: Annotated[Integer, Field(ge=1, le=1000)] = Field(
        25, description="Newton iterations per step before it is halved [-]."
    )
    tolerance: Positive = Field(1e-6, description="Relative force tolerance [-].")
    modified_newton: bool = Field(
        True, description="Let the first iteration of a step reuse the last step's "
        "factorised tangent where the steps so far say that saves work (modified Newton)."
    )
    lazy_tangent: bool = Field(
        True, description="Let an iteration close to the solution evaluate the residual "
        "alone and take its correction from the last iteration's factorised tangent, "
        "accepted only when it ends the step (else the iterate is evaluated again with its "
        "tangent); not where a node touches the seabed, and only while such iterations "
        "mostly end the step."
    )
    predictor: Literal["auto", "velocity", "acceleration", "jerk", "displacement"] = Field(
        "auto", description="Start of each step's iterations: the last velocity continued, "
        "constant acceleration, constant acceleration plus its rate from the last step "
        "(`jerk`), the last position, or `auto`: velocity, acceleration or jerk (jerk only "
        "after a step clear of the seabed) step by step, whichever has cost fewer "
        "evaluations (docs/fem.md, 'How a step starts')."
    )

    @model_validator(mode="after")
    def _interval(self) -> DynamicSettings:
        if self.time_step > self.duration:
            raise ValueError(
                f"time_step = {self.time_step} s: expected at most duration = {self.duration} s"
            )
        if self.output_interval is not None:
            k = self.output_interval / self.time_step
            if k < 1.0 - 1e-9 or abs(k - round(k)) > 1e-6 * max(1.0, k):
                raise ValueError(
                    f"output_interval = {self.output_interval} s: expected a whole multiple "
                    f"of time_step = {self.time_step} s"
                )
        return self


class EigenSettings(Strict):
    """Natural periods and mode shapes about the static equilibrium."""

    modes: Annotated[Integer, Field(ge=1, le=200)] = Field(
        10, description="Number of lowest natural modes computed [-]."
    )


class Damping(Strict):
    """Rayleigh damping of the structure C = a0 M + a1 K."""

    mass: NonNegative = Field(0.0, description="a0 [1/s].")
    stiffness: NonNegative = Field(0.0, description="a1 [s].")


class Analysis(Strict):
    """What to compute."""

    static: StaticSettings = Field(
        default_factory=lambda: StaticSettings.model_validate({}), description="Static settings."
    )
    dynamic: DynamicSettings | None = Field(
        None, description="Dynamic settings; omit for a static analysis only."
    )
    eigen: EigenSettings | None = Field(
        None, description="Eigen analysis about the static equilibrium (natural periods and "
        "mode shapes in the results, `mode_*` variables); omit for none."
    )
    structural_damping: Damping = Field(
        default_factory=lambda: Damping.model_validate({}),
        description="Rayleigh damping of the structure.",
    )
    mass_matrix: Literal["consistent", "lumped"] = Field(
        "consistent", description="Beam mass matrices."
    )
    end_pressure: bool = Field(
        True,
        description="Include the end-pressure forces on the element ends (the axial force "
        "output is then the effective tension); without them the axial part of the "
        "Froude-Krylov force is put on the sub-elements, so buoyancy stays vertical.",
    )
