"""The model file's `section_types` section: the structural and hydrodynamic properties of
each section type.

Structure is a pipe (from its dimensions and material) or given stiffnesses; hydrodynamics
are the cross section's shape and either the full approach, immersion-dependent added mass
and potential damping from a Frank (1967) close-fit table, or the simplified one, constant
added-mass coefficients (floating-element strip theory: Aarsnes et al. 1988, Ormberg 1991).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, field_validator, model_validator

from floatline.model.schema_common import Finite, Integer, NonNegative, Number, Positive, Strict


class PipeStructure(Strict):
    """Structural properties of a circular pipe from its dimensions and material."""

    type: Literal["pipe"]
    outer_diameter: Positive = Field(description="Outer diameter D [m].")
    wall_thickness: Positive = Field(description="Wall thickness t [m] (<= D/2).")
    density: NonNegative = Field(description="Wall material density [kg/m^3].")
    youngs_modulus: Positive = Field(description="Young's modulus E [Pa].")
    poisson_ratio: Annotated[Number, Field(gt=-1.0, lt=0.5)] = Field(
        0.3, description="Poisson's ratio nu [-] (gives the shear modulus)."
    )
    content_density: NonNegative = Field(
        0.0, description="Density of the contents (e.g. oil, water, air = 0) [kg/m^3]."
    )
    extra_mass_per_length: NonNegative = Field(
        0.0, description="Further mass per length (coating, brackets, walkway) [kg/m]."
    )

    @model_validator(mode="after")
    def _wall(self) -> PipeStructure:
        if self.wall_thickness > self.outer_diameter / 2.0:
            raise ValueError(
                f"wall_thickness = {self.wall_thickness}: expected at most outer_diameter/2 = "
                f"{self.outer_diameter / 2.0}"
            )
        return self


class GivenStructure(Strict):
    """Structural properties given directly."""

    type: Literal["given"]
    mass_per_length: NonNegative = Field(description="Mass per length m [kg/m].")
    ea: Positive = Field(description="Axial stiffness EA [N].")
    ei: Positive | None = Field(
        None,
        description="Bending stiffness EI [N m^2] (both axes; or give `eiy` and `eiz`). "
        "Not used by bar elements.",
    )
    eiy: Positive | None = Field(None, description="Bending stiffness about local y [N m^2].")
    eiz: Positive | None = Field(None, description="Bending stiffness about local z [N m^2].")
    gj: Positive | None = Field(
        None, description="Torsional stiffness GJ [N m^2]; default the mean EI."
    )
    roll_inertia: NonNegative | None = Field(
        None,
        description="Mass moment of inertia about the axis per length [kg m] (roll). "
        "Default: that of a solid section of the hydrodynamic shape, m (b^2 + h^2) / 16 "
        "(m D^2 / 8 for a circle), or 0 without hydrodynamics. A line with fluid loads needs "
        "some roll inertia: the fluid's moments act on the torsion DOF.",
    )

    @model_validator(mode="after")
    def _bending(self) -> GivenStructure:
        if self.ei is not None and (self.eiy is not None or self.eiz is not None):
            raise ValueError("give either 'ei' or 'eiy'/'eiz', not both")
        if self.ei is None and (self.eiy is None) != (self.eiz is None):
            raise ValueError("give both 'eiy' and 'eiz' (or 'ei' for both)")
        return self


StructureSpec = Annotated[PipeStructure | GivenStructure, Field(discriminator="type")]


class CircleShape(Strict):
    """Circular cross section."""

    type: Literal["circle"]
    diameter: Positive = Field(description="Outer diameter [m].")


class RectangleShape(Strict):
    """Rectangular cross section, centred on the element axis."""

    type: Literal["rectangle"]
    breadth: Positive = Field(description="Breadth along local y [m].")
    height: Positive = Field(description="Height along local z [m].")


class PolygonShape(Strict):
    """A section symmetric about local z, given by its half offsets."""

    type: Literal["polygon"]
    half_offsets: list[Annotated[list[Finite], Field(min_length=2, max_length=2)]] = Field(
        min_length=3,
        description="Points [y, z] (y >= 0) of the starboard half outline from keel to top, "
        "from the section centre [m].",
    )

    @field_validator("half_offsets")
    @classmethod
    def _starboard(cls, half_offsets: list[list[float]]) -> list[list[float]]:
        for k, (y, z) in enumerate(half_offsets):
            if y < 0.0:
                raise ValueError(
                    f"point {k} = [{y:g}, {z:g}]: expected y >= 0 (points of the starboard "
                    "half, y measured from the centre plane)"
                )
        return half_offsets


ShapeSpec = Annotated[CircleShape | RectangleShape | PolygonShape, Field(discriminator="type")]


class FrankSettings(Strict):
    """The Frank close-fit table of added mass and damping versus immersion."""

    omega: Positive | None = Field(
        None,
        description="Angular frequency [rad/s] of the table. Default: the peak frequency of "
        "the irregular sea, or the regular wave's frequency; in still water the section's "
        "own heave natural frequency floating freely, w^2 (m + A33(w)) = rho g b_w, with the "
        "added mass at that frequency (sqrt(2 g / breadth) for a section that does not "
        "float by itself).",
    )
    n_segments: Annotated[Integer, Field(ge=8, le=400)] = Field(
        40, description="Segments on the wetted contour [-]."
    )
    n_immersions: Annotated[Integer, Field(ge=8, le=401)] = Field(
        64, description="Immersion levels in the table, from dry to deep, graded toward the "
        "submergence transition [-]."
    )
    radiation: Literal["one_frequency", "memory"] = Field(
        "one_frequency",
        description="`one_frequency`: added mass and potential damping of the table at `omega` "
        "(Ormberg 1991). `memory`: radiation with memory (Cummins 1962): the infinite-"
        "frequency added mass and the retardation functions of every immersion, fitted to "
        "Frank solutions over frequency (w^2 a/g from 0.002 to 12, a the larger half-"
        "dimension), so that the steady state at any frequency has that frequency's added "
        "mass and damping; `omega` is then not used. The first build of a section's "
        "tables takes a few seconds (cached).",
    )


class SubmergenceDragSpec(Strict):
    """Cross-flow drag coefficients that depend on the submergence (Øritsland 1986)."""

    submergence: list[Finite] = Field(
        description="Submergences s = -Z_rel/h [-], strictly increasing: the depth of the "
        "section centre below the local wave surface, in the section plane, over the section "
        "height (-0.5 touching from above, 0 half-immersed, 0.5 just submerged for a section "
        "centred in its height; a wet vertical member takes the last value).",
        min_length=2,
    )
    cd_y: list[NonNegative] = Field(
        description="Drag coefficient in local y at each submergence, referred to the whole "
        "section height [-]."
    )
    cd_z: list[NonNegative] = Field(
        description="Drag coefficient in local z at each submergence, referred to the whole "
        "section breadth [-]."
    )

    @model_validator(mode="after")
    def _table(self) -> SubmergenceDragSpec:
        s = self.submergence
        if any(b <= a for a, b in zip(s[:-1], s[1:], strict=True)):
            raise ValueError(f"submergence = {s}: expected strictly increasing values")
        for name in ("cd_y", "cd_z"):
            if len(getattr(self, name)) != len(s):
                raise ValueError(f"{name} has {len(getattr(self, name))} values: expected one "
                                 f"per submergence ({len(s)})")
        return self


class Hydrodynamics(Strict):
    """Hydrodynamic properties of a section type (floating-element strip theory: Aarsnes et al.
    1988, Ormberg 1991)."""

    shape: ShapeSpec = Field(description="The cross section's shape.")
    approach: Literal["full", "simplified"] = Field(
        "full",
        description="`full`: immersion-dependent added mass and potential damping from a Frank "
        "close-fit table (Frank 1967); `simplified`: constant Cm times the immersed area, no "
        "potential damping.",
    )
    cm_y: NonNegative = Field(
        1.0, description="Added-mass coefficient in local y, simplified approach [-]."
    )
    cm_z: NonNegative = Field(
        1.0, description="Added-mass coefficient in local z, simplified approach [-]."
    )
    cd_y: NonNegative = Field(1.0, description="Cross-flow drag coefficient in local y [-].")
    cd_z: NonNegative = Field(1.0, description="Cross-flow drag coefficient in local z [-].")
    cd_x: NonNegative = Field(
        0.0, description="Axial skin-friction coefficient on the wetted perimeter [-]."
    )
    drag_submergence: SubmergenceDragSpec | None = Field(
        None,
        description="Cross-flow drag coefficients versus submergence, as measured for sections "
        "in the free-surface zone (Øritsland 1986); linear between the given submergences, "
        "constant beyond. They replace `cd_y`, `cd_z` and the scaling of the drag by the "
        "submerged fraction A_S/A (the constant coefficients' model is the table C_D A_S/A "
        "(s)). Default: constant coefficients.",
    )
    frank: FrankSettings = Field(
        default_factory=lambda: FrankSettings.model_validate({}),
        description="Frank table settings (full approach).",
    )
    moments: Literal["pressure", "buoyancy_centre"] = Field(
        "pressure",
        description="Moment about the member axis. `pressure`: each term's own moment about "
        "the section centre (the incident pressure on the wetted outline, A42 u' + B42 u for "
        "diffraction; none on a circle); `buoyancy_centre`: every transverse force through "
        "the buoyancy centre, r_B x f, as in the RIFLEX theory manual's floating element "
        "(docs/loads.md compares them).",
    )
    excitation: Literal["long_wave", "haskind"] = Field(
        "long_wave",
        description="The wave excitation. `long_wave`: the long-wave approximation of the "
        "floating element's theory (Froude-Krylov to the instantaneous surface, (rho A_S + "
        "A) u' + B u). `haskind`: to first order in the wave, the exact 2D exciting force "
        "(Haskind relation) added as its difference from the long-wave one, per wave "
        "component at each sub-element's immersion; for waves in the section planes (within "
        "10 deg: beam seas on the line), deep water.",
    )
    water_entry: Literal["off", "von_karman", "momentum"] = Field(
        "off",
        description="The water-entry (slamming) force of momentum theory, -(dA/dZ) dZ/dt w "
        "while the section goes in, pierces the surface and its added mass grows (von Karman "
        "1929). `von_karman`: the added mass of a flat "
        "plate of the water line, pi rho b_w^2 / 8 (a circle gets 1/2 rho pi D v^2 at the "
        "first contact, C_s = pi); `momentum`: the infinite-frequency added mass of the "
        "wetted section (C_s -> pi at the first contact, less as the section goes in). "
        "`off`: left out, as in the floating element's theory (Ormberg 1991).",
    )

    @model_validator(mode="after")
    def _one_drag_model(self) -> Hydrodynamics:
        given = sorted({"cd_y", "cd_z"} & self.model_fields_set)
        if self.drag_submergence is not None and given:
            raise ValueError(f"{' and '.join(given)} given with drag_submergence: expected "
                             "either drag_submergence or cd_y/cd_z (the table holds the "
                             "cross-flow coefficients)")
        return self


class SectionType(Strict):
    """A section type: structural and (optionally) hydrodynamic properties."""

    structure: StructureSpec = Field(description="Structural properties.")
    hydrodynamics: Hydrodynamics | None = Field(
        None, description="Hydrodynamic properties; omit for a line without fluid loads."
    )
