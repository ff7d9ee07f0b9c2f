"""Sparse assembly of batched element matrices on a precomputed pattern, and the solve.

The pattern is fixed when the assembler is made: every element group (beam, bar, node
blocks) has a DOF map of shape (n_e, k); the position of each of its ``k x k`` entries in
the global storage is computed once. An assembly is then one ``np.bincount`` per group with
those positions as bins and the batched matrices as weights, with no loop over elements.

Two storages and factorisations:

* ``banded``: LAPACK general band LU (``dgbtrf``/``dgbtrs``) after a reverse Cuthill-McKee
  renumbering of the nodes. DOF numbered along a line give a band of 11 sub- and
  super-diagonals, so this is the fast path for hoses, risers and mooring lines; a closed
  ring renumbered by RCM stays narrow too.
* ``sparse``: CSC with ``scipy.sparse.linalg.splu`` for a wide band.

Constrained DOF (fixed or prescribed, and the rotations of nodes that only bars meet) are
left out of the stored matrix: it holds the free DOF alone, in the renumbered order, and a
solution is zero at the constrained ones. On the ``vs-moordyn`` pipe with four chains (786
DOF, 252 of them held: the chain nodes' rotations and the anchors) that is 534 rows at a
half-bandwidth of 14 instead of 786 at 17: its dynamic tangent's band LU 101 against
140 µs. The fish-farm ring's band is 29 on 504 rows instead of 41 on 768: ``auto`` now takes
the banded LU there (the measurements below are of the full storage).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal, cast

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray
from scipy.linalg import lapack
from scipy.sparse.csgraph import reverse_cuthill_mckee
from scipy.sparse.linalg import splu

from floatline.fem.engine import NUMBA_AVAILABLE as ENGINE_NUMBA
from floatline.fem.engine import kernel
from floatline.fem.shape_functions import ElementArray, FramedMatrices

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

SolverKind = Literal["auto", "banded", "sparse"]

#: numba is optional; with it the scatter and the element mat-vec are compiled loops.
NUMBA_AVAILABLE = ENGINE_NUMBA


class SingularMatrixError(RuntimeError):
    """The assembled tangent could not be factorised (a mechanism or zero pivot)."""


@dataclass
class Factorization:
    """A factorised system matrix of the free DOF; :meth:`solve` returns the solution in
    the original numbering, zero at the constrained DOF."""

    kind: str
    data: object
    kl: int
    ku: int
    rows: IntArray  # the (original) DOF of each row of the stored matrix
    n_dof: int

    def solve(self, rhs: FloatArray) -> FloatArray:
        out = np.zeros(self.n_dof)
        if self.kind == "empty":
            return out
        b = rhs[self.rows]  # a copy
        if self.kind == "block":
            kernel("floatline.fem._block_lu", "block_tridiagonal_solve")(*cast(
                tuple[Any, ...], self.data), b)
            out[self.rows] = b
            return out
        if self.kind == "banded":
            lu, piv = cast(tuple[FloatArray, IntArray], self.data)
            x, info = lapack.dgbtrs(lu, self.kl, self.ku, b, piv, overwrite_b=1)  # b: a copy
            if info != 0:
                raise SingularMatrixError(f"dgbtrs failed with info = {info}")
        else:
            x = cast(Any, self.data).solve(b)
        out[self.rows] = x
        return out


class Assembler:
    """Assembly and factorisation on a fixed pattern.

    Parameters
    ----------
    n_dof : int
        Number of global DOF.
    groups : mapping name -> (n_e, k) int array
        Global DOF of each element (or node block) of each group.
    constrained : (n_dof,) bool
        DOF left out of the stored matrix (the solution is zero there).
    solver : 'auto', 'banded' or 'sparse'
        'auto' takes the banded LU when the renumbered half-bandwidth is at most
        ``max_band``, SuperLU on the same (reverse Cuthill-McKee) ordering above it.
        Measured per factorisation of a dynamic effective tangent: half-bandwidth 11 (the
        README's hose, 246 DOF) banded 74 µs, sparse 451 µs; 32 (the CALM-buoy example, 732
        DOF) 374 against 429 µs; 41 (the fish-farm ring, 768 DOF, whose band is 8 times
        fuller than its factors) 997 against 487 µs; the ring's 60 s then took 14.5 and 13.4 s
        of CPU against 14.9 and 13.8 s (the sparse solves are slower: 148 against 85 µs),
        its results the same to 6e-10 m.
    """

    def __init__(
        self,
        n_dof: int,
        groups: Mapping[str, IntArray],
        constrained: NDArray[np.bool_],
        solver: SolverKind = "auto",
        max_band: int = 36,
    ) -> None:
        if solver not in ("auto", "banded", "sparse"):
            raise ValueError(f"solver = {solver!r}: expected 'auto', 'banded' or 'sparse'")
        self.n_dof = n_dof
        self.groups = {k: np.asarray(v, dtype=np.int64) for k, v in groups.items()}
        self.constrained = np.asarray(constrained, dtype=bool)
        if self.constrained.shape != (n_dof,):
            raise ValueError(f"constrained has shape {self.constrained.shape}: expected ({n_dof},)")
        self.free = ~self.constrained
        # --- renumbering (by nodes, keeping the 6 DOF of a node together)
        rows, cols = self._coo()
        n_node = n_dof // 6
        g = sp.coo_matrix((np.ones(rows.size), (rows // 6, cols // 6)), shape=(n_node, n_node))
        node_perm = np.asarray(reverse_cuthill_mckee(g.tocsr(), symmetric_mode=True), np.int64)
        perm = (6 * node_perm[:, None] + np.arange(6)).ravel()
        # the stored rows: the free DOF in that order
        self.rows = perm[self.free[perm]]
        self.n_rows = int(self.rows.size)
        iperm = np.full(n_dof, -1, dtype=np.int64)
        iperm[self.rows] = np.arange(self.n_rows)
        self.iperm = iperm
        both = self.free[rows] & self.free[cols]
        band = int(np.max(np.abs(iperm[rows[both]] - iperm[cols[both]]))) if both.any() else 0
        self.band = band
        if solver == "auto":
            solver = "banded" if band <= max_band else "sparse"
        self.kind = solver
        #: compiled scatter when numba is installed (same sums as the bincount path)
        self.use_numba = NUMBA_AVAILABLE
        #: the number of 6 x 6 blocks where the banded matrix is block tridiagonal in the
        #: nodes (each free node coupled with its neighbours in the renumbering alone: a
        #: line of beams), else 0; its LU then goes block by block
        #: (:mod:`floatline.fem._block_lu`)
        self.n_blocks = (self._tridiagonal_blocks(node_perm, rows[both], cols[both])
                         if solver == "banded" and self.use_numba else 0)
        #: factorisations that took dgbtrf where the block recursion met a small pivot
        self.block_fallbacks = 0
        self._build_positions()

    def _tridiagonal_blocks(self, node_perm: IntArray, rows: IntArray, cols: IntArray
                            ) -> int:
        """The number of nodes with free DOF if each has all 6 free, the band is that of
        neighbouring 6 x 6 blocks (11) and every stored entry couples a node with itself or
        a neighbour in the renumbered order; else 0."""
        n_node = node_perm.size
        free_count = self.free.reshape(n_node, 6).sum(axis=1)[node_perm]
        present = free_count > 0
        if self.band != 11 or not present.any() or np.any(free_count[present] != 6):
            return 0
        block_of_node = np.full(n_node, -1, dtype=np.int64)
        block_of_node[node_perm[present]] = np.arange(int(present.sum()))
        if np.any(np.abs(block_of_node[rows // 6] - block_of_node[cols // 6]) > 1):
            return 0
        return int(present.sum())

    def _coo(self) -> tuple[IntArray, IntArray]:
        """Row and column DOF of every stored entry of every group, and the diagonal."""
        rs, cs = [], []
        for dofs in self.groups.values():
            k = dofs.shape[1]
            rs.append(np.repeat(dofs, k, axis=1).ravel())
            cs.append(np.tile(dofs, (1, k)).ravel())
        diag = np.arange(self.n_dof)
        rs.append(diag)
        cs.append(diag)
        return np.concatenate(rs), np.concatenate(cs)

    def _build_positions(self) -> None:
        n = self.n_rows
        kl = ku = self.band
        self.kl, self.ku = kl, ku
        keep_of: dict[str, FloatArray] = {}
        pos_of: dict[str, IntArray] = {}
        if self.kind == "banded":
            nrow = 2 * kl + ku + 1
            self.size = nrow * n

            def position(r: IntArray, c: IntArray) -> IntArray:
                # an entry with a constrained row or column goes to the sink (sliced off)
                i, j = self.iperm[r], self.iperm[c]
                # LAPACK's band storage in column-major order: row kl + ku + i − j of
                # column j, so that dgbtrf takes the array without a copy
                return np.where((i >= 0) & (j >= 0), (kl + ku + i - j) + j * nrow, self.size)

            for name, dofs in self.groups.items():
                k = dofs.shape[1]
                r = np.repeat(dofs, k, axis=1).ravel()
                c = np.tile(dofs, (1, k)).ravel()
                pos_of[name] = position(r, c)
                keep_of[name] = (self.free[r] & self.free[c]).astype(float)
        else:
            rows, cols = self._coo()
            both = self.free[rows] & self.free[cols]
            i, j = self.iperm[rows[both]], self.iperm[cols[both]]
            key = j * n + i  # column-major: CSC order after unique
            uniq = np.unique(key)
            self.size = int(uniq.size)
            self._csc_indices = (uniq % max(n, 1)).astype(np.int32)
            colcount = np.bincount(uniq // max(n, 1), minlength=n)
            self._csc_indptr = np.concatenate([[0], np.cumsum(colcount)]).astype(np.int32)
            for name, dofs in self.groups.items():
                k = dofs.shape[1]
                r = np.repeat(dofs, k, axis=1).ravel()
                c = np.tile(dofs, (1, k)).ravel()
                keep = self.free[r] & self.free[c]
                at = np.searchsorted(uniq, self.iperm[c] * n + self.iperm[r])
                pos_of[name] = np.where(keep, np.minimum(at, max(self.size - 1, 0)), self.size)
                keep_of[name] = keep.astype(float)
        self._pos = pos_of
        self._keep = keep_of

    # ------------------------------------------------------------------ assembly
    def assemble(
        self, parts: Sequence[tuple[str, ElementArray | None]],
        scales: Sequence[float] | None = None,
    ) -> FloatArray:
        """Storage array of the sum of the given batched matrices at the free DOF.

        ``parts`` is a sequence of ``(group name, (n_e, k, k) array or None)``; a group
        may appear several times (stiffness and load-correction stiffness, say).
        ``scales`` multiplies each part (e.g. ``1/(beta dt^2)`` for the mass).
        """
        # one slot more: the sink of the entries with a constrained row or column (their
        # weight is 0, but a non-finite value times 0 is NaN), sliced off at the end
        out = np.zeros(self.size + 1)
        if self.use_numba:
            add_scaled = kernel("floatline.fem._fem_kernels", "add_scaled")
            scatter_add = kernel("floatline.fem._fem_kernels", "scatter_add")

            # the parts of a group are summed (contiguous, vectorised) and then scattered
            # once: one random-access pass per group instead of one per part (hose-200's
            # effective tangent, 7 beam and 2 node parts: 138 against 67 µs)
            # matrices in element axes are summed per frame there and turned once
            sums: dict[str, FloatArray] = {}
            framed: dict[tuple[str, int], tuple[FloatArray, FloatArray]] = {}
            for i, (name, mats) in enumerate(parts):
                if mats is None:
                    continue
                scale = 1.0 if scales is None else float(scales[i])
                if isinstance(mats, FramedMatrices):
                    local = mats.local  # contiguous (n, d, d): its size checked alone
                    pos = self._pos.get(name)
                    if pos is None or local.size != pos.size:
                        self._flat(name, local)  # raises
                    key = (name, id(mats.frame))
                    entry = framed.get(key)
                    if entry is None:  # the first part: scaled into a new sum
                        framed[key] = (np.multiply(local, scale), mats.frame)
                    else:
                        add_scaled(entry[0].reshape(-1), local.reshape(-1), scale)
                    continue
                w = self._flat(name, mats)
                acc = sums.get(name)
                if acc is None:
                    sums[name] = np.multiply(w, scale)
                else:
                    add_scaled(acc, w, scale)
            for (name, _), (local, frame) in framed.items():
                acc = sums.get(name)
                if acc is None:
                    turned = np.empty_like(local)
                    kernel("floatline.fem._fem_kernels", "rotate_to_global")(local, frame,
                                                                            turned)
                    sums[name] = turned.reshape(-1)
                else:  # turned and added to the group's sum in global axes
                    kernel("floatline.fem._fem_kernels", "add_rotated")(
                        local, frame, acc.reshape(local.shape))
            for name, acc in sums.items():
                scatter_add(self._pos[name], acc, self._keep[name], 1.0, out)
        else:
            for i, (name, mats) in enumerate(parts):
                if mats is None:
                    continue
                w = self._flat(name, mats)
                scale = 1.0 if scales is None else float(scales[i])
                out += np.bincount(self._pos[name], weights=w * (self._keep[name] * scale),
                                   minlength=self.size + 1)
        return out[: self.size]

    def _flat(self, name: str, mats: ElementArray) -> FloatArray:
        """The batched matrices of group ``name`` as one flat array, checked against it."""
        pos = self._pos.get(name)
        if pos is None:
            raise ValueError(f"group {name!r}: expected one of {sorted(self._pos)}")
        w = np.ascontiguousarray(mats, dtype=float).reshape(-1)
        if w.size != pos.size:
            raise ValueError(f"group {name!r} matrices have {w.size} entries: expected {pos.size}")
        return w

    def factorize(self, storage: FloatArray) -> Factorization:
        """Factorise an assembled matrix; raises :class:`SingularMatrixError`. A banded
        storage is factorised in place by dgbtrf (it holds the factors afterwards); the
        block recursion of a block-tridiagonal one leaves it as it is."""
        n = self.n_rows
        if n == 0:  # everything held
            return Factorization("empty", None, 0, 0, self.rows, self.n_dof)
        if self.kind == "banded":
            ldab = 2 * self.kl + self.ku + 1
            if self.n_blocks:
                factor = kernel("floatline.fem._block_lu", "block_tridiagonal_factor")
                nb = self.n_blocks
                parts = (np.empty((nb, 6, 6)), np.empty((nb, 6), dtype=np.int64),
                         np.empty((nb, 6, 6)), np.empty((nb, 6, 6)))
                if factor(storage, ldab, self.kl, self.ku, *parts) == 0:
                    return Factorization("block", parts, self.kl, self.ku, self.rows,
                                         self.n_dof)
                # a small pivot (or a NaN): LAPACK's, which pivots across the band
                self.block_fallbacks += 1
            ab = storage.reshape(n, ldab).T  # column-major (ldab, n)
            lu, piv, info = lapack.dgbtrf(ab, self.kl, self.ku, overwrite_ab=1)
            if info != 0:
                dof = int(self.rows[info - 1])
                raise SingularMatrixError(
                    f"zero pivot at DOF {dof} (node {dof // 6}, dof {dof % 6}): the structure "
                    "is a mechanism there"
                )
            return Factorization("banded", (lu, piv), self.kl, self.ku, self.rows, self.n_dof)
        mat = sp.csc_matrix((storage, self._csc_indices, self._csc_indptr), shape=(n, n))
        try:
            # the rows and columns are in the renumbered (reverse Cuthill-McKee) order
            # already: kept ("NATURAL"), it gave the fewest fill-ins and the fastest
            # factorisation on the examples (ring: 487 µs against 695 with COLAMD)
            lu_sp = splu(mat, permc_spec="NATURAL")
        except RuntimeError as exc:
            raise SingularMatrixError(f"sparse LU failed: {exc}") from exc
        return Factorization("sparse", lu_sp, 0, 0, self.rows, self.n_dof)

    def to_csc(
        self, parts: Sequence[tuple[str, ElementArray | None]], constrained: bool = False
    ) -> sp.csc_matrix:
        """The plain sum as a CSC matrix in original numbering (for eigen analysis).

        With ``constrained=False`` no constraint is applied.
        """
        rs, cs, vs = [], [], []
        for name, mats in parts:
            if mats is None:
                continue
            dofs = self.groups[name]
            k = dofs.shape[1]
            rs.append(np.repeat(dofs, k, axis=1).ravel())
            cs.append(np.tile(dofs, (1, k)).ravel())
            vs.append(np.asarray(mats, dtype=float).reshape(-1))
        if not rs:
            return sp.csc_matrix((self.n_dof, self.n_dof))
        m = sp.coo_matrix(
            (np.concatenate(vs), (np.concatenate(rs), np.concatenate(cs))),
            shape=(self.n_dof, self.n_dof),
        ).tocsc()
        if constrained:
            keep = sp.diags(self.free.astype(float))
            m = (keep @ m @ keep + sp.diags(self.constrained.astype(float))).tocsc()
        return m


def scatter_vector(n_dof: int, dofs: IntArray, values: FloatArray) -> FloatArray:
    """Sum element vectors (n_e, k) into a global vector (n_dof,)."""
    out: FloatArray = np.bincount(
        dofs.ravel(), weights=np.asarray(values, dtype=float).ravel(), minlength=n_dof
    ).astype(float, copy=False)
    return out


def gather(vector: FloatArray, dofs: IntArray) -> FloatArray:
    """Element vectors (n_e, k) from a global vector."""
    return vector[dofs]


def matvec(
    n_dof: int,
    groups: Mapping[str, IntArray],
    parts: Sequence[tuple[str, ElementArray | None]],
    x: FloatArray,
    use_numba: bool = NUMBA_AVAILABLE,
) -> FloatArray:
    """``A x`` for a sum of batched element matrices, without assembling A."""
    out = np.zeros(n_dof)
    if use_numba:
        element_matvec = kernel("floatline.fem._fem_kernels", "element_matvec")

        xc = np.ascontiguousarray(x, dtype=float)
        for name, mats in parts:
            if isinstance(mats, FramedMatrices):
                kernel("floatline.fem._fem_kernels", "framed_matvec")(
                    mats.local, mats.frame, groups[name], xc, 1.0, out)
            elif mats is not None:
                element_matvec(np.ascontiguousarray(mats), groups[name], xc, 1.0, out)
        return out
    for name, mats in parts:
        if mats is None:
            continue
        dofs = groups[name]
        xe = x[dofs]
        out += np.bincount(
            dofs.ravel(), weights=np.einsum("nij,nj->ni", mats, xe).ravel(), minlength=n_dof
        )
    return out
