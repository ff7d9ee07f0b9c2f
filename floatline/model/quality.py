"""Is a run's answer trustworthy? Counts of step halvings and implausible jumps, and a verdict.

A dynamic run whose steps keep being halved, or whose output jumps between two output
steps by more than any physical motion could, has an answer in doubt even when every step
finally converged. :class:`RunQuality` counts, over the whole run:

* **halvings**: every step cut in two because Newton did not converge (at any depth), and
  the number of time steps that needed at least one (``halved_steps``);
* **jumps**: output steps where a node moved farther than
  ``V_bound * dt_out`` since the last output step, or an element's axial force changed by
  more than ``N_bound``, with::

      V_bound = SPEED_FACTOR * (sum_j a_j omega_j + U_current + max forced speed) + MIN_SPEED
      N_bound = TENSION_FACTOR * max(max |N_static|, N_floor)

  ``sum a_j omega_j`` bounds the orbital speed of the linear waves at the surface; the
  factors (5 and 10) leave room for snap loads and slamming but not for a numerical
  blow-up (thousands of kN in a line that hangs at tens).

The run is **in doubt** (:meth:`RunQuality.verdict`) when more than
:data:`MAX_HALVED_FRACTION` of its time steps were halved, or when any jump was found. The
counts go into the results file's attributes (:meth:`RunQuality.attributes`) whatever the
verdict.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

#: More than this fraction of the time steps halved: the run is in doubt [-].
MAX_HALVED_FRACTION = 0.05
#: The speed bound as a multiple of the sea's and the forced motions' speed scale [-].
SPEED_FACTOR = 5.0
#: Added to the speed bound (still water, slow forced motion) [m/s].
MIN_SPEED = 2.0
#: The bound on the change of an axial force between output steps, times the static one [-].
TENSION_FACTOR = 10.0


@dataclass
class RunQuality:
    """Counters of a dynamic run and the bounds they are checked against.

    Attributes
    ----------
    dt : float
        Time step [s].
    speed_bound : float
        V_bound [m/s].
    tension_bound : float
        N_bound [N].
    """

    dt: float
    speed_bound: float
    tension_bound: float
    steps: int = 0
    halvings: int = 0
    halved_step_times: set[int] = field(default_factory=set, repr=False)
    jumps: list[tuple[float, str]] = field(default_factory=list)
    not_converged: int = 0
    #: steps that failed from the start "auto" chose and were taken again from the last
    #: velocity at the same Δt (converged then: not halvings, but counted)
    predictor_retries: int = 0
    interrupted: bool = False
    _last: tuple[float, FloatArray, FloatArray | None] | None = field(default=None, repr=False)

    @property
    def halved_steps(self) -> int:
        return len(self.halved_step_times)

    @property
    def halved_fraction(self) -> float:
        return self.halved_steps / self.steps if self.steps else 0.0

    def add_events(self, events: list[Any]) -> None:
        """Count the halvings in a list of ``StepEvent`` (times from t = 0)."""
        for ev in events:
            self.halvings += 1
            self.halved_step_times.add(int(math.floor(ev.time / self.dt + 1e-6)))

    def check_output(self, t: float, position: FloatArray, tension: FloatArray | None,
                     label: Any = None) -> None:
        """Compare an output step with the previous one; record a jump beyond the bounds."""
        if tension is not None:  # elements without an axial force (NaN) count as zero
            tension = np.where(np.isnan(tension), 0.0, tension)
        last = self._last
        self._last = (t, position.copy(), tension)
        if last is None:
            return
        t0, x0, n0 = last
        h = t - t0
        if h <= 0.0:
            return
        d = position - x0
        move_sq = np.einsum("ij,ij->i", d, d)
        k = int(np.argmax(move_sq))
        if not move_sq[k] <= (self.speed_bound * h) ** 2:
            move = math.sqrt(move_sq[k])
            where = label(k) if label is not None else f"node {k}"
            self.jumps.append((t, f"{where} moved {move:.3g} m in {h:.3g} s (bound "
                                  f"{self.speed_bound:.3g} m/s x {h:.3g} s)"))
            return
        if tension is not None and n0 is not None:
            # a tension infinite at both steps (inf - inf) counts as a jump, as any non-finite
            with np.errstate(invalid="ignore"):
                dn = np.nan_to_num(np.abs(tension - n0), nan=np.inf)
            e = int(np.argmax(dn))
            if dn[e] > self.tension_bound:
                self.jumps.append((t, f"the axial force of element {e} changed by "
                                      f"{dn[e] / 1e3:.4g} kN in {h:.3g} s (bound "
                                      f"{self.tension_bound / 1e3:.4g} kN)"))

    def verdict(self) -> tuple[bool, list[str]]:
        """(trustworthy, reasons for doubt)."""
        why = []
        if self.halved_fraction > MAX_HALVED_FRACTION:
            why.append(f"{self.halved_steps} of the {self.steps} time steps "
                       f"({100 * self.halved_fraction:.3g} %) had to be halved "
                       f"({self.halvings} halvings; at most {100 * MAX_HALVED_FRACTION:g} % "
                       "expected of a time step that resolves the motion)")
        if self.jumps:
            t, what = self.jumps[0]
            why.append(f"{len(self.jumps)} output steps jump beyond any physical motion, the "
                       f"first at t = {t:.4g} s: {what}")
        return not why, why

    def attributes(self) -> dict[str, Any]:
        """The counts as results-file attributes (``quality.*``)."""
        ok, why = self.verdict()
        return {
            "quality.time_steps": self.steps,
            "quality.step_halvings": self.halvings,
            "quality.predictor_retries": self.predictor_retries,
            "quality.halved_steps": self.halved_steps,
            "quality.halved_fraction": self.halved_fraction,
            "quality.max_halved_fraction": MAX_HALVED_FRACTION,
            "quality.jumps": len(self.jumps),
            "quality.first_jump_time": self.jumps[0][0] if self.jumps else -1.0,
            "quality.speed_bound": self.speed_bound,
            "quality.tension_bound": self.tension_bound,
            "quality.not_converged_steps": self.not_converged,
            "quality.verdict": self._verdict_text(ok, why),
        }


    def _verdict_text(self, ok: bool, why: list[str]) -> str:
        if self.not_converged:
            return "not converged: a time step failed after all its halvings"
        if self.interrupted:
            return "interrupted: the run ended with an error"
        return "ok" if ok else "in doubt: " + "; ".join(why)


def speed_scale(built: Any) -> float:
    """``sum a_j omega_j + U_current + max forced-motion speed`` of a built model [m/s]."""
    v = 0.0
    comps = getattr(built.sea, "components", None)
    if comps is not None:
        v += float(np.sum(np.abs(comps.amplitude) * comps.omega))
    cur = getattr(built.sea, "current", None)
    if cur is not None:
        v += float(np.max(np.abs(np.atleast_1d(cur.speed))))
    forced = 0.0
    for p in built.system.supports.prescribed:
        m = p.motion
        # sample one slowest period of the motion (or 60 s) for its largest speed
        ts = np.linspace(0.0, 60.0, 601)
        try:
            sp = max(float(np.linalg.norm(np.asarray(m.velocity(float(t)))[:3])) for t in ts)
        except Exception:  # noqa: BLE001 - a motion we cannot sample adds nothing
            sp = 0.0
        forced = max(forced, sp)
    return v + forced


def for_run(built: Any, dt: float, static_tension: FloatArray | None) -> RunQuality:
    """The counters of a run of ``built`` with time step ``dt`` from its static state."""
    v = SPEED_FACTOR * speed_scale(built) + MIN_SPEED
    n_s = 0.0
    if static_tension is not None and static_tension.size:
        n_s = float(np.nanmax(np.abs(static_tension)))
    # floor: the weight of the heaviest 10 m of line, so a line at zero static tension still
    # has a finite bound
    st = built.structure
    w = 0.0
    for el in (st.beams, st.bars):
        if el is not None and el.n:
            mpl = el.section.mass_per_length if hasattr(el, "section") else el.mass_per_length
            w = max(w, float(np.max(mpl)) * 9.81 * 10.0)
    return RunQuality(dt, v, TENSION_FACTOR * max(n_s, w))
