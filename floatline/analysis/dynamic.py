"""Dynamic time-domain analysis: Newmark (average acceleration) and HHT-alpha.

Equilibrium at the end of a step, HHT form (Hilber, Hughes & Taylor 1977) with
``alpha`` in [-1/3, 0] (``alpha = 0`` is the trapezoidal Newmark rule)::

    M a_{n+1} + (1 + alpha) g_{n+1} - alpha g_n = 0,   g = f_int(u) + C v - f_ext(t)
    beta = (1 - alpha)^2 / 4,   gamma = 1/2 - alpha

with the Newmark relations ``a_{n+1} = (du - dt v_n - dt^2 (1/2 - beta) a_n) / (beta dt^2)``
and ``v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1})`` for the step increment ``du``.
Newton iterations on ``du`` use the effective tangent
``K_eff = M / (beta dt^2) + (1 + alpha) gamma / (beta dt) C + (1 + alpha) K``. M, C, K and
``f_ext`` are re-evaluated at every iteration, so state-dependent (immersion-dependent)
added mass and damping from the extra-terms hook enter both the residual and the tangent.

Rotations: the rotational part of ``du`` is the sum of the spatial incremental rotation
vectors of the step's iterations (each applied exactly, ``R <- exp(skew(dtheta)) R``);
angular velocity and acceleration are spatial (global axes) and the gyroscopic term
``omega x J omega`` is neglected, appropriate for slender lines where rotary inertia is
small.

A step that does not converge within ``max_iterations`` is redone as two half steps,
recursively up to ``max_halvings`` times; every halving is reported in ``events``.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from floatline.analysis.newton import ConvergenceError, NewtonOptions, Norms
from floatline.analysis.step_arithmetic import iterate_motion, masked_correction, step_residual
from floatline.fem.assembly import Factorization, SingularMatrixError
from floatline.fem.bar import CollapsedElementError
from floatline.fem.structure import State, StepBalance
from floatline.fem.system import Evaluation, FESystem

FloatArray = NDArray[np.float64]
log = logging.getLogger(__name__)

#: High-frequency spectral radius of the default scheme (generalized-alpha), see docs/fem.md.
DEFAULT_RHO_INF = 0.15


@dataclass(frozen=True)
class TimeScheme:
    """Generalized-alpha parameters (Chung & Hulbert 1993); HHT-alpha and Newmark are cases.

    The equilibrium of a step is taken at the intermediate points ``n+1-alpha_m`` (inertia)
    and ``n+1-alpha_f`` (the rest) with ``alpha_f = -alpha``::

        (1 - alpha_m) M a_{n+1} + alpha_m M a_n + (1 + alpha) g_{n+1} - alpha g_n = 0
        gamma = 1/2 - alpha_m - alpha,   beta = (1 - alpha_m - alpha)^2 / 4

    ``alpha_m = 0`` is HHT-alpha (``alpha`` in [-1/3, 0]); ``alpha = alpha_m = 0`` Newmark's
    average-acceleration rule. :meth:`generalized_alpha` sets both from the spectral radius
    at infinite frequency ``rho_inf``: ``alpha_m = (2 rho - 1)/(rho + 1)``,
    ``alpha_f = rho/(rho + 1)``; second-order accurate, unconditionally stable, with the least
    low-frequency dissipation for a given high-frequency one.

    Attributes
    ----------
    alpha : float
        ``-alpha_f``; HHT's alpha when ``alpha_m = 0`` (more negative damps high
        frequencies more).
    alpha_m : float
        The inertia weight; 0 for HHT and Newmark.
    """

    alpha: float = 0.0
    alpha_m: float = 0.0

    def __post_init__(self) -> None:
        if self.alpha_m == 0.0:
            if not -1.0 / 3.0 - 1e-12 <= self.alpha <= 0.0:
                raise ValueError(f"alpha = {self.alpha!r}: expected in [-1/3, 0] (HHT)")
        elif not (self.alpha_m <= -self.alpha + 1e-12 and -self.alpha <= 0.5 + 1e-12
                  and self.alpha <= 0.0):
            raise ValueError(
                f"alpha_m = {self.alpha_m!r}, alpha_f = {-self.alpha!r}: expected "
                "alpha_m <= alpha_f <= 1/2 (unconditionally stable generalized-alpha)"
            )

    @property
    def beta(self) -> float:
        return (1.0 - self.alpha_m - self.alpha) ** 2 / 4.0

    @property
    def gamma(self) -> float:
        return 0.5 - self.alpha_m - self.alpha

    @property
    def rho_inf(self) -> float:
        """Spectral radius of the amplification matrix at ``omega dt -> inf`` [-]."""
        if self.alpha_m == 0.0:
            return (1.0 + self.alpha) / (1.0 - self.alpha)
        return -self.alpha / (1.0 + self.alpha)

    def describe(self) -> str:
        if self.alpha_m != 0.0:
            return f"generalized-alpha, rho_inf = {self.rho_inf:.3g}"
        if self.alpha == 0.0:
            return "Newmark (average acceleration)"
        return f"HHT, alpha = {self.alpha:.3g}"

    @classmethod
    def newmark(cls) -> TimeScheme:
        """Average acceleration (trapezoidal) rule: beta = 1/4, gamma = 1/2."""
        return cls(0.0)

    @classmethod
    def hht(cls, alpha: float = -0.05) -> TimeScheme:
        return cls(alpha)

    @classmethod
    def generalized_alpha(cls, rho_inf: float = DEFAULT_RHO_INF) -> TimeScheme:
        """Chung & Hulbert's scheme with high-frequency spectral radius ``rho_inf`` in [0, 1]."""
        if not 0.0 <= rho_inf <= 1.0:
            raise ValueError(f"rho_inf = {rho_inf!r}: expected in [0, 1]")
        return cls(-rho_inf / (rho_inf + 1.0), (2.0 * rho_inf - 1.0) / (rho_inf + 1.0))


@dataclass(frozen=True)
class StepEvent:
    """A reported incident during time stepping."""

    time: float
    dt: float
    message: str


@dataclass
class TimeHistory:
    """Stored response.

    Attributes
    ----------
    time : (n_out,)
    position : (n_out, n_node, 3)
    rotation : (n_out, n_node, 3, 3)
    velocity, acceleration : (n_out, n_node, 6)
    iterations : list of int
        Newton iterations of every (sub)step taken.
    events : list of StepEvent
        Step halvings and other incidents.
    state : State
        The final state.
    friction_reverts : int
        Iterations whose correction from the seabed friction's exact tangent raised the
        residual and were evaluated again with its secant (NewtonOptions.exact_friction).
    predictor_retries : int
        Steps that did not converge from an extrapolating predictor chosen by "auto" and
        were taken again from the last velocity, at the same Δt, before any halving.
    """

    time: FloatArray
    position: FloatArray
    rotation: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    iterations: list[int] = field(default_factory=list)
    events: list[StepEvent] = field(default_factory=list)
    state: State | None = None
    friction_reverts: int = 0
    predictor_retries: int = 0


#: Start of the Newton iterations of a step (:func:`predicted_increment`): the last
#: displacement ("displacement"), the last velocity continued ("velocity"), constant
#: acceleration ("acceleration", which can jump to a wrong root when unresolved stiff modes
#: carry large accelerations), the acceleration's rate from the last step added ("jerk"),
#: or, the default, one of "velocity", "acceleration" and "jerk" step by step by what they
#: cost ("auto", :class:`StepStart`; a step that fails counts heavily against its
#: predictor). "displacement" is the most robust when unresolved modes also carry large
#: velocities.

PREDICTORS = ("auto", "displacement", "velocity", "acceleration", "jerk")

#: The seabed friction's exact tangent is taken once a step's correction is within this
#: many times the displacement tolerance (NewtonOptions.exact_friction). Measured with the
#: model files' modified Newton, iterations per step for 1, 10, 100 and 1000: fish-farm
#: ring 4.70, 3.92, 3.78, 3.69; pipe on four slack chains 6.70, 5.22, 5.04, 5.38 (the secant
#: alone: 7.73 and 11.10).
FRICTION_SWITCH = 100.0


#: An iteration is lazy (NewtonOptions.lazy_tangent: the residual alone, the correction
#: from the step's last factorisation) only after a correction within this many times the
#: displacement tolerance. A step's first correction is 140 (median) and at most 1900 times
#: the tolerance where the next iterate converges, over 60 s of the ``vs-moordyn`` pipe
#: with and without chains; the counts of evaluations were the same from 1e3 to 1e6.
#: Nor after an evaluation in which a node touched the seabed: the friction's tangent
#: changes by orders of magnitude as a node's sliding speed passes the slip velocity, and
#: the correction from the last iterate's factorisation then misjudges the error left. On
#: the chain dragged over the bed (``tests/test_seabed_friction_tangent.py``) lazy
#: iterations there ended 0.6 to 0.9 mm from the run converged to 1e-12, against 0.02 to
#: 0.16 mm without them, and one step of the modified-Newton run with the secant was halved.
LAZY_SWITCH = 1.0e4


def lazy_class(size: float) -> int | None:
    """The decade of a correction ``size`` (in displacement tolerances) whose lazy
    iterations :class:`StepStart` records apart: 0 below 10, 1 below 100, 2 below 1000, 3 up
    to :data:`LAZY_SWITCH`; None above it. How often a lazy iteration ends the step depends
    on this size, and differently from model to model. Measured before lazy iterations were
    kept off the seabed: over 30 s of the fish-farm ring 64 % of them did after a correction
    below 3 tolerances, 2 % after one of 300 to 1000; on the ``vs-moordyn`` pipe with chains
    100 % after 100 to 300. Those models now take none (their moorings touch the bed at
    every evaluation); on the shipped models clear of the bed (the hose, the pontoon) and
    the ``vs-moordyn`` pipe alone 97 to 100 % end the step, so the record seldom closes a
    class there."""
    if not size <= LAZY_SWITCH:
        return None
    return min(3, max(0, int(math.floor(math.log10(max(size, 1.0))))))


#: The predictors "auto" chooses between (see :class:`StepStart`).
AUTO_PREDICTORS = ("velocity", "acceleration", "jerk")

#: ... but "jerk" only after a step in which no node touched the seabed: contact and
#: friction make the acceleration jump (a node that lands, stops or turns), and the
#: acceleration's rate from the last step then extrapolates a jump. On a chain of bars
#: dragged over the bed (stick and slip, ``tests/test_seabed_friction_tangent.py``) "auto"
#: with "jerk" open on every step ended 1.7 mm from the run converged to 1e-12, against
#: 0.05 mm without it, for no fewer iterations.


@dataclass(frozen=True)
class Start:
    """How one step starts: its predictor, and whether its first iteration reuses the kept
    factorisation (modified Newton) or factorises a fresh tangent."""

    predictor: str
    keep: bool


@dataclass
class StepStart:
    """How each step starts, chosen by what the steps so far cost.

    Two choices change how many evaluations a step needs and what each costs, and neither
    is the better one on every model:

    * the predictor (:func:`predicted_increment`): "acceleration" (constant acceleration
      over the step) and "jerk" (its rate added) start closer to the solution where the
      waves drive the line (on the ``vs-moordyn`` pipe with four chains 1336 and 1327
      evaluations against 1704 with "velocity" over 60 s; on ``examples/hose.yaml``
      1642 and 1451 against 1765), "velocity" where moorings slide on the seabed (the
      fish-farm ring 5142 against 5345 and 5457), all with modified Newton; "jerk" is open
      only after a step in which no node touched the seabed (:attr:`last_contact`);
    * modified Newton (Bathe, *Finite Element Procedures*, 8.4): the first iteration on the
      last step's factorised tangent saves its tangent and factorisation, but its correction
      is poorer (in one run of the ``vs-moordyn`` pipe alone with the velocity predictor,
      the steps started on a fresh tangent took 2.27 evaluations on average, those on the
      kept one 2.84).

    Each start (predictor × kept or fresh) keeps the mean cost of its last :attr:`window`
    steps (a start taken only as a probe then follows a change in a few probes), priced in
    evaluations with a tangent:

        n_t (1 + c_f) + (n - n_t) c_r,

    for n evaluations of which n_t with a tangent (and its assembly and factorisation), c_r
    the cost of an evaluation without the tangent and c_f that of the assembly and
    factorisation, relative to an evaluation with it (about 0.85 and 0.25 on the shipped
    examples). A step that fails (it is then halved) counts as ``failure_cost`` evaluations
    with a tangent more.

    Every start is tried three times first; then the cheapest is taken, and every
    :attr:`probe_every` steps of choice one of the other open starts, in their fixed order,
    so that the choice follows the run (the ramp, the sea). Only counts enter: a run repeats
    exactly.

    A third choice is made iteration by iteration: the lazy iteration
    (NewtonOptions.lazy_tangent). One that ends the step saves ``1 - c_r + c_f``, one that
    does not costs ``c_r`` (the iterate is evaluated again with its tangent): it pays while
    more than ``c_r / (1 + c_f)`` of them end the step (0.68). The outcomes of the last
    :attr:`window` are kept per size class of the correction before (:func:`lazy_class`,
    :meth:`lazy_open`); a class whose last one failed and whose share is below that is taken
    only every :attr:`probe_every` chances, so that it comes back when the run changes. A
    longer record takes more of them: over 120 s (1200 steps) of ``hose-200``, where 96 % of
    the lazy iterations end the step, one of 20 left 183 chances untaken instead of 418 and
    factorised 1449 times instead of 1655, but the positions after 60 s were then 1.1 mm
    from a run converged to 1e-11, against 0.52 mm with 4: the record stays short.
    """

    predictors: tuple[str, ...] = AUTO_PREDICTORS
    modified: bool = True
    residual_only_cost: float = 0.85
    factorisation_cost: float = 0.25
    failure_cost: float = 25.0
    window: int = 4
    probe_every: int = 25
    recent: dict[Start, list[float]] = field(default_factory=dict)
    counts: dict[Start, int] = field(default_factory=dict)
    steps: int = 0
    probes: int = 0
    #: the acceleration (n_dof,) at the start of the last accepted step and that step's
    #: Δt: the rate of change of the acceleration for the "jerk" predictor
    last_acceleration: FloatArray | None = None
    last_dt: float = 0.0
    #: some node touched the seabed in the last accepted step
    last_contact: bool = False
    #: steps retried from the last velocity after the chosen start failed
    retries: int = 0
    #: per size class of the correction before (:func:`lazy_class`): whether the last lazy
    #: iterations ended the step, and the chances of one left untaken since the last, while
    #: they do not pay
    lazy_outcomes: dict[int, list[bool]] = field(default_factory=dict)
    lazy_skipped: dict[int, int] = field(default_factory=dict)

    @classmethod
    def for_predictor(cls, predictor: str, modified: bool) -> StepStart:
        """The record for ``predictor`` ("auto": :data:`AUTO_PREDICTORS`) and modified Newton
        on or off."""
        return cls(predictors=AUTO_PREDICTORS if predictor == "auto" else (predictor,),
                   modified=modified)

    def __post_init__(self) -> None:
        for name in ("window", "probe_every"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} = {getattr(self, name)!r}: expected >= 1")
        bad = [p for p in self.predictors if p not in PREDICTORS or p == "auto"]
        if not self.predictors or bad:
            raise ValueError(f"predictors = {self.predictors!r}: expected some of "
                             f"{PREDICTORS[1:]}")

    def starts(self, can_keep: bool) -> list[Start]:
        """The starts open to a step (the kept factorisation only where there is one;
        "jerk" among others only after a step clear of the seabed, :attr:`last_contact`)."""
        keeps = (False, True) if (self.modified and can_keep) else (False,)
        predictors = self.predictors
        if self.last_contact and len(predictors) > 1:
            predictors = tuple(p for p in predictors if p != "jerk")
        return [Start(p, k) for p in predictors for k in keeps]

    def price(self, start: Start) -> float:
        """The mean cost of a step from ``start``, in evaluations with a tangent."""
        last = self.recent[start]
        return sum(last) / len(last)

    def lazy_open(self, size: int) -> bool:
        """A lazy iteration may be taken now after a correction of size class ``size``
        (:func:`lazy_class`): in that class it has been tried fewer than three times, or
        the last one ended the step, or enough of the last :attr:`window` did to pay, or
        this is the :attr:`probe_every`-th chance since the last one."""
        last = self.lazy_outcomes.setdefault(size, [])
        if len(last) < 3 or last[-1]:
            return True
        c_r = self.residual_only_cost
        if sum(last) >= len(last) * c_r / (1.0 + self.factorisation_cost):
            return True
        skipped = self.lazy_skipped.get(size, 0) + 1
        self.lazy_skipped[size] = 0 if skipped >= self.probe_every else skipped
        return skipped >= self.probe_every

    def record_lazy(self, size: int, passed: bool) -> None:
        """A lazy iteration after a correction of class ``size`` ended the step or not."""
        last = self.lazy_outcomes.get(size, [])
        self.lazy_outcomes[size] = [*last[max(0, len(last) - self.window + 1):], passed]

    def choose(self, can_keep: bool) -> Start:
        """The next step's start."""
        open_ = self.starts(can_keep)
        if len(open_) == 1:
            return open_[0]
        untried = [st for st in open_ if self.counts.get(st, 0) < 3]
        if untried:
            return min(untried, key=lambda st: self.counts.get(st, 0))
        best = min(open_, key=self.price)
        self.steps += 1
        if self.steps % self.probe_every == 0:
            others = [st for st in open_ if st != best]
            self.probes += 1
            return others[(self.probes - 1) % len(others)]
        return best

    def record(self, start: Start, evaluations: int, failed: bool = False,
               tangents: int | None = None) -> None:
        """A step from ``start`` took ``evaluations``, ``tangents`` of them with a tangent
        (default: all but a kept start's first), and failed, if ``failed``."""
        if tangents is None:
            tangents = evaluations - 1 if start.keep else evaluations
        n = (tangents * (1.0 + self.factorisation_cost)
             + (evaluations - tangents) * self.residual_only_cost
             + (self.failure_cost * (1.0 + self.factorisation_cost) if failed else 0.0))
        last = self.recent.get(start, [])
        self.recent[start] = [*last[max(0, len(last) - self.window + 1):], n]
        self.counts[start] = self.counts.get(start, 0) + 1


class _Stepper:
    def __init__(
        self, system: FESystem, scheme: TimeScheme, options: NewtonOptions, predictor: str
    ) -> None:
        if predictor not in PREDICTORS:
            raise ValueError(f"predictor = {predictor!r}: expected one of {PREDICTORS}")
        self.system = system
        self.scheme = scheme
        self.opts = options
        self.factor: Factorization | None = None
        self.factor_dt: float | None = None
        #: counts: factorisations of the effective tangent, steps accepted on a correction
        self.refactorisations = 0
        self.accepted_corrected = 0
        #: the kept factorisation holds the seabed friction's exact tangent
        self.factor_exact = False
        #: steps whose exact friction tangent overshot (evaluated again with the secant)
        self.friction_reverts = 0
        #: how each step starts (predictor, kept or fresh factorisation), step by step
        self.start = StepStart.for_predictor(predictor, options.modified)
        #: some evaluation of the step being iterated touched the seabed
        self.step_contact = False
        #: evaluations of the step being iterated that had a tangent (and a factorisation)
        self.step_tangents = 0

    def g_vector(self, ev: Evaluation, state: State) -> FloatArray:
        v = state.velocity.reshape(-1)
        return ev.f_int - ev.f_ext + self.system.damping_force(ev, v)

    def step(
        self, state_n: State, g_n: FloatArray, t_n: float, dt: float
    ) -> tuple[bool, State, FloatArray, int, Norms]:
        can_keep = self.factor is not None and self.factor_dt == dt and not self.factor_exact
        start = self.start.choose(can_keep)
        ok, s, g, its, norms, evaluations = self._iterate(state_n, g_n, t_n, dt, start)
        self.start.record(start, evaluations, failed=not ok, tangents=self.step_tangents)
        if not ok and start.predictor != "velocity" and "velocity" in self.start.predictors:
            # An extrapolation (constant acceleration, or its rate) taken by the choice can
            # start far off where the acceleration jumps (a node that stops on the bed):
            # once more from the last velocity, the predictor they extrapolate, before
            # the step is halved.
            self.start.retries += 1
            start = Start("velocity", keep=False)
            ok, s, g, its, norms, evaluations = self._iterate(state_n, g_n, t_n, dt, start)
            self.start.record(start, evaluations, failed=not ok, tangents=self.step_tangents)
        if ok:
            self.start.last_contact = self.step_contact
        if ok and "jerk" in self.start.predictors:
            self.start.last_acceleration = state_n.acceleration.reshape(-1).copy()
            self.start.last_dt = dt
        return ok, s, g, its, norms

    def _iterate(
        self, state_n: State, g_n: FloatArray, t_n: float, dt: float, start: Start
    ) -> tuple[bool, State, FloatArray, int, Norms, int]:
        """The Newton iterations of one step from ``start``; also returns the number of
        evaluations."""
        sysm = self.system
        free = sysm.free
        a_, b_, c_ = self.scheme.alpha, self.scheme.beta, self.scheme.gamma
        a_m = self.scheme.alpha_m
        v_n = state_n.velocity.reshape(-1).copy()
        acc_n = state_n.acceleration.reshape(-1).copy()
        t1 = t_n + dt
        s = state_n.copy()
        dd = np.where(free, predicted_increment(start.predictor, dt, v_n, acc_n,
                                                self.start.last_acceleration,
                                                self.start.last_dt), 0.0)
        sysm.apply_increment(s, dd)
        sysm.apply_prescribed(s, t1)
        norms = Norms(np.inf, 0.0, np.inf, np.inf)
        c_m = 1.0 / (b_ * dt * dt)
        c_mi = (1.0 - a_m) * c_m  # the inertia's share of the effective tangent
        c_c = (1.0 + a_) * c_ / (b_ * dt)
        c_k = 1.0 + a_
        du_t, du_r = np.inf, np.inf
        freef = sysm.free_float
        acc0 = -(dt * v_n + dt * dt * (0.5 - b_) * acc_n) * c_m  # acc1 = acc0 + c_m dd
        vel0 = v_n + dt * (1.0 - c_) * acc_n  # vel1 = vel0 + dt c_ acc1
        sv = s.velocity.reshape(-1)
        sa = s.acceleration.reshape(-1)
        history: list[float] = []
        # The seabed friction's secant tangent (robust where a node stops or turns) makes
        # the iterations converge linearly. Near the solution (a correction within
        # FRICTION_SWITCH times the displacement tolerance) the exact tangent converges
        # quadratically. Should the residual grow after a correction from the exact
        # tangent, that iterate is evaluated again with the secant, which then stays for
        # the rest of the step (NewtonOptions.exact_friction).
        exact_friction = False  # the tangent of the next evaluation
        friction_tried = False  # the exact tangent overshot in this step: not again
        delta_exact = False  # the last correction came from an exact-tangent factorisation
        limit = self.opts.max_iterations
        it = 0
        prev: Norms | None = None
        evaluations = 0
        self.step_contact = False
        self.step_tangents = 0
        # this iteration evaluates the residual alone and takes its correction from the
        # step's last factorisation, to be accepted on it or taken again with its tangent
        # (NewtonOptions.lazy_tangent)
        lazy = False
        lazy_size = 0  # the size class of the correction before it (lazy_class)
        tangent_ev: Evaluation | None = None  # the step's last evaluation with a tangent
        # the inertia's weights for the added-mass slopes of the immersion tangent, which
        # the effective tangent multiplies by (1 + alpha) with the stiffness
        w_now, w_last = (1.0 - a_m) / (1.0 + a_), a_m / (1.0 + a_)
        while it < limit:
            it += 1
            iterate_motion(acc0, vel0, dd, c_m, dt * c_, free, sa, sv)
            if w_now != 1.0 or w_last != 0.0:  # Newmark: the iterate's own
                s.slope_acceleration = w_now * s.acceleration + w_last * state_n.acceleration
            # Modified Newton reuses the last step's factorisation for the first iteration of
            # a step only (``modified``); that iteration then evaluates the residual alone.
            # Keeping the step's first tangent for the later corrections was tried: it saved
            # 3 % of the CPU time on hose-200 (3.42 against 3.51 s for 60 s), and a pipe on
            # four slack chains diverged with it. A lazy iteration moves the iterate only
            # when that ends the step.
            # (a factorisation with the friction's exact tangent is not kept for the next
            # step: its first iteration would meet a stopping node without the secant)
            need = not (start.keep if it == 1 else lazy)
            evaluations += 1
            self.step_tangents += need
            try:
                ev = sysm.evaluate(s, t1, 1.0, matrices=True, dynamic=True, tangent=need,
                                   exact_friction=exact_friction)
            except CollapsedElementError:
                return False, s, g_n, it, norms, evaluations
            self.step_contact = self.step_contact or ev.seabed_contact
            inertia = self._inertia(ev, sa, acc_n)
            g, r, scale, res = step_residual(inertia, ev.f_int, ev.f_ext,
                                             sysm.damping_force(ev, sv), g_n, a_, freef)
            ref = max(scale, ev.load_norm)
            history.append(res)
            if it == limit and limit == self.opts.max_iterations and _converging(history):
                # converging steadily (linearly: an inexact tangent, e.g. the secant of
                # seabed friction): more iterations rather than a halved step
                limit += self.opts.max_iterations
            if not np.isfinite(res):
                return False, s, g, it, Norms(res, ref, du_t, du_r), evaluations
            if need:
                tangent_ev = ev
                parts, scales = sysm.effective_tangent(ev, c_mi, c_c, c_k)
                try:
                    self.factor = sysm.assembler.factorize(sysm.assembler.assemble(parts, scales))
                except SingularMatrixError as exc:
                    self.factor = None
                    log.debug("singular effective tangent at t = %g: %s", t1, exc)
                    return False, s, g, it, Norms(res, ref, du_t, du_r), evaluations
                self.factor_dt = dt
                # a factorisation holds the friction's exact tangent only where a node
                # touched the bed (without contact the exact and secant tangents are both
                # zero): only then is it not kept for the next step
                self.factor_exact = exact_friction and ev.seabed_contact
                self.refactorisations += 1
            assert self.factor is not None
            delta, du_t, du_r = masked_correction(self.factor.solve(r), freef)
            norms = Norms(res, ref, du_t, du_r)
            if not (np.isfinite(du_t) and np.isfinite(du_r)):
                return False, s, g, it, norms, evaluations
            if lazy:
                # a lazy iteration ends the step (converged, or accepted after this
                # correction below) or is taken back: this iterate again, with its tangent,
                # the step going on as it would have without it; also where a node touched
                # the bed since the factorisation
                ends = not ev.seabed_contact and (
                    norms.converged(self.opts, sysm.length_scale, sysm.rotation_scale)
                    or (self.opts.accept_contracting and norms.converged_after_correction(
                        _contraction(prev, norms), self.opts, sysm.length_scale,
                        sysm.rotation_scale)))
                self.start.record_lazy(lazy_size, ends)
                if not ends:
                    lazy = False
                    it -= 1
                    history.pop()
                    continue
            # converged: this (evaluated) iterate has a small residual and the correction
            # it would receive is small; it is accepted as it is, so that g, the state's
            # kinematics and the hook's last evaluation all belong to the accepted state
            if norms.converged(self.opts, sysm.length_scale, sysm.rotation_scale):
                s.balance = StepBalance(ev.mass, g)
                return True, s, g, it - 1, norms, evaluations
            if delta_exact and res > history[-2]:
                # the exact tangent's correction overshot: this iterate again, with the
                # secant; no contraction rate spans the change of tangent
                exact_friction, friction_tried, delta_exact = False, True, False
                prev = None
                self.friction_reverts += 1
                continue
            if (self.opts.exact_friction and not exact_friction and not friction_tried
                    and sysm.seabed is not None):
                exact_friction = norms.displacement_converged(
                    self.opts, FRICTION_SWITCH * sysm.length_scale,
                    FRICTION_SWITCH * sysm.rotation_scale)
            delta_exact = self.factor_exact
            dd += delta
            sysm.apply_increment(s, delta)
            rates = _contraction(prev, norms)
            if self.opts.accept_contracting and norms.converged_after_correction(
                    rates, self.opts, sysm.length_scale, sysm.rotation_scale):
                # the corrected iterate is accepted without evaluating it: the iterations
                # contract by ``rate``, so its error is below rate/(1 - rate) of this
                # correction, and its residual about rate times this one
                iterate_motion(acc0, vel0, dd, c_m, dt * c_, free, sa, sv)
                # the element kinematics were the evaluated iterate's: computed again when
                # the state is stored or handed out (FESystem.ensure_kinematics), not for
                # the next step, whose first evaluation makes its own
                s.beam = None
                s.bar = None
                # g at the accepted state from its (satisfied) equilibrium equation
                g_eval = g
                g = np.where(free, (a_ * g_n - self._inertia(ev, sa, acc_n)) / (1.0 + a_), g)
                self.accepted_corrected += 1
                # the reactions' balance: the evaluated iterate's g plus its change over the
                # correction, (c_v C_t + K) δ (M a is taken at the corrected accelerations),
                # with the step's last tangent (a lazy iteration's is that of the iterate
                # before)
                corr = None
                if tangent_ev is not None:
                    parts, scales = sysm.effective_tangent(tangent_ev, 0.0, c_ / (b_ * dt), 1.0)
                    corr = (parts, scales, delta)
                s.balance = StepBalance(ev.mass, g_eval, corr)
                return True, s, g, it, norms, evaluations
            prev = norms
            # a lazy iteration after a correction from a tangent of this step (not after a
            # kept factorisation's), close to the solution, clear of the seabed, while they
            # pay
            lazy = False
            if self.opts.lazy_tangent and need and not ev.seabed_contact:
                size = max(du_t / (self.opts.displacement_tolerance * sysm.length_scale),
                           du_r / (self.opts.displacement_tolerance * sysm.rotation_scale))
                size_class = lazy_class(size)
                if size_class is not None:
                    lazy_size = size_class
                    lazy = self.start.lazy_open(size_class)

        return False, s, g, it, norms, evaluations

    def _inertia(self, ev: Evaluation, acc: FloatArray, acc_n: FloatArray) -> FloatArray:
        """``(1 - alpha_m) M a + alpha_m M a_n`` with M of the evaluation ``ev``."""
        a_m = self.scheme.alpha_m
        if a_m == 0.0:
            return self.system.matvec(ev.mass, acc)
        return self.system.matvec(ev.mass, (1.0 - a_m) * acc + a_m * acc_n)


def predicted_increment(predictor: str, dt: float, v_n: FloatArray, a_n: FloatArray,
                        a_last: FloatArray | None = None, dt_last: float = 0.0
                        ) -> FloatArray:
    """A step's predicted displacement increment, the Taylor series of the motion:

        "displacement": 0;  "velocity": Δt v_n;  "acceleration": Δt v_n + Δt²/2 a_n;
        "jerk": Δt v_n + Δt²/2 a_n + Δt³/6 ȧ_n,  ȧ_n = (a_n − a_last)/Δt_last,

    a_last the acceleration at the start of the last accepted step, of length Δt_last (the
    rate of the acceleration by a backward difference; without it, "jerk" is
    "acceleration").
    """
    if predictor == "displacement":
        return np.zeros_like(v_n)
    if predictor == "velocity":
        return dt * v_n
    dd = dt * v_n + 0.5 * dt * dt * a_n
    if predictor == "jerk" and a_last is not None:
        dd = dd + (a_n - a_last) * (dt**3 / (6.0 * dt_last))
    return dd


def _contraction(prev: Norms | None, now: Norms) -> tuple[float, float, float]:
    """Ratios of this iteration's residual, translation and rotation corrections to the
    last one's: the contraction factors of the iterations (zeros without a last one, so
    that a step's first iteration is never accepted on them; 0 where both are zero)."""
    if prev is None:
        return 0.0, 0.0, 0.0
    return (_ratio(now.residual, prev.residual), _ratio(now.translation, prev.translation),
            _ratio(now.rotation, prev.rotation))


def _ratio(b: float, a: float) -> float:
    if b == 0.0:
        return 0.0
    return b / a if a > 0.0 else math.inf


def _converging(history: list[float], window: int = 5, rate: float = 0.8) -> bool:
    """The residual fell at every one of the last ``window`` iterations, by at least the
    factor ``rate`` on average."""
    if len(history) <= window:
        return False
    last = history[-window - 1:]
    steady = all(b < a for a, b in zip(last[:-1], last[1:], strict=True))
    return steady and last[-1] <= rate**window * last[0]


def initial_acceleration(system: FESystem, state: State, t: float) -> None:
    """Solve ``M a0 = f_ext - f_int - C v0`` for the free DOF (in place on ``state``).

    Leaves ``state.acceleration`` unchanged where M is singular (no rotary inertia).
    """
    ev = system.evaluate(state, t, 1.0, matrices=True, dynamic=True)
    v = state.velocity.reshape(-1)
    rhs = ev.f_ext - ev.f_int - system.damping_force(ev, v)

    rhs[~system.free] = 0.0
    try:
        fac = system.assembler.factorize(system.assembler.assemble(ev.mass))
    except SingularMatrixError:
        log.info("mass matrix singular: initial acceleration left as given")
        return
    a = fac.solve(rhs)
    if np.all(np.isfinite(a)):
        acc = state.acceleration.reshape(-1)
        acc[system.free] = a[system.free]


def solve_dynamic(
    system: FESystem,
    t_end: float,
    dt: float,
    state: State | None = None,
    t_start: float = 0.0,
    scheme: TimeScheme | None = None,
    options: NewtonOptions | None = None,
    max_halvings: int = 6,
    output_every: int = 1,
    solve_initial_acceleration: bool = True,
    callback: Callable[[State], None] | None = None,
    on_step: Callable[[State], None] | None = None,
    predictor: str = "auto",
    events: list[StepEvent] | None = None,
    new_history: bool = True,
    start: StepStart | None = None,
) -> TimeHistory:
    """Integrate from ``t_start`` to ``t_end`` with steps ``dt`` [s].

    Parameters
    ----------
    system : FESystem
    t_end, dt : float
        End time and time step [s].
    state : State or None
        Initial state (e.g. a static equilibrium), not modified; default undeformed at rest.
    scheme : TimeScheme
        Newmark (default) or HHT-alpha.
    options : NewtonOptions
        ``modified=True`` reuses the factorised effective tangent across iterations and
        steps while convergence is fast.
    max_halvings : int
        Step halvings allowed for a step that does not converge.
    output_every : int
        Store every k-th step (the first and last state are always stored).
    solve_initial_acceleration : bool
        Start from the acceleration in equilibrium with the initial state.
    callback : callable or None
        Called with the state after every stored step.
    on_step : callable or None
        Called with the state after every step, stored or not (before ``callback``). The
        state may come without its element kinematics (a step accepted on its last
        correction): :meth:`FESystem.ensure_kinematics` gives them where they are needed.
    predictor : str
        Start of each step's iterations, one of :data:`PREDICTORS`; "auto" chooses
        among :data:`AUTO_PREDICTORS` step by step (:class:`StepStart`).
    events : list or None
        A list the step halvings are appended to as they happen (so that the caller has
        them even when a step finally fails); default a new one, in the returned history.
    new_history : bool
        The motion starts at ``t_start`` with no past (the radiation memory begins empty);
        False continues the history of the last run, which ended at ``t_start`` (a run
        computed in pieces).
    start : StepStart or None
        The record of which step start is cheaper (default a new one for ``predictor`` and
        ``options.modified``): a run computed in pieces passes the same one to each.
    """
    if not (np.isfinite(dt) and dt > 0.0):
        raise ValueError(f"dt = {dt!r}: expected a positive time step [s]")
    if not t_end > t_start:
        raise ValueError(f"t_end = {t_end!r}: expected later than t_start = {t_start!r}")
    if output_every < 1:
        raise ValueError(f"output_every = {output_every!r}: expected >= 1")
    scheme = scheme or TimeScheme()
    opts = options or NewtonOptions()
    if start is not None:  # a record made for these settings (checked before any work)
        wanted = StepStart.for_predictor(predictor, opts.modified)
        if tuple(start.predictors) != wanted.predictors or start.modified != wanted.modified:
            raise ValueError(
                f"start: a record for predictors {tuple(start.predictors)} and modified = "
                f"{start.modified}: expected {wanted.predictors} and modified = "
                f"{wanted.modified}, as predictor and options ask")
    st = state.copy() if state is not None else system.initial_state()
    st.balance = None  # the initial state's own balance, if any, is not this run's
    system.apply_prescribed(st, t_start)
    if new_history:
        system.start_dynamic(st, t_start)
        if start is not None:  # no past motion: no earlier acceleration for "jerk"
            start.last_acceleration = None
            start.last_contact = False
    if solve_initial_acceleration:
        initial_acceleration(system, st, t_start)
    stepper = _Stepper(system, scheme, opts, predictor)
    if start is not None:
        stepper.start = start
    retries_before = stepper.start.retries
    ev0 = system.evaluate(st, t_start, 1.0, matrices=True, dynamic=True)
    g = stepper.g_vector(ev0, st)
    n_steps = int(np.ceil((t_end - t_start) / dt - 1e-9))
    times = [t_start]
    pos = [st.position.copy()]
    rot = [st.rotation.copy()]
    vel = [st.velocity.copy()]
    acc = [st.acceleration.copy()]
    hist_its: list[int] = []
    if events is None:
        events = []

    def advance(
        s: State, g_n: FloatArray, t: float, h: float, depth: int
    ) -> tuple[State, FloatArray]:
        ok, s1, g1, its, norms = stepper.step(s, g_n, t, h)
        if ok:
            hist_its.append(its)
            system.accept_step(s1, t + h)
            return s1, g1
        if depth >= max_halvings:
            raise ConvergenceError(
                f"dynamic step from t = {t:.6g} s with dt = {h:.3g} s did not converge after "
                f"{max_halvings} halvings; {norms.describe()}"
            )
        events.append(StepEvent(t, h, f"step did not converge ({norms.describe()}); halved"))
        log.info("t = %.6g s: step dt = %.3g s did not converge; halving", t, h)
        s_mid, g_mid = advance(s, g_n, t, h / 2.0, depth + 1)
        return advance(s_mid, g_mid, t + h / 2.0, h / 2.0, depth + 1)

    t = t_start
    for k in range(1, n_steps + 1):
        h = min(dt, t_end - t) if k == n_steps else dt
        st, g = advance(st, g, t, h, 0)
        t = t_start + k * dt if k < n_steps else t_end
        st.time = t
        if on_step is not None:
            on_step(st)
        if k % output_every == 0 or k == n_steps:
            system.ensure_kinematics(st)
            times.append(t)
            pos.append(st.position.copy())
            rot.append(st.rotation.copy())
            vel.append(st.velocity.copy())
            acc.append(st.acceleration.copy())
            if callback is not None:
                callback(st)
    return TimeHistory(
        time=np.array(times),
        position=np.array(pos),
        rotation=np.array(rot),
        velocity=np.array(vel),
        acceleration=np.array(acc),
        iterations=hist_its,
        events=events,
        state=st,
        friction_reverts=stepper.friction_reverts,
        predictor_retries=stepper.start.retries - retries_before,
    )
