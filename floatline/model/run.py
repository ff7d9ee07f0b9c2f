"""Running a built model: static equilibrium, then the dynamic run, results written as they come.

Every output step goes through :class:`floatline.results.ResultsWriter` (crash-safe netCDF4):
a SIGKILL at any moment leaves a file that :func:`floatline.results.open_results` reads with
every step flushed before it. Ctrl-C (SIGINT) and SIGTERM (what batch schedulers send) ask the
run to stop; it stops at the end of the time step in hand, writes it and closes the file
normally. The time stepping is done in
chunks of a bounded number of steps, so memory does not grow with the duration.

Output variables: :data:`VARIABLE_INFO` (dimensions after ``time``, units, meaning); the
table is in ``docs/model.md``.
"""

from __future__ import annotations

import math
import os
import signal
import threading
import time as _time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from floatline.analysis import ConvergenceError
from floatline.model.build import BuiltModel
from floatline.model.notices import WarningLog
from floatline.results.writer import update_attributes, write_modes

FloatArray = NDArray[np.float64]

#: A run is solved in pieces of this many bytes of node states (20 to 2000 steps), each
#: reporting its step halvings as it ends; the solver keeps a piece's first and last states
#: only, and each piece starts without a kept factorisation (one more per piece).
CHUNK_BYTES = 2 * 2**20

VARIABLE_INFO: dict[str, tuple[tuple[str, ...], str, str]] = {
    "position": (("node", "component"), "m", "node position"),
    "displacement": (("node", "component"), "m", "position minus static equilibrium position"),
    "velocity": (("node", "component"), "m/s", "node velocity"),
    "effective_tension": (("element",), "N", "effective axial force"),
    "curvature": (("element",), "1/m", "largest bending curvature of the element ends"),
    "bending_moment": (("element",), "N m", "largest bending moment of the element ends"),
    "torsion": (("element",), "N m", "torsion moment"),
    "z_rel": (("sub_element",), "m", "section centre height above the local wave surface"),
    "immersed_area": (("sub_element",), "m^2", "immersed cross-section area"),
    "hydro_force": (("element", "term", "component"), "N",
                    "hydrodynamic force on the element per load term (global axes)"),
    "wave_elevation": (("node",), "m", "wave elevation at the nodes' (X, Y)"),
    "rotation": (("node", "angle"), "deg",
                 "node rotation from static equilibrium: roll, pitch and yaw about the line's "
                 "static axes (tangent, across, vertical)"),
    "shear_force": (("element",), "N", "largest shear force of the element (beams)"),
    "reaction": (("support", "force_component"), "N",
                 "force (fx, fy, fz [N]) and moment (mx, my, mz [N m]) applied to the "
                 "structure at supports, anchors, springs, forced-motion nodes and fairleads"),
    "seabed_contact": (("node", "component"), "N", "force of the seabed on the node"),
}
HYDRO_VARIABLES = ("z_rel", "immersed_area", "hydro_force")


class StopRequested(Exception):
    """Raised inside the solver's callback to end the run after the step in hand."""


@dataclass
class Extremes:
    """Running extremes of the quantities of the summary table, per line or support point.

    ``values[(quantity, where)]`` is ``[min, t_min, max, t_max, at_min, at_max]`` with
    ``at_*`` the arc length [m] along the line where the extreme occurred (NaN for a
    support point).
    """

    values: dict[tuple[str, str], list[float]] = field(default_factory=dict)

    def update(self, name: str, where: str, a: FloatArray, t: float,
               s: FloatArray | None = None) -> None:
        """Fold the values ``a`` (at arc lengths ``s``) of one step into the extremes."""
        self.update_columns((name,), where, np.asarray(a, dtype=float).reshape(-1, 1), t, s)

    def update_columns(self, names: tuple[str, ...], where: str, a: FloatArray, t: float,
                       s: FloatArray | None = None) -> None:
        """:meth:`update` for each column of ``a`` (n, len(names)), one quantity each."""
        if a.shape[0] == 0:
            return
        lo, hi = np.argmin(a, axis=0), np.argmax(a, axis=0)
        cols = np.arange(a.shape[1])
        # a NaN anywhere in a column is its argmin and argmax: a finite sum of the extremes
        # says there is none (an overflow to inf only takes the slow path)
        if not math.isfinite(float(a[lo, cols].sum() + a[hi, cols].sum())):
            for c in range(a.shape[1]):  # column by column, the finite values alone
                idx = np.flatnonzero(np.isfinite(a[:, c]))
                if idx.size:
                    lo[c] = idx[np.argmin(a[idx, c])]
                    hi[c] = idx[np.argmax(a[idx, c])]
                else:
                    lo[c] = -1
        for k, name in enumerate(names):
            if lo[k] >= 0:
                self._fold(name, where, float(a[lo[k], k]), float(a[hi[k], k]), int(lo[k]),
                           int(hi[k]), t, s)

    def _fold(self, name: str, where: str, lo: float, hi: float, i_lo: int, i_hi: int,
              t: float, s: FloatArray | None) -> None:
        at = (lambda i: float(s[i])) if s is not None else (lambda i: math.nan)
        cur = self.values.get((name, where))
        if cur is None:
            self.values[(name, where)] = [lo, t, hi, t, at(i_lo), at(i_hi)]
            return
        if lo < cur[0]:
            cur[0], cur[1], cur[4] = lo, t, at(i_lo)
        if hi > cur[2]:
            cur[2], cur[3], cur[5] = hi, t, at(i_hi)


#: Summary quantities: key -> (label, unit, scale from the file's units).
SUMMARY_QUANTITIES: dict[str, tuple[str, str, float]] = {
    "effective_tension": ("effective tension", "kN", 1e-3),
    "bending_moment": ("bending moment", "kN m", 1e-3),
    "curvature": ("curvature", "1/m", 1.0),
    "shear_force": ("shear force", "kN", 1e-3),
    "displacement_x": ("motion x (from static)", "m", 1.0),
    "displacement_y": ("motion y (from static)", "m", 1.0),
    "displacement_z": ("motion z (from static)", "m", 1.0),
    "roll": ("roll (from static)", "deg", 1.0),
    "pitch": ("pitch (from static)", "deg", 1.0),
    "yaw": ("yaw (from static)", "deg", 1.0),
    "z_rel": ("Z_rel", "m", 1.0),
    "seabed_contact": ("seabed contact force", "kN", 1e-3),
    "reaction_h": ("reaction, horizontal", "kN", 1e-3),
    "reaction_v": ("reaction, vertical", "kN", 1e-3),
}


def _cell(x: float, t: float, at: float) -> str:
    """A summary cell: the value, its time and (for a line) its arc length."""
    where = f", {at:.4g} m" if math.isfinite(at) else ""
    return f"{x:.4g} @ {t:.4g} s{where}"


@dataclass
class RunResult:
    """What a run did."""

    path: Path
    steps_written: int
    t_end: float
    stopped: bool
    wall_time: float
    static_iterations: list[int]
    extremes: Extremes
    dynamic_steps: int = 0
    quality: Any = None
    #: The signal that stopped the run ("SIGINT", "SIGTERM"), None if it ran to its end.
    stop_signal: str | None = None
    #: Every warning of the model and the run, once each, in the order they came.
    warnings: list[str] = field(default_factory=list)
    #: Natural modes about the static equilibrium (analysis.eigen), or None.
    modes: Any = None

    def summary_rows(self) -> list[tuple[str, str, str, str, str]]:
        """(quantity, line or support point, min, max, unit) rows.

        Each extreme is written ``value @ t s, s m``: the time and (on a line) the arc
        length along that line where it occurred.
        """
        rows = []
        order = list(SUMMARY_QUANTITIES)
        keys = sorted(self.extremes.values, key=lambda k: (order.index(k[0]), ))
        by_where: dict[str, list[tuple[str, str]]] = {}
        for key in keys:
            by_where.setdefault(key[1], []).append(key)
        for where, group in by_where.items():
            for key in group:
                label, unit, scale = SUMMARY_QUANTITIES[key[0]]
                v = self.extremes.values[key]
                if key[0] == "seabed_contact" and v[0] == 0.0 and v[2] == 0.0:
                    continue  # the line never touches the seabed

                rows.append((label, where, _cell(v[0] * scale, v[1], v[4]),
                             _cell(v[2] * scale, v[3], v[5]), unit))
        q = self.quality
        if q is not None:
            rows.append(("time steps halved", "", "", f"{q.halved_steps} of {q.steps} "
                         f"({q.halvings} halvings)", "steps"))
            rows.append(("implausible jumps", "", "", f"{len(q.jumps)}", "output steps"))
        rows.append(("warnings", "", "", f"{len(self.warnings)}", ""))
        if self.modes is not None:
            shown = ", ".join(f"{p:.4g}" for p in self.modes.period[:5])
            rows.append(("natural periods (lowest)", "", "", shown, "s"))
        return rows


@dataclass(frozen=True)
class LineIndex:
    """Where a line's nodes and elements are in the results file, and their arc lengths."""

    name: str
    kind: str
    nodes: NDArray[np.int64]
    node_arc: FloatArray
    elements: slice
    element_arc: FloatArray


def line_indices(built: BuiltModel) -> list[LineIndex]:
    """Every line's nodes, elements (in the file's order: beam lines, then bar lines) and arc
    lengths along the line itself, from 0 at its first node (model-file geometry)."""
    x0 = built.mesh.positions
    out = []
    k = 0
    for ln in built.beam_lines + built.bar_lines:
        seg = np.linalg.norm(x0[ln.elements[:, 1]] - x0[ln.elements[:, 0]], axis=1)
        s = np.concatenate([[0.0], np.cumsum(seg)])
        n_el = len(ln.elements)
        nodes = np.asarray(ln.nodes, dtype=np.int64)
        out.append(LineIndex(ln.name, ln.kind, nodes, s[: len(nodes)],
                             slice(k, k + n_el), 0.5 * (s[:-1] + s[1:])))
        k += n_el
    return out


class Output:
    """The layout of the results file and the per-step values of a built model."""

    def __init__(self, built: BuiltModel, variables: list[str], precision: str) -> None:
        from floatline.model.response import SupportPoints

        self.built = built
        st = built.structure
        self.n_beam = st.beams.n if st.beams is not None else 0
        self.n_bar = st.bars.n if st.bars is not None else 0
        self.n_el = self.n_beam + self.n_bar
        cp = built.coupling
        self.sets = list(cp.sets) if cp is not None else []
        self.n_sub = sum(s.layout.n_sub for s in self.sets)
        self.beam_subs = np.concatenate(
            [np.full(s.layout.n_sub, s.kind == "beam") for s in self.sets]
        ) if self.sets else np.zeros(0, dtype=bool)
        self.lines = line_indices(built)
        self.supports = SupportPoints(built)
        names = list(dict.fromkeys(variables))
        if self.n_sub == 0:
            names = [v for v in names if v not in ("z_rel", "immersed_area")]
        if cp is None:
            names = [v for v in names if v != "hydro_force"]
        if built.system.seabed is None:
            names = [v for v in names if v != "seabed_contact"]
        if not len(self.supports):
            names = [v for v in names if v != "reaction"]
        if self.n_beam == 0:
            names = [v for v in names if v not in ("rotation", "shear_force")]
        self.names = names
        self.precision = precision
        self.static_position: FloatArray | None = None
        self.static_rotation: FloatArray | None = None
        self.frames: FloatArray | None = None
        self.sub_arc = np.zeros(0)

    def set_static(self, state: Any) -> None:
        """Take ``state`` as the static equilibrium: the reference of motions and rotations."""
        from floatline.model.response import line_frames

        self.static_position = state.position.copy()
        self.static_rotation = state.rotation.copy()
        self.frames = line_frames(self.built, self.static_position)

    # ------------------------------------------------------------------ file layout
    def layout(self) -> dict[str, Any]:
        from floatline.coupling import TERMS
        from floatline.model.response import ANGLES, FORCE_COMPONENTS

        b = self.built
        mesh = b.mesh
        x0 = mesh.positions
        coords: dict[str, Any] = {
            "node": np.arange(mesh.n_node),
            "element": np.arange(max(self.n_el, 1)),
            "component": np.array(["x", "y", "z"]),
            "term": np.array(list(TERMS)),
            "end": 2,
            "angle": np.array(list(ANGLES)),
            "force_component": np.array(list(FORCE_COMPONENTS)),
        }
        if len(self.supports):
            coords["support"] = np.arange(len(self.supports))
        if self.n_sub:
            coords["sub_element"] = np.arange(self.n_sub)
        lines = b.beam_lines + b.bar_lines
        el_line = np.concatenate([[ln.name] * len(ln.elements) for ln in lines])
        el_kind = np.concatenate([[ln.kind] * len(ln.elements) for ln in lines])
        conn = np.vstack([ln.elements for ln in lines])
        # arc length along each line, from 0 at its first node; a node shared by two lines
        # (a fairlead) has the arc length of the line it belongs to (node_line)
        node_arc = np.full(mesh.n_node, np.nan)
        el_arc = np.zeros(self.n_el)
        for li in self.lines:
            own = np.array([mesh.node_line[n] == li.name for n in li.nodes])
            node_arc[li.nodes[own]] = li.node_arc[own]
            el_arc[li.elements] = li.element_arc
        static: dict[str, Any] = {
            "initial_position": (("node", "component"), x0, {"units": "m",
                                 "long_name": "node position of the model file"}),
            "element_nodes": (("element", "end"), conn.astype(np.int64),
                              {"long_name": "node numbers of the two element ends"}),
        }
        aux: dict[str, Any] = {
            "node_line": (("node",), np.array(mesh.node_line, dtype=object).astype(str)),
            "node_index": (("node",), np.array(mesh.node_index, dtype=np.int64),
                           {"long_name": "node index along its line"}),
            "node_arc_length": (("node",), node_arc, {"units": "m",
                                "long_name": "arc length along the node's line"}),
            "element_line": (("element",), el_line.astype(str)),
            "element_kind": (("element",), el_kind.astype(str)),
            "element_arc_length": (("element",), el_arc, {"units": "m",
                                   "long_name": "arc length of the element mid-point "
                                   "along its line"}),
        }
        if len(self.supports):
            pts = self.supports.points
            aux["support_label"] = (("support",), np.array([p.label for p in pts]))
            aux["support_kind"] = (("support",), np.array([p.kind for p in pts]))
            aux["support_node"] = (("support",), np.array([p.node for p in pts], np.int64),
                                   {"long_name": "node of the support point"})
            aux["support_line"] = (("support",), np.array([p.line for p in pts]))
        if self.n_sub:
            sub_el = np.concatenate([s.layout.element + (0 if s.kind == "beam" else self.n_beam)
                                     for s in self.sets])
            xi = np.concatenate([s.layout.xi for s in self.sets])
            l0 = np.linalg.norm(x0[conn[sub_el, 1]] - x0[conn[sub_el, 0]], axis=1)
            self.sub_arc = el_arc[sub_el] + (xi - 0.5) * l0
            self.sub_line = el_line[sub_el]
            aux["sub_element_element"] = (("sub_element",), sub_el.astype(np.int64),
                                          {"long_name": "element of the sub-element"})
            aux["sub_element_line"] = (("sub_element",), self.sub_line.astype(str))
            aux["sub_element_arc_length"] = (
                ("sub_element",), self.sub_arc,
                {"units": "m", "long_name": "arc length of the sub-element mid-point along "
                 "its line"})
        from floatline.results import VariableSpec

        specs = []
        for name in self.names:
            dims, units, long_name = VARIABLE_INFO[name]
            attrs: dict[str, Any] = {}
            if name == "reaction":
                attrs["units_of_moments"] = "N m"
            if name == "displacement":
                attrs["reference"] = "static equilibrium (the output step at t = 0)"
            specs.append(VariableSpec(name, dims, units, long_name, self.precision, attrs))
        return {"coords": coords, "variables": specs, "static": static, "aux_coords": aux}

    # ------------------------------------------------------------------ values
    def values(self, state: Any, t: float, static: bool = False) -> dict[str, FloatArray]:
        from floatline.fem import section_forces

        b = self.built
        st = b.structure
        out: dict[str, FloatArray] = {}
        need = set(self.names)
        if "position" in need:
            out["position"] = state.position
        if "displacement" in need:
            ref = self.static_position if self.static_position is not None else st.nodes
            out["displacement"] = state.position - ref
        if "velocity" in need:
            out["velocity"] = state.velocity[:, :3]
        if need & {"effective_tension", "curvature", "bending_moment", "torsion",
                   "shear_force"}:
            ten = np.full(self.n_el, np.nan)
            curv = np.full(self.n_el, np.nan)
            mom = np.full(self.n_el, np.nan)
            tor = np.full(self.n_el, np.nan)
            shear = np.full(self.n_el, np.nan)
            if self.n_beam:
                kin = state.beam if state.beam is not None else st.beams.kinematics(
                    state.position, state.rotation)
                if need & {"curvature", "bending_moment", "torsion", "shear_force"}:
                    f = section_forces(st.beams, kin)
                    ten[: self.n_beam] = f.tension
                    curv[: self.n_beam] = np.max(np.hypot(f.curvature_y, f.curvature_z),
                                                 axis=1)
                    mom[: self.n_beam] = np.max(np.hypot(f.moment_y, f.moment_z), axis=1)
                    tor[: self.n_beam] = f.torsion
                    shear[: self.n_beam] = np.hypot(f.shear_y, f.shear_z)
                else:  # the tension alone: the axial end force
                    ten[: self.n_beam] = st.beams.local_forces(kin)[:, 0]
            if self.n_bar:
                kb = state.bar if state.bar is not None else st.bars.kinematics(state.position)
                ten[self.n_beam:] = kb.tension
            for name, arr in (("effective_tension", ten), ("curvature", curv),
                              ("bending_moment", mom), ("torsion", tor),
                              ("shear_force", shear)):
                if name in need:
                    out[name] = arr
        cp = b.coupling
        if cp is not None and need & set(HYDRO_VARIABLES):
            hs = [cp.last.get(s.kind) for s in self.sets]
            if "z_rel" in need:
                out["z_rel"] = np.concatenate([
                    h.z_rel if h is not None else np.full(s.layout.n_sub, np.nan)
                    for h, s in zip(hs, self.sets, strict=True)])
            if "immersed_area" in need:
                out["immersed_area"] = np.concatenate([
                    h.area if h is not None else np.zeros(s.layout.n_sub)
                    for h, s in zip(hs, self.sets, strict=True)])
            if "hydro_force" in need:
                from floatline.coupling import TERMS

                hf = np.zeros((self.n_el, len(TERMS), 3))
                for h, s in zip(hs, self.sets, strict=True):
                    if h is None:
                        continue
                    off = 0 if s.kind == "beam" else self.n_beam
                    for j, term in enumerate(TERMS):
                        hf[off:off + s.n_el, j] = h.term_forces[term]
                out["hydro_force"] = hf
        if "wave_elevation" in need:
            out["wave_elevation"] = b.sea.elevation(state.position[:, 0], state.position[:, 1],
                                                    t)
        if "rotation" in need:
            from floatline.model.response import rotation_angles

            ref_r = self.static_rotation if self.static_rotation is not None else \
                state.rotation
            frames = self.frames if self.frames is not None else np.broadcast_to(
                np.eye(3), (st.n_node, 3, 3))
            out["rotation"] = rotation_angles(state.rotation, ref_r, frames,
                                              st.rotation_free)
        if "seabed_contact" in need:
            from floatline.model.response import seabed_contact

            out["seabed_contact"] = seabed_contact(b.system, state, static)
        if "reaction" in need:
            out["reaction"] = self.supports.reactions(b.system, state, t, static)
        return out

    def track(self, ex: Extremes, v: dict[str, FloatArray], state: Any, t: float) -> None:
        """Update the running extremes of the summary with one step (NaN ignored)."""
        for li in self.lines:
            el = li.elements
            for name in ("effective_tension", "curvature", "bending_moment", "shear_force"):
                if name in v:
                    ex.update(name, li.name, v[name][el], t, li.element_arc)
            if self.static_position is not None:
                d = state.position[li.nodes] - self.static_position[li.nodes]
                ex.update_columns(("displacement_x", "displacement_y", "displacement_z"),
                                  li.name, d, t, li.node_arc)
            if "rotation" in v and li.kind == "beam":
                ex.update_columns(("roll", "pitch", "yaw"), li.name,
                                  v["rotation"][li.nodes], t, li.node_arc)
            if "seabed_contact" in v:
                ex.update("seabed_contact", li.name,
                          np.linalg.norm(v["seabed_contact"][li.nodes], axis=1), t, li.node_arc)
            if "z_rel" in v and li.kind == "beam" and self.sub_arc.size:
                mine = self.sub_line == li.name
                ex.update("z_rel", li.name, v["z_rel"][mine], t, self.sub_arc[mine])
        if "reaction" in v:
            r = v["reaction"]
            for i, p in enumerate(self.supports.points):
                ex.update("reaction_h", p.label, np.hypot(r[i, 0:1], r[i, 1:2]), t)
                ex.update("reaction_v", p.label, r[i, 2:3], t)


@dataclass
class Progress:
    """Progress reporting hooks (the command line draws a bar with them)."""

    start: Callable[[float], None] = lambda total: None
    update: Callable[[float], None] = lambda t: None
    stop: Callable[[], None] = lambda: None
    message: Callable[[str], None] = lambda text: None
    #: Called once for each warning of the run, as it comes; None: each is re-issued as a
    #: Python warning (:class:`RunWarning`) when the run ends.
    warning: Callable[[str], None] | None = None


class RunWarning(UserWarning):
    """A warning of a run (validity limits, halved steps), issued once each."""


def _static(built: BuiltModel, n_steps: int, options: Any) -> Any:
    """Static equilibrium; with cables, first against soft start springs, then without.

    The springs are removed at once; if that does not converge (cables slack in the first
    solution, whose nodes then have no stiffness of their own), they are scaled down in
    steps (1, 0.1, 0.01, ..., then 0; see :func:`floatline.analysis.static.solve_homotopy`),
    each solution the start of the next.
    """
    from floatline.analysis import solve_static
    from floatline.analysis.static import solve_homotopy

    mesh = built.mesh

    def label(n: int) -> str:
        return f"{mesh.node_line[n]}[{mesh.node_index[n]}]"

    if built.start_system is None:
        return solve_static(built.system, n_steps=n_steps, t=0.0, options=options,
                            node_label=label)
    first = solve_static(built.start_system, n_steps=n_steps, t=0.0, options=options,
                         node_label=label)
    if built.start_scaled is None:
        try:
            final = solve_static(built.system, state=first.state, n_steps=1, t=0.0,
                                 options=options)
        except ConvergenceError:
            final = solve_static(built.system, state=first.state, n_steps=n_steps, t=0.0,
                                 options=options, node_label=label)
    else:
        final = solve_homotopy(lambda s: built.start_scaled(s) if s > 0.0 else built.system,
                               first.state, (0.0,), t=0.0, options=options, start_scale=1.0)
    final.iterations = first.iterations + final.iterations
    return final


def natural_modes_of(built: BuiltModel, state: Any, n_modes: int) -> Any:
    """The ``n_modes`` lowest natural modes about ``state`` (at most the free DOF less one)."""
    from floatline.analysis.eigen import natural_modes

    n_free = int(np.count_nonzero(built.system.free))
    return natural_modes(built.system, state, max(1, min(n_modes, n_free - 1)))


class AccuracyWarning(RunWarning):
    """Some time steps of a run had to be halved: their accuracy is lower."""


class AccuracyError(ConvergenceError):
    """A run finished, but its answer is in doubt (see :mod:`floatline.model.quality`).

    A :class:`~floatline.analysis.ConvergenceError`, so the command line ends with the
    not-converged exit code. ``result`` is the :class:`RunResult` of the run.
    """

    def __init__(self, message: str, result: Any = None) -> None:
        super().__init__(message)
        self.result = result


def _tension(vals: dict[str, FloatArray], state: Any) -> FloatArray | None:
    if "effective_tension" in vals:
        return vals["effective_tension"]
    if state.bar is not None:
        return np.asarray(state.bar.tension)
    return None


def time_scheme(dyn: Any) -> Any:
    """The integrator of ``analysis.dynamic``.

    ``integrator`` left out of the model file (or ``{type: hht}`` without ``alpha``): the
    default, generalized-alpha with ``rho_inf`` =
    :data:`floatline.analysis.dynamic.DEFAULT_RHO_INF` (see docs/fem.md, "Time
    integration"); otherwise the scheme the file names.
    """
    from floatline.analysis import dynamic as _dyn

    spec = dyn.integrator
    explicit = "integrator" in dyn.model_fields_set and (
        spec.type != "hht" or "alpha" in spec.model_fields_set)
    if not explicit:
        return _dyn.TimeScheme.generalized_alpha(_dyn.DEFAULT_RHO_INF)
    if spec.type == "hht":
        return _dyn.TimeScheme.hht(spec.alpha)
    if spec.type == "generalized_alpha":
        return _dyn.TimeScheme.generalized_alpha(spec.rho_inf)
    return _dyn.TimeScheme.newmark()


def stop_signal_name(names: list[str]) -> str | None:
    """The first stop signal received, or None."""
    return names[0] if names else None


def run_built(
    built: BuiltModel,
    path: str | os.PathLike[str],
    *,
    model_text: str | None = None,
    progress: Progress | None = None,
    overwrite: bool = True,
    handle_sigint: bool = True,
    model_warnings: list[str] | None = None,
) -> RunResult:
    """Static equilibrium then (if the model asks for it) the dynamic run, written to ``path``.

    Parameters
    ----------
    built : BuiltModel
    path : str or Path
        The netCDF results file.
    model_text : str, optional
        The model file's text, stored in the results.
    progress : Progress, optional
        Progress hooks.
    overwrite : bool
        Replace an existing results file.
    handle_sigint : bool
        Turn Ctrl-C (SIGINT) and SIGTERM into a clean stop at the end of the step in hand
        (main thread only); a second one aborts.
    model_warnings : list of str, optional
        Warnings of the model file (already shown to the user): counted with the run's and
        stored in the results (``warnings``, ``warning_messages`` attributes).

    Every warning of the run (Python warnings raised while it computes, and the build notes
    of ``built``) is collected, reported once through ``progress.warning`` and stored.
    """
    from floatline.analysis import NewtonOptions, solve_dynamic
    from floatline.analysis.dynamic import StepStart
    from floatline.results import ResultsWriter

    model = built.model
    prog = progress or Progress()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    out = Output(built, list(model.output.variables), model.output.precision)
    lay = out.layout()
    settings = {
        "analysis": model.analysis.model_dump(mode="json"),
        "ramp_duration": built.ramp,
        "frank_omega": built.frank_omega,
    }
    wall0 = _time.perf_counter()
    ex = Extremes()
    mesh = built.mesh

    def label(n: int) -> str:
        return f"{mesh.node_line[n]}[{mesh.node_index[n]}]"

    writer = ResultsWriter(
        path, coords=lay["coords"], variables=lay["variables"], static=lay["static"],
        aux_coords=lay["aux_coords"], model_name=model.name, model_text=model_text,
        settings=settings, overwrite=overwrite, flush_interval=model.output.flush_interval,
        attrs={"description": model.description} if model.description else None,
    )
    stop = threading.Event()
    stop_signal: list[str] = []
    old_handlers: dict[int, Any] = {}
    if handle_sigint and threading.current_thread() is threading.main_thread():
        def on_signal(signum: int, frame: Any) -> None:
            if stop.is_set():
                raise KeyboardInterrupt
            stop.set()
            name = signal.Signals(signum).name
            stop_signal.append(name)
            what = "Ctrl-C" if signum == signal.SIGINT else name
            prog.message(f"{what}: stopping at the end of the step in hand (again to abort)")

        for sig in (signal.SIGINT, signal.SIGTERM):
            old_handlers[sig] = signal.signal(sig, on_signal)
    notes = WarningLog(prog.warning)
    for text in (model_warnings or []):
        notes.known(str(text))
    for text in getattr(built, "notes", []):
        notes.known(str(text))
    catcher = warnings.catch_warnings(record=True)
    caught = catcher.__enter__()
    warnings.simplefilter("always")
    modes: Any = None
    stopped = False
    t_last = 0.0
    n_dyn = 0
    quality: Any = None
    try:
        sopts = NewtonOptions(max_iterations=model.analysis.static.max_iterations,
                              force_tolerance=model.analysis.static.tolerance)
        prog.message("static equilibrium ...")
        static = _static(built, model.analysis.static.load_steps, sopts)
        state = static.state
        out.set_static(state)
        v = out.values(state, 0.0, static=True)
        writer.append(0.0, v)
        writer.flush()
        out.track(ex, v, state, 0.0)
        prog.message(f"static equilibrium: {len(static.iterations)} load steps, "
                     f"{sum(static.iterations)} iterations")
        if model.analysis.eigen is not None:
            modes = natural_modes_of(built, state, model.analysis.eigen.modes)
            prog.message("natural periods: " + ", ".join(f"{p:.4g}" for p in
                                                           modes.period[:6]) + " s")
        notes.take(caught)
        dyn = model.analysis.dynamic
        if dyn is not None and not stop.is_set():
            dt = dyn.time_step
            from floatline.model import quality as _quality

            quality = _quality.for_run(built, dt, v.get("effective_tension"))
            quality.check_output(0.0, state.position, v.get("effective_tension"))
            n_steps = int(round(dyn.duration / dt))
            n_steps = max(n_steps, 1)
            every = max(1, int(round((dyn.output_interval or dt) / dt)))
            scheme = time_scheme(dyn)
            dopts = NewtonOptions(max_iterations=dyn.max_iterations,
                                  force_tolerance=dyn.tolerance, modified=dyn.modified_newton,
                                  lazy_tangent=dyn.lazy_tangent)
            per_step = built.structure.n_node * 8 * 24 + 64
            chunk = int(np.clip(CHUNK_BYTES // per_step, 20, 2000))
            t_end = n_steps * dt
            prog.start(t_end)
            k = 0
            # Warn once per element beyond ±30° to the wave surface (the limit of the
            # upright-section Frank coefficients), at output steps.
            from floatline.loads import ValidityMonitor

            monitor = ValidityMonitor()

            def on_step(s: Any) -> None:
                nonlocal k, t_last
                k += 1
                t = k * dt
                if k % every == 0 or k == n_steps or stop.is_set():
                    built.system.ensure_kinematics(s)
                    vals = out.values(s, t)
                    writer.append(t, vals)
                    out.track(ex, vals, s, t)
                    quality.check_output(t, s.position, _tension(vals, s), label)
                    t_last = t
                    if built.coupling is not None:
                        built.coupling.check_validity(s, t, monitor)
                    notes.take(caught)
                prog.update(t)
                if stop.is_set():
                    raise StopRequested

            k_done = 0
            # how the steps start (predictor, kept factorisation), chosen over the whole run
            start = StepStart.for_predictor(dyn.predictor, dyn.modified_newton)
            while k_done < n_steps:
                k1 = min(n_steps, k_done + chunk)
                events: list[Any] = []
                try:
                    # the piece's history holds its first and last states alone: on_step
                    # writes the output steps as they come
                    hist = solve_dynamic(
                        built.system, k1 * dt, dt, state=state, t_start=k_done * dt,
                        scheme=scheme, options=dopts, output_every=k1 - k_done,
                        solve_initial_acceleration=(k_done == 0), on_step=on_step,
                        events=events, new_history=(k_done == 0), start=start,
                        predictor=dyn.predictor,
                    )
                except StopRequested:
                    stopped = True
                    quality.add_events(events)
                    quality.steps = k
                    quality.predictor_retries = start.retries
                    break
                except ConvergenceError:
                    quality.add_events(events)
                    quality.steps = k + 1
                    quality.not_converged = 1
                    quality.predictor_retries = start.retries
                    raise
                assert hist.state is not None
                state = hist.state
                quality.add_events(events)
                quality.steps = k1
                quality.predictor_retries = start.retries
                if events:
                    prog.message(f"t = {k_done * dt:.4g} ... {k1 * dt:.4g} s: "
                                 f"{len(events)} step halvings (now "
                                 f"{quality.halved_steps} of {k1} time steps halved)")
                k_done = k1
            n_dyn = k
            prog.stop()
        elif stop.is_set():
            stopped = True
    except BaseException:
        if quality is not None and not quality.not_converged:
            quality.interrupted = True
        raise
    finally:
        writer.close()
        for signum, handler in old_handlers.items():
            signal.signal(signum, handler)
        notes.take(caught)
        catcher.__exit__(None, None, None)
        if quality is not None and quality.halvings:
            notes.add(f"{quality.halved_steps} of {quality.steps} time steps were halved "
                      f"({quality.halvings} halvings): their accuracy is lower than the "
                      f"time step's; see quality.* in {path}", AccuracyWarning)
        if not writer.failed:
            attrs = dict(quality.attributes()) if quality is not None else {}
            attrs.update(notes.attributes())
            attrs["stopped_by"] = stop_signal_name(stop_signal) or "None"
            update_attributes(path, attrs)
            if modes is not None:
                write_modes(path, modes)
        notes.flush_deferred()
    result = RunResult(path, writer.n_written, t_last, stopped, _time.perf_counter() - wall0,
                       static.iterations, ex, n_dyn, quality,
                       stop_signal_name(stop_signal), notes.messages, modes)
    if quality is not None:
        ok, why = quality.verdict()
        if not ok:
            dyn = model.analysis.dynamic
            assert dyn is not None
            raise AccuracyError(
                "the results are in doubt: " + "; ".join(why) + f". Try a smaller "
                f"analysis.dynamic.time_step (now {dyn.time_step:g} s; about 1/50 of the "
                "shortest wave or motion period resolves it, docs/timestep.md); the counts "
                f"are the quality.* attributes of {path}", result)
    return result
