"""Newton-Raphson options, convergence test and the error raised when it fails."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


class ConvergenceError(RuntimeError):
    """Equilibrium iterations did not converge; the message says where and by how much."""


@dataclass(frozen=True)
class NewtonOptions:
    """Equilibrium-iteration settings.

    Attributes
    ----------
    max_iterations : int
        Iterations per load or time step before the step is cut.
    force_tolerance : float
        Converged when ``|r| <= force_tolerance * F_ref`` (``|r|`` over the free DOF),
        ``F_ref`` the largest of the norms of the external, internal (including reactions)
        and inertia forces over all DOF.
    displacement_tolerance : float
        ... and ``|du| <= displacement_tolerance * L`` (translations; L the structure's
        size) and ``|dtheta| <= displacement_tolerance * L / l_el`` [rad] (l_el the mean
        beam element length) for the last correction.

    line_search : bool
        Energy line search ``du . r(u + s du)`` in every static iteration. Off by default:
        full Newton steps converge faster on the usual problems, and the static driver
        retries a failed load step with the line search on before it halves the step.
    modified : bool
        Modified Newton (dynamic analysis): the first iteration of a time step may reuse
        the previous step's factorised tangent, where the steps so far say that saves work
        (:class:`floatline.analysis.dynamic.StepStart`).
    accept_contracting : bool
        Dynamic analysis: accept the corrected iterate without evaluating it when the
        iterations contract fast enough that its error estimate (Deuflhard's; Hairer &
        Wanner's stopping rule for simplified Newton) is within the tolerances, see
        :meth:`Norms.converged_after_correction`.
    lazy_tangent : bool
        Dynamic analysis: an iteration that follows a correction within
        :data:`floatline.analysis.dynamic.LAZY_SWITCH` times the displacement tolerance
        evaluates the residual alone and tests convergence with the correction from the
        factorisation of the last iteration: the iterate is accepted if it has converged,
        or after this correction if the iterations contract fast enough
        (``accept_contracting``, the stopping rule of simplified Newton, whose matrix is
        that factorisation). Otherwise it is evaluated again with its tangent and the step
        goes on as without the option. Not after an evaluation that touched the seabed
        (friction's tangent changes too fast); used while such iterations mostly end the
        step (:class:`floatline.analysis.dynamic.StepStart`).
    exact_friction : bool
        Dynamic analysis: once a correction is within
        :data:`floatline.analysis.dynamic.FRICTION_SWITCH` times the displacement
        tolerance, the seabed friction enters the later iterations of the step with its
        exact tangent instead of its secant (:class:`~floatline.fem.seabed.FlatSeabed`):
        the secant, which keeps Newton's method from overshooting where a sliding node
        stops or turns, converges only linearly; close to the solution the exact tangent
        converges quadratically. Should a correction from the exact tangent raise the
        residual, that iterate is evaluated again with the secant, which then stays for
        the rest of the step; and a factorisation with the exact tangent of a bed that some
        node touched is not kept for the next step's first iteration (``modified``;
        without contact the exact and secant tangents are both zero).
    """

    max_iterations: int = 25
    force_tolerance: float = 1e-6
    displacement_tolerance: float = 1e-7
    line_search: bool = False
    modified: bool = False
    accept_contracting: bool = True
    lazy_tangent: bool = True
    exact_friction: bool = True

    def __post_init__(self) -> None:
        if self.max_iterations < 1:
            raise ValueError(f"max_iterations = {self.max_iterations!r}: expected >= 1")
        for name in ("force_tolerance", "displacement_tolerance"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} = {v!r}: expected a positive number")


#: Largest contraction factor at which a correction's result is accepted unevaluated.
_MAX_ACCEPT_RATE = 0.25


@dataclass(frozen=True)
class Norms:
    """Norms of one iteration."""

    residual: float
    reference: float
    translation: float
    rotation: float

    def converged(
        self, opts: NewtonOptions, length_scale: float, rotation_scale: float = 1.0
    ) -> bool:
        """Force and displacement criteria; or a correction at round-off level.

        Translations are measured against the structure's size L, rotations against
        ``rotation_scale`` = L / (mean element length): a rotation correction dtheta moves
        the element ends by about dtheta * l_el, so this asks the same relative accuracy of
        both. The round-off case covers a residual floor set by round-off (stiff axial
        terms times coordinates) above ``force_tolerance * F_ref`` when the loads are tiny:
        once the corrections are ~1e-13 of the structure's size, iterating cannot improve
        anything.
        """
        at_roundoff = self.translation <= 1e-13 * length_scale and self.rotation <= 1e-13
        return at_roundoff or (
            self.residual <= opts.force_tolerance * max(self.reference, 1e-300)
            and self.displacement_converged(opts, length_scale, rotation_scale)
        )

    def displacement_converged(
        self, opts: NewtonOptions, length_scale: float, rotation_scale: float = 1.0
    ) -> bool:
        """The correction criteria of :meth:`converged` alone (translation and rotation)."""
        return (self.translation <= opts.displacement_tolerance * length_scale
                and self.rotation <= opts.displacement_tolerance * rotation_scale)

    def converged_after_correction(
        self, rates: tuple[float, float, float], opts: NewtonOptions, length_scale: float,
        rotation_scale: float = 1.0,
    ) -> bool:
        """The iterate *after* this correction meets the tolerances, estimated from the
        contraction factors ``rates`` of the iterations: the ratios of this iteration's
        residual, translation and rotation corrections to the previous iteration's.

        For iterations contracting by θ < 1 the error left after the correction δ is at
        most θ/(1 − θ) |δ| and the residual about θ |r| (the stopping rule of simplified
        Newton iterations; Hairer & Wanner 1996, IV.8). Only when every θ <= 1/4 (a first
        iteration has none), where one ratio estimates the rate well enough; the same
        scales as :meth:`converged`.
        """
        th_f, th_t, th_r = rates
        if not (0.0 < max(rates) <= _MAX_ACCEPT_RATE):
            return False
        return (
            th_f * self.residual <= opts.force_tolerance * max(self.reference, 1e-300)
            and th_t / (1.0 - th_t) * self.translation <= opts.displacement_tolerance * length_scale
            and th_r / (1.0 - th_r) * self.rotation <= opts.displacement_tolerance * rotation_scale
        )

    def describe(self) -> str:
        return (
            f"|r| = {self.residual:.3e} (reference force {self.reference:.3e}), last correction "
            f"|du| = {self.translation:.3e} m, |dtheta| = {self.rotation:.3e} rad"
        )


def correction_norms(du: FloatArray, free: NDArray[np.bool_]) -> tuple[float, float]:
    """Norms of the translational and rotational parts of a correction (free DOF)."""
    d = du.reshape(-1, 6)  # constrained entries of a correction are zero already

    t = d[:, :3].ravel()
    r = d[:, 3:].ravel()
    return math.sqrt(float(t @ t)), math.sqrt(float(r @ r))


def norm(v: FloatArray) -> float:
    """Euclidean norm (a cheaper call than numpy.linalg.norm for 1-D arrays)."""
    return math.sqrt(float(v @ v))
