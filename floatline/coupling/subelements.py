"""Sub-elements of the elements, for the hydrodynamic load distribution (Ormberg 1991).

Each element carries its own number of sub-elements, chosen for the load distribution
independently of the element length. Sub-element ``i`` of an element spans
``[(i)/n, (i+1)/n]`` of the *secant of the deformed element*; its loads are evaluated at its
mid-point ``ξ_i = (i + ½)/n`` and its initial length is ``Δx0 = L0/n``.

The consistent integration (RIFLEX theory manual) needs the element's displacement
functions over each sub-element. They are computed once here as (4, n_dof_el)
interpolation matrices, rows (u, v, w, θx) in local axes:

* beams (12 local DOF): linear N_u and N_θx, cubic Hermitian N_v and N_w (with the initial
  element length in the slope terms, the small-strain assumption);
* bars (6 translational DOF): linear functions for u, v and w and no θx row (RIFLEX
  theory manual: "by use of corresponding displacement functions and by omitting
  rotational degrees of freedom").

Two integration rules for the sums of the consistent formulation, both with the load per
unit length constant over a sub-element, as the theory assumes:

* ``"exact"`` (default): the shape functions are integrated exactly over each sub-element
  (Gauss–Legendre, 2 points for vectors, 4 for matrices: exact for the cubic N and for
  N^T N). A uniform load then gives exactly the consistent nodal loads q L/2, q L²/12 that
  gravity gets, so a floating pipe in still water settles at its closed-form draft with no
  spurious end bending.
* ``"midpoint"``: the theory's literal formula, N evaluated at the sub-element's mid-point
  times Δx0. Its end moments of a uniform load are off by O(1/n_sub²) (3 % with 4
  sub-elements), which bends the free ends of a floating line slightly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from floatline.fem.shape_functions import (
    THETA_X_DOFS,
    U_DOFS,
    V_DOFS,
    W_DOFS,
    n_theta_x,
    n_u,
    n_v,
    n_w,
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class SubElementLayout:
    """Flat arrays over all sub-elements of a set of elements.

    Attributes
    ----------
    element : (n_sub,) int
        Element that each sub-element belongs to.
    xi : (n_sub,)
        Mid-point of each sub-element as a fraction of the element length [-].
    dx0 : (n_sub,)
        Initial length of each sub-element Δx0 [m].
    shape : (n_sub, 4, n_dof_el)
        Displacement functions at ``xi``: rows (u, v, w, θx), local axes.
    vector_shape : (n_sub, 4, n_dof_el)
        ∫ N dx over each sub-element (or N(ξ_i) Δx0 with the midpoint rule) [m].
    matrix_shape : (n_sub, n_points, 4, n_dof_el)
        N at the matrix quadrature points, scaled by the square root of the weight times Δx0.
    summation : sparse (n_el, n_sub)
        Sums per-sub-element quantities per element.
    """

    element: IntArray
    xi: FloatArray
    dx0: FloatArray
    shape: FloatArray
    vector_shape: FloatArray
    matrix_shape: FloatArray
    summation: sp.csr_matrix

    @property
    def n_sub(self) -> int:
        return int(self.element.size)

    @classmethod
    def build(
        cls, length0: ArrayLike, n_sub: ArrayLike, kind: str = "beam", rule: str = "exact"
    ) -> SubElementLayout:
        """Layout for elements of initial lengths ``length0`` [m] with ``n_sub`` each.

        ``kind`` is ``"beam"`` (12 DOF, Hermitian bending) or ``"bar"`` (6 DOF, linear);
        ``rule`` is ``"exact"`` or ``"midpoint"`` (see the module notes).
        """
        if kind not in ("beam", "bar"):
            raise ValueError(f"kind = {kind!r}: expected 'beam' or 'bar'")
        if rule not in ("exact", "midpoint"):
            raise ValueError(f"rule = {rule!r}: expected 'exact' or 'midpoint'")
        l0 = np.atleast_1d(np.asarray(length0, dtype=float))
        counts = np.broadcast_to(np.asarray(n_sub), l0.shape)
        if np.any(~np.isfinite(l0)) or np.any(l0 <= 0.0):
            raise ValueError(f"length0 = {l0!r}: expected positive element lengths [m]")
        if not np.issubdtype(counts.dtype, np.integer) or np.any(counts < 1):
            raise ValueError(f"n_sub = {n_sub!r}: expected whole numbers >= 1 per element")
        counts = counts.astype(np.int64)
        element = np.repeat(np.arange(l0.size), counts)
        first = np.cumsum(counts) - counts
        local_index = np.arange(element.size) - first[element]
        xi = (local_index + 0.5) / counts[element]
        dx0 = l0[element] / counts[element]
        width = 1.0 / counts[element]  # sub-element length as a fraction of the element
        shape = _shape(xi, l0[element], kind)
        if rule == "midpoint":
            vector_shape = shape * dx0[:, None, None]
            matrix_shape = (shape * np.sqrt(dx0)[:, None, None])[:, None]
        else:
            vector_shape = np.zeros_like(shape)
            for point, weight in zip(*np.polynomial.legendre.leggauss(2), strict=True):
                at = xi + 0.5 * point * width
                vector_shape += 0.5 * weight * _shape(at, l0[element], kind)
            vector_shape *= dx0[:, None, None]
            points, weights = np.polynomial.legendre.leggauss(4)
            matrix_shape = np.stack(
                [np.sqrt(0.5 * w * dx0)[:, None, None] * _shape(xi + 0.5 * p * width,
                                                               l0[element], kind)
                 for p, w in zip(points, weights, strict=True)],
                axis=1,
            )
        summation = sp.csr_matrix(
            (np.ones(element.size), (element, np.arange(element.size))),
            shape=(l0.size, element.size),
        )
        return cls(element, xi, dx0, shape, vector_shape, matrix_shape, summation)

    def integrate_vector(self, f_local: FloatArray) -> FloatArray:
        """Σ_i N^T(ξ_i) f(ξ_i) Δx0 per element: (n_sub, 4) loads -> (n_el, n_dof_el)."""
        contrib = np.einsum("sri,sr->si", self.vector_shape, f_local)
        return np.asarray(self.summation @ contrib)

    @property
    def _uniform_count(self) -> int:
        """Sub-elements per element when every element has the same number, else 0."""
        cache = self.__dict__.setdefault("_basis_cache", {})
        if "uniform" not in cache:
            counts = np.bincount(self.element)
            cache["uniform"] = (int(counts[0]) if counts.size and np.all(counts == counts[0])
                                else 0)
        return cache["uniform"]  # type: ignore[no-any-return]

    @property
    def _length_groups(self) -> list[tuple[IntArray, int]] | None:
        """With the same count in every element: the elements grouped by initial length
        (equal to 1e-9 relative, which is what the shape functions depend on besides ξ),
        each group with its first element; None when there are more than 16 lengths."""
        cache = self.__dict__.setdefault("_basis_cache", {})
        if "groups" not in cache:
            per = self._uniform_count
            groups: list[tuple[IntArray, int]] | None = None
            if per:
                length = self.dx0[::per] * per
                key = np.round(np.log(length), 9)  # equal to 1e-9 of each length
                values, inverse = np.unique(key, return_inverse=True)
                if values.size <= 16:
                    groups = []
                    for g in range(values.size):
                        members = np.flatnonzero(inverse == g)
                        groups.append((members, int(members[0])))
            cache["groups"] = groups
        return cache["groups"]  # type: ignore[no-any-return]

    def _pair_basis(self, rows: tuple[int, int, int]) -> FloatArray:
        """Σ_g N_r^T N_q over the quadrature points for r, q in ``rows``: (n_sub, 9, d²)."""
        cache = self.__dict__.setdefault("_basis_cache", {})
        if rows not in cache:
            n = self.matrix_shape[:, :, list(rows), :]
            d = n.shape[-1]
            basis = np.einsum("sgri,sgqj->srqij", n, n)
            cache[rows] = np.ascontiguousarray(basis.reshape(self.n_sub, 9, d * d))
        return cache[rows]  # type: ignore[no-any-return]

    def integrate_matrix(
        self, m_local: FloatArray, rows: tuple[int, int, int] = (1, 2, 3)
    ) -> FloatArray:
        """Σ_i ∫ N^T m N dx per element: (..., n_sub, 4, 4) -> (..., n_el, d, d).

        Only the rows and columns ``rows`` of the (u, v, w, θx) order enter: (v, w, θx) for
        added mass and potential damping (no axial part), (u, v, w) for the drag tangent.
        Leading axes (e.g. mass and damping stacked) are evaluated in one product.
        """
        m = np.asarray(m_local, dtype=float)
        lead = m.shape[:-3]
        idx = np.array(rows)
        coeff = m[..., idx[:, None], idx[None, :]].reshape(-1, self.n_sub, 9)
        basis = self._pair_basis(rows)  # (n_sub, 9, d²)
        k = coeff.shape[0]
        d = self.shape.shape[2]
        per = self._uniform_count
        if per:  # same count in every element
            n_el = self.n_sub // per
            c_el = coeff.reshape(k, n_el, per * 9)
            groups = self._length_groups
            if groups is not None:  # few distinct lengths: one matrix product per length
                if len(groups) == 1:
                    w = basis[:per].reshape(per * 9, d * d)
                    return (c_el @ w).reshape(*lead, n_el, d, d)
                out_el = np.empty((k, n_el, d * d))
                for members, first in groups:
                    w = basis[first * per:(first + 1) * per].reshape(per * 9, d * d)
                    out_el[:, members] = c_el[:, members] @ w
                return out_el.reshape(*lead, n_el, d, d)
            w_el = basis.reshape(n_el, per * 9, d * d)
            out_el = np.matmul(c_el.transpose(1, 0, 2), w_el)  # (n_el, k, d²)
            out = out_el.reshape(n_el, k, d, d).transpose(1, 0, 2, 3)
            return out.reshape(*lead, -1, d, d)
        per_sub = np.zeros((self.n_sub, k, d * d))
        for c in range(9):
            weights = coeff[:, :, c]
            if np.any(weights):
                per_sub += weights.T[:, :, None] * basis[:, c, None, :]
        per_el = self.summation @ per_sub.reshape(self.n_sub, k * d * d)
        out = np.asarray(per_el).reshape(-1, k, d, d).transpose(1, 0, 2, 3)
        return out.reshape(*lead, -1, d, d)


    def integrate_secant_tangent(self, t_local: FloatArray) -> FloatArray:
        """Σ_i ∫ N^T t N_s dx per element: (n_sub, 4, 4) -> (n_el, d, d), on (u, v, w).

        The derivative of the load Σ_i ∫ N^T f dx with respect to the nodal translations
        (or their velocities) when f depends on them through the secant's value at the
        sub-element, (1 − ξ_i) q_1 + ξ_i q_2 (N_s), with ``t_local`` = ∂f/∂q there: the drag
        tangent, f being the drag on the secant velocity. Not symmetric.
        """
        t = np.asarray(t_local, dtype=float)[:, :3, :3]
        d = self.shape.shape[2]
        half = d // 2
        secant = np.zeros((self.n_sub, 3, d))
        for q in range(3):
            secant[:, q, q] = 1.0 - self.xi
            secant[:, q, half + q] = self.xi
        per_sub = np.einsum("sra,srq,sqb->sab", self.vector_shape[:, :3, :], t, secant)
        per_el = self.summation @ per_sub.reshape(self.n_sub, d * d)
        return np.asarray(per_el).reshape(-1, d, d)


    def integrate_linear_tangent(self, t_local: FloatArray) -> FloatArray:
        """Σ_i ∫ N^T t N_l dx per element: (n_sub, 4, 4) over (u, v, w, θx) -> (n_el, d, d).

        As :meth:`integrate_secant_tangent`, with the roll rate too: the derivative of the
        load Σ_i ∫ N^T f dx with respect to the nodal velocities when f depends on the
        secant's translational velocity and the linearly interpolated roll rate at the
        sub-element, (1 − ξ_i) q̇_1 + ξ_i q̇_2 (N_l), with ``t_local`` = ∂f/∂q̇ there (the
        radiation memory's tangent). Not symmetric.
        """
        t = np.asarray(t_local, dtype=float)
        d = self.shape.shape[2]
        half = d // 2
        rows = 4 if d == 12 else 3
        linear = np.zeros((self.n_sub, rows, d))
        for q in range(rows):
            linear[:, q, q] = 1.0 - self.xi
            linear[:, q, half + q] = self.xi
        per_sub = self.vector_shape[:, :rows, :].transpose(0, 2, 1) @ (
            t[:, :rows, :rows] @ linear)
        per_el = self.summation @ per_sub.reshape(self.n_sub, d * d)
        return np.asarray(per_el).reshape(-1, d, d)


def _shape(xi: FloatArray, length0: FloatArray, kind: str) -> FloatArray:
    """Interpolation matrices (n, 4, n_dof_el), rows (u, v, w, θx), at ``xi``."""
    if kind == "beam":
        out = np.zeros((xi.size, 4, 12))
        out[:, 0, U_DOFS] = n_u(xi)
        out[:, 1, V_DOFS] = n_v(xi, length0)
        out[:, 2, W_DOFS] = n_w(xi, length0)
        out[:, 3, THETA_X_DOFS] = n_theta_x(xi)
        return out
    out = np.zeros((xi.size, 4, 6))
    linear = n_u(xi)
    for row in range(3):
        out[:, row, [row, 3 + row]] = linear
    return out
