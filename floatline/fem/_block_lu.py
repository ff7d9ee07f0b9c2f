"""Compiled (numba) LU of a block-tridiagonal matrix held in LAPACK's band storage.

A line of beams numbered node after node couples each node with its two neighbours only:
its effective tangent is block tridiagonal in 6 × 6 blocks (the nodes' DOF). LAPACK's
banded LU (dgbtrf) treats the whole band of half-width kl = ku = 11 as full; the block
recursion (the block Thomas algorithm: Golub & Van Loan, "Matrix Computations", §4.5,
block tridiagonal systems) touches the blocks alone, about a third of dgbtrf's arithmetic
on such a band:

    S_0 = A_00,   W_k = S_k⁻¹ A_k,k+1,   S_k+1 = A_k+1,k+1 − A_k+1,k W_k,

that is A = L̃ Ũ with L̃ block lower bidiagonal (diagonal S_k, below it A_k+1,k) and Ũ
unit upper block bidiagonal (above the diagonal W_k). Each S_k is factorised with partial
pivoting within its block; there is no pivoting between blocks, so the recursion stops
(and the caller takes dgbtrf instead) where a pivot is small against its row of A.

This module imports numba; :mod:`floatline.fem.assembly` imports it only when numba is
installed.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

from floatline.kernel_cache import refresh_kernel_caches

refresh_kernel_caches()  # entries built from changed kernel sources are dropped first

#: The block size: the 6 DOF of a node.
BLOCK = 6

#: A pivot below this fraction of the largest entry of its own row of A stops the block
#: recursion: without pivoting between blocks, a small pivot amplifies the rounding by
#: about its inverse (a pivot at this bound would cost some 1e-10 of relative accuracy).
SMALL_PIVOT = 1e-6


@njit(cache=True, nogil=True, inline="always")
def _lu_solve(lu: Any, piv: Any, k: int, x: Any) -> None:
    """x ← S_k⁻¹ x from the factors of block k (P S = L U, L unit lower)."""
    for i in range(BLOCK):  # P x
        p = piv[k, i]
        if p != i:
            x[i], x[p] = x[p], x[i]
    for i in range(BLOCK):  # L y = P x
        s = x[i]
        for j in range(i):
            s -= lu[k, i, j] * x[j]
        x[i] = s
    for i in range(BLOCK - 1, -1, -1):  # U x = y
        s = x[i]
        for j in range(i + 1, BLOCK):
            s -= lu[k, i, j] * x[j]
        x[i] = s / lu[k, i, i]


@njit(cache=True, nogil=True)
def block_tridiagonal_factor(ab: Any, ldab: int, kl: int, ku: int, s_lu: Any, s_piv: Any,
                             w: Any, a_low: Any) -> int:
    """Factorise the block-tridiagonal matrix of order 6 n_blk in the band storage ``ab``
    (flat, column-major: A[i, j] at kl + ku + i − j + j ldab; not changed). Fills the
    pivoted LU of each S_k (``s_lu``, ``s_piv``), W_k (``w``) and A_k,k−1 (``a_low``).
    Returns 0, or the row + 1 of the first pivot that is zero, small against its row of A
    (:data:`SMALL_PIVOT`) or not finite."""
    n_blk = s_lu.shape[0]
    b = BLOCK
    d0 = kl + ku  # A[i, j] = ab[d0 + i − j + j ldab]
    scale = np.zeros(b)  # each row's largest entry in A, for the pivot test
    for k in range(n_blk):
        o = b * k
        scale[:] = 0.0
        for j in range(max(o - b, 0), min(o + 2 * b, b * n_blk)):
            for i in range(b):
                scale[i] = max(scale[i], abs(ab[d0 + (o + i) - j + j * ldab]))
        for j in range(b):  # (column by column: contiguous in the band storage)
            for i in range(b):
                s_lu[k, i, j] = ab[d0 + i - j + (o + j) * ldab]
        if k > 0:  # S_k = A_kk − A_k,k−1 W_k−1
            for j in range(b):
                for i in range(b):
                    a_low[k, i, j] = ab[d0 + i + b - j + (o - b + j) * ldab]
            for i in range(b):
                for q in range(b):
                    f = a_low[k, i, q]
                    for j in range(b):
                        s_lu[k, i, j] -= f * w[k - 1, q, j]
        # P S = L U, partial pivoting within the block (``scale`` follows the rows)
        for c in range(b):
            p = c
            big = abs(s_lu[k, c, c])
            for r in range(c + 1, b):
                if abs(s_lu[k, r, c]) > big:
                    big = abs(s_lu[k, r, c])
                    p = r
            s_piv[k, c] = p
            if not big > SMALL_PIVOT * scale[p]:  # zero, small or NaN
                return o + c + 1
            if p != c:
                scale[c], scale[p] = scale[p], scale[c]
                for j in range(b):
                    s_lu[k, c, j], s_lu[k, p, j] = s_lu[k, p, j], s_lu[k, c, j]
            inv = 1.0 / s_lu[k, c, c]
            for r in range(c + 1, b):
                f = s_lu[k, r, c] * inv
                s_lu[k, r, c] = f
                for j in range(c + 1, b):
                    s_lu[k, r, j] -= f * s_lu[k, c, j]
        # W_k = S_k⁻¹ A_k,k+1: its rows interchanged, then L and U solved for its six
        # columns at once
        if k + 1 < n_blk:
            for j in range(b):
                for i in range(b):
                    w[k, i, j] = ab[d0 + i - b - j + (o + b + j) * ldab]
            for i in range(b):
                p = s_piv[k, i]
                if p != i:
                    for j in range(b):
                        w[k, i, j], w[k, p, j] = w[k, p, j], w[k, i, j]
            for i in range(b):
                for q in range(i):
                    f = s_lu[k, i, q]
                    for j in range(b):
                        w[k, i, j] -= f * w[k, q, j]
            for i in range(b - 1, -1, -1):
                for q in range(i + 1, b):
                    f = s_lu[k, i, q]
                    for j in range(b):
                        w[k, i, j] -= f * w[k, q, j]
                inv = 1.0 / s_lu[k, i, i]
                for j in range(b):
                    w[k, i, j] *= inv
    return 0


@njit(cache=True, nogil=True)
def block_tridiagonal_solve(s_lu: Any, s_piv: Any, w: Any, a_low: Any, rhs: Any) -> None:
    """rhs ← A⁻¹ rhs with the factors of :func:`block_tridiagonal_factor`: L̃ z = rhs
    downwards (z_k = S_k⁻¹ (rhs_k − A_k,k−1 z_k−1)), then Ũ x = z upwards
    (x_k = z_k − W_k x_k+1)."""
    n_blk = s_lu.shape[0]
    b = BLOCK
    x = np.empty(b)
    for k in range(n_blk):
        o = b * k
        for i in range(b):
            x[i] = rhs[o + i]
        if k > 0:
            for i in range(b):
                s = 0.0
                for q in range(b):
                    s += a_low[k, i, q] * rhs[o - b + q]
                x[i] -= s
        _lu_solve(s_lu, s_piv, k, x)
        for i in range(b):
            rhs[o + i] = x[i]
    for k in range(n_blk - 2, -1, -1):
        o = b * k
        for i in range(b):
            s = 0.0
            for j in range(b):
                s += w[k, i, j] * rhs[o + b + j]
            rhs[o + i] -= s
