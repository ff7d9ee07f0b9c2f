"""Running a built model: static equilibrium, then the dynamic run, results written as they come.

Every output step goes through :class:`floatline.results.ResultsWriter` (crash-safe netCDF4):
a SIGKILL at any moment leaves a file that :func:`floatline.results.open_results` reads with
every step flushed before it. Ctrl-C (SIGINT) asks the run to stop; it stops at the end of
the time step in hand, writes it and closes the file normally. The time stepping is done in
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
from floatline.results.writer import update_attributes

FloatArray = NDArray[np.float64]

#: Bytes of solver history per chunk of steps (the solver keeps a chunk's states).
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
}
HYDRO_VARIABLES = ("z_rel", "immersed_area", "hydro_force")


class StopRequested(Exception):
    """Raised inside the solver's callback to end the run after the step in hand."""


@dataclass
class Extremes:
    """Running extremes of the quantities of the summary table."""

    values: dict[str, list[float]] = field(default_factory=dict)

    def update(self, name: str, lo: float, hi: float, t: float) -> None:
        if not (math.isfinite(lo) or math.isfinite(hi)):
            return
        cur = self.values.get(name)
        if cur is None:
            self.values[name] = [lo, t, hi, t]
            return
        if lo < cur[0]:
            cur[0], cur[1] = lo, t
        if hi > cur[2]:
            cur[2], cur[3] = hi, t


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

    def summary_rows(self) -> list[tuple[str, str, str, str]]:
        """(quantity, min (at t), max (at t), unit) rows."""
        labels = {
            "effective_tension": ("effective tension", "kN", 1e-3),
            "curvature": ("curvature", "1/m", 1.0),
            "bending_moment": ("bending moment", "kN m", 1e-3),
            "displacement_x": ("motion x (from static)", "m", 1.0),
            "displacement_y": ("motion y (from static)", "m", 1.0),
            "displacement_z": ("motion z (from static)", "m", 1.0),
            "z_rel": ("Z_rel, floating lines", "m", 1.0),
        }
        rows = []
        for key, (label, unit, scale) in labels.items():
            v = self.extremes.values.get(key)
            if v is None:
                continue
            rows.append((label, f"{v[0] * scale:.4g} (t = {v[1]:.4g} s)",
                         f"{v[2] * scale:.4g} (t = {v[3]:.4g} s)", unit))
        q = self.quality
        if q is not None:
            rows.append(("time steps halved", "", f"{q.halved_steps} of {q.steps} "
                         f"({q.halvings} halvings)", "steps"))
            rows.append(("implausible jumps", "", f"{len(q.jumps)}", "output steps"))
        return rows


class Output:
    """The layout of the results file and the per-step values of a built model."""

    def __init__(self, built: BuiltModel, variables: list[str], precision: str) -> None:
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
        names = list(dict.fromkeys(variables))
        if self.n_sub == 0:
            names = [v for v in names if v not in ("z_rel", "immersed_area")]
        if cp is None:
            names = [v for v in names if v != "hydro_force"]
        self.names = names
        self.precision = precision
        self.static_position: FloatArray | None = None

    # ------------------------------------------------------------------ file layout
    def layout(self) -> dict[str, Any]:
        from floatline.coupling import TERMS

        b = self.built
        mesh = b.mesh
        x0 = mesh.positions
        coords: dict[str, Any] = {
            "node": np.arange(mesh.n_node),
            "element": np.arange(max(self.n_el, 1)),
            "component": np.array(["x", "y", "z"]),
            "term": np.array(list(TERMS)),
            "end": 2,
        }
        if self.n_sub:
            coords["sub_element"] = np.arange(self.n_sub)
        lines = b.beam_lines + b.bar_lines
        el_line = np.concatenate([[ln.name] * len(ln.elements) for ln in lines])
        el_kind = np.concatenate([[ln.kind] * len(ln.elements) for ln in lines])
        conn = np.vstack([ln.elements for ln in lines])
        # arc length along the structure, line after line (in the order of the file)
        node_arc = np.full(mesh.n_node, np.nan)
        el_arc = np.zeros(self.n_el)
        offset = 0.0
        order = {id(ln): k for k, ln in enumerate(lines)}
        starts = np.cumsum([0] + [len(ln.elements) for ln in lines])
        for ln in mesh.lines:
            seg = np.linalg.norm(x0[ln.elements[:, 1]] - x0[ln.elements[:, 0]], axis=1)
            s = offset + np.concatenate([[0.0], np.cumsum(seg)])
            fresh = np.isnan(node_arc[ln.nodes])
            node_arc[ln.nodes[fresh]] = s[: len(ln.nodes)][fresh]
            k = order[id(ln)]
            el_arc[starts[k]:starts[k + 1]] = 0.5 * (s[:-1] + s[1:])
            offset = float(s[-1])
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
                                "long_name": "arc length along the structure"}),
            "element_line": (("element",), el_line.astype(str)),
            "element_kind": (("element",), el_kind.astype(str)),
            "element_arc_length": (("element",), el_arc, {"units": "m",
                                   "long_name": "arc length of the element mid-point"}),
        }
        if self.n_sub:
            sub_el = np.concatenate([s.layout.element + (0 if s.kind == "beam" else self.n_beam)
                                     for s in self.sets])
            xi = np.concatenate([s.layout.xi for s in self.sets])
            l0 = np.linalg.norm(x0[conn[sub_el, 1]] - x0[conn[sub_el, 0]], axis=1)
            aux["sub_element_element"] = (("sub_element",), sub_el.astype(np.int64),
                                          {"long_name": "element of the sub-element"})
            aux["sub_element_arc_length"] = (
                ("sub_element",), el_arc[sub_el] + (xi - 0.5) * l0,
                {"units": "m", "long_name": "arc length of the sub-element mid-point"})
        from floatline.results import VariableSpec

        specs = []
        for name in self.names:
            dims, units, long_name = VARIABLE_INFO[name]
            specs.append(VariableSpec(name, dims, units, long_name, self.precision))
        return {"coords": coords, "variables": specs, "static": static, "aux_coords": aux}

    # ------------------------------------------------------------------ values
    def values(self, state: Any, t: float) -> dict[str, FloatArray]:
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
        if need & {"effective_tension", "curvature", "bending_moment", "torsion"}:
            ten = np.full(self.n_el, np.nan)
            curv = np.full(self.n_el, np.nan)
            mom = np.full(self.n_el, np.nan)
            tor = np.full(self.n_el, np.nan)
            if self.n_beam:
                kin = state.beam if state.beam is not None else st.beams.kinematics(
                    state.position, state.rotation)
                f = section_forces(st.beams, kin)
                ten[: self.n_beam] = f.tension
                curv[: self.n_beam] = np.max(np.hypot(f.curvature_y, f.curvature_z), axis=1)
                mom[: self.n_beam] = np.max(np.hypot(f.moment_y, f.moment_z), axis=1)
                tor[: self.n_beam] = f.torsion
            if self.n_bar:
                kb = state.bar if state.bar is not None else st.bars.kinematics(state.position)
                ten[self.n_beam:] = kb.tension
            for name, arr in (("effective_tension", ten), ("curvature", curv),
                              ("bending_moment", mom), ("torsion", tor)):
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
        return out

    def track(self, ex: Extremes, v: dict[str, FloatArray], state: Any, t: float) -> None:
        """Update the running extremes of the summary with one step (NaN ignored)."""

        def rng(a: FloatArray) -> tuple[float, float]:
            if a.size == 0:
                return math.nan, math.nan
            return float(np.fmin.reduce(a, axis=None)), float(np.fmax.reduce(a, axis=None))

        for name in ("effective_tension", "curvature", "bending_moment"):
            if name in v:
                ex.update(name, *rng(v[name]), t)
        if "z_rel" in v:
            # the immersion range of the floating (beam) lines; cables hang deep
            ex.update("z_rel", *rng(v["z_rel"][self.beam_subs]), t)
        ref = self.static_position
        if ref is not None:
            d = state.position - ref
            lo = np.fmin.reduce(d, axis=0)
            hi = np.fmax.reduce(d, axis=0)
            for k, c in enumerate("xyz"):
                ex.update(f"displacement_{c}", float(lo[k]), float(hi[k]), t)


@dataclass
class Progress:
    """Progress reporting hooks (the command line draws a bar with them)."""

    start: Callable[[float], None] = lambda total: None
    update: Callable[[float], None] = lambda t: None
    stop: Callable[[], None] = lambda: None
    message: Callable[[str], None] = lambda text: None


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


class AccuracyWarning(UserWarning):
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
    return _dyn.TimeScheme.newmark()


def run_built(
    built: BuiltModel,
    path: str | os.PathLike[str],
    *,
    model_text: str | None = None,
    progress: Progress | None = None,
    overwrite: bool = True,
    handle_sigint: bool = True,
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
        Turn Ctrl-C into a clean stop at the end of the step in hand (main thread only).
    """
    from floatline.analysis import NewtonOptions, solve_dynamic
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
    stop = threading.Event()
    old_handler: Any = None
    if handle_sigint and threading.current_thread() is threading.main_thread():
        def on_sigint(signum: int, frame: Any) -> None:
            if stop.is_set():
                raise KeyboardInterrupt
            stop.set()
            prog.message("Ctrl-C: stopping at the end of the step in hand (again to abort)")

        old_handler = signal.signal(signal.SIGINT, on_sigint)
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
        out.static_position = state.position.copy()
        v = out.values(state, 0.0)
        writer.append(0.0, v)
        writer.flush()
        out.track(ex, v, state, 0.0)
        prog.message(f"static equilibrium: {len(static.iterations)} load steps, "
                     f"{sum(static.iterations)} iterations")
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
                                  force_tolerance=dyn.tolerance, modified=dyn.modified_newton)
            per_step = built.structure.n_node * 8 * 24 + 64
            chunk = int(np.clip(CHUNK_BYTES // per_step, 20, 2000))
            t_end = n_steps * dt
            prog.start(t_end)
            k = 0
            # Seed §5: warn once per element beyond ±30° to the wave surface (output steps).
            from floatline.loads import ValidityMonitor

            monitor = ValidityMonitor()

            def callback(s: Any) -> None:
                nonlocal k, t_last
                k += 1
                t = k * dt
                if k % every == 0 or k == n_steps or stop.is_set():
                    vals = out.values(s, t)
                    writer.append(t, vals)
                    out.track(ex, vals, s, t)
                    quality.check_output(t, s.position, _tension(vals, s), label)
                    t_last = t
                    if built.coupling is not None:
                        built.coupling.check_validity(s, t, monitor)
                prog.update(t)
                if stop.is_set():
                    raise StopRequested

            k_done = 0
            while k_done < n_steps:
                k1 = min(n_steps, k_done + chunk)
                events: list[Any] = []
                try:
                    hist = solve_dynamic(
                        built.system, k1 * dt, dt, state=state, t_start=k_done * dt,
                        scheme=scheme, options=dopts, output_every=1,
                        solve_initial_acceleration=(k_done == 0), callback=callback,
                        events=events,
                    )
                except StopRequested:
                    stopped = True
                    quality.add_events(events)
                    quality.steps = k
                    break
                except ConvergenceError:
                    quality.add_events(events)
                    quality.steps = k + 1
                    quality.not_converged = 1
                    raise
                assert hist.state is not None
                state = hist.state
                quality.add_events(events)
                quality.steps = k1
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
        if old_handler is not None:
            signal.signal(signal.SIGINT, old_handler)
        if quality is not None:
            update_attributes(path, quality.attributes())
    result = RunResult(path, writer.n_written, t_last, stopped, _time.perf_counter() - wall0,
                       static.iterations, ex, n_dyn, quality)
    if quality is not None:
        ok, why = quality.verdict()
        if quality.halvings:
            text = (f"{quality.halved_steps} of {quality.steps} time steps were halved "
                    f"({quality.halvings} halvings): their accuracy is lower than the time "
                    f"step's; see quality.* in {path}")
            prog.message(f"warning: {text}")
            warnings.warn(text, AccuracyWarning, stacklevel=2)
        if not ok:
            dyn = model.analysis.dynamic
            assert dyn is not None
            raise AccuracyError(
                "the results are in doubt: " + "; ".join(why) + f". Try a smaller "
                f"analysis.dynamic.time_step (now {dyn.time_step:g} s; about 1/50 of the "
                "shortest wave or motion period resolves it); the counts are the quality.* "
                f"attributes of {path}", result)
    return result
