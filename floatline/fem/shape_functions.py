"""Displacement (shape) functions of the beam element and the local-to-global DOF map.

These are the functions of the consistent formulation of the RIFLEX theory manual ("a
consistent formulation ... using the same displacement functions as for the element
deformation"): the hydrodynamic mass, damping and load vectors of the coupling layer are
sums ``N^T(x_i) f(x_i) dx0`` over sub-elements.

Local element DOF order (12), in the co-rotated element frame ``T`` (rows i1, i2, i3)::

    index   0   1   2   3     4     5     6   7   8   9     10    11
    dof     u1  v1  w1  thx1  thy1  thz1  u2  v2  w2  thx2  thy2  thz2

u along i1, v along i2, w along i3; th* rotation components about i1, i2, i3.
Bending in the (i1, i2) plane uses ``(v1, thz1, v2, thz2)`` with ``v' = +thz``; bending in
the (i1, i3) plane uses ``(w1, thy1, w2, thy2)`` with ``w' = -thy`` (right-handed frame).

The global DOF order of an element is the same, in global axes: node 1 (ux, uy, uz, thx,
thy, thz), then node 2. Local and global increments are related by ``d_loc = L d_glob`` with
``L = blockdiag(T, T, T, T)`` (:func:`frame_transformation`), so a matrix built in local
coordinates goes to global as ``K_glob = L^T K_loc L`` (:func:`local_to_global`).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.fem.engine import NUMBA_AVAILABLE as ENGINE_NUMBA
from floatline.fem.engine import kernel

FloatArray = NDArray[np.float64]

#: numba is optional; with it :func:`local_to_global` is a compiled block-wise loop.
NUMBA_AVAILABLE = ENGINE_NUMBA

#: Local DOF indices of the axial displacement (u1, u2).
U_DOFS = np.array([0, 6])
#: Local DOF indices of the torsion rotation (thx1, thx2).
THETA_X_DOFS = np.array([3, 9])
#: Local DOF indices of bending in the (i1, i2) plane (v1, thz1, v2, thz2).
V_DOFS = np.array([1, 5, 7, 11])
#: Local DOF indices of bending in the (i1, i3) plane (w1, thy1, w2, thy2).
W_DOFS = np.array([2, 4, 8, 10])


def _xi(xi: ArrayLike) -> FloatArray:
    x = np.asarray(xi, dtype=float)
    if np.any(x < -1e-12) or np.any(x > 1.0 + 1e-12):
        raise ValueError(f"xi = {xi!r}: expected values in [0, 1] (x / L along the element)")
    return x


def n_u(xi: ArrayLike) -> FloatArray:
    """Linear axial functions ``[1 - xi, xi]`` on (u1, u2); shape ``xi.shape + (2,)``."""
    x = _xi(xi)
    return np.stack([1.0 - x, x], axis=-1)


def n_theta_x(xi: ArrayLike) -> FloatArray:
    """Linear torsion functions ``[1 - xi, xi]`` on (thx1, thx2); shape ``xi.shape + (2,)``."""
    return n_u(xi)


def hermite(xi: ArrayLike, length: ArrayLike) -> FloatArray:
    """Cubic Hermite functions ``[H1, L H2, H3, L H4]`` for (d1, d1', d2, d2').

    ``H1 = 1 - 3x^2 + 2x^3``, ``H2 = x - 2x^2 + x^3``, ``H3 = 3x^2 - 2x^3``,
    ``H4 = -x^2 + x^3`` with ``x = xi``; the slope entries are multiplied by the element
    length [m] so that they act on slopes (rotations). Shape ``broadcast + (4,)``.
    """
    x = _xi(xi)
    ln = np.asarray(length, dtype=float)
    x, ln = np.broadcast_arrays(x, ln)
    x2, x3 = x * x, x * x * x
    return np.stack(
        [1.0 - 3.0 * x2 + 2.0 * x3, ln * (x - 2.0 * x2 + x3), 3.0 * x2 - 2.0 * x3, ln * (x3 - x2)],
        axis=-1,
    )


def n_v(xi: ArrayLike, length: ArrayLike) -> FloatArray:
    """Transverse functions in the (i1, i2) plane on (v1, thz1, v2, thz2); ``v' = thz``."""
    return hermite(xi, length)


def n_w(xi: ArrayLike, length: ArrayLike) -> FloatArray:
    """Transverse functions in the (i1, i3) plane on (w1, thy1, w2, thy2); ``w' = -thy``."""
    h = hermite(xi, length)
    return h * np.array([1.0, -1.0, 1.0, -1.0])


def hermite_dx(xi: ArrayLike, length: ArrayLike) -> FloatArray:
    """d/dx of :func:`hermite` [1/m on the displacement entries, 1 on the slope entries]."""
    x = _xi(xi)
    ln = np.asarray(length, dtype=float)
    x, ln = np.broadcast_arrays(x, ln)
    x2 = x * x
    return np.stack(
        [
            (-6.0 * x + 6.0 * x2) / ln,
            1.0 - 4.0 * x + 3.0 * x2,
            (6.0 * x - 6.0 * x2) / ln,
            3.0 * x2 - 2.0 * x,
        ],
        axis=-1,
    )


def interpolation_matrix(xi: ArrayLike, length: ArrayLike) -> FloatArray:
    """The (3, 12) matrix giving local (u, v, w) at ``xi`` from the 12 local DOF.

    Shape ``broadcast(xi, length) + (3, 12)``; rows are displacements along i1, i2, i3.
    """
    x = _xi(xi)
    ln = np.asarray(length, dtype=float)
    x, ln = np.broadcast_arrays(x, ln)
    out = np.zeros(x.shape + (3, 12))
    out[..., 0, U_DOFS] = n_u(x)
    out[..., 1, V_DOFS] = n_v(x, ln)
    out[..., 2, W_DOFS] = n_w(x, ln)
    return out


def frame_transformation(frames: ArrayLike) -> FloatArray:
    """``L = blockdiag(T, T, T, T)``, shape ``(n, 12, 12)``, with ``d_loc = L d_glob``.

    Parameters
    ----------
    frames : array (n, 3, 3)
        Element frames ``T`` with rows i1, i2, i3 in global components.
    """
    t = np.asarray(frames, dtype=float)
    if t.ndim != 3 or t.shape[1:] != (3, 3):
        raise ValueError(f"frames has shape {t.shape}: expected (n, 3, 3)")
    out = np.zeros((t.shape[0], 12, 12))
    for k in range(4):
        out[:, 3 * k : 3 * k + 3, 3 * k : 3 * k + 3] = t
    return out


def local_to_global(matrices: ArrayLike, frames: ArrayLike) -> FloatArray:
    """Transform element matrices from local to global: ``L^T A L`` for each element.

    Parameters
    ----------
    matrices : array (..., n, d, d)
        Element matrices in local DOF order and local axes; d = 12 for beams, 6 for bars
        (any multiple of 3: L is blockdiag(T, ..., T)). Leading axes stack several matrices
        of the same elements (mass and damping, say).
    frames : array (n, 3, 3)
        Element frames ``T`` (rows i1, i2, i3).
    """
    a = np.asarray(matrices, dtype=float)
    t = np.asarray(frames, dtype=float)
    if (a.ndim < 3 or a.shape[-1] != a.shape[-2] or a.shape[-1] % 3 != 0
            or t.shape != (a.shape[-3], 3, 3)):
        raise ValueError(
            f"matrices {a.shape} and frames {t.shape}: expected (..., n, d, d) with d a "
            "multiple of 3 and (n, 3, 3)"
        )
    n, d = a.shape[-3], a.shape[-1]
    if NUMBA_AVAILABLE:
        flat = np.ascontiguousarray(a.reshape(-1, d, d))
        out = np.empty_like(flat)
        if n > 0:  # stacked matrices take their element's frame (index modulo n)
            kernel("floatline.fem._fem_kernels", "rotate_to_global")(
                flat, np.ascontiguousarray(t), out)
        return out.reshape(a.shape)
    lam = np.zeros((n, d, d))
    for k in range(d // 3):
        lam[:, 3 * k : 3 * k + 3, 3 * k : 3 * k + 3] = t
    return np.matmul(np.matmul(lam.transpose(0, 2, 1), a), lam)


class FramedMatrices:
    """Element matrices kept in element axes with their frames: ``L^T A L`` in global axes.

    The assembly (:meth:`floatline.fem.assembly.Assembler.assemble`) sums the scaled
    matrices that share a frame in element axes and turns the sum once; the mat-vec
    (:func:`floatline.fem.assembly.matvec`) turns the vector instead of the matrices. Read
    as an array (``np.asarray``, indexing, ``shape``) they are the global matrices, turned
    on first use.

    Parameters
    ----------
    local : (n, d, d)
        Element matrices in element axes (d a multiple of 3).
    frame : (n, 3, 3)
        Element frames ``T`` (rows i1, i2, i3).
    """

    __slots__ = ("_global", "frame", "local")

    def __init__(self, local: FloatArray, frame: FloatArray) -> None:
        self.local = np.ascontiguousarray(local, dtype=float)
        self.frame = np.ascontiguousarray(frame, dtype=float)
        if self.local.ndim != 3 or self.frame.shape != (self.local.shape[0], 3, 3):
            raise ValueError(f"local {self.local.shape} and frame {self.frame.shape}: "
                             "expected (n, d, d) and (n, 3, 3)")
        self._global: FloatArray | None = None

    @property
    def global_matrices(self) -> FloatArray:
        """``L^T A L`` (n, d, d), computed once."""
        if self._global is None:
            self._global = local_to_global(self.local, self.frame)
        return self._global

    def __array__(self, dtype: Any = None, copy: Any = None) -> FloatArray:
        out = self.global_matrices
        if copy:  # a copy the caller may change without changing these matrices
            return np.array(out, dtype=dtype, copy=True)
        return out if dtype is None else out.astype(dtype, copy=False)

    def __getitem__(self, key: Any) -> Any:
        return self.global_matrices[key]

    def __len__(self) -> int:
        return int(self.local.shape[0])

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(self.local.shape)

    @property
    def ndim(self) -> int:
        return 3

    @property
    def dtype(self) -> np.dtype[Any]:
        return self.local.dtype

    # compared as arrays too: the global matrices
    __hash__ = None  # type: ignore[assignment]

    def __eq__(self, other: object) -> Any:  # type: ignore[override]
        return self.global_matrices == other


#: element matrices in global axes, or in element axes with their frames
ElementArray = FloatArray | FramedMatrices


def local_vector_to_global(vectors: ArrayLike, frames: ArrayLike) -> FloatArray:
    """Transform element vectors (n, 12) from local to global: ``L^T f``."""
    f = np.asarray(vectors, dtype=float)
    t = np.asarray(frames, dtype=float)
    n = f.shape[0]
    return np.einsum("nai,nka->nki", t, f.reshape(n, 4, 3)).reshape(n, 12)


def global_vector_to_local(vectors: ArrayLike, frames: ArrayLike) -> FloatArray:
    """Transform element vectors (n, 12) from global to local: ``L d``."""
    d = np.asarray(vectors, dtype=float)
    t = np.asarray(frames, dtype=float)
    n = d.shape[0]
    return np.einsum("nai,nki->nka", t, d.reshape(n, 4, 3)).reshape(n, 12)
