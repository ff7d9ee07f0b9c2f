"""Assembly on a precomputed pattern, banded and sparse factorisation, compiled kernels."""

import numpy as np
import pytest

from floatline.fem import (
    Assembler,
    BarElements,
    BeamSection,
    FESystem,
    Structure,
    Supports,
    chain,
    exp_so3,
    line_nodes,
)
from floatline.fem.assembly import matvec
from floatline.fem.engine import NUMBA_AVAILABLE
from floatline.fem.shape_functions import FramedMatrices


def _ring_groups(n_node: int):
    conn = np.stack([np.arange(n_node), (np.arange(n_node) + 1) % n_node], 1)  # a closed ring
    dofs = np.concatenate([6 * conn[:, :1] + np.arange(6), 6 * conn[:, 1:] + np.arange(6)], 1)
    nodes = 6 * np.arange(n_node)[:, None] + np.arange(6)
    return {"beam": dofs, "node": nodes}


@pytest.mark.parametrize("kind", ["banded", "sparse"])
def test_assembled_solve_matches_a_dense_solve(kind):
    """Random element matrices on a ring (renumbered by RCM) vs a dense solve on free DOF.

    Tolerance 1e-8 relative: random non-symmetric matrices have condition numbers ~1e3-1e5.
    """
    rng = np.random.default_rng(0)
    n_node = 30
    groups = _ring_groups(n_node)
    cons = np.zeros(6 * n_node, bool)
    cons[:6] = True
    cons[40] = True
    a = rng.normal(size=(n_node, 12, 12)) + 12 * np.eye(12)
    d = rng.normal(size=(n_node, 6, 6))
    asm = Assembler(6 * n_node, groups, cons, solver=kind)
    assert asm.kind == kind
    assert asm.band < 6 * 4  # RCM keeps the closed ring narrow (ring order would give ~180)
    assert asm.n_rows == 6 * n_node - 7  # the constrained DOF are not stored
    parts = [("beam", a), ("node", d), ("beam", a)]
    x = asm.factorize(asm.assemble(parts, scales=[1.0, 2.0, 0.5])).solve(
        b := rng.normal(size=6 * n_node) * ~cons
    )
    dense = np.zeros((6 * n_node, 6 * n_node))
    for e in range(n_node):
        for s, mats in ((1.5, a), (2.0, d)):
            idx = groups["beam"][e] if mats is a else groups["node"][e]
            dense[np.ix_(idx, idx)] += s * mats[e]
    free = ~cons
    ref = np.zeros_like(b)
    ref[free] = np.linalg.solve(dense[np.ix_(free, free)], b[free])
    assert np.abs(x - ref).max() < 1e-8 * np.abs(ref).max()
    assert np.all(x[cons] == 0.0)
    # the plain sum as CSC (for eigen analysis) agrees with the dense sum
    csc = asm.to_csc([("beam", 1.5 * a), ("node", 2.0 * d)]).toarray()
    assert np.allclose(csc, dense)
    # the compiled assembly (parts of a group summed, then scattered once) and the numpy
    # one (a bincount per part) give the same storage to round-off
    stored = {}
    for use_numba in {False, NUMBA_AVAILABLE}:
        asm.use_numba = use_numba
        stored[use_numba] = asm.assemble(parts, scales=[1.0, 2.0, 0.5])
    assert np.abs(stored[False] - stored[NUMBA_AVAILABLE]).max() < 1e-13 * np.abs(
        stored[False]).max()


def test_matvec_equals_the_assembled_product():
    rng = np.random.default_rng(1)
    groups = _ring_groups(10)
    a = rng.normal(size=(10, 12, 12))
    x = rng.normal(size=60)
    asm = Assembler(60, groups, np.zeros(60, bool), solver="sparse")
    dense = asm.to_csc([("beam", a)]).toarray()
    for use_numba in {False, NUMBA_AVAILABLE}:
        assert np.allclose(matvec(60, groups, [("beam", a)], x, use_numba=use_numba), dense @ x)


def test_bad_group_and_solver_are_rejected():
    groups = _ring_groups(4)
    with pytest.raises(ValueError, match="solver"):
        Assembler(24, groups, np.zeros(24, bool), solver="magic")  # type: ignore[arg-type]
    asm = Assembler(24, groups, np.zeros(24, bool))
    with pytest.raises(ValueError, match="group"):
        asm.assemble([("bars", np.zeros((4, 6, 6)))])


@pytest.mark.skipif(not NUMBA_AVAILABLE, reason="numba not installed: only the numpy path exists")
def test_compiled_kernels_equal_the_numpy_reference():
    """Beam and bar kernels, block rotation and scatter against the numpy paths (1e-12)."""
    rng = np.random.default_rng(4)
    n = 12
    x = line_nodes([0, 0, 0], [6.0, 1.0, -0.5], n)
    sec = BeamSection.from_stiffness(2.0, 300.0, 5.0, 7.0, 3.0, shear_y=80.0, shear_z=90.0)
    st = Structure.build(x, chain(n + 1), sec)
    pos = x + rng.normal(size=x.shape) * 0.1
    rot = exp_so3(rng.normal(size=(n + 1, 3)) * 0.9)
    kin_a, fa, ka = st.beams.internal_force(pos, rot, engine="numba")
    kin_b, fb, kb = st.beams.internal_force(pos, rot, engine="numpy")
    assert np.allclose(fa, fb, rtol=0, atol=1e-12 * np.abs(fb).max())
    assert np.allclose(ka, kb, rtol=0, atol=1e-12 * np.abs(kb).max())
    assert np.allclose(kin_a.frame, kin_b.frame, atol=1e-13)
    assert np.allclose(kin_a.local_rotation, kin_b.local_rotation, atol=1e-12)
    # the tangent handed out in element axes: read as an array it is the global one, and
    # its local matrices are L K L^T with L = blockdiag(T, T, T, T) of the element frames
    _, fc, kc = st.beams.internal_force(pos, rot, engine="numba", framed=True)
    assert isinstance(kc, FramedMatrices) and np.array_equal(kc.frame, kin_a.frame)
    assert np.allclose(np.asarray(kc), kb, rtol=0, atol=1e-12 * np.abs(kb).max())
    lam = np.zeros((n, 12, 12))
    for k in range(4):
        lam[:, 3 * k:3 * k + 3, 3 * k:3 * k + 3] = kin_b.frame
    assert np.allclose(kc.local, lam @ kb @ lam.transpose(0, 2, 1), rtol=0,
                       atol=1e-12 * np.abs(kb).max())
    assert np.array_equal(fc, fa)
    bars = BarElements(chain(n + 1), 1e4, 1.0, 0.45, no_compression=True)
    ra = bars.internal_force(pos, engine="numba")
    rb = bars.internal_force(pos, engine="numpy")
    assert np.allclose(ra[1], rb[1]) and np.allclose(ra[2], rb[2])
    assert np.array_equal(ra[0].slack, rb[0].slack)


def test_solver_choice_on_a_line_and_system_assembly():
    """A line numbered along its length has a band of 11: 'auto' picks the banded LU."""
    x = line_nodes([0, 0, 0], [10.0, 0, 0], 20)
    st = Structure.build(x, chain(21), BeamSection.from_stiffness(1.0, 1e3, 1.0))
    sysm = FESystem(st, Supports(21).fix(0))
    assert sysm.assembler.kind == "banded"
    assert sysm.assembler.band == 11


def test_matrices_in_element_axes_assemble_and_multiply_as_turned_ones():
    """FramedMatrices (element axes and frames): the assembly sums the parts that share a
    frame in element axes and turns the sum once, the mat-vec turns the vector; both equal
    the same with the matrices turned first (L^T A L by local_to_global), to round-off
    (1e-13 of the largest entry: the sums are reordered). Two frames for the same elements,
    a part in global axes beside them, and scales."""
    from floatline.fem.shape_functions import FramedMatrices, local_to_global

    rng = np.random.default_rng(4)
    n_node = 12
    groups = _ring_groups(n_node)
    cons = np.zeros(6 * n_node, bool)
    cons[:6] = True
    frames = [exp_so3(rng.normal(size=(n_node, 3))) for _ in range(2)]
    local = [rng.normal(size=(n_node, 12, 12)) for _ in range(3)]
    plain = rng.normal(size=(n_node, 12, 12)) + 12 * np.eye(12)
    framed_parts = [("beam", FramedMatrices(local[0], frames[0])),
                    ("beam", FramedMatrices(local[1], frames[0])),
                    ("beam", FramedMatrices(local[2], frames[1])), ("beam", plain)]
    turned_parts = [("beam", local_to_global(local[0], frames[0])),
                    ("beam", local_to_global(local[1], frames[0])),
                    ("beam", local_to_global(local[2], frames[1])), ("beam", plain)]
    scales = [2.0, -0.5, 3.0, 1.0]
    asm = Assembler(6 * n_node, groups, cons, solver="banded")
    for use_numba in {False, NUMBA_AVAILABLE}:
        asm.use_numba = use_numba
        got, ref = asm.assemble(framed_parts, scales), asm.assemble(turned_parts, scales)
        assert np.abs(got - ref).max() <= 1e-13 * np.abs(ref).max()
    x = rng.normal(size=6 * n_node)
    for use_numba in {False, NUMBA_AVAILABLE}:
        got = matvec(6 * n_node, groups, framed_parts, x, use_numba=use_numba)
        ref = matvec(6 * n_node, groups, turned_parts, x, use_numba=use_numba)
        assert np.abs(got - ref).max() <= 1e-13 * np.abs(ref).max()
    # read as arrays they are the turned matrices
    m = framed_parts[2][1]
    assert np.array_equal(np.asarray(m), turned_parts[2][1])
    assert np.array_equal(m[3], turned_parts[2][1][3]) and m.shape == (n_node, 12, 12)
    assert np.array_equal(asm.to_csc(framed_parts[:1]).toarray(),
                          asm.to_csc(turned_parts[:1]).toarray())


@pytest.mark.filterwarnings("ignore:invalid value encountered in multiply")
def test_held_entries_never_reach_the_stored_matrix():
    """Entries with a constrained row or column go to a sink: a non-finite value there
    (times its zero weight, NaN) leaves the free DOF's matrix as it is, in both storages and
    both assembly paths; with every DOF held the solution is zero."""
    rng = np.random.default_rng(2)
    n_node = 8
    groups = _ring_groups(n_node)
    cons = np.zeros(6 * n_node, bool)
    cons[:6] = True
    a = rng.normal(size=(n_node, 12, 12)) + 12 * np.eye(12)
    bad = a.copy()
    bad[0, 0, :] = np.inf  # element 0's first row: node 0's ux, which is held
    b = rng.normal(size=6 * n_node) * ~cons
    for kind in ("banded", "sparse"):
        asm = Assembler(6 * n_node, groups, cons, solver=kind)
        for use_numba in {False, NUMBA_AVAILABLE}:
            asm.use_numba = use_numba
            ref = asm.factorize(asm.assemble([("beam", a)])).solve(b)
            x = asm.factorize(asm.assemble([("beam", bad)])).solve(b)
            assert np.all(np.isfinite(x))
            np.testing.assert_array_equal(x, ref)
    held = Assembler(6 * n_node, groups, np.ones(6 * n_node, bool))
    assert not np.any(held.factorize(held.assemble([("beam", a)])).solve(b))


def _line_groups(n_node: int):
    conn = np.stack([np.arange(n_node - 1), np.arange(1, n_node)], 1)  # an open line
    dofs = np.concatenate([6 * conn[:, :1] + np.arange(6), 6 * conn[:, 1:] + np.arange(6)], 1)
    return {"beam": dofs, "node": 6 * np.arange(n_node)[:, None] + np.arange(6)}


def _dense(groups, parts, n_dof):
    out = np.zeros((n_dof, n_dof))
    for name, mats in parts:
        for e, idx in enumerate(groups[name]):
            out[np.ix_(idx, idx)] += mats[e]
    return out


@pytest.mark.skipif(not NUMBA_AVAILABLE, reason="numba not installed: no block recursion")
@pytest.mark.parametrize("pivoting", [False, True])
def test_block_tridiagonal_lu_solves_a_line_as_a_dense_solve(pivoting):
    """A line's band (kl = ku = 11, neighbouring 6 x 6 node blocks) is factorised block by
    block; its solutions equal a dense solve (numpy's LAPACK gesv) to 1e-10 relative
    (random non-symmetric blocks, condition numbers ~1e3-1e4), also where each diagonal
    block needs row interchanges (zero leading entries: ``pivoting``)."""
    rng = np.random.default_rng(11)
    n_node = 25
    groups = _line_groups(n_node)
    a = rng.normal(size=(n_node - 1, 12, 12)) + 8 * np.eye(12)
    if pivoting:  # no element contributes to the first rows' leading entries
        a[:, 0, 0] = a[:, 6, 6] = a[:, 1, 1] = a[:, 7, 7] = 0.0
        a[:, 0, 1] = a[:, 6, 7] = 9.0
        a[:, 1, 0] = a[:, 7, 6] = 9.0
    cons = np.zeros(6 * n_node, bool)
    asm = Assembler(6 * n_node, groups, cons, solver="banded")
    assert asm.band == 11 and asm.n_blocks == n_node
    parts = [("beam", a)]
    dense = _dense(groups, parts, 6 * n_node)
    b = rng.normal(size=(3, 6 * n_node))
    storage = asm.assemble(parts)
    kept = storage.copy()
    fac = asm.factorize(storage)
    assert fac.kind == "block" and asm.block_fallbacks == 0
    assert np.array_equal(storage, kept)  # the block recursion leaves the storage as it is
    for rhs in b:
        ref = np.linalg.solve(dense, rhs)
        assert np.abs(fac.solve(rhs) - ref).max() < 1e-10 * np.abs(ref).max()


@pytest.mark.skipif(not NUMBA_AVAILABLE, reason="numba not installed: no block recursion")
def test_block_lu_row_interchanges_in_any_order_and_lines_numbered_out_of_order():
    """Blocks whose largest entries sit on a random row permutation (each node's half of
    each element matrix 8 P + 0.3 N(0, 1)): the interchanges inside every block, applied in
    their order in the factors, the W_k and the solves, against a dense solve (1e-10
    relative). Also a line with a wholly held node in the middle and its nodes numbered in
    a shuffled order (the renumbering puts them back along the line)."""
    rng = np.random.default_rng(13)
    n_node = 20
    for held_middle, shuffled in ((False, False), (True, True)):
        order = rng.permutation(n_node) if shuffled else np.arange(n_node)
        conn = np.stack([order[:-1], order[1:]], 1)
        groups = {"beam": np.concatenate([6 * conn[:, :1] + np.arange(6),
                                          6 * conn[:, 1:] + np.arange(6)], 1),
                  "node": 6 * np.arange(n_node)[:, None] + np.arange(6)}
        a = 0.3 * rng.normal(size=(n_node - 1, 12, 12))
        for e in range(n_node - 1):
            for half in (0, 6):
                perm = rng.permutation(6)
                a[e, half + np.arange(6), half + perm] += 8.0
        cons = np.zeros(6 * n_node, bool)
        if held_middle:
            cons[6 * order[n_node // 2]: 6 * order[n_node // 2] + 6] = True
        asm = Assembler(6 * n_node, groups, cons, solver="banded")
        assert asm.n_blocks == n_node - held_middle
        fac = asm.factorize(asm.assemble([("beam", a)]))
        assert fac.kind == "block"
        dense = _dense(groups, [("beam", a)], 6 * n_node)
        free = ~cons
        rhs = rng.normal(size=6 * n_node) * free
        ref = np.zeros(6 * n_node)
        ref[free] = np.linalg.solve(dense[np.ix_(free, free)], rhs[free])
        x = fac.solve(rhs)
        assert np.abs(x - ref).max() < 1e-10 * np.abs(ref).max()
        assert np.all(x[cons] == 0.0)


@pytest.mark.skipif(not NUMBA_AVAILABLE, reason="numba not installed: no block recursion")
def test_a_small_block_pivot_falls_back_to_the_banded_lu_and_a_mechanism_still_fails():
    """The recursion does not pivot between blocks: with a zero first block (either end
    of the line may come first in the renumbering: both ends' blocks are zero; the matrix
    is regular, the couplings to the next nodes carry it) it stops and dgbtrf, which pivots
    across the band, solves it (counted); a line with a node that nothing holds in one DOF
    is a mechanism, named by SingularMatrixError."""
    from floatline.fem.assembly import SingularMatrixError

    rng = np.random.default_rng(12)
    n_node = 6
    groups = _line_groups(n_node)
    a = rng.normal(size=(n_node - 1, 12, 12)) + 8 * np.eye(12)
    a[0, :6, :6] = 0.0  # the end nodes' own blocks are zero
    a[-1, 6:, 6:] = 0.0
    asm = Assembler(6 * n_node, groups, np.zeros(6 * n_node, bool), solver="banded")
    dense = _dense(groups, [("beam", a)], 6 * n_node)
    assert np.linalg.cond(dense) < 1e6
    fac = asm.factorize(asm.assemble([("beam", a)]))
    assert fac.kind == "banded" and asm.block_fallbacks == 1
    rhs = rng.normal(size=6 * n_node)
    ref = np.linalg.solve(dense, rhs)
    assert np.abs(fac.solve(rhs) - ref).max() < 1e-10 * np.abs(ref).max()
    # a small pivot that is not zero: the end blocks 1e-8 of their couplings (the recursion
    # would lose about 1e-8 of accuracy there; dgbtrf solves it to round-off)
    small = rng.normal(size=(n_node - 1, 12, 12)) + 8 * np.eye(12)
    small[0, :6, :6] *= 1e-8
    small[-1, 6:, 6:] *= 1e-8
    fac = asm.factorize(asm.assemble([("beam", small)]))
    assert fac.kind == "banded" and asm.block_fallbacks == 2
    dense = _dense(groups, [("beam", small)], 6 * n_node)
    ref = np.linalg.solve(dense, rhs)
    assert np.abs(fac.solve(rhs) - ref).max() < 1e-12 * np.abs(ref).max()
    a = rng.normal(size=(n_node - 1, 12, 12)) + 8 * np.eye(12)
    a[-1, 9, :] = a[-1, :, 9] = 0.0  # the last node's DOF 3 is held by nothing
    with pytest.raises(SingularMatrixError, match="node 5, dof 3"):
        asm.factorize(asm.assemble([("beam", a)]))


def test_block_recursion_only_where_the_pattern_is_block_tridiagonal():
    """A closed ring (a node coupled with two others beyond its neighbours in any order)
    and a line with a partly held node keep dgbtrf; an open line takes the blocks."""
    n_node = 12
    ring = Assembler(6 * n_node, _ring_groups(n_node), np.zeros(6 * n_node, bool),
                     solver="banded")
    assert ring.n_blocks == 0
    line = _line_groups(n_node)
    held = np.zeros(6 * n_node, bool)
    held[6 * 3 + 2] = True
    assert Assembler(6 * n_node, line, held, solver="banded").n_blocks == 0
    fixed = np.zeros(6 * n_node, bool)
    fixed[:6] = True  # a whole node held: the others still form the blocks
    expected = n_node - 1 if NUMBA_AVAILABLE else 0
    assert Assembler(6 * n_node, line, fixed, solver="banded").n_blocks == expected


@pytest.mark.skipif(not NUMBA_AVAILABLE, reason="numba not installed: no block recursion")
def test_a_line_system_solves_through_the_blocks_as_through_dgbtrf():
    """A dry line of beams on springs at both ends, falling from rest under its weight (10
    s of HHT-α): its effective tangents factorised block by block give the same motion as
    dgbtrf's to 1e-9 m (the Newton iterations stop at their tolerance either way; the two
    LUs round differently)."""
    from floatline.analysis.dynamic import TimeScheme, solve_dynamic
    from floatline.fem.loads import Gravity

    def run(blocks: bool):
        n = 30
        x = line_nodes([0, 0, 0], [60.0, 0, 0], n)
        st = Structure.build(x, chain(n + 1), BeamSection.from_stiffness(50.0, 5e6, 2e4,
                                                                         gj=1e4, inertia_x=3.0))
        k = [2e3, 2e3, 2e3, 1e3, 1e3, 1e3]
        sysm = FESystem(st, Supports(n + 1).spring(0, k).spring(n, k), Gravity(9.81))
        assert sysm.assembler.n_blocks == n + 1
        if not blocks:
            sysm.assembler.n_blocks = 0
        h = solve_dynamic(sysm, 10.0, 0.1, scheme=TimeScheme.hht(-0.05))
        return h.position, sysm.assembler
    pos_b, asm_b = run(True)
    pos_d, _ = run(False)
    assert asm_b.block_fallbacks == 0
    assert np.abs(pos_b - pos_d).max() < 1e-9
    assert np.abs(pos_b[-1] - pos_b[0]).max() > 0.1  # it moved
