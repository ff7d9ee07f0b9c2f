"""How each time step starts: predictor and kept factorisation, chosen step by step."""

from __future__ import annotations

import numpy as np
import pytest

from floatline.analysis import NewtonOptions, solve_dynamic
from floatline.analysis.dynamic import Start, StepStart
from floatline.fem import FESystem
from floatline.model import load_model
from tests.test_analysis_dynamic import _oscillator


def _choices(cost: dict[Start, int], steps: int, can_keep: bool = True) -> list[Start]:
    """The starts chosen over ``steps`` steps when every step from start s takes
    ``cost[s]`` evaluations."""
    policy = StepStart()
    out = []
    for _ in range(steps):
        st = policy.choose(can_keep)
        out.append(st)
        policy.record(st, cost[st])
    return out


VK, VF = Start("velocity", True), Start("velocity", False)
AK, AF = Start("acceleration", True), Start("acceleration", False)


def test_every_start_is_tried_three_times_first() -> None:
    first = _choices({VK: 3, VF: 3, AK: 3, AF: 3}, 12)
    assert {st: first.count(st) for st in (VK, VF, AK, AF)} == {VK: 3, VF: 3, AK: 3, AF: 3}


def test_the_cheapest_start_by_its_price() -> None:
    """Priced in evaluations with a tangent: kept 0.85 + (n - 1) 1.25, fresh 1.25 n. At 3
    evaluations from every start the kept ones (3.35) beat the fresh (3.75); a fresh start
    saving one evaluation (2.5) beats a kept one (3.35); the predictor that saves an
    evaluation wins."""
    late = _choices({VK: 3, VF: 3, AK: 3, AF: 3}, 112)[12:]
    assert sum(st.keep for st in late) >= 0.9 * len(late)
    late = _choices({VK: 3, VF: 2, AK: 3, AF: 3}, 112)[12:]
    assert late.count(VF) >= 0.9 * len(late)
    late = _choices({VK: 4, VF: 4, AK: 3, AF: 3}, 112)[12:]
    assert late.count(AK) >= 0.9 * len(late)


def test_the_others_are_probed_in_turn() -> None:
    """After the trials, one step in ``probe_every`` goes to another start, in turn."""
    policy = StepStart()
    late = _choices({VK: 4, VF: 4, AK: 3, AF: 4}, 12 + 6 * policy.probe_every)[12:]
    probes = [st for st in late if st != AK]
    assert len(probes) == 6
    assert set(probes) == {VK, VF, AF}


def test_a_failed_step_counts_against_its_start() -> None:
    policy = StepStart(predictors=("velocity",))
    for _ in range(3):
        policy.record(VF, 2)
        policy.record(VK, 3)
    policy.record(VF, 2, failed=True)
    assert policy.price(VF) > policy.price(VK)
    assert policy.choose(True) == VK


def test_without_a_kept_factorisation_only_fresh_starts() -> None:
    late = _choices({VF: 3, AF: 2}, 40, can_keep=False)
    assert not any(st.keep for st in late)
    assert StepStart(modified=False).starts(True) == [VF, AF]


def test_a_fixed_predictor_and_full_newton_leave_no_choice() -> None:
    policy = StepStart(predictors=("velocity",), modified=False)
    assert [policy.choose(True) for _ in range(5)] == [VF] * 5


@pytest.mark.parametrize("predictor", ["auto", "velocity"])
def test_a_run_repeats_exactly_and_matches_full_newton(predictor: str) -> None:
    """The choice uses evaluation counts only: the same run twice gives the same bits; and
    the converged response is that of full Newton from the velocity predictor: both iterate
    to the same tolerances (force 1e-6 of the load, displacement 1e-7 of the length scale),
    which leaves the positions over 4 s about 2e-6 m apart on the hose example (it moves by
    0.11 m): a tenfold margin."""
    model = load_model("examples/hose.yaml")
    dyn = model.spec.analysis.dynamic
    assert dyn is not None
    dyn.duration = 4.0
    runs = []
    for modified, pred in ((True, predictor), (True, predictor), (False, "velocity")):
        dyn.modified_newton = modified
        dyn.predictor = pred  # type: ignore[assignment]
        runs.append(np.asarray(model.run()["position"].values))
    assert np.array_equal(runs[0], runs[1])
    assert np.abs(runs[0] - runs[2]).max() < 2e-5


def test_solve_dynamic_takes_a_shared_record() -> None:
    """A run in pieces passes one record to each piece: it keeps counting."""
    st, sup = _oscillator(400.0, 2.0)
    sysm = FESystem(st, sup)
    s0 = sysm.initial_state()
    s0.position[1, 0] += 1e-3
    record = StepStart()
    h1 = solve_dynamic(sysm, t_end=0.5, dt=0.01, state=s0, start=record,
                       options=NewtonOptions(modified=True))
    n1 = sum(record.counts.values())
    assert h1.state is not None
    solve_dynamic(sysm, t_end=1.0, dt=0.01, state=h1.state, t_start=0.5, start=record,
                  new_history=False, options=NewtonOptions(modified=True))
    assert sum(record.counts.values()) > n1 > 0
