"""Modified Newton's step-by-step choice of the first iteration (KeptFactorisation)."""

from __future__ import annotations

import numpy as np

from floatline.analysis import NewtonOptions, solve_dynamic
from floatline.analysis.dynamic import KeptFactorisation
from floatline.fem import FESystem
from floatline.model import load_model
from tests.test_analysis_dynamic import _oscillator


def _run_choices(kept_evaluations: int, fresh_evaluations: int, steps: int
                 ) -> list[bool]:
    """The choices over ``steps`` steps when every kept start takes ``kept_evaluations``
    and every fresh one ``fresh_evaluations``."""
    k = KeptFactorisation()
    out = []
    for _ in range(steps):
        keep = k.keep()
        out.append(keep)
        k.record(keep, kept_evaluations if keep else fresh_evaluations)
    return out


def test_both_starts_are_tried_three_times_first() -> None:
    choices = _run_choices(3, 3, 6)
    assert choices == [True, False, True, False, True, False]


def test_the_cheaper_start_is_taken_by_its_price() -> None:
    """Priced in evaluations with a tangent: kept c_r + (n - 1)(1 + c_f) = 0.85 + 2 * 1.25
    = 3.35 against fresh 3 * 1.25 = 3.75 at three evaluations each (kept wins), and 3.35
    against 2 * 1.25 = 2.5 when a fresh start saves an evaluation (fresh wins)."""
    even = _run_choices(3, 3, 106)[6:]
    saves_one = _run_choices(3, 2, 106)[6:]
    assert sum(even) > 0.9 * len(even)
    assert sum(saves_one) < 0.1 * len(saves_one)


def test_the_dearer_start_is_probed_every_so_often() -> None:
    """After the first six steps the dearer start comes back once in ``probe_every``
    steps, so that a change over the run (the ramp, the sea) is seen."""
    k = KeptFactorisation()
    choices = _run_choices(3, 2, 6 + 4 * k.probe_every)[6:]
    assert sum(choices) == 4


def test_a_change_during_the_run_changes_the_choice() -> None:
    """Kept starts cheap at first (3 against 3), then dear (4 against 3): the exponential
    means (weight 0.1) move the choice to fresh starts within a few probes."""
    k = KeptFactorisation()
    late = []
    for step in range(400):
        keep = k.keep()
        if step >= 300:
            late.append(keep)
        k.record(keep, (3 if step < 150 else 4) if keep else 3)
    assert sum(late) <= 5  # only probes


def test_modified_newton_run_repeats_exactly_and_matches_full_newton() -> None:
    """The choice uses evaluation counts only: the same run twice gives the same bits; and
    the converged response is that of full Newton: the two iterate to the same tolerances
    (force 1e-6 of the load, displacement 1e-7 of the length scale), which leaves the
    positions over 4 s about 2e-6 m apart on the hose example (it moves by 0.11 m): a
    tenfold margin."""
    model = load_model("examples/hose.yaml")
    dyn = model.spec.analysis.dynamic
    assert dyn is not None
    dyn.duration = 4.0
    runs = []
    for modified in (True, True, False):
        dyn.modified_newton = modified
        runs.append(np.asarray(model.run()["position"].values))
    assert np.array_equal(runs[0], runs[1])
    assert np.abs(runs[0] - runs[2]).max() < 2e-5


def test_solve_dynamic_takes_a_shared_record() -> None:
    """A run in pieces passes one record to each piece: it keeps counting."""
    st, sup = _oscillator(400.0, 2.0)
    sysm = FESystem(st, sup)
    s0 = sysm.initial_state()
    s0.position[1, 0] += 1e-3
    kept = KeptFactorisation()
    h1 = solve_dynamic(sysm, t_end=0.5, dt=0.01, state=s0, kept=kept,
                       options=NewtonOptions(modified=True))
    n1 = kept.n_kept + kept.n_fresh
    assert h1.state is not None
    solve_dynamic(sysm, t_end=1.0, dt=0.01, state=h1.state, t_start=0.5, kept=kept,
                  new_history=False, options=NewtonOptions(modified=True))
    assert kept.n_kept + kept.n_fresh > n1 > 0
