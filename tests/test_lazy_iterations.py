"""Lazy iterations (NewtonOptions.lazy_tangent): the residual alone, the correction from the
step's last factorisation, accepted only where it ends the step."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from floatline.analysis import NewtonOptions, solve_dynamic
from floatline.analysis.dynamic import LAZY_SWITCH, StepStart, TimeScheme, lazy_class
from floatline.analysis.newton import Norms
from floatline.analysis.static import solve_static
from floatline.fem import FESystem
from floatline.fem.assembly import Assembler
from floatline.model import load_model
from tests.test_analysis_dynamic import _oscillator
from tests.test_seabed_friction_tangent import _dragged_line


def test_the_size_classes_are_decades_of_the_tolerance() -> None:
    assert [lazy_class(x) for x in (0.0, 0.5, 9.9, 10.0, 99.0, 500.0, 5e3, LAZY_SWITCH)] == [
        0, 0, 0, 1, 1, 2, 3, 3]
    assert lazy_class(1.01 * LAZY_SWITCH) is None
    assert lazy_class(float("nan")) is None


def test_the_record_closes_a_class_that_does_not_pay_and_probes_it() -> None:
    """Three tries first; after a failure the class stays open while enough of the last
    ``window`` passed (break-even c_r / (1 + c_f) = 0.68); closed, it is taken every
    ``probe_every``-th chance, and one pass opens it again. Classes are kept apart."""
    rec = StepStart()
    for _ in range(3):
        assert rec.lazy_open(2)
        rec.record_lazy(2, False)
    chances = [rec.lazy_open(2) for _ in range(2 * rec.probe_every)]
    assert chances.count(True) == 2
    assert chances[rec.probe_every - 1] and chances[-1]
    assert rec.lazy_open(0)  # another class: untried
    rec.record_lazy(2, True)
    assert rec.lazy_open(2)
    # 3 of the last 4 passed (0.75 >= 0.68): open after a failure; 2 of 4 is not
    rec.lazy_outcomes[1] = [True, True, True, False]
    assert rec.lazy_open(1)
    rec.lazy_outcomes[1] = [True, False, True, False]
    assert not rec.lazy_open(1)
    # the record keeps the last window outcomes of a class
    for _ in range(3 * rec.window):
        rec.record_lazy(3, True)
    rec.record_lazy(3, False)
    assert len(rec.lazy_outcomes[3]) == rec.window and not rec.lazy_outcomes[3][-1]


@pytest.fixture(scope="module")
def hose() -> Iterator[tuple[FESystem, object]]:
    built = load_model("examples/hose.yaml").build()
    start = solve_static(built.start_system or built.system).state
    yield built.system, start


def _run(system: FESystem, start: object, options: NewtonOptions, monkeypatch,
         predictor: str = "auto") -> tuple[np.ndarray, int, int]:
    count = [0]
    factorize = Assembler.factorize

    def counted(self, storage):  # type: ignore[no-untyped-def]
        count[0] += 1
        return factorize(self, storage)

    monkeypatch.setattr(Assembler, "factorize", counted)
    h = solve_dynamic(system, 10.0, 0.1, state=start, options=options,  # type: ignore[arg-type]
                      scheme=TimeScheme.generalized_alpha(), output_every=10,
                      predictor=predictor)
    monkeypatch.setattr(Assembler, "factorize", factorize)
    assert not h.events
    return h.position, count[0], sum(h.iterations)


_TIGHT = NewtonOptions(force_tolerance=1e-12, displacement_tolerance=1e-13,
                       accept_contracting=False, max_iterations=400, lazy_tangent=False)


def test_lazy_iterations_keep_the_answer_with_half_the_factorisations(
        hose, monkeypatch) -> None:
    """The README's hose, 10 s, full Newton from the velocity predictor (the same start
    every step): against a run converged to 1e-12, the run at the default tolerances ends
    within two per-step correction tolerances (1e-7 L = 2e-5 m, L = 200 m) with lazy
    iterations as without (measured 8.6e-6 and 9.0e-7 m; accepting every lazy iterate as
    converged ends 6.9e-4 m off), and factorises about half as often (measured 101 against
    201) for the same iterations."""
    system, start = hose
    tight, _, _ = _run(system, start, _TIGHT, monkeypatch, "velocity")
    plain, n_plain, its_plain = _run(
        system, start, NewtonOptions(lazy_tangent=False), monkeypatch, "velocity")
    lazy, n_lazy, its_lazy = _run(system, start, NewtonOptions(), monkeypatch, "velocity")
    bound = 2 * NewtonOptions().displacement_tolerance * system.length_scale
    assert np.max(np.abs(plain - tight)) < bound
    assert np.max(np.abs(lazy - tight)) < bound
    assert n_lazy < 0.6 * n_plain
    assert abs(its_lazy - its_plain) <= 0.05 * its_plain


def test_with_the_chosen_starts_the_answer_stays_within_the_tolerances(
        hose, monkeypatch) -> None:
    """Modified Newton with ``auto`` (the model files' settings): lazy iterations make
    fresh starts cheaper and change which starts are taken, so the iteration paths differ
    more; both runs stay within 5 per-step tolerances of the tight run (measured 0.42
    without and 0.76 with them), and the lazy one factorises less (101 against 165)."""
    system, start = hose
    tight, _, _ = _run(system, start, _TIGHT, monkeypatch, "velocity")
    plain, n_plain, _ = _run(system, start, NewtonOptions(modified=True, lazy_tangent=False),
                             monkeypatch)
    lazy, n_lazy, _ = _run(system, start, NewtonOptions(modified=True), monkeypatch)
    bound = 5 * NewtonOptions().displacement_tolerance * system.length_scale
    assert np.max(np.abs(plain - tight)) < bound
    assert np.max(np.abs(lazy - tight)) < bound
    assert n_lazy < 0.8 * n_plain


def _spied(monkeypatch, change=None) -> dict[str, bool]:
    """FESystem.evaluate watched: ``last["tangent"]`` is the last call's flag; ``change``
    may alter each evaluation (ev, tangent) in place."""
    last = {"tangent": True}
    evaluate = FESystem.evaluate

    def spy(self, *args, **kwargs):  # type: ignore[no-untyped-def]
        last["tangent"] = kwargs.get("tangent", True)
        ev = evaluate(self, *args, **kwargs)
        if change is not None:
            change(ev, last["tangent"])
        return ev

    monkeypatch.setattr(FESystem, "evaluate", spy)
    return last


def _pair(system: FESystem, start: object, dt: float) -> tuple[object, object, StepStart]:
    """The same run without and with lazy iterations (full Newton from the velocity
    predictor; every chance of a lazy iteration taken)."""
    runs = []
    for lazy in (False, True):
        record = StepStart(predictors=("velocity",), modified=False, probe_every=1)
        runs.append((solve_dynamic(
            system, 10.0, dt, state=start,  # type: ignore[arg-type]
            options=NewtonOptions(lazy_tangent=lazy), scheme=TimeScheme.generalized_alpha(),
            predictor="velocity", start=record), record))
    (off, _), (on, record) = runs
    return off, on, record


@pytest.mark.parametrize("dt", [0.1, 0.3])
def test_a_lazy_iteration_that_does_not_end_the_step_leaves_it_as_without(
        hose, monkeypatch, dt: float) -> None:
    """No iterate evaluated without its tangent passes the tests here: every lazy iteration
    fails, is evaluated again with its tangent, and the run is the run without lazy
    iterations to the bit (iterations counted alike: the lazy one is taken back)."""
    last = _spied(monkeypatch)
    converged, after = Norms.converged, Norms.converged_after_correction
    monkeypatch.setattr(Norms, "converged",
                        lambda self, *a, **k: last["tangent"] and converged(self, *a, **k))
    monkeypatch.setattr(Norms, "converged_after_correction",
                        lambda self, *a, **k: last["tangent"] and after(self, *a, **k))
    off, on, record = _pair(*hose, dt)
    outcomes = [o for v in record.lazy_outcomes.values() for o in v]
    assert outcomes and not any(outcomes)
    np.testing.assert_array_equal(on.position, off.position)
    np.testing.assert_array_equal(on.velocity, off.velocity)
    assert on.iterations == off.iterations


def test_a_lazy_iteration_that_meets_the_bed_is_not_accepted(hose, monkeypatch) -> None:
    """Every evaluation without a tangent says a node touched the bed (the factorisation
    before it has no contact in it): no lazy iteration may end a step, and the run is the
    run without them."""
    def touch(ev, tangent: bool) -> None:
        if not tangent:
            ev.seabed_contact = True

    _spied(monkeypatch, touch)
    off, on, record = _pair(*hose, 0.1)
    outcomes = [o for v in record.lazy_outcomes.values() for o in v]
    assert outcomes and not any(outcomes)
    np.testing.assert_array_equal(on.position, off.position)
    assert on.iterations == off.iterations


def test_no_lazy_iteration_after_a_kept_factorisation(hose, monkeypatch) -> None:
    """A lazy iteration follows a correction from a tangent of its own step: with modified
    Newton (a kept start's first evaluation has no tangent) no two evaluations without a
    tangent come in a row within a step."""
    system, start = hose
    log: list[tuple[float, bool]] = []
    evaluate = FESystem.evaluate

    def spy(self, state, t, *args, **kwargs):  # type: ignore[no-untyped-def]
        log.append((t, kwargs.get("tangent", True)))
        return evaluate(self, state, t, *args, **kwargs)

    monkeypatch.setattr(FESystem, "evaluate", spy)
    record = StepStart(predictors=("velocity",), modified=True)
    solve_dynamic(system, 10.0, 0.1, state=start, options=NewtonOptions(modified=True),
                  scheme=TimeScheme.generalized_alpha(), predictor="velocity", start=record)
    kept_starts = sum(n for st, n in record.counts.items() if st.keep)
    assert kept_starts > 0 and any(record.lazy_outcomes.values())
    pairs = zip(log[:-1], log[1:], strict=True)
    assert not any(a[0] == b[0] and not a[1] and not b[1] for a, b in pairs)


def test_no_lazy_iteration_on_the_seabed() -> None:
    """Every evaluation of the chain dragged over the bed touches it: the run is the same,
    bit for bit, with lazy iterations allowed or not."""
    for modified in (False, True):
        on, _, _ = _dragged_line(NewtonOptions(modified=modified))
        off, _, _ = _dragged_line(NewtonOptions(modified=modified, lazy_tangent=False))
        np.testing.assert_array_equal(on, off)


def test_every_step_is_handed_out_and_the_stored_ones_after() -> None:
    st, sup = _oscillator(400.0, 2.0)
    sysm = FESystem(st, sup)
    s0 = sysm.initial_state()
    s0.position[1, 0] += 1e-3
    seen: list[tuple[str, float]] = []
    solve_dynamic(sysm, 0.1, 0.01, state=s0, output_every=4,
                  on_step=lambda s: seen.append(("step", s.time)),
                  callback=lambda s: seen.append(("stored", s.time)))
    steps = [t for kind, t in seen if kind == "step"]
    stored = [t for kind, t in seen if kind == "stored"]
    np.testing.assert_allclose(steps, np.arange(1, 11) * 0.01, rtol=1e-12)
    np.testing.assert_allclose(stored, [0.04, 0.08, 0.1], rtol=1e-12)
    assert seen.index(("stored", stored[0])) == seen.index(("step", stored[0])) + 1
