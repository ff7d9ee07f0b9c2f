"""A time step accepted on its last correction, without evaluating the corrected iterate.

The rule (Hairer & Wanner 1996, IV.8, for simplified Newton iterations): iterations that
contract by θ leave an error of at most θ/(1 − θ) |δ| after the correction δ, and a
residual of about θ |r|. The checks compare against the same problem iterated to 1e-12
(a reference that does not use the rule): the positions must agree within the
displacement tolerance × the structure's size (the rule's promise, times a factor 10 for
the accumulation of the per-step errors over the steps of the record, which the damping
of the structure in water keeps from growing), and the rule must actually save
evaluations.

The wave sums are not reused within a step here (``reuse_kinematics=0``): a reused sum is
that of a point up to a thousandth of the shortest wave length away, which makes the answer
depend on the iterates' path at that level (1.2 mm of sway over these 20 s between the
velocity and the acceleration predictor, both iterated to 1e-12; 1.4e-5 m without the
reuse), more than the rule's promise this test checks.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from floatline.analysis.dynamic import solve_dynamic
from floatline.analysis.newton import NewtonOptions, Norms
from floatline.analysis.static import solve_static
from floatline.coupling import HydroCoupling
from floatline.fem.loads import Gravity
from floatline.fem.properties import BeamSection
from floatline.fem.structure import Structure, chain, line_nodes
from floatline.fem.supports import Supports
from floatline.fem.system import FESystem
from floatline.hydro2d import ImmersionTable
from floatline.loads import FrankRadiation, HydroProperties
from floatline.sections import Circle
from floatline.waves import Sea, jonswap

RHO, G = 1025.0, 9.80665


def _pipe_in_waves(tmp_path) -> tuple[FESystem, object]:
    section = Circle(0.5)
    n_el, length = 30, 60.0
    mass = 0.5 * RHO * section.area
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    beam = BeamSection.from_stiffness(mass, 1e8, 2e5, gj=1e5, inertia_x=mass * 0.25**2)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    end = [1e4, 1e4, 0.0, 1e3, 0.0, 0.0]
    supports = Supports(n_el + 1).spring(0, end).spring(n_el, end)
    table = ImmersionTable.build(section, 2 * math.pi / 6.0, rho=RHO, g=G, cache_dir=tmp_path)
    props = HydroProperties(section, FrankRadiation(table), cd_y=1.0, cd_z=1.0, cd_x=0.02,
                            rho=RHO, gravity=G)
    types = np.zeros(n_el, dtype=int)

    def system(sea: Sea) -> FESystem:
        return FESystem(structure, supports, Gravity(G), extra=HydroCoupling(
            structure, sea, [props], beam_section_type=types, reuse_kinematics=0.0))

    start = solve_static(system(Sea.still_water())).state
    sea = Sea.irregular(jonswap(1.5, 6.0), 60, seed=5, direction=math.pi / 3,
                        ramp_duration=6.0, gravity=G, water_density=RHO)
    return system(sea), start


def test_the_accepted_correction_is_within_the_tolerance_of_the_converged_answer(tmp_path
                                                                                  ) -> None:
    sysm, start = _pipe_in_waves(tmp_path)
    calls = {"n": 0}
    evaluate = sysm.evaluate

    def counted(*args, **kwargs):  # type: ignore[no-untyped-def]
        calls["n"] += 1
        return evaluate(*args, **kwargs)

    sysm.evaluate = counted  # type: ignore[method-assign]
    tight = NewtonOptions(force_tolerance=1e-12, displacement_tolerance=1e-13,
                          accept_contracting=False)
    ref = solve_dynamic(sysm, 20.0, 0.1, state=start, options=tight)
    n_strict = calls["n"]
    results = {}
    for accept in (False, True):
        calls["n"] = 0
        opts = NewtonOptions(accept_contracting=accept)
        results[accept] = (solve_dynamic(sysm, 20.0, 0.1, state=start, options=opts),
                           calls["n"])
    length = sysm.length_scale
    tol = NewtonOptions().displacement_tolerance * length
    for accept, (hist, _) in results.items():
        err = float(np.max(np.abs(hist.position - ref.position)))
        assert err <= 10.0 * tol, (accept, err, tol)
        assert not hist.events
    # the motion is not trivial: the pipe heaves by decimetres
    assert float(np.ptp(ref.position[:, 15, 2])) > 0.2
    # fewer evaluations: one per step at least in most steps
    n_plain, n_accept = results[False][1], results[True][1]
    n_steps = 200
    assert n_accept <= n_plain - 0.5 * n_steps, (n_plain, n_accept)
    assert n_strict > n_plain


@pytest.mark.parametrize(
    ("rates", "expected"),
    [
        ((0.01, 0.01, 0.01), True),    # fast contraction: the estimate is below tolerance
        ((0.0, 0.0, 0.0), False),      # a first iteration: no rate, no acceptance
        ((0.3, 0.01, 0.01), False),    # one slow ratio: the estimate is not trusted
        ((0.2, 0.2, 0.2), False),      # θ/(1-θ) |δ| = 0.25 · 8e-7 > 1e-7
    ],
)
def test_the_acceptance_rule(rates: tuple[float, float, float], expected: bool) -> None:
    """Norms chosen so that the plain test fails (|δ| = 8 tol) and the estimate decides."""
    opts = NewtonOptions()
    norms = Norms(residual=8e-6, reference=1.0, translation=8e-7, rotation=8e-7)
    assert not norms.converged(opts, 1.0)
    assert norms.converged_after_correction(rates, opts, 1.0) is expected
