"""How each time step starts: predictor and kept factorisation, chosen step by step."""

from __future__ import annotations

import numpy as np
import pytest

from floatline.analysis import NewtonOptions, solve_dynamic
from floatline.analysis.dynamic import Start, StepStart, predicted_increment
from floatline.fem import FESystem
from floatline.model import load_model
from tests.test_analysis_dynamic import _oscillator


def _choices(cost: dict[Start, int], steps: int, can_keep: bool = True) -> list[Start]:
    """The starts chosen over ``steps`` steps when every step from start s takes
    ``cost[s]`` evaluations (velocity and acceleration predictors)."""
    policy = StepStart(predictors=("velocity", "acceleration"))
    out = []
    for _ in range(steps):
        st = policy.choose(can_keep)
        out.append(st)
        policy.record(st, cost[st])
    return out


VK, VF = Start("velocity", True), Start("velocity", False)
AK, AF = Start("acceleration", True), Start("acceleration", False)
JF = Start("jerk", False)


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
    policy = StepStart(predictors=("velocity", "acceleration"))
    late = _choices({VK: 4, VF: 4, AK: 3, AF: 4}, 12 + 6 * policy.probe_every)[12:]
    probes = [st for st in late if st != AK]
    assert len(probes) == 6
    assert set(probes) == {VK, VF, AF}


def test_probes_take_the_other_starts_in_turn_when_their_prices_move() -> None:
    """A probe's result changes its start's price (here it alternates between 4 and 5
    evaluations); the probes still go to each of the other starts in turn."""
    policy = StepStart(predictors=("velocity", "acceleration"))
    probes: list[Start] = []
    seen = 0
    for step in range(12 + 9 * policy.probe_every):
        st = policy.choose(True)
        if step >= 12 and st != AF:
            probes.append(st)
        seen += 1
        policy.record(st, 2 if st == AF else 4 + seen % 2)
    assert probes == [VF, VK, AK] * 3  # the other open starts, in their fixed order


def test_bad_settings_are_refused() -> None:
    for kwargs in ({"window": 0}, {"probe_every": 0}, {"predictors": ()},
                   {"predictors": ("auto",)}, {"predictors": ("velocity", "sideways")}):
        with pytest.raises(ValueError, match=next(iter(kwargs))):
            StepStart(**kwargs)  # type: ignore[arg-type]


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
    assert StepStart(modified=False).starts(True) == [VF, AF, JF]
    # after a step that touched the bed, no "jerk" (unless it is the only predictor)
    assert StepStart(modified=False, last_contact=True).starts(True) == [VF, AF]
    assert StepStart(predictors=("jerk",), modified=False,
                     last_contact=True).starts(True) == [JF]


def test_a_fixed_predictor_and_full_newton_leave_no_choice() -> None:
    policy = StepStart(predictors=("velocity",), modified=False)
    assert [policy.choose(True) for _ in range(5)] == [VF] * 5


def test_the_predictors_are_the_taylor_series_of_the_motion() -> None:
    """For a cubic motion u = c t³ the "jerk" predictor (acceleration rate by a backward
    difference, exact for a linear acceleration) gives the increment exactly; "acceleration"
    misses it by c Δt³, "velocity" by 3 c t Δt² + c Δt³; with no earlier step "jerk" is
    "acceleration"."""
    c = np.array([0.3, -1.7])
    t, dt, dt_last = 2.0, 0.1, 0.05
    v, a, a_last = 3 * c * t**2, 6 * c * t, 6 * c * (t - dt_last)
    exact = c * ((t + dt) ** 3 - t**3)
    np.testing.assert_allclose(predicted_increment("jerk", dt, v, a, a_last, dt_last), exact,
                               rtol=1e-13)
    np.testing.assert_allclose(exact - predicted_increment("acceleration", dt, v, a),
                               c * dt**3, rtol=1e-9)
    np.testing.assert_allclose(exact - predicted_increment("velocity", dt, v, a),
                               3 * c * t * dt**2 + c * dt**3, rtol=1e-12)
    assert np.array_equal(predicted_increment("jerk", dt, v, a),
                          predicted_increment("acceleration", dt, v, a))
    assert not np.any(predicted_increment("displacement", dt, v, a))


def test_the_record_carries_the_last_acceleration_between_pieces() -> None:
    """The "jerk" predictor's earlier acceleration travels with the record from one piece of
    a run to the next; a run with no past (``new_history``) starts without it."""
    st, sup = _oscillator(400.0, 2.0)
    sysm = FESystem(st, sup)
    s0 = sysm.initial_state()
    s0.position[1, 0] += 1e-3
    record = StepStart.for_predictor("jerk", modified=False)
    h1 = solve_dynamic(sysm, t_end=0.5, dt=0.01, state=s0, start=record, predictor="jerk")
    assert h1.state is not None and record.last_dt == pytest.approx(0.01)
    # the acceleration at the start of the last step (t = 0.49 s)
    assert record.last_acceleration is not None
    np.testing.assert_array_equal(record.last_acceleration, h1.acceleration[-2].reshape(-1))
    # a new history ignores what the record held: the same steps as with a fresh record
    record.last_acceleration = np.full(sysm.n_dof, 50.0)
    runs = [solve_dynamic(sysm, t_end=0.6, dt=0.01, state=h1.state, t_start=0.5,
                          start=rec, predictor="jerk").position
            for rec in (record, StepStart.for_predictor("jerk", modified=False))]
    assert np.array_equal(runs[0], runs[1])


@pytest.mark.parametrize("predictor", ["auto", "velocity", "jerk"])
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
    with pytest.raises(ValueError, match="modified"):  # a record made for other settings
        solve_dynamic(sysm, t_end=0.1, dt=0.01, state=s0, start=StepStart(),
                      options=NewtonOptions(modified=False))


@pytest.mark.parametrize(("path", "least_kept"), [
    ("tests/models/pipe_4_slack_chains.yaml", 1),  # on the bed: mostly the exact tangent
    # clear of the bed: the kept factorisation is open (taken on 10 of the 80 steps: a fresh
    # start's later iteration is mostly lazy, which makes fresh starts as cheap)
    ("examples/hose.yaml", 5),
])
def test_a_kept_start_is_only_taken_with_a_valid_factorisation(
        monkeypatch, path: str, least_kept: int) -> None:
    """A step starts on the kept factorisation only when there is one, for its time step,
    made without the exact tangent of a bed that a node
    touched; its first evaluation then goes without the tangent and no factorisation
    precedes its first solve; a fresh start's first evaluation has the tangent."""
    from floatline.analysis import dynamic
    from floatline.fem.assembly import Assembler

    log: list[tuple[str, object]] = []
    iterate = dynamic._Stepper._iterate

    def watched(self, state_n, g_n, t_n, dt, start):  # type: ignore[no-untyped-def]
        if start.keep:
            assert self.opts.modified and self.factor is not None
            assert self.factor_dt == dt and not self.factor_exact
        log.append(("step", start))
        return iterate(self, state_n, g_n, t_n, dt, start)

    evaluate = FESystem.evaluate

    def evaluated(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        log.append(("evaluate", kwargs.get("tangent", True)))
        return evaluate(self, *args, **kwargs)

    factorize = Assembler.factorize

    def factorized(self, storage):  # type: ignore[no-untyped-def]
        log.append(("factorize", None))
        return factorize(self, storage)

    monkeypatch.setattr(dynamic._Stepper, "_iterate", watched)
    monkeypatch.setattr(FESystem, "evaluate", evaluated)
    monkeypatch.setattr(Assembler, "factorize", factorized)
    model = load_model(path)
    dyn = model.spec.analysis.dynamic
    assert dyn is not None
    dyn.duration = 8.0
    model.run()
    starts = [i for i, (kind, _) in enumerate(log) if kind == "step"]
    kept = fresh = 0
    for i in starts:
        start = log[i][1]
        assert isinstance(start, Start)
        assert log[i + 1][0] == "evaluate"
        assert log[i + 1][1] is (not start.keep)
        if start.keep:
            kept += 1
            assert i + 2 >= len(log) or log[i + 2][0] != "factorize"
        else:
            fresh += 1
    assert kept >= least_kept and fresh > 10


def test_a_failed_extrapolation_is_retried_from_the_velocity(monkeypatch) -> None:
    """A step that does not converge from a predictor "auto" chose other than the last
    velocity is taken again from that, at the same Δt, before any halving: here every
    extrapolating start is made to fail, so the run is the velocity predictor's, to the
    bit, with no halving and one retry per step that tried another start."""
    from floatline.analysis import dynamic

    st, sup = _oscillator(400.0, 2.0)
    sysm = FESystem(st, sup)
    s0 = sysm.initial_state()
    s0.position[1, 0] += 1e-3
    plain = solve_dynamic(sysm, t_end=1.0, dt=0.01, state=s0, predictor="velocity")
    iterate = dynamic._Stepper._iterate
    tried: list[str] = []

    def failing(self, state_n, g_n, t_n, dt, start):  # type: ignore[no-untyped-def]
        tried.append(start.predictor)
        out = iterate(self, state_n, g_n, t_n, dt, start)
        return (out if start.predictor == "velocity" else (False, *out[1:]))

    monkeypatch.setattr(dynamic._Stepper, "_iterate", failing)
    hist = solve_dynamic(sysm, t_end=1.0, dt=0.01, state=s0, predictor="auto")
    assert not hist.events
    others = sum(p != "velocity" for p in tried)
    assert others >= 6 and hist.predictor_retries == others  # the three trials of each
    assert np.array_equal(hist.position, plain.position)


def test_a_step_on_the_bed_closes_jerk_for_the_next(monkeypatch) -> None:
    """The stepper records whether a step's evaluations touched the seabed; "auto" then
    leaves "jerk" out of the next step's choice (the chain of the seabed-friction tests
    lies on the bed throughout: jerk is never taken)."""
    from floatline.analysis import dynamic
    from tests.test_seabed_friction_tangent import _dragged_line

    taken: list[str] = []
    iterate = dynamic._Stepper._iterate

    def watched(self, state_n, g_n, t_n, dt, start):  # type: ignore[no-untyped-def]
        taken.append(start.predictor)
        return iterate(self, state_n, g_n, t_n, dt, start)

    monkeypatch.setattr(dynamic._Stepper, "_iterate", watched)
    _dragged_line(NewtonOptions(modified=True))
    assert taken and "jerk" not in taken[3:]  # the first step knows no contact yet
