"""Building models: catenary guess, ring, ramped motion, and a floating pipe's static draft."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from floatline.model import loads_model
from floatline.model.geometry import catenary, ring
from floatline.model.motion import RampedMotion


def test_catenary_has_its_length_and_satisfies_the_catenary_equation() -> None:
    a, b = np.array([0.0, 0.0, 0.0]), np.array([60.0, 80.0, -20.0])
    pts = catenary(a, b, 130.0, 400, None)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    # chords of 400 equal arcs: shorter than the arc by O(h^2) (1e-4 relative)
    assert seg.sum() == pytest.approx(130.0, rel=1e-4)
    assert np.allclose(pts[0], a) and np.allclose(pts[-1], b)
    # planar: every point in the vertical plane through the ends
    e = (b - a)[:2] / np.linalg.norm((b - a)[:2])
    normal = np.array([-e[1], e[0]])
    assert np.max(np.abs((pts[:, :2] - a[:2]) @ normal)) < 1e-9
    # the standard catenary through both ends: sqrt(L^2 - dz^2) = 2 A sinh(X / (2 A)), then
    # z(x) = A cosh((x - x0)/A) + c with x0, c from the two end conditions
    span, dz, length = 100.0, -20.0, 130.0
    big_a = brentq(lambda q: 2 * q * math.sinh(span / (2 * q)) - math.sqrt(length**2 - dz**2),
                   1.0, 1e4)
    x0 = brentq(lambda q: big_a * (math.cosh((span - q) / big_a) - math.cosh(-q / big_a)) - dz,
                -1e3, 1e3)
    c = -big_a * math.cosh(-x0 / big_a)
    x = (pts[:, :2] - a[:2]) @ e
    z_exact = big_a * np.cosh((x - x0) / big_a) + c
    # the nodes come from a 2001-point sampling, linearly interpolated: error ~1e-5 m
    assert np.allclose(pts[:, 2], z_exact, atol=1e-4)


def test_catenary_lies_on_the_seabed_where_it_would_dip_below() -> None:
    pts = catenary(np.array([0.0, 0, 0]), np.array([100.0, 0, -40]), 130.0, 130, -40.0)
    assert pts[:, 2].min() >= -40.0 - 1e-9
    on_bed = np.isclose(pts[:, 2], -40.0)
    # touch-down with zero slope: the grounded part is a contiguous run at the anchor end
    assert on_bed[-1] and on_bed.sum() > 10
    assert np.all(np.diff(on_bed.astype(int)) >= 0)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert seg.sum() == pytest.approx(130.0, rel=2e-3)  # chords of a resampled curve


def test_catenary_shorter_than_its_span_is_refused() -> None:
    with pytest.raises(ValueError, match="at least the distance"):
        catenary(np.zeros(3), np.array([10.0, 0, 0]), 9.0, 5, None)


def test_catenary_too_long_to_lie_taut_is_refused_with_the_limit() -> None:
    """25 m drop plus 90 m span: 115 m is the longest line that hangs and then lies straight
    to the anchor; a longer one would have to lie slack, which the initial shape cannot do."""
    start, end = np.array([0.0, 0, -5]), np.array([90.0, 0, -30])
    with pytest.raises(ValueError, match=r"length = 120 m: .*\(115 m\).*at most 115 m"):
        catenary(start, end, 120.0, 60, -30.0)
    pts = catenary(start, end, 114.0, 60, -30.0)
    assert np.isclose(pts[:, 2], -30.0).sum() > 30  # mostly grounded, and laid
    # at the limit itself: the tautest laid shape, not a straight line
    at_limit = catenary(start, end, 115.0, 60, -30.0)
    assert np.isclose(at_limit[:, 2], -30.0).sum() > 30
    # an anchor 5 m off the bottom: the line drops 5 m to the bed there, so 25 + 5 + 90 m
    off = np.array([90.0, 0, -25])
    with pytest.raises(ValueError, match=r"at most 120 m"):
        catenary(start, off, 121.0, 60, -30.0)
    for length in (100.0, 119.0):
        pts = catenary(start, off, length, 60, -30.0)
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        assert np.allclose(pts[-1], off) and pts[:, 2].min() >= -30.0 - 1e-9
        # equal arcs of the guess: no element stretched to reach an end it missed
        assert seg.max() < 1.2 * length / 60 and seg.sum() == pytest.approx(length, rel=1e-2)


def test_ring_nodes_are_on_the_circle() -> None:
    pts = ring(np.array([1.0, 2.0, 0.0]), 25.0, 32, 0.0)
    assert np.allclose(np.hypot(pts[:, 0] - 1.0, pts[:, 1] - 2.0), 25.0)
    assert np.allclose(pts[:, 2], 0.0)


class _Sine:
    def displacement(self, t: float) -> np.ndarray:
        return np.full(6, math.sin(t))

    def velocity(self, t: float) -> np.ndarray:
        return np.full(6, math.cos(t))

    def acceleration(self, t: float) -> np.ndarray:
        return np.full(6, -math.sin(t))


@pytest.mark.parametrize("t", [0.7, 2.3, 4.9, 6.0])
def test_ramped_motion_derivatives_match_finite_differences(t: float) -> None:
    m = RampedMotion(_Sine(), 5.0)
    h = 1e-5
    v_fd = (m.displacement(t + h) - m.displacement(t - h)) / (2 * h)
    a_fd = (m.velocity(t + h) - m.velocity(t - h)) / (2 * h)
    # central differences with h = 1e-5: error ~ h^2 |x'''| ~ 1e-10, round-off ~ 1e-11/h
    assert np.allclose(m.velocity(t), v_fd, atol=1e-6)
    assert np.allclose(m.acceleration(t), a_fd, atol=1e-6)
    assert np.allclose(RampedMotion(_Sine(), 5.0).displacement(0.0), 0.0)


FLOATING_PIPE = """\
name: draft
environment: {depth: 50}
section_types:
  pipe:
    structure: {type: pipe, outer_diameter: 0.5, wall_thickness: 0.03, density: 950,
                youngs_modulus: 1.0e9}
    hydrodynamics: {shape: {type: circle, diameter: 0.5}, approach: simplified}
lines:
  - {name: pipe, section: pipe, elements: 6,
     geometry: {type: straight, start: [0, 0, 0], end: [30, 0, 0]}}
supports:
  - {node: pipe.start, dofs: [ux, uy, rx, rz]}
  - {node: pipe.end, dofs: [uy]}
output:
  variables: [position, z_rel, immersed_area, effective_tension]
"""


def _segment_area(z_centre: float, radius: float) -> float:
    """Immersed area of a circle whose centre is z_centre above the water line (closed form)."""
    c = np.clip(z_centre / radius, -1.0, 1.0)
    return float(radius**2 * math.acos(c) - z_centre * math.sqrt(max(radius**2 - z_centre**2,
                                                                         0.0)))


def test_static_draft_of_a_floating_pipe_matches_the_closed_form() -> None:
    ds = loads_model(FLOATING_PIPE, "draft.yaml").run()
    r_o, r_i = 0.25, 0.22
    mass = 950.0 * math.pi * (r_o**2 - r_i**2)  # kg/m, empty pipe
    # Archimedes: rho A_S(z) = m, solved for the centre height with an independent formula
    z_expected = brentq(lambda z: 1025.0 * _segment_area(z, r_o) - mass, -r_o, r_o)
    z = ds["position"].isel(time=0).values[:, 2]
    # Newton tolerance 1e-7 of the weight: draft error far below a micrometre
    assert np.allclose(z, z_expected, atol=1e-6)
    assert np.allclose(ds["z_rel"].isel(time=0).values, z_expected, atol=1e-6)
    assert np.allclose(ds["immersed_area"].isel(time=0).values, mass / 1025.0, rtol=1e-5)
    assert ds.sizes["time"] == 1  # static only


TWO_LINES = """\
name: two
environment: {depth: 50}
section_types:
  s: {structure: {type: given, mass_per_length: 10, ea: 1.0e6, ei: 1.0e3}}
lines:
  - {name: a, section: s, elements: 4, geometry: {type: straight, start: [0, 0, 0], end: [8, 0, 0]}}
  - {name: b, section: s, elements: 2, geometry: {type: straight, start: a.end, end: [8, 4, 0]}}
  - {name: c, section: s, elements: 3, geometry: {type: straight, start: [0, 6, 0], end: [8, 6, 0]}}
connections:
  - {nodes: [b.end, "c[-1]"]}
"""


def test_lines_share_referenced_and_connected_nodes() -> None:
    # line c moved so that its last node is where b ends
    text = TWO_LINES.replace("start: [0, 6, 0], end: [8, 6, 0]", "start: [0, 4, 0], end: [8, 4, 0]")
    mesh = loads_model(text, "two.yaml").mesh
    a, b, c = mesh.lines
    # a: 5 nodes; b starts at a.end (2 elements: 2 new nodes); c: 4 nodes, its last merged
    # with b's last: 5 + 2 + 4 - 1 = 10 nodes
    assert mesh.n_node == 10
    assert b.nodes[0] == a.nodes[-1]
    assert b.nodes[-1] == c.nodes[-1]
    assert np.allclose(mesh.positions[b.nodes[-1]], [8.0, 4.0, 0.0])
    # every element joins two distinct nodes at its initial length
    for ln in mesh.lines:
        d = np.linalg.norm(np.diff(mesh.positions[ln.elements], axis=1)[:, 0], axis=1)
        assert np.all(d > 0.0)


def test_connection_of_distant_nodes_is_refused() -> None:
    from floatline.model import ModelFileError

    with pytest.raises(ModelFileError, match=r"connections\[0\]\.nodes \(line 10\).*2 m apart"):
        loads_model(TWO_LINES, "two.yaml")


def test_forced_motion_from_a_csv_table_is_followed_at_its_knots(tmp_path: Path) -> None:
    t = np.round(np.arange(0.0, 1.01, 0.1), 10)
    ux = 0.02 * t**2
    rows = ["time,ux,uy,uz,rx,ry,rz"] + [f"{a:.10g},{b:.10g},0,0,0,0,0" for a, b in
                                         zip(t, ux, strict=True)]
    (tmp_path / "motion.csv").write_text("\n".join(rows) + "\n")
    text = (Path(__file__).parent / "models" / "tiny_pipe.yaml").read_text().replace(
        "supports:\n  - {node: pipe.start, dofs: [ux, uy, uz, rx]}",
        "forced_motions:\n  - {node: pipe.start, dofs: [ux, uy, uz], ramp: false,\n"
        "     motion: {type: table, csv: motion.csv}}\nsupports:\n"
        "  - {node: pipe.start, dofs: [rx]}",
    )
    (tmp_path / "m.yaml").write_text(text)
    from floatline.model import load_model

    ds = load_model(tmp_path / "m.yaml").run()
    x = ds["position"].isel(node=0).sel(component="x").values
    # a spline through the table passes through its knots: exact up to round-off
    assert np.allclose(x, 0.02 * ds["time"].values ** 2, atol=1e-12)


def test_a_motion_table_shorter_than_the_run_is_refused(tmp_path: Path) -> None:
    from floatline.model import ModelFileError

    text = (Path(__file__).parent / "models" / "tiny_pipe.yaml").read_text().replace(
        "supports:\n  - {node: pipe.start, dofs: [ux, uy, uz, rx]}",
        "forced_motions:\n  - node: pipe.start\n    dofs: [ux]\n    motion:\n"
        "      type: table\n      time: [0, 0.2]\n      values: [[0, 0, 0, 0, 0, 0], "
        "[0.1, 0, 0, 0, 0, 0]]\nsupports:\n  - {node: pipe.start, dofs: [uy, uz, rx]}",
    )
    with pytest.raises(ModelFileError, match=r"forced_motions\[0\]\.motion \(line \d+\).*"
                                             r"covers t = 0 \.\.\. 0\.2 s"):
        loads_model(text, "m.yaml")


def test_coarse_floating_line_is_reported_with_the_length_that_would_do() -> None:
    """tiny_pipe: 5 m elements in a 39 m wave, (kL)²/8 = 8 %; with 2.5 m elements 2 %."""
    text = (Path(__file__).parent / "models" / "tiny_pipe.yaml").read_text()
    notes = loads_model(text, "m.yaml").build().notes
    coarse = [n for n in notes if n.startswith("line 'pipe'")]
    assert len(coarse) == 1 and "is 5 m long" in coarse[0] and "8.1 %" in coarse[0]
    fine = loads_model(text.replace("elements: 8", "elements: 16"), "m.yaml").build().notes
    assert not [n for n in fine if n.startswith("line 'pipe'")]


PIPE_ON_SEABED = """\
name: laid
environment: {depth: 20, seabed: {normal_stiffness: 1.0e5}}
section_types:
  pipe:
    structure: {type: pipe, outer_diameter: 0.5, wall_thickness: 0.03, density: 7850,
                youngs_modulus: 2.1e11}
    hydrodynamics: {shape: {type: circle, diameter: 0.5}, approach: simplified}
lines:
  - {name: pipe, section: pipe, elements: 10,
     geometry: {type: straight, start: [0, 0, -20], end: [50, 0, -20]}}
supports:
  - {node: pipe.start, dofs: [ux, uy, rx, rz]}
  - {node: pipe.end, dofs: [uy]}
output:
  variables: [position]
"""


def test_a_pipe_rests_on_the_bottom_of_its_section() -> None:
    """A steel pipe laid on the seabed: its axis settles one radius above the bed, less the
    penalty penetration w / k_n of its submerged weight w per metre (closed form)."""
    ds = loads_model(PIPE_ON_SEABED, "laid.yaml").run()
    r_o, r_i = 0.25, 0.22
    w = (7850.0 * math.pi * (r_o**2 - r_i**2) - 1025.0 * math.pi * r_o**2) * 9.80665
    z = ds["position"].isel(time=0).values[:, 2]
    penetration = -20.0 + r_o - z
    # vertical balance, exact: Σ k_n l_i p_i carries the whole submerged weight (tributary
    # lengths 2.5 m at the ends, 5 m inside; Newton tolerance 1e-7 of the weight)
    tributary = np.full(z.size, 5.0)
    tributary[[0, -1]] = 2.5
    assert 1.0e5 * np.sum(tributary * penetration) == pytest.approx(w * 50.0, rel=1e-6)
    # node by node: the consistent end moments of the weight bend the pipe on its elastic
    # bed, by 0.54 mm at the free ends and at most 0.13 mm inside (of a 14 mm penetration);
    # on its axis (offset 0) the nodes would sit 0.25 m lower
    assert np.allclose(penetration[1:-1], w / 1.0e5, atol=2e-4)
    assert np.allclose(penetration[[0, -1]], w / 1.0e5, atol=1e-3)  # 0.54 mm at the ends


CHAIN_WITH_TOUCHDOWN = """\
name: touchdown
environment: {depth: 30, seabed: {normal_stiffness: 1.0e4}}
section_types:
  chain:
    structure: {type: given, mass_per_length: 200, ea: 5.0e8}
    hydrodynamics: {shape: {type: circle, diameter: 0.4}, approach: simplified}
lines:
  - {name: m, section: chain, element_type: bar, elements: 60,
     geometry: {type: catenary, start: [0, 0, -5], end: [90, 0, -30], length: 105}}
supports:
  - {node: m.start, dofs: [ux, uy, uz]}
  - {node: m.end, dofs: [ux, uy, uz]}
"""


def test_a_chain_touching_down_starts_and_stays_on_the_bottom_of_its_section() -> None:
    """Catenary nodes laid on the bed, and those near the touchdown that the 0.2 m radius
    would put into it, start with their bottom on the bed; in equilibrium no node sinks
    more than the penalty penetration of the chain's weight."""
    built = loads_model(CHAIN_WITH_TOUCHDOWN, "m.yaml").build()
    z0 = built.system.initial_state().position[:, 2]
    assert z0.min() >= -30.0 + 0.2 - 1e-12
    assert np.sum(np.isclose(z0, -29.8)) > 10  # a grounded run
    ds = loads_model(CHAIN_WITH_TOUCHDOWN, "m.yaml").run()
    z = ds["position"].isel(time=0).values[:, 2]
    w = (200.0 - 1025.0 * math.pi * 0.2**2) * 9.80665  # submerged weight [N/m]
    # a grounded node carries the weight of its own tributary length on its own contact
    # spring: it sinks w / k_n exactly (Newton tolerance 1e-7 of the weight: far below a
    # micrometre), and none sinks more
    assert z.min() == pytest.approx(-29.8 - w / 1.0e4, abs=1e-6)
