"""The model file's schema (pydantic v2): every key, its type, default, unit and meaning.

Each class is one mapping of the YAML file; unknown keys are errors (``extra="forbid"``).
The ``description`` of every field is the text of the generated reference
(``docs/model-reference.md``, ``python -m floatline.model.docs``), so the documentation cannot
drift from what the loader accepts. Units are SI; angles carry a ``_deg`` suffix and are in
degrees. Cross-references between parts of the file (section names, node references) are
checked after this schema, in :mod:`floatline.model.checks`.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    PlainValidator,
    field_validator,
    model_validator,
)

from floatline.constants import DEFAULTS

#: A node reference: ``LINE.start``, ``LINE.end`` or ``LINE[i]`` (0-based node index, negative
#: from the end).
NODE_REF = re.compile(
    r"^(?P<line>[A-Za-z_][A-Za-z0-9_\-]*)(\.(?P<end>start|end)|\[(?P<idx>-?\d+)\])$"
)
#: DOF names, in node order.
DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")


def _check_node_ref(value: str) -> str:
    if not NODE_REF.match(value):
        raise ValueError("expected a node reference like 'hose.start', 'hose.end' or 'hose[12]'")
    return value


def _point_or_ref(value: Any) -> list[float] | str:
    """A point [x, y, z] [m] or a node reference."""
    if isinstance(value, str):
        return _check_node_ref(value)
    if isinstance(value, list | tuple) and len(value) == 3:
        out = []
        for v in value:
            if isinstance(v, bool) or not isinstance(v, int | float | str):
                break
            try:
                f = float(v)
            except ValueError:
                break
            if not math.isfinite(f):
                break
            out.append(f)
        else:
            return out
    raise ValueError(
        "expected a point [x, y, z] of three finite numbers [m] or a node reference like 'ring[3]'"
    )


NodeRef = Annotated[
    str,
    AfterValidator(_check_node_ref),
    Field(
        description="Node reference: `LINE.start`, `LINE.end` or `LINE[i]` (0-based node index "
        "along the line, negative counts from the end).",
        json_schema_extra={"pattern": NODE_REF.pattern},
    ),
]


def _not_bool(value: Any) -> Any:
    """Refuse true/false where a number is expected (YAML reads yes/no/on/off as those)."""
    if isinstance(value, bool):
        raise ValueError(
            f"expected a number, not {str(value).lower()} (YAML reads true/false, yes/no and "
            "on/off as true/false)"
        )
    return value


#: A number (YAML true/false/yes/no are refused, not read as 1 and 0).
Number = Annotated[float, BeforeValidator(_not_bool)]
#: A whole number (YAML true/false/yes/no are refused).
Integer = Annotated[int, BeforeValidator(_not_bool)]
Finite = Annotated[Number, Field(allow_inf_nan=False)]
Positive = Annotated[Number, Field(gt=0.0, allow_inf_nan=False)]
NonNegative = Annotated[Number, Field(ge=0.0, allow_inf_nan=False)]
Vector3 = Annotated[list[Finite], Field(min_length=3, max_length=3)]


class Strict(BaseModel):
    """Base of every mapping: unknown keys are errors, values are validated on assignment."""

    model_config = ConfigDict(extra="forbid", validate_default=True)


# ----------------------------------------------------------------------------- environment
class Seabed(Strict):
    """Flat seabed at Z = -depth: penalty contact normal to it, Coulomb friction along it."""

    normal_stiffness: Positive = Field(
        1.0e5,
        description="Contact stiffness per unit length of line k_n [N/m/m]: a line pressed "
        "1 m into the seabed feels k_n newton per metre of line.",
    )
    friction: NonNegative = Field(
        0.0, description="Coulomb friction coefficient mu [-] (dynamic analysis only)."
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


# ----------------------------------------------------------------------------- sections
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
        "the irregular sea, or the regular wave's frequency; in still water the heave "
        "frequency sqrt(2 g / breadth) of a half-immersed section.",
    )
    n_segments: Annotated[Integer, Field(ge=8, le=400)] = Field(
        40, description="Segments on the wetted contour [-]."
    )
    n_immersions: Annotated[Integer, Field(ge=8, le=401)] = Field(
        41, description="Immersion levels in the table, from just touching to just submerged [-]."
    )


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


class SectionType(Strict):
    """A section type: structural and (optionally) hydrodynamic properties."""

    structure: StructureSpec = Field(description="Structural properties.")
    hydrodynamics: Hydrodynamics | None = Field(
        None, description="Hydrodynamic properties; omit for a line without fluid loads."
    )


# ----------------------------------------------------------------------------- lines
PointOrRef = Annotated[Any, PlainValidator(_point_or_ref)]


class StraightGeometry(Strict):
    """A straight line from `start` to `end`."""

    type: Literal["straight"]
    start: PointOrRef = Field(description="Start point [x, y, z] [m] or a node reference.")
    end: PointOrRef = Field(description="End point [x, y, z] [m] or a node reference.")


class NodesGeometry(Strict):
    """A polyline through given node coordinates (one element per segment)."""

    type: Literal["nodes"]
    points: list[Vector3] = Field(
        min_length=2, description="Node coordinates [[x, y, z], ...] [m]."
    )


class RingGeometry(Strict):
    """A closed circular ring in a horizontal plane."""

    type: Literal["ring"]
    centre: Vector3 = Field([0.0, 0.0, 0.0], description="Centre [x, y, z] [m].")
    radius: Positive = Field(description="Radius of the ring's axis [m].")
    start_angle_deg: Finite = Field(0.0, description="Angle of node 0 from +X toward +Y [deg].")


class CatenaryGeometry(Strict):
    """A catenary guess between two points (the static analysis finds the real shape)."""

    type: Literal["catenary"]
    start: PointOrRef = Field(description="Start point [x, y, z] [m] or a node reference.")
    end: PointOrRef = Field(description="End point [x, y, z] [m] or a node reference.")
    length: Positive = Field(
        description="Unstretched length [m] (at least the distance between the ends); the part "
        "that would hang below the seabed is laid on it."
    )


GeometrySpec = Annotated[
    StraightGeometry | NodesGeometry | RingGeometry | CatenaryGeometry,
    Field(discriminator="type"),
]


class Line(Strict):
    """A line of elements with one section type."""

    name: Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*$")] = Field(
        description="Name used in node references (`NAME.start`, `NAME[3]`)."
    )
    section: str = Field(description="Name of a section type in `section_types`.")
    geometry: GeometrySpec = Field(description="Initial geometry of the line.")
    element_type: Literal["beam", "bar"] = Field(
        "beam", description="`beam` (bending, torsion) or `bar` (axial only, e.g. mooring)."
    )
    elements: Annotated[Integer, Field(ge=1, le=100000)] | None = Field(
        None,
        description="Number of elements (or give `element_length`; default 20; a "
        "`nodes` geometry has one element per segment).",
    )
    element_length: Positive | None = Field(
        None, description="Target element length [m] (instead of `elements`)."
    )
    sub_elements: Annotated[Integer, Field(ge=1, le=100)] = Field(
        4, description="Sub-elements per element for the hydrodynamic loads [-]."
    )
    roll_deg: Finite = Field(
        0.0, description="Roll of the section about the axis, every element of the line [deg]."
    )
    no_compression: bool = Field(
        False, description="Bars only: no axial force when slack (chains, ropes)."
    )

    @model_validator(mode="after")
    def _mesh(self) -> Line:
        if self.elements is not None and self.element_length is not None:
            raise ValueError("give either 'elements' or 'element_length', not both")
        if self.geometry.type == "nodes" and (
            self.elements is not None or self.element_length is not None
        ):
            raise ValueError(
                "a 'nodes' geometry has one element per segment: remove 'elements' and "
                "'element_length'"
            )
        if self.geometry.type == "ring" and self.elements is not None and self.elements < 3:
            raise ValueError(f"elements = {self.elements}: a ring needs at least 3 elements")
        return self


class MooringLine(Strict):
    """A mooring line from a fairlead node to a fixed anchor (bar elements, catenary guess)."""

    name: Annotated[str, Field(pattern=r"^[A-Za-z_][A-Za-z0-9_\-]*$")] = Field(
        description="Name (also usable in node references)."
    )
    fairlead: NodeRef = Field(description="Node the line is attached to.")
    anchor: Vector3 = Field(description="Anchor position [x, y, z] [m] (held fixed).")
    length: Positive = Field(description="Unstretched length [m].")
    section: str = Field(description="Section type (structure with `ea`, mass, hydrodynamics).")
    elements: Annotated[Integer, Field(ge=1, le=10000)] = Field(
        10, description="Number of bar elements."
    )
    sub_elements: Annotated[Integer, Field(ge=1, le=100)] = Field(
        1, description="Sub-elements per element for the hydrodynamic loads."
    )
    no_compression: bool = Field(True, description="No axial force when slack.")


# ----------------------------------------------------------------------------- boundary
DofList = list[Literal["ux", "uy", "uz", "rx", "ry", "rz"]]
DofSelection = Literal["all", "translations", "rotations"] | DofList


class Support(Strict):
    """Fixed degrees of freedom of a node (held at their initial value)."""

    node: NodeRef = Field(description="The supported node.")
    dofs: DofSelection = Field(
        "all", description="`all`, `translations`, `rotations` or a list of ux, uy, uz, rx, ry, rz."
    )


class Spring(Strict):
    """Linear springs from a node to ground, per DOF."""

    node: NodeRef = Field(description="The node.")
    ux: NonNegative = Field(0.0, description="Stiffness along X [N/m].")
    uy: NonNegative = Field(0.0, description="Stiffness along Y [N/m].")
    uz: NonNegative = Field(0.0, description="Stiffness along Z [N/m].")
    rx: NonNegative = Field(0.0, description="Rotational stiffness about X [N m/rad].")
    ry: NonNegative = Field(0.0, description="Rotational stiffness about Y [N m/rad].")
    rz: NonNegative = Field(0.0, description="Rotational stiffness about Z [N m/rad].")


class Attachment(Strict):
    """A point mass and/or constant point force on a node (a buoy, a clump weight, a valve)."""

    node: NodeRef = Field(description="The node.")
    mass: NonNegative = Field(0.0, description="Point mass [kg] (its weight is included).")
    force: Vector3 = Field(
        [0.0, 0.0, 0.0],
        description="Constant force [Fx, Fy, Fz] [N], e.g. a buoy's buoyancy [0, 0, rho g V].",
    )


class Connection(Strict):
    """Two nodes joined into one (they must be at the same place)."""

    nodes: list[NodeRef] = Field(min_length=2, max_length=2, description="The two nodes.")


class HarmonicDof(Strict):
    """Harmonic motion of one DOF: amplitude cos(2 pi t / period + phase)."""

    amplitude: Finite = Field(description="Amplitude [m] (translations) or [deg] (rotations).")
    period: Positive = Field(description="Period [s].")
    phase_deg: Finite = Field(0.0, description="Phase [deg].")


class HarmonicMotionSpec(Strict):
    """Harmonic forced motion, per DOF (unlisted DOF of `dofs` stay at their initial value)."""

    type: Literal["harmonic"]
    ux: HarmonicDof | None = Field(None, description="Motion along/about global X: surge (X) [m].")
    uy: HarmonicDof | None = Field(None, description="Motion along/about global Y: sway (Y) [m].")
    uz: HarmonicDof | None = Field(None, description="Motion along/about global Z: heave (Z) [m].")
    rx: HarmonicDof | None = Field(
        None, description="Motion along/about global X: roll about X [deg]."
    )
    ry: HarmonicDof | None = Field(
        None, description="Motion along/about global Y: pitch about Y [deg]."
    )
    rz: HarmonicDof | None = Field(
        None, description="Motion along/about global Z: yaw about Z [deg]."
    )


class TableMotionSpec(Strict):
    """Forced motion from a time table (cubic-spline interpolation)."""

    type: Literal["table"]
    time: list[Finite] | None = Field(None, description="Times [s], increasing (inline table).")
    values: list[Annotated[list[Finite], Field(min_length=6, max_length=6)]] | None = Field(
        None, description="Per time [ux, uy, uz, rx, ry, rz] [m, deg] (inline table)."
    )
    csv: str | None = Field(
        None,
        description="CSV file (path relative to the model file) with columns time, ux, "
        "uy, uz, rx, ry, rz [s, m, deg] and a header row.",
    )

    @model_validator(mode="after")
    def _one_of(self) -> TableMotionSpec:
        inline = self.time is not None or self.values is not None
        if inline == (self.csv is not None):
            raise ValueError("expected either 'time' and 'values' (inline) or 'csv'")
        if inline:
            if self.time is None or self.values is None:
                raise ValueError("an inline table needs both 'time' and 'values'")
            if len(self.time) != len(self.values) or len(self.time) < 2:
                raise ValueError(
                    f"time has {len(self.time)} entries and values {len(self.values)}: expected "
                    "the same number, at least 2"
                )
            if any(b <= a for a, b in zip(self.time, self.time[1:], strict=False)):
                raise ValueError("time: expected strictly increasing times")
        return self


MotionSpec = Annotated[HarmonicMotionSpec | TableMotionSpec, Field(discriminator="type")]


class ForcedMotion(Strict):
    """Prescribed motion of a node (e.g. the vessel end of a hose), from its initial position."""

    node: NodeRef = Field(description="The node that follows the motion.")
    dofs: DofSelection = Field(
        "all",
        description="DOF that are prescribed (the others are free). Rotations are "
        "prescribed all three or none.",
    )
    motion: MotionSpec = Field(description="The motion.")
    ramp: bool = Field(
        True, description="Ramp the motion in over the dynamic analysis' ramp duration."
    )


# ----------------------------------------------------------------------------- analysis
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
        True, description="Reuse the last step's factorised tangent for the first iteration "
        "of each step."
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


OUTPUT_VARIABLES = (
    "position",
    "displacement",
    "velocity",
    "effective_tension",
    "curvature",
    "bending_moment",
    "torsion",
    "z_rel",
    "immersed_area",
    "hydro_force",
    "wave_elevation",
    "rotation",
    "shear_force",
    "reaction",
    "seabed_contact",
)
OutputVariable = Literal[
    "position",
    "displacement",
    "velocity",
    "effective_tension",
    "curvature",
    "bending_moment",
    "torsion",
    "z_rel",
    "immersed_area",
    "hydro_force",
    "wave_elevation",
    "rotation",
    "shear_force",
    "reaction",
    "seabed_contact",
]


class Output(Strict):
    """What is written to the results file."""

    variables: list[OutputVariable] = Field(
        default_factory=lambda: [  # type: ignore[arg-type]
            "position",
            "effective_tension",
            "curvature",
            "bending_moment",
            "z_rel",
            "hydro_force",
            "wave_elevation",
            "rotation",
            "reaction",
            "seabed_contact",
        ],
        description="Time-dependent variables: "
        + ", ".join(f"`{v}`" for v in OUTPUT_VARIABLES)
        + " (see docs/model.md for their dimensions and units).",
    )
    precision: Literal["f4", "f8"] = Field(
        "f8", description="Storage precision: `f8` (double) or `f4` (single, half the size)."
    )
    flush_interval: Positive = Field(
        1.0, description="Wall-clock seconds between flushes to disk (what a kill can lose) [s]."
    )


class ModelFile(Strict):
    """A floatline model file."""

    name: str = Field("model", description="Name of the model (stored in the results).")
    description: str = Field("", description="Free text.")
    environment: Environment = Field(description="Water, seabed, waves, current.")
    section_types: dict[str, SectionType] = Field(
        min_length=1, description="Section types by name."
    )
    lines: list[Line] = Field(min_length=1, description="The lines of the structure.")
    mooring_lines: list[MooringLine] = Field(
        default_factory=list, description="Mooring lines (bars from a fairlead to an anchor)."
    )
    connections: list[Connection] = Field(
        default_factory=list, description="Nodes of different lines joined into one."
    )
    supports: list[Support] = Field(default_factory=list, description="Fixed DOF.")
    springs: list[Spring] = Field(default_factory=list, description="Springs to ground.")
    attachments: list[Attachment] = Field(
        default_factory=list, description="Point masses and point forces."
    )
    forced_motions: list[ForcedMotion] = Field(
        default_factory=list, description="Prescribed node motions (vessel ends)."
    )
    analysis: Analysis = Field(
        default_factory=lambda: Analysis.model_validate({}), description="Analysis settings."
    )
    output: Output = Field(
        default_factory=lambda: Output.model_validate({}), description="Output selection."
    )


def deg(value: float) -> float:
    """Degrees to radians."""
    return math.radians(value)
