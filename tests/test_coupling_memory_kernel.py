"""The compiled radiation-memory kernel against the numpy reference of MemoryStates."""

from __future__ import annotations

import numpy as np
import pytest

from floatline.coupling.memory import MemoryStates
from floatline.hydro2d.memory import RadiationMemory
from floatline.sections import Rectangle

pytest.importorskip("numba")


@pytest.mark.parametrize("axisymmetric", [False, True])
def test_compiled_memory_force_matches_numpy(tmp_path, axisymmetric: bool) -> None:
    memory = RadiationMemory.build(Rectangle(2.0, 1.0), cache_dir=tmp_path)
    rng = np.random.default_rng(3)
    n = 57
    # immersions across the table: deep, partly immersed, dry, below the deepest knot
    z = rng.uniform(memory.z_rel[0] - 1.0, memory.z_rel[-1] + 0.2, n)
    z[:5] = [memory.z_rel[-1], memory.z_rel[0], 0.0, 0.3, -0.49]
    pair = [MemoryStates(memory, slice(None), n, axisymmetric) for _ in range(2)]
    pair[0].compiled, pair[1].compiled = False, True
    for m in pair:
        m.start(0.0)
        m.force(z, np.zeros((n, 3)), 0.0)  # the run's first evaluation
    for step in range(1, 4):
        w = rng.normal(size=(n, 3))
        t = 0.05 * step
        (f0, d0), (f1, d1) = (m.force(z, w, t) for m in pair)
        scale = np.max(np.abs(f0))
        np.testing.assert_allclose(f1, f0, rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(d1, d0, rtol=0, atol=1e-12 * np.max(np.abs(d0)))
        for m in pair:
            m.commit(w, t)
    # at the committed time (h = 0): the states alone, no tangent
    (f0, d0), (f1, d1) = (m.force(z, w, 0.15) for m in pair)
    np.testing.assert_allclose(f1, f0, rtol=0, atol=1e-12 * np.max(np.abs(f0)))
    assert not np.any(d1) and not np.any(d0)


@pytest.mark.parametrize("kind", ["circle", "box"])
def test_compiled_memory_in_a_run_matches_the_numpy_path(kind: str, tmp_path, monkeypatch
                                                         ) -> None:
    # The same short run with the compiled hook and memory kernels, and with both off
    # (FLOATLINE_COMPILED_HOOK=0): every stored position within 1e-9 m, and the hook's
    # force at the end (memory included) within 1e-8 of its size.
    import math

    from floatline.analysis.dynamic import solve_dynamic
    from floatline.analysis.static import solve_static
    from floatline.coupling import HydroCoupling
    from floatline.fem.loads import Gravity
    from floatline.fem.properties import BeamSection
    from floatline.fem.structure import Structure, chain, line_nodes
    from floatline.fem.supports import Supports
    from floatline.fem.system import FESystem
    from floatline.loads import HydroProperties, MemoryRadiation
    from floatline.sections import Circle
    from floatline.waves import Sea

    rho, g = 1025.0, 9.80665
    section = Circle(0.5) if kind == "circle" else Rectangle(2.0, 1.0)
    memory = RadiationMemory.build(section, rho=rho, g=g, cache_dir=tmp_path)
    mass = 0.5 * rho * section.area
    n_el = 6
    nodes = line_nodes([0.0, 0.0, 0.0], [12.0, 0.0, 0.0], n_el)
    beam = BeamSection.from_stiffness(mass, 1e8, 1e4, gj=1e4, inertia_x=0.1 * mass)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    supports = Supports(n_el + 1).spring(0, [1e3, 1e3, 0, 1e3, 0, 0]).spring(
        n_el, [1e3, 1e3, 0, 1e3, 0, 0])
    props = HydroProperties(section, MemoryRadiation(memory), rho=rho, gravity=g)
    types = np.zeros(n_el, dtype=int)
    results = []
    for compiled in ("1", "0"):
        monkeypatch.setenv("FLOATLINE_COMPILED_HOOK", compiled)
        calm = FESystem(structure, supports, Gravity(g), extra=HydroCoupling(
            structure, Sea.still_water(), [props], beam_section_type=types))
        start = solve_static(calm).state
        sea = Sea.regular(0.4, 3.0, direction=math.radians(60.0), ramp_duration=0.5,
                          gravity=g, water_density=rho)
        coupling = HydroCoupling(structure, sea, [props], beam_section_type=types)
        assert all(m.compiled == (compiled == "1") for m in coupling._memory["beam"])
        system = FESystem(structure, supports, Gravity(g), extra=coupling)
        history = solve_dynamic(system, 1.0, 0.05, state=start)
        force = coupling.evaluate(history.state, 1.0).force
        memory_force = coupling.last["beam"].memory_force
        assert memory_force is not None and np.max(np.abs(memory_force)) > 1.0  # [N/m]
        results.append((history.position, force))
    (p1, f1), (p0, f0) = results
    np.testing.assert_allclose(p1, p0, rtol=0, atol=1e-9)
    np.testing.assert_allclose(f1, f0, rtol=0, atol=1e-8 * np.max(np.abs(f0)))
