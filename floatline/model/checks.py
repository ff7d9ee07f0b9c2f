"""Checks of a model that the schema cannot make: physics, plausibility, size.

They run after the mesh is built (:func:`floatline.model.build.build_mesh`) and before any
long computation (Frank tables, static equilibrium). :func:`check_model` raises a
:class:`~floatline.model.errors.ModelFileError` for what cannot run, and returns warnings for
what can run but is probably not what was meant:

* **construction** -- every section shape, structural section, spectrum and sea is built
  once; what their constructors refuse becomes an error at its key;
* **impossible physics** -- a line without mass; a structure that sinks (weight above its
  full buoyancy) or is lifted out of the water by its point forces with nothing to hold it;
  a mooring anchor above the water;
* **waves** -- a wave beyond the breaking limit (error); steep waves, waves higher than
  0.78 times the depth, periods outside 1 ... 40 s (warnings);
* **time step** -- a dynamic time step coarse against the shortest excitation period (the
  regular wave period, the irregular sea's peak period, a harmonic forced motion's period) is
  warned about, with the bound measured in ``docs/timestep.md``;
* **size** -- the run's memory is estimated from the element, sub-element and wave-component
  counts and refused above :func:`memory_limit`; very many time steps and very large results
  files are warned about.

The limits are module constants, documented in ``docs/model.md``.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from floatline.model.errors import ModelFileError, Problem, format_path
from floatline.model.nodesets import NodeSets
from floatline.model.schema import (
    DOF_NAMES,
    CircleShape,
    GivenStructure,
    HarmonicMotionSpec,
    IrregularWaves,
    ModelFile,
    PipeStructure,
    RectangleShape,
    RegularWaves,
    SectionType,
)
from floatline.model.yamlio import Located

#: Breaking limit of a regular wave (Miche): H / lambda <= MICHE * tanh(k h); 1/7 deep.
MICHE = 0.142
#: A wave higher than this share of the breaking limit is warned about as steep.
STEEP_SHARE = 0.7
#: Depth-limited breaking: waves higher than this times the depth are warned about.
DEPTH_BREAKING = 0.78
#: Wave periods outside this range [s] are warned about (no sea has them).
SEA_PERIODS = (1.0, 40.0)
#: Current speeds above this [m/s] are warned about.
MAX_CURRENT = 5.0
#: Depths beyond this [m] are warned about (the deepest ocean is 11 km; use inf).
MAX_DEPTH = 12_000.0
#: More time steps than this are warned about.
MAX_TIME_STEPS = 10_000_000
#: A dynamic time step giving fewer steps than this per excitation period (regular wave
#: period, peak period, harmonic forced-motion period) is warned about [-]. Measured on the
#: hose, pontoon and fish-farm examples (docs/timestep.md): at 20 to 25 steps per period each had
#: extremes 6 to 17 % off the converged ones, halved steps, or a run in doubt.
MIN_STEPS_PER_PERIOD = 25.0
#: Steps per excitation period that the warning recommends [-]. Measured on the same
#: examples on both sides of it (docs/timestep.md): at T/40 and T/80 the heave standard
#: deviation within 0.6 % and 0.2 %, the tension and bending-moment maxima within 2.4 % and
#: 1.3 % of the converged ones.
RECOMMENDED_STEPS_PER_PERIOD = 50.0
#: Results files estimated larger than this [bytes] are warned about.
MAX_RESULTS_BYTES = 20e9

#: Memory model of a run [bytes]: interpreter and libraries, per element, per sub-element,
#: per (sub-element, wave component) pair. Measured on the shipped examples and on straight
#: pipes of 500 to 2000 elements (peak resident set size, static and dynamic).
MEMORY_BASE = 150e6
MEMORY_PER_ELEMENT = 40e3
MEMORY_PER_SUB_ELEMENT = 32e3
MEMORY_PER_SUB_COMPONENT = 16.0
#: Environment variable that sets the memory limit [GB].
MEMORY_LIMIT_ENV = "FLOATLINE_MEMORY_LIMIT_GB"


@dataclass
class Findings:
    """Errors and warnings found so far, each located in the file."""

    located: Located | None
    errors: list[Problem] = field(default_factory=list)
    warnings: list[Problem] = field(default_factory=list)

    def _problem(self, loc: Sequence[str | int], message: str, value: object,
                 has_value: bool) -> Problem:
        line = self.located.line_of(loc) if self.located is not None else None
        if has_value and value is None and self.located is not None:
            found, v = self.located.value_at(loc)
            value, has_value = (v, True) if found else (None, False)
        return Problem(format_path(loc), line, message, value, has_value)

    def error(self, loc: Sequence[str | int], message: str, value: object = None,
              has_value: bool = True) -> None:
        """Record an error at ``loc`` (its value is looked up in the file when not given)."""
        self.errors.append(self._problem(loc, message, value, has_value))

    def warn(self, loc: Sequence[str | int], message: str, value: object = None,
             has_value: bool = True) -> None:
        """Record a warning at ``loc``."""
        self.warnings.append(self._problem(loc, message, value, has_value))


def check_model(model: ModelFile, mesh: Any, located: Located | None = None,
                source: str = "<model>") -> list[Problem]:
    """Every check of this module; the warnings, in file order.

    Raises
    ------
    ModelFileError
        Listing every error found (the warnings are not in it).
    """
    f = Findings(located)
    _constructions(model, f)
    _environment(model, f)
    _waves(model, f)
    _time_step(model, f)
    _masses(model, mesh, f)
    _radiation(model, f)
    _anchors(model, f)
    _floating(model, mesh, f)
    _size(model, mesh, f)
    if f.errors:
        raise ModelFileError(source, f.errors)
    return f.warnings


# ----------------------------------------------------------------------------- construction
def _constructions(model: ModelFile, f: Findings) -> None:
    """Build each shape, section, spectrum and the sea once; their refusals become errors."""
    from floatline.model.build import _shape, beam_section, make_sea, make_spectrum, ramp_duration

    used = {ln.section for ln in model.lines} | {ml.section for ml in model.mooring_lines}
    for name, st in model.section_types.items():
        if name not in used:
            continue
        loc: list[str | int] = ["section_types", name]
        if st.hydrodynamics is not None:
            _attempt(f, [*loc, "hydrodynamics", "shape"], _shape, st.hydrodynamics.shape)
        _attempt(f, [*loc, "structure"], beam_section, st)
    w = model.environment.waves
    if isinstance(w, IrregularWaves):
        if not _attempt(f, ["environment", "waves", "spectrum"], make_spectrum, w.spectrum):
            return
    ramp = _attempt(f, ["environment", "waves"], ramp_duration, model, default=None)
    if ramp is not None:
        _attempt(f, ["environment"], make_sea, model, ramp)


_NUMPY_NOISE = re.compile(r"np\.float64\(([^()]*)\)")


def _attempt(f: Findings, loc: list[str | int], build: Any, *args: Any,
             default: Any = False) -> Any:
    """``build(*args)``, or ``default`` after recording its ValueError as an error at ``loc``."""
    try:
        out = build(*args)
    except (ValueError, ArithmeticError) as exc:
        f.error(loc, _NUMPY_NOISE.sub(r"\1", str(exc)) or type(exc).__name__, has_value=False)
        return default
    return True if out is None else out


# ----------------------------------------------------------------------------- environment
def _environment(model: ModelFile, f: Findings) -> None:
    env = model.environment
    if math.isfinite(env.depth) and env.depth > MAX_DEPTH:
        f.warn(["environment", "depth"], f"deeper than any ocean ({MAX_DEPTH:g} m): for deep "
               "water write `depth: inf`")
    if not 900.0 <= env.water_density <= 1300.0:
        f.warn(["environment", "water_density"], "expected a water density of about 1000 "
               "(fresh) to 1025 (sea) kg/m^3")
    if not 9.7 <= env.gravity <= 9.9:
        f.warn(["environment", "gravity"], "expected the Earth's gravity, about 9.81 m/s^2")
    cur = env.current
    if cur is None:
        return
    if cur.speed is not None and cur.speed > MAX_CURRENT:
        f.warn(["environment", "current", "speed"],
               f"faster than the strongest tidal currents ({MAX_CURRENT:g} m/s)")
    for k, lv in enumerate(cur.profile or []):
        if lv.speed > MAX_CURRENT:
            f.warn(["environment", "current", "profile", k, "speed"],
                   f"faster than the strongest tidal currents ({MAX_CURRENT:g} m/s)")
        if math.isfinite(env.depth) and lv.z < -env.depth:
            f.warn(["environment", "current", "profile", k, "z"],
                   f"below the seabed (Z = {-env.depth:g} m)")


def wave_number(omega: float, depth: float, gravity: float) -> float:
    """Wave number k [1/m] of the linear dispersion relation omega^2 = g k tanh(k h)."""
    k = omega * omega / gravity
    if not math.isfinite(depth) or k * depth > 20.0:
        return k
    k = max(k, omega / math.sqrt(gravity * depth))
    for _ in range(60):
        t = math.tanh(k * depth)
        fk = gravity * k * t - omega * omega
        dk = gravity * (t + k * depth * (1.0 - t * t))
        step = fk / dk
        k -= step
        if abs(step) <= 1e-12 * k:
            break
    return k


def breaking_height(period: float, depth: float, gravity: float) -> tuple[float, float]:
    """(highest regular wave H_max [m], its wave length lambda [m]) of a period (Miche)."""
    k = wave_number(2.0 * math.pi / period, depth, gravity)
    lam = 2.0 * math.pi / k
    kh = k * depth if math.isfinite(depth) else math.inf
    return MICHE * lam * math.tanh(kh), lam


def _waves(model: ModelFile, f: Findings) -> None:
    env = model.environment
    w = env.waves
    loc: list[str | int] = ["environment", "waves"]
    ramp_given = model.analysis.dynamic is not None and \
        model.analysis.dynamic.ramp_duration is not None
    if isinstance(w, RegularWaves):
        _period(f, [*loc, "period"], w.period, ramp_given)
        _height(f, [*loc, "height"], "H", w.height, w.period, env.depth, env.gravity, True)
    elif isinstance(w, IrregularWaves):
        s = w.spectrum
        sloc = [*loc, "spectrum"]
        sea = significant_height_and_peak_period(w)
        if sea is None:
            return
        hs, tp = sea
        _period(f, [*sloc, "omega" if s.type == "tabulated" else "tp"], tp, ramp_given,
                what="peak period T_p")
        _height(f, [*sloc, "hs" if s.type != "tabulated" else "density"], "H_s", hs, tp,
                env.depth, env.gravity, False)


def significant_height_and_peak_period(waves: IrregularWaves) -> tuple[float, float] | None:
    """(H_s [m], T_p [s]) of an irregular sea's spectrum: as given, or of a tabulated one
    (4 sqrt(m0), the period of its largest density); None for a table without energy."""
    s = waves.spectrum
    if s.type != "tabulated":
        return s.hs, s.tp
    om = np.asarray(s.omega, dtype=float)
    dens = np.asarray(s.density, dtype=float)
    m0 = float(np.sum(0.5 * (dens[1:] + dens[:-1]) * np.diff(om)))
    wp = float(om[int(np.argmax(dens))])
    if m0 <= 0.0 or wp <= 0.0:
        return None
    return 4.0 * math.sqrt(m0), 2.0 * math.pi / wp


def _period(f: Findings, loc: list[str | int], period: float, ramp_given: bool,
            what: str = "period") -> None:
    lo, hi = SEA_PERIODS
    if lo <= period <= hi:
        return
    ramp = "" if ramp_given else (f"; the default start-up ramp is two periods, "
                                  f"{2.0 * period:.3g} s")
    f.warn(loc, f"{what} {period:.4g} s: expected a sea-wave period of {lo:g} ... {hi:g} s"
           f"{ramp}", period)


def _height(f: Findings, loc: list[str | int], name: str, height: float, period: float,
            depth: float, gravity: float, regular: bool) -> None:
    if height <= 0.0:
        return
    h_max, lam = breaking_height(period, depth, gravity)
    steep = height / lam
    if height > h_max:
        f.error(loc, f"{name} = {height:g} m at T = {period:g} s is steeper than the breaking "
                f"limit: {name}/lambda = {steep:.3g} (wave length {lam:.4g} m), expected at "
                f"most {MICHE} tanh(k h) = {h_max / lam:.3g}, i.e. {name} <= {h_max:.3g} m "
                "(such waves break; 1/7 in deep water)")
        return
    if math.isfinite(depth) and height > DEPTH_BREAKING * depth:
        f.warn(loc, f"{name} = {height:g} m is more than {DEPTH_BREAKING} x depth = "
               f"{DEPTH_BREAKING * depth:.3g} m: waves this high break in this depth")
    if regular and height > STEEP_SHARE * h_max:
        f.warn(loc, f"steep wave: H/lambda = {steep:.3g} is {height / h_max:.0%} of the "
               f"breaking limit {h_max / lam:.3g}; linear (Airy) kinematics are inaccurate "
               "this close to breaking")
    if not regular:
        # DNV-RP-C205: steepness 2 pi H_s / (g T_p^2) of at most 1/15 (T_p <= 8 s) ...
        # 1/25 (T_p >= 15 s), linear in between
        s_p = 2.0 * math.pi * height / (gravity * period * period)
        limit = float(np.interp(period, [8.0, 15.0], [1.0 / 15.0, 1.0 / 25.0]))
        if s_p > limit:
            f.warn(loc, f"steep sea: 2 pi H_s / (g T_p^2) = {s_p:.3g} above the limit "
                   f"{limit:.3g} of DNV-RP-C205 for T_p = {period:g} s")


# ----------------------------------------------------------------------------- time step
def excitation_periods(model: ModelFile) -> list[tuple[list[str | int], str, float]]:
    """(key path, name, period [s]) of every period that drives the model: the regular wave
    period or the irregular sea's peak period, and each harmonic forced-motion period (of a
    non-zero amplitude). Empty in still water without harmonic forced motion."""
    out: list[tuple[list[str | int], str, float]] = []
    w = model.environment.waves
    loc: list[str | int] = ["environment", "waves"]
    if isinstance(w, RegularWaves) and w.height > 0.0:
        out.append(([*loc, "period"], "wave period T", w.period))
    elif isinstance(w, IrregularWaves):
        sea = significant_height_and_peak_period(w)
        if sea is not None:
            key = "omega" if w.spectrum.type == "tabulated" else "tp"
            out.append(([*loc, "spectrum", key], "peak period T_p", sea[1]))
    for i, fm in enumerate(model.forced_motions):
        if not isinstance(fm.motion, HarmonicMotionSpec):
            continue
        for dof in DOF_NAMES:
            h = getattr(fm.motion, dof)
            if h is not None and h.amplitude != 0.0:
                out.append((["forced_motions", i, "motion", dof, "period"],
                            f"forced-motion period ({dof})", h.period))
    return [p for p in out if math.isfinite(p[2]) and p[2] > 0.0]


def _time_step(model: ModelFile, f: Findings) -> None:
    """A time step coarse against the shortest excitation period (docs/timestep.md)."""
    dyn = model.analysis.dynamic
    periods = excitation_periods(model)
    if dyn is None or not periods:
        return
    key, what, period = min(periods, key=lambda p: p[2])
    dt = dyn.time_step
    steps = period / dt
    if steps >= MIN_STEPS_PER_PERIOD:
        return
    f.warn(["analysis", "dynamic", "time_step"],
           f"coarse against the {what} = {period:.4g} s (`{format_path(key)}`): "
           f"{steps:.3g} time steps per period, expected at least {MIN_STEPS_PER_PERIOD:g}, "
           f"i.e. time_step <= {period / MIN_STEPS_PER_PERIOD:.3g} s; "
           f"{RECOMMENDED_STEPS_PER_PERIOD:g} steps per period "
           f"(time_step <= {period / RECOMMENDED_STEPS_PER_PERIOD:.3g} s) resolve the "
           "response at that period. Coarser steps damp and lengthen the periods, miss "
           "extremes and make the iterations fail (halved steps); see docs/timestep.md, and "
           "check by halving the time step", dt)


# ----------------------------------------------------------------------------- physics
def mass_per_length(st: SectionType) -> float:
    """Mass per length [kg/m] of a section type's structure (wall, contents, extra)."""
    s = st.structure
    if isinstance(s, GivenStructure):
        return s.mass_per_length
    assert isinstance(s, PipeStructure)
    d_in = s.outer_diameter - 2.0 * s.wall_thickness
    wall = 0.25 * math.pi * (s.outer_diameter**2 - d_in**2)
    return s.density * wall + s.content_density * 0.25 * math.pi * d_in**2 \
        + s.extra_mass_per_length


def displaced_area(st: SectionType) -> float:
    """Area [m^2] of the hydrodynamic shape (0 without hydrodynamics): full buoyancy / rho g."""
    h = st.hydrodynamics
    if h is None:
        return 0.0
    shape = h.shape
    if isinstance(shape, CircleShape):
        return 0.25 * math.pi * shape.diameter**2
    if isinstance(shape, RectangleShape):
        return shape.breadth * shape.height
    pts = np.asarray(shape.half_offsets, dtype=float)
    y = np.concatenate([pts[:, 0], [0.0, 0.0]])
    z = np.concatenate([pts[:, 1], [pts[-1, 1], pts[0, 1]]])
    half = 0.5 * abs(float(np.dot(y, np.roll(z, -1)) - np.dot(z, np.roll(y, -1))))
    return 2.0 * half


def _line_specs(model: ModelFile) -> list[tuple[list[str | int], str]]:
    """(key path, section name) of every line and mooring line, in mesh order."""
    out: list[tuple[list[str | int], str]] = [(["lines", i], ln.section)
                                              for i, ln in enumerate(model.lines)]
    out += [(["mooring_lines", i], ml.section) for i, ml in enumerate(model.mooring_lines)]
    return out


def _masses(model: ModelFile, mesh: Any, f: Findings) -> None:
    """A line needs mass; a beam with fluid loads needs roll inertia."""
    done: set[str] = set()
    for ln in mesh.lines:
        st = model.section_types[ln.section]
        if ln.section in done:
            continue
        done.add(ln.section)
        loc: list[str | int] = ["section_types", ln.section, "structure"]
        if mass_per_length(st) <= 0.0:
            key = "mass_per_length" if isinstance(st.structure, GivenStructure) else "density"
            f.error([*loc, key], f"line {ln.name!r} has no mass (mass per length 0): expected "
                    "a positive mass per length (a massless line has no dynamics, and no "
                    "weight to hold it in the water)")
        s = st.structure
        if ln.kind == "beam" and st.hydrodynamics is not None and \
                isinstance(s, GivenStructure) and s.roll_inertia == 0.0:
            f.error([*loc, "roll_inertia"], f"line {ln.name!r} has fluid loads and no roll "
                    "inertia: expected roll_inertia > 0 (or leave it out for that of a solid "
                    "section), the fluid's moments act on the roll DOF")


def _radiation(model: ModelFile, f: Findings) -> None:
    """Frank-table settings that the section's approach would not use."""
    for name, st in model.section_types.items():
        h = st.hydrodynamics
        if h is None:
            continue
        loc: list[str | int] = ["section_types", name, "hydrodynamics", "frank"]
        if h.approach == "simplified" and h.frank.radiation == "memory":
            f.error([*loc, "radiation"], "radiation with memory needs `approach: full` (the "
                    "simplified approach has no Frank tables, only C_m); expected "
                    "`approach: full`, or no `frank.radiation`")
        elif h.frank.radiation == "memory" and h.frank.omega is not None:
            f.warn([*loc, "omega"], "not used: with `radiation: memory` the section has the "
                   "added mass and damping of every frequency, no table frequency")


def _anchors(model: ModelFile, f: Findings) -> None:
    for i, ml in enumerate(model.mooring_lines):
        if ml.anchor[2] > 0.0:
            f.error(["mooring_lines", i, "anchor"], f"anchor {ml.anchor[2]:g} m above the "
                    "water (Z > 0): expected an anchor at or below Z = 0, on the seabed")


@dataclass
class _Group:
    """A connected part of the structure: what weighs on it and what holds it."""

    lines: list[int] = field(default_factory=list)
    weight: float = 0.0        # lines and point masses [N]
    buoyancy: float = 0.0      # fully submerged [N]
    up_force: float = 0.0      # upward point forces [N]
    down_force: float = 0.0    # downward point forces [N]
    held: bool = False         # a support, spring or forced motion in Z, or an anchor
    held_xy: set[str] = field(default_factory=set)  # of ux, uy: held somewhere


def _groups(model: ModelFile, mesh: Any) -> tuple[list[_Group], dict[int, int]]:
    """The connected parts of the mesh and, per node, the index of its part."""
    n = mesh.n_node
    sets = NodeSets(n)
    # rigid links join a body's node to the line ends attached to it
    for ln in [*mesh.lines, *getattr(mesh, "links", [])]:
        for node in ln.nodes[1:]:
            sets.union(int(ln.nodes[0]), int(node))
    index: dict[int, int] = {}
    groups: list[_Group] = []
    node_group: dict[int, int] = {}
    for k in range(n):
        r = sets.find(k)
        if r not in index:
            index[r] = len(groups)
            groups.append(_Group())
        node_group[k] = index[r]
    return groups, node_group


def _floating(model: ModelFile, mesh: Any, f: Findings) -> None:
    """Does each connected part float, rest on the seabed or hang from what holds it?"""
    from floatline.model.build import _dof_list

    if mesh.n_node == 0:
        return
    env = model.environment
    g, rho = env.gravity, env.water_density
    groups, node_group = _groups(model, mesh)
    specs = _line_specs(model)
    per_length: list[tuple[float, float]] = []
    for li, ln in enumerate(mesh.lines):
        st = model.section_types[ln.section]
        ends = mesh.positions[ln.elements]
        length = float(np.sum(ln.unstretched)) if ln.unstretched is not None else \
            float(np.sum(np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)))
        w, b = mass_per_length(st) * g, rho * g * displaced_area(st)
        per_length.append((w, b))
        grp = groups[node_group[int(ln.nodes[0])]]
        grp.lines.append(li)
        grp.weight += w * length
        grp.buoyancy += b * length
    assert mesh.masses is not None and mesh.forces is not None
    for k in range(mesh.n_node):
        grp = groups[node_group[k]]
        grp.weight += float(mesh.masses[k]) * g
        fz = float(mesh.forces[k, 2])
        grp.up_force += max(fz, 0.0)
        grp.down_force += max(-fz, 0.0)
    for bm in getattr(mesh, "bodies", []):  # a body: its weight and what it can float
        grp = groups[node_group[bm.node]]
        spec = model.bodies[bm.index]
        grp.weight += spec.mass * g
        grp.buoyancy += _body_buoyancy(spec, rho, g)
    for node, dofs in mesh.fixed:
        _hold(groups[node_group[node]], _dof_list(dofs))
    for node, k in mesh.springs:
        _hold(groups[node_group[node]], [d for d, kd in zip(("ux", "uy", "uz"), k[:3],
                                                             strict=True) if kd > 0.0])
    for node, _m, dofs, _r in mesh.motions:
        _hold(groups[node_group[node]], dofs)
    seabed = env.seabed is not None and math.isfinite(env.depth)
    for grp in groups:
        if not grp.lines:
            continue
        _sinks(model, mesh, f, grp, specs, per_length, seabed)
        _lifted(model, mesh, f, grp)
        _drifts(mesh, f, grp, specs)


def _hold(grp: _Group, dofs: Sequence[str]) -> None:
    grp.held = grp.held or "uz" in dofs
    grp.held_xy.update(d for d in dofs if d in ("ux", "uy"))


def _drifts(mesh: Any, f: Findings, grp: _Group,
            specs: list[tuple[list[str | int], str]]) -> None:
    """A part held nowhere along X or Y has no static equilibrium (a free drift): a warning,
    since a mesh may be checked before its supports are added."""
    free = [d for d in ("ux", "uy") if d not in grp.held_xy]
    if not free:
        return
    loc = specs[grp.lines[0]][0]
    f.warn(loc, f"the structure of line(s) {_names(mesh, grp)} is held nowhere along "
            f"{' and '.join('XY'[('ux', 'uy').index(d)] for d in free)}: expected a support, "
            "spring, forced motion or mooring line that holds it horizontally (nothing but "
           "its drag would stop it drifting, and the static equilibrium is undetermined)",
           has_value=False)


def _names(mesh: Any, grp: _Group) -> str:
    names = [repr(mesh.lines[li].name) for li in grp.lines]
    return ", ".join(names[:4]) + (", ..." if len(names) > 4 else "")


def _body_buoyancy(spec: Any, rho: float, g: float) -> float:
    """The largest buoyancy of a body [N]: a cylinder wholly immersed, a linear model's
    buoyancy at rest (its stiffness may add more, which is not counted), none without
    hydrostatics."""
    hs = spec.hydrostatics
    if hs is None:
        return 0.0
    if getattr(hs, "type", "") == "cylinder":
        return rho * g * math.pi * hs.diameter**2 / 4.0 * hs.height
    return float(hs.buoyancy)


def _sinks(model: ModelFile, mesh: Any, f: Findings, grp: _Group,
           specs: list[tuple[list[str | int], str]], per_length: list[tuple[float, float]],
           seabed: bool) -> None:
    down = grp.weight + grp.down_force
    up = grp.buoyancy + grp.up_force
    if grp.held or seabed or down <= up:
        return
    why = ("and nothing holds it up: no support, spring or forced motion in Z, no mooring "
           "line, and no seabed (depth inf or seabed: null)")
    heavy = [li for li in grp.lines if per_length[li][0] > per_length[li][1]]
    if heavy:
        li = max(heavy, key=lambda k: per_length[k][0] - per_length[k][1])
        w, b = per_length[li]
        loc, section = specs[li]
        f.error([*loc, "section"], f"line {mesh.lines[li].name!r} sinks: weight w = {w:.4g} "
                f"N/m > buoyancy rho g A = {b:.4g} N/m of section type {section!r}, {why}")
        return
    k = _heaviest_attachment(model)
    loc = ["attachments", k] if k is not None else ["lines"]
    f.error(loc, f"the structure of line(s) {_names(mesh, grp)} sinks: weight and downward "
            f"forces {down:.4g} N > full buoyancy and upward forces {up:.4g} N, {why}",
            has_value=False)


def _heaviest_attachment(model: ModelFile) -> int | None:
    if not model.attachments:
        return None
    scores = [a.mass * model.environment.gravity - a.force[2] for a in model.attachments]
    return int(np.argmax(scores))


def _lifted(model: ModelFile, mesh: Any, f: Findings, grp: _Group) -> None:
    """Upward point forces larger than all the weight lift the structure out of the water."""
    if grp.up_force <= grp.weight + grp.down_force:
        return
    k = int(np.argmax([a.force[2] for a in model.attachments])) if model.attachments else None
    loc: list[str | int] = ["attachments", k, "force"] if k is not None else ["attachments"]
    what = (f"upward point forces {grp.up_force:.4g} N exceed the weight {grp.weight:.4g} N "
            f"of line(s) {_names(mesh, grp)} and everything on them")
    if grp.held:
        f.warn(loc, f"{what}: only the supports, springs or forced motions hold it down "
               "(expect it lifted out of the water, with large deformation)")
    else:
        f.error(loc, f"{what}, and nothing holds it down: it would fly out of the water "
                "(expected upward forces that the weight can carry, or a support)")


# ----------------------------------------------------------------------------- size
def memory_limit() -> tuple[float, str]:
    """(limit [bytes], where it comes from): ``$FLOATLINE_MEMORY_LIMIT_GB`` or 75 % of RAM."""
    env = os.environ.get(MEMORY_LIMIT_ENV)
    if env:
        try:
            value = float(env)
        except ValueError:
            value = math.nan
        if math.isfinite(value) and value > 0.0:
            return value * 1e9, f"{MEMORY_LIMIT_ENV}={env}"
    try:
        ram = float(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES"))
    except (ValueError, OSError, AttributeError):
        ram = 10.7e9
    return 0.75 * ram, (f"75 % of this machine's {ram / 1e9:.3g} GB; {MEMORY_LIMIT_ENV} sets "
                        "another limit")


def wave_components(model: ModelFile) -> int:
    """Number of wave components of the sea (0 in still water)."""
    w = model.environment.waves
    if isinstance(w, RegularWaves):
        return 1
    if isinstance(w, IrregularWaves):
        dirs = w.spreading.n_directions if w.spreading is not None else 1
        return w.n_components * dirs
    return 0


def estimate_memory(model: ModelFile, mesh: Any) -> tuple[float, list[tuple[float, int]]]:
    """(estimated peak memory of a run [bytes], (bytes, line index) per line, largest first)."""
    n_comp = wave_components(model)
    share: list[tuple[float, int]] = []
    for li, ln in enumerate(mesh.lines):
        n_el = len(ln.elements)
        n_sub = n_el * ln.n_sub
        has_hydro = model.section_types[ln.section].hydrodynamics is not None
        b = n_el * MEMORY_PER_ELEMENT + n_sub * MEMORY_PER_SUB_ELEMENT \
            + (n_sub * n_comp * MEMORY_PER_SUB_COMPONENT if has_hydro else 0.0)
        share.append((b, li))
    share.sort(key=lambda item: (-item[0], item[1]))
    return MEMORY_BASE + sum(b for b, _ in share), share


def _mesh_key(model: ModelFile, li: int) -> list[str | int]:
    """The key that sets the element count of line ``li`` (mesh order)."""
    if li < len(model.lines):
        line = model.lines[li]
        key = "element_length" if line.element_length is not None else "elements"
        return ["lines", li, key]
    return ["mooring_lines", li - len(model.lines), "elements"]


def _size(model: ModelFile, mesh: Any, f: Findings) -> None:
    total, share = estimate_memory(model, mesh)
    limit, origin = memory_limit()
    n_el = sum(len(ln.elements) for ln in mesh.lines)
    n_sub = sum(len(ln.elements) * ln.n_sub for ln in mesh.lines)
    if total > limit and share:
        b, li = share[0]
        ln = mesh.lines[li]
        key = _mesh_key(model, li)
        f.error(key, f"the run needs an estimated {total / 1e9:.3g} GB of memory ({n_el} "
                f"elements, {n_sub} sub-elements, {wave_components(model)} wave components): "
                f"expected at most {limit / 1e9:.3g} GB ({origin}). Line {ln.name!r} takes "
                f"{b / 1e9:.3g} GB with {len(ln.elements)} elements of {ln.n_sub} "
                f"sub-elements: change `{format_path(key)}` (fewer, longer elements) or "
                f"`{format_path([*key[:2], 'sub_elements'])}`")
    dyn = model.analysis.dynamic
    if dyn is None:
        return
    steps = dyn.duration / dyn.time_step
    if steps > MAX_TIME_STEPS:
        f.warn(["analysis", "dynamic", "time_step"], f"{steps:.3g} time steps (duration "
               f"{dyn.duration:g} s / time_step {dyn.time_step:g} s): expected at most "
               f"{MAX_TIME_STEPS:.0e}; this run would take very long")
    interval = dyn.output_interval or dyn.time_step
    n_out = dyn.duration / interval + 1.0
    per_step = 8.0 * (12 * mesh.n_node + 12 * n_el + 2 * n_sub)
    size = n_out * per_step
    if size > MAX_RESULTS_BYTES:
        f.warn(["analysis", "dynamic", "output_interval" if dyn.output_interval else
                "time_step"], f"the results file would be about {size / 1e9:.3g} GB "
               f"({n_out:.3g} output steps): expected at most {MAX_RESULTS_BYTES / 1e9:g} GB; "
               "lengthen analysis.dynamic.output_interval or output fewer output.variables")


# ----------------------------------------------------------------------------- static failure
_RESIDUAL = re.compile(r"\|r\| = (?P<r>[-+.\deEinfa]+) \(reference force (?P<ref>[-+.\deEinfa]+)\)")


def explain_convergence(message: str, model: ModelFile) -> str:
    """A solver's convergence message in the words of the model file.

    The solver's own names become the keys of the file (``n_steps`` is
    ``analysis.static.load_steps``); a residual far above the reference force says that the
    model has no equilibrium near its start, and what to look at.
    """
    steps = model.analysis.static.load_steps
    out = message.replace("more load steps (n_steps)",
                          f"more load steps (analysis.static.load_steps, now {steps})")
    out = out.replace("(n_steps)", f"(analysis.static.load_steps, now {steps})")
    if re.search(r"\|du\| = (inf|nan)", message):
        out += (" The corrections are infinite: the stiffness is singular, some part of the "
                "model can move without resistance (a mechanism). Hold every part along X, Y "
                "and about Z (supports, springs, mooring lines), and give every line mass.")
    m = _RESIDUAL.search(message)
    if m is None:
        return out
    try:
        r, ref = float(m.group("r")), float(m.group("ref"))
    except ValueError:
        return out
    if not math.isfinite(r) or not math.isfinite(ref) or r > 1e3 * max(ref, 1e-300):
        out += (f" The residual force {r:.3g} N is far above the forces of the model "
                f"({ref:.3g} N): it has no equilibrium near its initial shape. Check that the "
                "weights are carried (weight against buoyancy, supports, springs, mooring "
                "lines), that point forces are in newton, and that every line is held "
                "horizontally (supports, springs or mooring lines).")
    return out
