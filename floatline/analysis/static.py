"""Static equilibrium by Newton-Raphson with load incrementation and line search.

The load factor ``lambda`` goes from 0 to 1 in steps; gravity, point loads, prescribed
offsets and (through ``load_factor``) the extra-terms hook (buoyancy, current) are scaled by
it. In each step Newton iterations solve ``f_ext(lambda) - f_int(u) = 0`` with the
consistent tangent ``K = K_struct + K_load-correction``. A step that does not converge is
halved (down to ``min_step``); then :class:`ConvergenceError` says at which load factor,
after how many iterations, and with which residual it stopped.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import NDArray

from floatline.analysis.newton import ConvergenceError, NewtonOptions, Norms, correction_norms
from floatline.fem.assembly import SingularMatrixError
from floatline.fem.bar import CollapsedElementError
from floatline.fem.structure import State
from floatline.fem.system import Evaluation, FESystem

FloatArray = NDArray[np.float64]
log = logging.getLogger(__name__)


@dataclass
class StaticResult:
    """Outcome of a static analysis.

    Attributes
    ----------
    state : State
        The equilibrium state (with its element kinematics).
    load_factors : list of float
        Accepted load factors.
    iterations : list of int
        Newton iterations per accepted step.
    cuts : int
        Number of step halvings.
    """

    state: State
    load_factors: list[float] = field(default_factory=list)
    iterations: list[int] = field(default_factory=list)
    cuts: int = 0


def _norms(system: FESystem, ev: Evaluation, du: FloatArray | None) -> Norms:
    free = system.free
    r = ev.residual[free]
    # over all DOF, so that reactions (prescribed offsets, supports) set the force scale
    # ... and the separate loads' norms, which do not vanish when weight and buoyancy balance
    ref = max(float(np.linalg.norm(ev.f_ext)), float(np.linalg.norm(ev.f_int)), ev.load_norm)
    t, rot = correction_norms(du, free) if du is not None else (np.inf, np.inf)
    return Norms(float(np.linalg.norm(r)), ref, t, rot)


def newton_static(
    system: FESystem,
    state: State,
    t: float,
    load_factor: float,
    options: NewtonOptions,
) -> tuple[bool, int, Norms]:
    """Newton iterations at one load factor, in place on ``state``.

    Returns (converged, iterations, last norms).
    """
    asm = system.assembler
    free = system.free
    try:
        ev = system.evaluate(state, t, load_factor)
    except CollapsedElementError:
        return False, 0, Norms(np.inf, 0.0, np.inf, np.inf)
    du: FloatArray | None = None
    fac = None
    norms = _norms(system, ev, None)
    for it in range(1, options.max_iterations + 1):
        r = np.where(free, ev.residual, 0.0)
        if fac is None or not options.modified:
            try:
                fac = asm.factorize(asm.assemble(ev.stiffness))
            except SingularMatrixError as exc:
                log.debug("singular tangent at load factor %g: %s", load_factor, exc)
                return False, it, norms
        du = np.where(free, fac.solve(r), 0.0)
        if not np.all(np.isfinite(du)):
            return False, it, norms
        if float(np.max(np.abs(du.reshape(-1, 6)[:, :3]))) > system.length_scale:
            # a correction larger than the structure itself: diverging (or a mechanism)
            return False, it, replace(norms, translation=correction_norms(du, free)[0])
        g0 = float(du @ r)
        trial = state.copy()
        system.apply_increment(trial, du)
        if not _finite(trial):
            return False, it, norms
        try:
            ev_new = system.evaluate(trial, t, load_factor)
        except CollapsedElementError:
            return False, it, norms
        s = 1.0
        if options.line_search and g0 > 0.0:
            # energy line search (Crisfield 1991, sec. 9.3): shorten the step while it
            # overshoots, i.e. while g(s) = du . r(u + s du) is strongly negative
            for _ in range(4):
                g = float(du @ np.where(free, ev_new.residual, 0.0))
                if g >= -0.8 * g0:
                    break
                s = float(np.clip(s * g0 / (g0 - g), 0.1 * s, 0.9 * s))
                trial = state.copy()
                system.apply_increment(trial, s * du)
                try:
                    ev_new = system.evaluate(trial, t, load_factor)
                except CollapsedElementError:
                    return False, it, norms
        _copy_into(state, trial)
        ev = ev_new
        norms = _norms(system, ev, s * du)
        if norms.converged(options, system.length_scale, system.rotation_scale):
            return True, it, norms
        if not np.isfinite(norms.residual):
            return False, it, norms
    return False, options.max_iterations, norms


DOF_NAMES = ("ux", "uy", "uz", "rx", "ry", "rz")


def weakest_dofs(system: FESystem, state: State, t: float, load_factor: float,
                 node_label: Callable[[int], str] | None = None, n: int = 3) -> str:
    """The free DOF that dominate the softest mode of the static tangent, as text.

    Two steps of inverse iteration on the tangent with a diagonal scaling
    ``D = |diag K|``: ``(K + eps D) x = D b`` (``eps = 1e-10``, ``b`` uniform over the free
    DOF) makes ``x`` the (near-)null vector of K when K is (nearly) singular; the DOF with
    the largest ``|x_i| sqrt(D_i)`` are named, with the Rayleigh quotient
    ``x^T K x / x^T D x`` (about 0 for a mechanism).
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as sla

    label = node_label or (lambda k: f"node {k}")
    try:
        ev = system.evaluate(state, t, load_factor)
        rows, cols, vals = [], [], []
        for name, mats in ev.stiffness:
            if mats is None:
                continue
            dofs = system.groups[name]
            m = dofs.shape[1]
            rows.append(np.repeat(dofs, m, axis=1).ravel())
            cols.append(np.tile(dofs, (1, m)).ravel())
            vals.append(np.asarray(mats).reshape(-1))
        nd = system.n_dof
        k = sp.csc_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                          shape=(nd, nd))
    except Exception as exc:  # noqa: BLE001 - the probe must not hide the real error
        return f"(not found: {exc})"
    free = np.flatnonzero(system.free)
    kf = k[free][:, free]
    d = np.abs(kf.diagonal())
    d = np.where(d > 0.0, d, max(float(np.max(d, initial=0.0)), 1.0) * 1e-12)
    try:
        lu = sla.splu((kf + 1e-10 * sp.diags(d)).tocsc())
        x = np.ones(free.size)
        for _ in range(2):
            x = lu.solve(d * x)
            x /= max(float(np.max(np.abs(x))), 1e-300)
    except Exception as exc:  # noqa: BLE001
        return f"(not found: {exc})"
    amp = np.abs(x) * np.sqrt(d)
    quotient = float(x @ (kf @ x)) / max(float(x @ (d * x)), 1e-300)
    top = np.argsort(-amp)[:n]
    parts = [f"{label(int(free[i]) // 6)} {DOF_NAMES[int(free[i]) % 6]}" for i in top]
    return ", ".join(parts) + f" (stiffness ratio of that mode {quotient:.2g})"


def _finite(state: State) -> bool:
    return bool(np.all(np.isfinite(state.position)) and np.all(np.isfinite(state.rotation)))


def _copy_into(dst: State, src: State) -> None:
    dst.position[...] = src.position
    dst.rotation[...] = src.rotation
    dst.beam = src.beam
    dst.bar = src.bar
    dst.time = src.time
    dst.balance = src.balance


def solve_static(
    system: FESystem,
    state: State | None = None,
    n_steps: int = 10,
    t: float = 0.0,
    options: NewtonOptions | None = None,
    min_step: float = 1e-4,
    node_label: Callable[[int], str] | None = None,
) -> StaticResult:
    """Static equilibrium with the loads ramped from 0 to 1 in ``n_steps`` increments.

    Parameters
    ----------
    system : FESystem
    state : State or None
        Start state (default: undeformed). Not modified.
    n_steps : int
        Initial number of load increments (steps grow again after easy convergence).
    t : float
        Time at which prescribed displacements and time-dependent loads are taken [s].
    options : NewtonOptions
    min_step : float
        Smallest load-factor increment before giving up.
    node_label : callable or None
        ``node_label(node) -> str`` names nodes in the error message (default "node i").
    """
    if n_steps < 1:
        raise ValueError(f"n_steps = {n_steps!r}: expected at least 1")
    opts = options or NewtonOptions()
    st = state.copy() if state is not None else system.initial_state()
    system.stop_dynamic()  # an equilibrium has no motion history (no radiation memory)
    st.velocity[...] = 0.0
    st.acceleration[...] = 0.0
    st.balance = None  # a dynamic step's balance does not belong to the static state
    result = StaticResult(state=st)
    lam = 0.0
    dlam = 1.0 / n_steps
    base = dlam
    while lam < 1.0 - 1e-12:
        step = min(dlam, 1.0 - lam)
        trial = st.copy()
        system.apply_prescribed(trial, t, scale=lam + step, kinematics=False)
        ok, its, norms = newton_static(system, trial, t, lam + step, opts)
        if not ok and not opts.line_search:
            trial = st.copy()
            system.apply_prescribed(trial, t, scale=lam + step, kinematics=False)
            ok, its, norms = newton_static(
                system, trial, t, lam + step, replace(opts, line_search=True)
            )
        if ok:
            lam += step
            _copy_into(st, trial)
            result.load_factors.append(lam)
            result.iterations.append(its)
            if its <= opts.max_iterations // 4:
                dlam = min(2.0 * dlam, max(base, dlam))
        else:
            result.cuts += 1
            dlam = step / 2.0
            log.info(
                "static step to load factor %.4g failed (%s); halving", lam + step, norms.describe()
            )
            if dlam < min_step:
                weak = weakest_dofs(system, trial, t, lam + step, node_label)
                raise ConvergenceError(
                    f"static equilibrium did not converge: stuck at load factor {lam:.6g} "
                    f"(trying {lam + step:.6g}) after {its} iterations and {result.cuts} step "
                    f"halvings; {norms.describe()}. The tangent is weakest at {weak}: if that "
                    "is a mechanism (nothing holds those DOF), add a spring (`springs`) or a "
                    "support (`supports`) there; a straight line of circular section needs "
                    "its roll (rotation about its axis) held at one node. Otherwise try more "
                    "load steps (analysis.static.load_steps in the model file, n_steps here) "
                    "or more iterations (analysis.static.max_iterations)."
                )
    system.evaluate(st, t, 1.0, matrices=False)
    return result


def solve_homotopy(
    make_system: Callable[[float], FESystem],
    state: State,
    scales: Sequence[float],
    t: float = 0.0,
    options: NewtonOptions | None = None,
    max_cuts: int = 16,
    start_scale: float | None = None,
) -> StaticResult:
    """Equilibrium at full load while a parameter ``s`` of the system goes through ``scales``.

    ``make_system(s)`` gives the system at ``s`` (e.g. auxiliary start springs times ``s``,
    ``s = 0`` the real system); each equilibrium is the start of the next. A step from ``s0``
    to ``s1`` that does not converge is split at the geometric mean (the arithmetic mean
    when ``s1 = 0``: then at ``s0 / 10``), up to ``max_cuts`` times in all. ``start_scale``
    is the ``s`` at which ``state`` is in equilibrium (None: not in equilibrium).
    """
    opts = options or NewtonOptions()
    st = state.copy()
    result = StaticResult(state=st)
    todo = list(scales)
    s0 = start_scale
    cuts = 0
    while todo:
        s1 = todo[0]
        system = make_system(s1)
        trial = st.copy()
        system.apply_prescribed(trial, t, scale=1.0, kinematics=False)
        ok, its, norms = newton_static(system, trial, t, 1.0, opts)
        if not ok and not opts.line_search:
            trial = st.copy()
            system.apply_prescribed(trial, t, scale=1.0, kinematics=False)
            ok, its, norms = newton_static(system, trial, t, 1.0, replace(opts, line_search=True))
        if ok:
            _copy_into(st, trial)
            result.iterations.append(its)
            result.load_factors.append(1.0)
            todo.pop(0)
            s0 = s1
            continue
        cuts += 1
        result.cuts = cuts
        if s0 is None or cuts > max_cuts:
            raise ConvergenceError(
                f"static equilibrium did not converge while the start springs were taken away "
                f"(at {s1:.3g} times their value, after {cuts} cuts); {norms.describe()}"
            )
        mid = (s0 * s1) ** 0.5 if s1 > 0.0 else s0 / 10.0
        todo.insert(0, mid)
    make_system(0.0).evaluate(st, t, 1.0, matrices=False)
    return result
