"""Lazy iterations (NewtonOptions.lazy_tangent): the residual alone, the correction from the
step's last factorisation, accepted only where it ends the step."""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np
import pytest

from floatline.analysis import NewtonOptions, solve_dynamic
from floatline.analysis.dynamic import LAZY_SWITCH, StepStart, TimeScheme, lazy_class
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


@pytest.fixture(scope="module")
def hose() -> Iterator[tuple[FESystem, object]]:
    built = load_model("examples/hose.yaml").build()
    start = solve_static(built.start_system or built.system).state
    yield built.system, start


def _run(system: FESystem, start: object, options: NewtonOptions, monkeypatch
         ) -> tuple[np.ndarray, int, int]:
    count = [0]
    factorize = Assembler.factorize

    def counted(self, storage):  # type: ignore[no-untyped-def]
        count[0] += 1
        return factorize(self, storage)

    monkeypatch.setattr(Assembler, "factorize", counted)
    h = solve_dynamic(system, 10.0, 0.1, state=start, options=options,  # type: ignore[arg-type]
                      scheme=TimeScheme.generalized_alpha(), output_every=10)
    monkeypatch.setattr(Assembler, "factorize", factorize)
    assert not h.events
    return h.position, count[0], sum(h.iterations)


@pytest.mark.parametrize("modified", [False, True])
def test_lazy_iterations_keep_the_answer_with_half_the_factorisations(
        hose, monkeypatch, modified: bool) -> None:
    """The README's hose, 10 s: against a run converged to 1e-12, the runs at the default
    tolerances end 2.7e-5 to 3.2e-5 m off (measured; 1.3 to 1.6 times the per-step
    correction tolerance 1e-7 L, L = 200 m), with or without lazy iterations: they must
    stay within 5 such tolerances, and within 1.5 times the deviation without them. The
    lazy run factorises about half as often (measured 101 against 201 and 165), for the
    same iterations."""
    system, start = hose
    tight, _, _ = _run(system, start, NewtonOptions(
        force_tolerance=1e-12, displacement_tolerance=1e-13, accept_contracting=False,
        max_iterations=400, lazy_tangent=False), monkeypatch)
    plain, n_plain, its_plain = _run(
        system, start, NewtonOptions(modified=modified, lazy_tangent=False), monkeypatch)
    lazy, n_lazy, its_lazy = _run(
        system, start, NewtonOptions(modified=modified), monkeypatch)
    bound = 5 * NewtonOptions().displacement_tolerance * system.length_scale
    dev_plain = np.max(np.abs(plain - tight))
    dev_lazy = np.max(np.abs(lazy - tight))
    assert dev_plain < bound and dev_lazy < bound
    assert dev_lazy < 1.5 * dev_plain
    assert n_lazy < 0.7 * n_plain
    assert abs(its_lazy - its_plain) <= 0.05 * its_plain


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
