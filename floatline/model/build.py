"""From a validated model file to runnable objects: mesh, sections, sea, FE system, coupling.

Two stages:

1. :func:`build_mesh` — the nodes and elements of every line, the node references, supports,
   springs, attachments and forced motions. Cheap; it finds every remaining problem of the
   file (unknown section names, node references out of range, a catenary shorter than its
   span, ...) and raises one :class:`~floatline.model.errors.ModelFileError` listing them with
   their places, before any computation.
2. :func:`build_system` — the structural sections, the Frank tables (cached on disk), the
   :class:`~floatline.waves.Sea`, the :class:`~floatline.coupling.HydroCoupling` and the
   :class:`~floatline.fem.FESystem`.
"""

from __future__ import annotations

import csv
import logging
import math
import os
import warnings
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from floatline.model import geometry
from floatline.model.errors import ModelFileError, Problem, format_path
from floatline.model.motion import RampedMotion
from floatline.model.schema import (
    DOF_NAMES,
    NODE_REF,
    CatenaryGeometry,
    GivenStructure,
    HarmonicMotionSpec,
    IrregularWaves,
    Line,
    ModelFile,
    NodesGeometry,
    PipeStructure,
    RegularWaves,
    RingGeometry,
    SectionType,
    StraightGeometry,
)
from floatline.model.yamlio import Located

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
log = logging.getLogger(__name__)

#: Nodes closer than this are the same place for connections [m].
CONNECT_TOLERANCE = 1e-3
#: Elements of a line when neither `elements` nor `element_length` is given.
DEFAULT_ELEMENTS = 20
#: Strain over which the no-compression law of mooring bars is rounded at the slack limit
#: (see floatline.fem.bar).
BAR_SLACK_BAND = 1e-4


@dataclass
class LineMesh:
    """One line's part of the mesh."""

    name: str
    kind: str  # "beam" or "bar"
    section: str
    nodes: IntArray  # global node numbers along the line
    elements: IntArray  # (n_el, 2) global node numbers
    unstretched: FloatArray | None  # bars: unstretched length per element
    n_sub: int
    roll: float
    no_compression: bool
    closed: bool = False


@dataclass
class Mesh:
    """Nodes, elements and boundary conditions of the whole model (numbers only)."""

    positions: FloatArray
    lines: list[LineMesh]
    fixed: list[tuple[int, str | list[str]]] = field(default_factory=list)
    springs: list[tuple[int, FloatArray]] = field(default_factory=list)
    masses: FloatArray | None = None
    forces: FloatArray | None = None
    motions: list[tuple[int, Any, list[str], bool]] = field(default_factory=list)
    node_line: list[str] = field(default_factory=list)
    node_index: list[int] = field(default_factory=list)

    @property
    def n_node(self) -> int:
        return int(self.positions.shape[0])


class _Problems:
    def __init__(self, located: Located | None) -> None:
        self.located = located
        self.items: list[Problem] = []

    def add(self, loc: list[str | int], message: str, value: object = None,
            has_value: bool = True) -> None:
        line = self.located.line_of(loc) if self.located is not None else None
        if has_value and value is None and self.located is not None:
            found, v = self.located.value_at(loc)
            value = v if found else None
            has_value = found
        self.items.append(Problem(format_path(loc), line, message, value, has_value))


def _n_elements(line: Line, length: float) -> int:
    if line.elements is not None:
        return line.elements
    if line.element_length is not None:
        n = length / line.element_length - 1e-9
        return max(1, int(math.ceil(n))) if n < MAX_MODEL_ELEMENTS else MAX_MODEL_ELEMENTS + 1
    return DEFAULT_ELEMENTS


#: Most elements of one line (as the schema allows for `elements`).
MAX_LINE_ELEMENTS = 100_000
#: Most elements of a whole model (the memory check refuses far fewer on most machines).
MAX_MODEL_ELEMENTS = 1_000_000


class _ElementBudget:
    """Refuses a line, before its nodes are made, whose element count is beyond the limits."""

    def __init__(self, pr: _Problems) -> None:
        self.pr = pr
        self.used = 0

    def take(self, line: Line, n: int, loc: list[str | int]) -> bool:
        """Whether ``n`` more elements of ``line`` (at ``loc``) fit; else a problem there."""
        key = "element_length" if line.element_length is not None else "elements"
        if n > MAX_LINE_ELEMENTS:
            shown = f"{n}" if n <= MAX_MODEL_ELEMENTS else f"more than {MAX_MODEL_ELEMENTS}"
            self.pr.add([*loc, key], f"gives {shown} elements on this line: expected at most "
                        f"{MAX_LINE_ELEMENTS} (a longer element_length or fewer elements)")
            return False
        if self.used + n > MAX_MODEL_ELEMENTS:
            self.pr.add([*loc, key], f"brings the model to more than {MAX_MODEL_ELEMENTS} "
                        "elements: expected fewer (longer elements)")
            return False
        self.used += n
        return True


def build_mesh(model: ModelFile, located: Located | None = None, source: str = "<model>",
               base_dir: Path | None = None) -> Mesh:
    """Nodes, elements, supports, springs, attachments, forced motions of ``model``.

    Raises
    ------
    ModelFileError
        Listing every problem found (each with its key path and line).
    """
    pr = _Problems(located)
    pos: list[FloatArray] = []
    node_line: list[str] = []
    node_index: list[int] = []
    line_nodes: dict[str, IntArray] = {}
    lines: list[LineMesh] = []
    depth = model.environment.depth
    seabed_z = -depth if math.isfinite(depth) else None
    n_total = 0

    def resolve(ref: str, loc: list[str | int]) -> int | None:
        m = NODE_REF.match(ref)
        if m is None:  # pragma: no cover - the schema checks the syntax
            pr.add(loc, "expected a node reference like 'hose.start' or 'hose[3]'")
            return None
        name = m.group("line")
        if name not in line_nodes:
            known = ", ".join(line_nodes) or "none yet"
            pr.add(loc, f"no line named {name!r} defined before this point (lines: {known})")
            return None
        nodes = line_nodes[name]
        if m.group("end") == "start":
            return int(nodes[0])
        if m.group("end") == "end":
            return int(nodes[-1])
        i = int(m.group("idx"))
        if not -len(nodes) <= i < len(nodes):
            pr.add(loc, f"line {name!r} has nodes 0 to {len(nodes) - 1}: index {i} is out of range")
            return None
        return int(nodes[i])

    def point(value: Any, loc: list[str | int]) -> tuple[FloatArray | None, int | None]:
        if isinstance(value, str):
            node = resolve(value, loc)
            if node is None:
                return None, None
            return pos_array()[node], node
        return np.asarray(value, dtype=float), None

    def pos_array() -> FloatArray:
        return np.concatenate(pos) if pos else np.zeros((0, 3))

    sections = model.section_types
    names_seen: dict[str, int] = {}
    budget = _ElementBudget(pr)

    def add_line(name: str, kind: str, section: str, pts: FloatArray, first: int | None,
                 last: int | None, closed: bool, unstretched: FloatArray | None, n_sub: int,
                 roll: float, no_compression: bool) -> None:
        nonlocal n_total
        n_pts = pts.shape[0]
        numbers = np.empty(n_pts, dtype=np.int64)
        new: list[int] = []
        for k in range(n_pts):
            if k == 0 and first is not None:
                numbers[k] = first
            elif k == n_pts - 1 and last is not None:
                numbers[k] = last
            else:
                numbers[k] = n_total + len(new)
                new.append(k)
        if new:
            pos.append(pts[new])
            node_line.extend([name] * len(new))
            node_index.extend(new)
            n_total += len(new)
        line_nodes[name] = numbers
        conn = np.stack([numbers[:-1], numbers[1:]], axis=1)
        if closed:
            conn = np.vstack([conn, [numbers[-1], numbers[0]]])
        lines.append(LineMesh(name, kind, section, numbers, conn, unstretched, n_sub, roll,
                              no_compression, closed))

    for i, line in enumerate(model.lines):
        loc: list[str | int] = ["lines", i]
        if line.name in names_seen:
            pr.add([*loc, "name"], f"line name already used by lines[{names_seen[line.name]}]: "
                   "expected unique names")
            continue
        names_seen[line.name] = i
        if line.section not in sections:
            pr.add([*loc, "section"],
                   f"unknown section type: expected one of {', '.join(sections)}")
        g = line.geometry
        gloc = [*loc, "geometry"]
        first = last = None
        closed = False
        unstretched = None
        pts: FloatArray | None
        if isinstance(g, StraightGeometry | CatenaryGeometry):
            a, first = point(g.start, [*gloc, "start"])
            b, last = point(g.end, [*gloc, "end"])
            if a is None or b is None:
                continue
            if np.linalg.norm(b - a) < 1e-9:
                pr.add(gloc, "start and end are at the same place: expected a line of "
                       "non-zero length", has_value=False)
                continue
            if isinstance(g, StraightGeometry):
                n = _n_elements(line, float(np.linalg.norm(b - a)))
                if not budget.take(line, n, loc):
                    continue
                pts = geometry.straight(a, b, n)
            else:
                n = _n_elements(line, g.length)
                if not budget.take(line, n, loc):
                    continue
                try:
                    pts = geometry.catenary(a, b, g.length, n, seabed_z)
                except ValueError as exc:
                    pr.add([*gloc, "length"], str(exc))
                    continue
                unstretched = np.full(n, g.length / n)
        elif isinstance(g, NodesGeometry):
            pts = np.asarray(g.points, dtype=float)
            seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
            if np.any(seg < 1e-9):
                k = int(np.argmin(seg))
                pr.add([*gloc, "points", k + 1], f"point {k + 1} coincides with point {k}: "
                       "expected distinct consecutive points")
                continue
        elif isinstance(g, RingGeometry):
            n = _n_elements(line, 2.0 * math.pi * g.radius)
            if not budget.take(line, n, loc):
                continue
            if n < 3:
                pr.add([*loc, "elements"], f"a ring needs at least 3 elements, got {n}")
                continue
            pts = geometry.ring(np.asarray(g.centre, float), g.radius, n,
                                math.radians(g.start_angle_deg))
            closed = True
        else:  # pragma: no cover - the schema admits nothing else
            continue
        if line.element_type == "bar" and unstretched is None:
            unstretched = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        add_line(line.name, line.element_type, line.section, pts, first, last, closed,
                 unstretched, line.sub_elements, math.radians(line.roll_deg), line.no_compression)

    anchors: list[int] = []
    for i, ml in enumerate(model.mooring_lines):
        loc = ["mooring_lines", i]
        if ml.name in names_seen:
            pr.add([*loc, "name"], "name already used by a line: expected unique names")
            continue
        names_seen[ml.name] = i
        if ml.section not in sections:
            pr.add([*loc, "section"],
                   f"unknown section type: expected one of {', '.join(sections)}")
        a, first = point(ml.fairlead, [*loc, "fairlead"])
        if a is None:
            continue
        b = np.asarray(ml.anchor, dtype=float)
        if seabed_z is not None and b[2] < seabed_z - 1e-6:
            pr.add([*loc, "anchor"], f"anchor is below the seabed (Z = {seabed_z:g} m): expected "
                   f"Z >= {seabed_z:g}")
            continue
        gap = float(np.linalg.norm(b - a))
        if gap < CONNECT_TOLERANCE:
            pr.add([*loc, "anchor"], f"mooring line {ml.name!r}: the anchor is on its fairlead "
                   f"{ml.fairlead} (at {gap:.3g} m): expected an anchor away from the fairlead "
                   "(a mooring line of zero span has no direction)")
            continue
        try:
            pts = geometry.catenary(a, b, ml.length, ml.elements, seabed_z)
        except ValueError as exc:
            pr.add([*loc, "length"], str(exc))
            continue
        add_line(ml.name, "bar", ml.section, pts, first, None, False,
                 np.full(ml.elements, ml.length / ml.elements), ml.sub_elements, 0.0,
                 ml.no_compression)
        anchors.append(int(line_nodes[ml.name][-1]))

    positions = pos_array()
    n_node = positions.shape[0]
    # ---- connections: merge node pairs
    parent = np.arange(n_node)

    def find(k: int) -> int:
        while parent[k] != k:
            parent[k] = parent[parent[k]]
            k = int(parent[k])
        return k

    for i, c in enumerate(model.connections):
        loc = ["connections", i, "nodes"]
        a_node = resolve(c.nodes[0], [*loc, 0])
        b_node = resolve(c.nodes[1], [*loc, 1])
        if a_node is None or b_node is None:
            continue
        d = float(np.linalg.norm(positions[a_node] - positions[b_node]))
        if d > CONNECT_TOLERANCE:
            pr.add(loc, f"the two nodes are {d:.4g} m apart: expected the same place (within "
                   f"{CONNECT_TOLERANCE * 1000:g} mm)")
            continue
        ra, rb = find(a_node), find(b_node)
        if ra == rb:
            pr.add(loc, "the two nodes are already the same node", has_value=False)
            continue
        parent[max(ra, rb)] = min(ra, rb)

    # ---- boundary conditions (by the original numbers, renumbered below)
    fixed: list[tuple[int, Any]] = [(a, "translations") for a in anchors]
    for i, s in enumerate(model.supports):
        node = resolve(s.node, ["supports", i, "node"])
        if node is not None:
            fixed.append((node, s.dofs))
    springs: list[tuple[int, FloatArray]] = []
    for i, sp in enumerate(model.springs):
        node = resolve(sp.node, ["springs", i, "node"])
        if node is not None:
            springs.append((node, np.array([getattr(sp, d) for d in DOF_NAMES])))
    masses = np.zeros(n_node)
    forces = np.zeros((n_node, 3))
    for i, at in enumerate(model.attachments):
        node = resolve(at.node, ["attachments", i, "node"])
        if node is not None:
            masses[node] += at.mass
            forces[node] += np.asarray(at.force, float)
    motions: list[tuple[int, Any, list[str], bool]] = []
    for i, fm in enumerate(model.forced_motions):
        loc = ["forced_motions", i]
        node = resolve(fm.node, [*loc, "node"])
        dofs = _dof_list(fm.dofs)
        rot = [d for d in dofs if d.startswith("r")]
        if 0 < len(rot) < 3:
            pr.add([*loc, "dofs"], "a prescribed rotation needs all three rotation DOF (rx, ry, "
                   "rz) or none")
            continue
        m = fm.motion
        if isinstance(m, HarmonicMotionSpec):
            given = [d for d in DOF_NAMES if getattr(m, d) is not None]
            outside = [d for d in given if d not in dofs]
            if outside:
                pr.add([*loc, "motion", outside[0]],
                       f"motion given for {', '.join(outside)} but `dofs` does not prescribe it: "
                       f"expected DOF among {dofs}", has_value=False)
                continue
        else:
            try:
                table = read_motion_table(m, base_dir)
            except ValueError as exc:
                pr.add([*loc, "motion", "csv" if m.csv is not None else "time"], str(exc))
                continue
            dyn = model.analysis.dynamic
            t_table = table[0]
            if t_table[0] > 0.0 or (dyn is not None and t_table[-1] < dyn.duration - 1e-9):
                end = dyn.duration if dyn is not None else 0.0
                pr.add([*loc, "motion"], f"the table covers t = {t_table[0]:g} ... "
                       f"{t_table[-1]:g} s: expected it to cover the analysis, 0 ... {end:g} s",
                       has_value=False)
                continue
        if node is not None:
            motions.append((node, m, dofs, fm.ramp))

    # ---- renumber after merging
    roots = np.array([find(k) for k in range(n_node)], dtype=np.int64)
    keep = np.unique(roots)
    new_number = np.full(n_node, -1, dtype=np.int64)
    new_number[keep] = np.arange(keep.size)
    renum = new_number[roots]
    for ln in lines:
        ln.nodes = renum[ln.nodes]
        ln.elements = renum[ln.elements]
    mesh_masses = np.zeros(keep.size)
    np.add.at(mesh_masses, renum, masses)
    mesh_forces = np.zeros((keep.size, 3))
    np.add.at(mesh_forces, renum, forces)
    mesh = Mesh(
        positions=positions[keep] if n_node else positions,
        lines=lines,
        fixed=[(int(renum[n]), d) for n, d in fixed],
        springs=[(int(renum[n]), k) for n, k in springs],
        masses=mesh_masses,
        forces=mesh_forces,
        motions=[(int(renum[n]), m, d, r) for n, m, d, r in motions],
        node_line=[node_line[k] for k in keep],
        node_index=[node_index[k] for k in keep],
    )
    if n_node and seabed_z is not None:
        below = np.flatnonzero(mesh.positions[:, 2] < seabed_z - 1e-6)
        for k in below[:3]:
            pr.add(["lines"], f"node {mesh.node_index[k]} of line {mesh.node_line[k]!r} is "
                   f"below the seabed (Z = {mesh.positions[k, 2]:.3g} m < {seabed_z:g} m)",
                   has_value=False)
    _check_conflicts(mesh, pr)
    if pr.items:
        raise ModelFileError(source, pr.items)
    return mesh


def _dof_list(dofs: Any) -> list[str]:
    if dofs == "all":
        return list(DOF_NAMES)
    if dofs == "translations":
        return list(DOF_NAMES[:3])
    if dofs == "rotations":
        return list(DOF_NAMES[3:])
    return list(dict.fromkeys(dofs))


def _check_conflicts(mesh: Mesh, pr: _Problems) -> None:
    held: dict[tuple[int, str], str] = {}
    for node, dofs in mesh.fixed:
        for d in _dof_list(dofs):
            held[(node, d)] = "support"
    for i, (node, _m, dofs, _r) in enumerate(mesh.motions):
        for d in dofs:
            if (node, d) in held:
                pr.add(["forced_motions", i, "node"],
                       f"DOF {d} of this node is also held by a {held[(node, d)]}: expected "
                       "each DOF fixed or prescribed, not both")
                break
            held[(node, d)] = "forced motion"


# ----------------------------------------------------------------------------- sections
def beam_section(st: SectionType) -> Any:
    """The :class:`floatline.fem.BeamSection` of a section type."""
    from floatline.fem import BeamSection

    s = st.structure
    if isinstance(s, PipeStructure):
        sec = BeamSection.pipe(s.outer_diameter, s.wall_thickness, s.density, s.youngs_modulus,
                               s.poisson_ratio, s.content_density)
        if s.extra_mass_per_length > 0.0:
            sec = BeamSection(**{**{f: getattr(sec, f) for f in sec.__dataclass_fields__},
                                 "mass_per_length": sec.mass_per_length
                                 + s.extra_mass_per_length})
        return sec
    assert isinstance(s, GivenStructure)
    eiy = s.ei if s.ei is not None else s.eiy
    eiz = s.ei if s.ei is not None else s.eiz
    if eiy is None or eiz is None:
        # bars need no bending stiffness; a nominal value keeps the section valid
        eiy = eiz = 1.0
    gj = s.gj if s.gj is not None else 0.5 * (eiy + eiz)
    roll = s.roll_inertia
    if roll is None:
        roll = 0.0
        if st.hydrodynamics is not None:
            shape = _shape(st.hydrodynamics.shape)
            roll = s.mass_per_length * (shape.breadth**2 + shape.height**2) / 16.0
    return BeamSection.from_stiffness(s.mass_per_length, s.ea, eiy, eiz, gj, inertia_x=roll)


def _is_circle(st: SectionType) -> bool:
    """A circular (or no) hydrodynamic section: no roll moment from pressure or weight."""
    h = st.hydrodynamics
    return h is None or getattr(h.shape, "type", None) == "circle"


def _shape(spec: Any) -> Any:
    from floatline.sections import Circle, Rectangle, SymmetricPolygon

    if spec.type == "circle":
        return Circle(spec.diameter)
    if spec.type == "rectangle":
        return Rectangle(spec.breadth, spec.height)
    return SymmetricPolygon(np.asarray(spec.half_offsets, dtype=float))


def default_cache_dir() -> Path:
    """Where Frank tables are cached: ``$FLOATLINE_CACHE`` or ``~/.cache/floatline``."""
    env = os.environ.get("FLOATLINE_CACHE")
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "floatline"


def frank_table(section: Any, omega: float, rho: float, gravity: float, n_segments: int,
                n_immersions: int, cache_dir: Path | None) -> Any:
    """An :class:`floatline.hydro2d.ImmersionTable` (cached on disk by hydro2d)."""
    from floatline.hydro2d import ImmersionTable

    return ImmersionTable.build(section, omega, rho=rho, n_segments=n_segments,
                                n_immersions=n_immersions, cache_dir=cache_dir, g=gravity)


def wave_omega(model: ModelFile) -> float | None:
    """The sea's characteristic angular frequency: spectral peak or regular-wave frequency."""
    w = model.environment.waves
    if isinstance(w, RegularWaves):
        return 2.0 * math.pi / w.period
    if isinstance(w, IrregularWaves):
        return float(make_spectrum(w.spectrum).peak_frequency)
    return None


def make_spectrum(spec: Any) -> Any:
    from floatline.waves import jonswap, pierson_moskowitz, tabulated_spectrum, torsethaugen

    if spec.type == "jonswap":
        return jonswap(spec.hs, spec.tp, spec.gamma)
    if spec.type == "pierson_moskowitz":
        return pierson_moskowitz(spec.hs, spec.tp)
    if spec.type == "torsethaugen":
        return torsethaugen(spec.hs, spec.tp)
    return tabulated_spectrum(spec.omega, spec.density)


def ramp_duration(model: ModelFile) -> float:
    """The dynamic ramp: as given, else two wave (peak) periods or forced-motion periods."""
    dyn = model.analysis.dynamic
    if dyn is not None and dyn.ramp_duration is not None:
        return dyn.ramp_duration
    periods: list[float] = []
    w = wave_omega(model)
    if w is not None:
        periods.append(2.0 * math.pi / w)
    for fm in model.forced_motions:
        if isinstance(fm.motion, HarmonicMotionSpec):
            periods.extend(getattr(fm.motion, d).period for d in DOF_NAMES
                           if getattr(fm.motion, d) is not None)
    return 2.0 * max(periods) if periods else 0.0


def make_sea(model: ModelFile, ramp: float) -> Any:
    """The :class:`floatline.waves.Sea` of the environment."""
    from floatline.waves import Current, Sea

    env = model.environment
    cur = None
    if env.current is not None:
        c = env.current
        if c.profile is None:
            assert c.speed is not None
            cur = Current.uniform(c.speed, math.radians(c.direction_deg))
        else:
            cur = Current.profile(
                [lv.z for lv in c.profile], [lv.speed for lv in c.profile],
                [math.radians(lv.direction_deg if lv.direction_deg is not None
                              else c.direction_deg) for lv in c.profile],
            )
    common: dict[str, Any] = dict(
        depth=env.depth, gravity=env.gravity, water_density=env.water_density,
        wave_zone=env.wave_zone, ramp_duration=ramp, current=cur,
    )
    w = env.waves
    if isinstance(w, RegularWaves):
        return Sea.regular(w.height, w.period, math.radians(w.direction_deg),
                           math.radians(w.phase_deg), **common)
    if isinstance(w, IrregularWaves):
        spreading = (w.spreading.s, w.spreading.n_directions) if w.spreading else None
        return Sea.irregular(
            make_spectrum(w.spectrum), w.n_components, w.seed, spreading=spreading,
            discretisation=w.discretisation,
            omega_range=tuple(w.omega_range) if w.omega_range else None,  # type: ignore[arg-type]
            direction=math.radians(w.direction_deg), **common,
        )
    return Sea(None, **common)


def read_motion_table(spec: Any, base_dir: Path | None) -> tuple[FloatArray, FloatArray]:
    """Times [s] and (n, 6) values [m, rad] of a table motion (inline or CSV, rotations in deg).

    Raises
    ------
    ValueError
        For a missing file, a wrong header, unreadable numbers or times not increasing.
    """
    if spec.csv is not None:
        path = Path(spec.csv) if base_dir is None else base_dir / spec.csv
        if not path.is_file():
            raise ValueError(f"file {path} does not exist")
        with open(path, newline="") as fh:
            rows = [r for r in csv.reader(fh) if r]
        cols = ["time", *DOF_NAMES]
        header = [h.strip() for h in rows[0]] if rows else []
        missing = [c for c in cols if c not in header]
        if missing:
            raise ValueError(f"{path}: header {header}: expected the columns {', '.join(cols)}")
        idx = [header.index(c) for c in cols]
        try:
            data = np.array([[float(r[i]) for i in idx] for r in rows[1:]], dtype=float)
        except (ValueError, IndexError) as exc:
            raise ValueError(f"{path}: a row is not {len(cols)} numbers ({exc})") from None
        if data.shape[0] < 2 or np.any(np.diff(data[:, 0]) <= 0.0):
            raise ValueError(f"{path}: expected at least 2 rows with increasing times")
        t, v = data[:, 0], data[:, 1:]
    else:
        t = np.asarray(spec.time, dtype=float)
        v = np.asarray(spec.values, dtype=float)
    v = v.copy()
    v[:, 3:] = np.radians(v[:, 3:])
    return t, v


def _motion(spec: Any, base_dir: Path | None) -> Any:
    from floatline.fem import HarmonicMotion, TabulatedMotion

    if isinstance(spec, HarmonicMotionSpec):
        amp = np.zeros(6)
        omega = np.zeros(6)
        phase = np.zeros(6)
        for k, d in enumerate(DOF_NAMES):
            h = getattr(spec, d)
            if h is None:
                continue
            amp[k] = h.amplitude if k < 3 else math.radians(h.amplitude)
            omega[k] = 2.0 * math.pi / h.period
            phase[k] = math.radians(h.phase_deg)
        # displacement from the initial position: a cos(w t + p)
        return HarmonicMotion(amp, omega, phase)
    t, v = read_motion_table(spec, base_dir)
    return TabulatedMotion(t, v)


# ----------------------------------------------------------------------------- the system
@dataclass
class BuiltModel:
    """Everything a run needs, built from a model file."""

    model: ModelFile
    mesh: Mesh
    structure: Any
    system: Any
    sea: Any
    coupling: Any
    beam_lines: list[LineMesh]
    bar_lines: list[LineMesh]
    frank_omega: dict[str, float]
    ramp: float
    #: the system with soft start springs on cable nodes (models with bars), see
    #: :func:`_start_springs`
    start_system: Any = None
    #: ``start_scaled(s)``: the system with the start springs times ``s`` (0 < s <= 1), for
    #: removing them gradually (see :func:`floatline.model.run._static`)
    start_scaled: Any = None
    #: validity warnings found while building (the load model's validity limits)
    notes: list[str] = field(default_factory=list)


def _contact_offsets(model: ModelFile, mesh: Mesh) -> FloatArray:
    """Per node, how far the lowest point of the hydrodynamic section (at the line's roll)
    lies below the section centre, the largest of the lines that meet there: the height of
    the line axis above the seabed it rests on [m]. Lines without a hydrodynamic shape rest
    on their axis."""
    offset = np.zeros(mesh.n_node)
    for ln in mesh.lines:
        h = model.section_types[ln.section].hydrodynamics
        if h is None:
            continue
        outline = np.asarray(_shape(h.shape).half_outline(), dtype=float)
        y, z = outline[:, 0], outline[:, 1]
        roll = ln.roll if ln.kind == "beam" else 0.0  # bars have no roll of their section
        c, s = math.cos(roll), math.sin(roll)
        # both sides of the symmetric outline, turned by the roll about the local x-axis
        low = float(max(np.max(-(z * c + y * s)), np.max(-(z * c - y * s)), 0.0))
        offset[ln.nodes] = np.maximum(offset[ln.nodes], low)
    return offset


def build_system(model: ModelFile, mesh: Mesh, base_dir: Path | None = None,
                 cache_dir: Path | None = None) -> BuiltModel:
    """Structure, supports, loads, seabed, sea, hydrodynamic coupling and FE system."""
    from floatline.coupling import HydroCoupling
    from floatline.fem import (
        BeamSection,
        FESystem,
        FlatSeabed,
        Gravity,
        NodalLoads,
        Structure,
        Supports,
        element_frames,
    )
    from floatline.loads import (
        ConstantAddedMass,
        FrankRadiation,
        HydroProperties,
        check_element_length,
        check_long_wave,
    )

    env = model.environment
    beam_lines = [ln for ln in mesh.lines if ln.kind == "beam"]
    bar_lines = [ln for ln in mesh.lines if ln.kind == "bar"]
    x = mesh.positions
    on_seabed = env.seabed is not None and math.isfinite(env.depth)
    contact = _contact_offsets(model, mesh) if on_seabed else np.zeros(mesh.n_node)
    if np.any(contact > 0.0):
        # nodes laid on the seabed (catenaries, anchors) or closer to it than their sections
        # reach (near a touchdown) start with the bottom of the section on the bed
        bottom = -env.depth + contact
        x = x.copy()
        x[:, 2] = np.maximum(x[:, 2], bottom)

    beam_conn = beam_sec = beam_frames = None
    if beam_lines:
        beam_conn = np.vstack([ln.elements for ln in beam_lines])
        secs = []
        rolls = []
        for ln in beam_lines:
            s = beam_section(model.section_types[ln.section]).broadcast(len(ln.elements))
            secs.append(s)
            rolls.append(np.full(len(ln.elements), ln.roll))
        fields = BeamSection.__dataclass_fields__
        beam_sec = BeamSection(**{f: np.concatenate([getattr(s, f) for s in secs])
                                  for f in fields})
        beam_frames = element_frames(x, beam_conn, roll=np.concatenate(rolls))
    bar_conn = None
    bar_kw: dict[str, Any] = {}
    if bar_lines:
        bar_conn = np.vstack([ln.elements for ln in bar_lines])
        ea, mass, l0, nc = [], [], [], []
        for ln in bar_lines:
            sec = beam_section(model.section_types[ln.section])
            n = len(ln.elements)
            ea.append(np.full(n, float(sec.ea[0])))
            mass.append(np.full(n, float(sec.mass_per_length[0])))
            assert ln.unstretched is not None
            l0.append(ln.unstretched)
            nc.append(np.full(n, ln.no_compression))
        bar_kw = dict(bar_ea=np.concatenate(ea), bar_mass_per_length=np.concatenate(mass),
                      bar_unstretched_length=np.concatenate(l0),
                      bar_no_compression=np.concatenate(nc))
    pm = np.zeros((mesh.n_node, 6))
    assert mesh.masses is not None and mesh.forces is not None
    pm[:, :3] = mesh.masses[:, None]
    structure = Structure.build(x, beam_conn, beam_sec, beam_frames, bar_conn, point_mass=pm,
                                bar_slack_band=BAR_SLACK_BAND, **bar_kw)

    ramp = ramp_duration(model)
    supports = Supports(mesh.n_node)
    for node, dofs in mesh.fixed:
        supports = supports.fix(node, dofs)
    for node, k in mesh.springs:
        supports = supports.spring(node, k)
    for node, spec, dofs, use_ramp in mesh.motions:
        motion = _motion(spec, base_dir)
        if use_ramp and ramp > 0.0:
            motion = RampedMotion(motion, ramp)
        supports = supports.prescribe(node, motion, dofs)

    if beam_lines:
        from floatline.model.mechanisms import roll_restraints

        circ = np.concatenate([
            np.full(len(ln.elements), _is_circle(model.section_types[ln.section]))
            for ln in beam_lines])
        supports, roll_notes = roll_restraints(
            structure, supports, circ,
            lambda n: f"{mesh.node_line[n]}[{mesh.node_index[n]}]")
        for note in roll_notes:
            log.warning("%s", note)
    else:
        roll_notes = []

    loads = []
    if np.any(mesh.forces != 0.0):
        nodes = np.flatnonzero(np.any(mesh.forces != 0.0, axis=1))
        vals = np.zeros((nodes.size, 6))
        vals[:, :3] = mesh.forces[nodes]
        loads.append(NodalLoads(nodes, vals))
    seabed = None
    if env.seabed is not None and math.isfinite(env.depth):
        seabed = FlatSeabed(env.depth, env.seabed.normal_stiffness, env.seabed.friction,
                            env.seabed.slip_velocity, offset=contact)

    sea = make_sea(model, ramp)
    # hydrodynamic properties per section type that has them
    props: list[Any] = []
    notes: list[str] = list(roll_notes)
    type_index: dict[str, int] = {}
    omega_used: dict[str, float] = {}
    w_sea = wave_omega(model)
    for name, st in model.section_types.items():
        h = st.hydrodynamics
        if h is None:
            continue
        used = {ln.section for ln in mesh.lines}
        if name not in used:
            continue
        shape = _shape(h.shape)
        if h.approach == "full":
            omega = h.frank.omega or w_sea or math.sqrt(2.0 * env.gravity / shape.breadth)
            omega_used[name] = omega
            table = frank_table(shape, omega, env.water_density, env.gravity, h.frank.n_segments,
                                h.frank.n_immersions,
                                cache_dir if cache_dir is not None else default_cache_dir())
            radiation: Any = FrankRadiation(table)
        else:
            radiation = ConstantAddedMass(h.cm_y, h.cm_z, env.water_density)
        type_index[name] = len(props)
        props.append(HydroProperties(shape, radiation, h.cd_y, h.cd_z, h.cd_x,
                                     env.water_density, env.gravity, moments=h.moments))
        if sea.components is not None:
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                check_long_wave(shape.breadth, sea.wave_numbers, sea.components.amplitude,
                                name=f"section type {name!r}")
            notes.extend(str(w.message) for w in caught)

    if props and sea.components is not None:
        # Sub-elements on the element secant need elements short against the waves that a
        # floating line follows. Lines with most of their nodes clear of the wave zone
        # (mooring lines hanging from a buoy, say) do not follow the surface and are left out.
        comps = sea.components
        reach = 4.0 * math.sqrt(0.5 * float(np.sum(comps.amplitude**2)))  # H_s = 4 sqrt(m0)
        for ln in mesh.lines:
            if ln.section not in type_index:
                continue
            breadth = props[type_index[ln.section]].section.breadth
            near = np.abs(mesh.positions[ln.nodes, 2]) <= reach + breadth
            if np.mean(near) < 0.5:
                continue
            ends = mesh.positions[ln.elements]
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                check_element_length(ends[:, 1] - ends[:, 0], sea.wave_numbers,
                                     comps.direction, comps.amplitude, name=f"line {ln.name!r}")
            notes.extend(str(w.message) for w in caught)

    def types_of(group: list[LineMesh]) -> tuple[IntArray, IntArray]:
        t = np.concatenate([np.full(len(ln.elements), type_index.get(ln.section, -1))
                            for ln in group])
        n = np.concatenate([np.full(len(ln.elements), ln.n_sub) for ln in group])
        return t.astype(np.int64), n.astype(np.int64)

    coupling = None
    if props:
        kw: dict[str, Any] = {}
        if beam_lines:
            kw["beam_section_type"], kw["beam_n_sub"] = types_of(beam_lines)
        if bar_lines:
            kw["bar_section_type"], kw["bar_n_sub"] = types_of(bar_lines)
        coupling = HydroCoupling(structure, sea, props, end_pressure=model.analysis.end_pressure,
                                 **kw)
    damping = model.analysis.structural_damping
    common: dict[str, Any] = dict(mass=model.analysis.mass_matrix,
                                  rayleigh=(damping.mass, damping.stiffness))
    system = FESystem(structure, supports, Gravity(env.gravity), loads, seabed, coupling,
                      **common)
    start_system = None
    start_scaled = None
    if bar_lines:
        start_sup = _start_springs(structure, supports, env.gravity)
        start_system = FESystem(structure, start_sup, Gravity(env.gravity), loads, seabed,
                                coupling, **common)

        def start_scaled(scale: float) -> Any:
            from dataclasses import replace

            sup = replace(supports, springs=supports.springs
                          + scale * (start_sup.springs - supports.springs))
            return FESystem(structure, sup, Gravity(env.gravity), loads, seabed, coupling,
                            **common)

    return BuiltModel(model, mesh, structure, system, sea, coupling, beam_lines, bar_lines,
                      omega_used, ramp, start_system, start_scaled, notes)


#: Sag [m] of a node under its own weight against the start springs.
START_SPRING_SAG = 1.0


def _start_springs(structure: Any, supports: Any, gravity: float) -> Any:
    """Supports plus soft springs on the translations of every node not held.

    A cable (bar) node has no stiffness across the line until the line carries tension, so
    the first Newton iteration from a slack guess is singular; so is a floating line held
    only by cables (it is free to move sideways while they are slack, e.g. chains in its own
    vertical plane). These springs, of stiffness
    ``k = (weight of the node's share of line and point mass) / START_SPRING_SAG``, give the
    first static solution; the runner then removes them and solves again from there.
    """
    w = np.zeros(structure.n_node)
    bars = structure.bars
    floor = 0.0
    if bars is not None and bars.n:
        half = np.repeat(bars.mass_per_length * bars.length0 / 2.0, 2)
        w += np.bincount(bars.connectivity.ravel(), weights=half, minlength=structure.n_node)
        floor = 1e-6 * float(np.min(bars.ea / bars.length0))
    beams = structure.beams
    if beams is not None and beams.n:
        half = np.repeat(beams.section.mass_per_length * beams.length0 / 2.0, 2)
        w += np.bincount(beams.connectivity.ravel(), weights=half, minlength=structure.n_node)
    w += structure.point_mass[:, 0]
    weight = w * gravity
    if floor == 0.0:
        floor = 1e-6 * float(np.max(weight, initial=1.0))
    out = supports
    held = supports.fixed[:, :3].all(axis=1)
    for node in np.flatnonzero(~held):
        k = max(float(weight[node]) / START_SPRING_SAG, floor)
        out = out.spring(int(node), [k, k, k, 0.0, 0.0, 0.0])
    return out
