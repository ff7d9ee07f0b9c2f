"""Exact clip of a fixed polygon by many half-planes at once (Green's theorem on edges).

For a simple polygon P_0 … P_{N−1} listed counter-clockwise, and for each pose a half-plane
n·p < d, the boundary of the immersed part consists of the wet pieces of the polygon's
edges and of the water-line chords between them. With the origin at the section centre,
the shoelace/Green sums over that boundary give the area and first moments:

    2 A_S   = Σ_edges cross(A, B)                   + Σ_chords cross(X1, X2)
    6 ∫y dA = Σ_edges (y_A + y_B) cross(A, B)       + Σ_chords (…)

For edge i the wet piece runs from A = P_i + t0 Δ_i to B = P_i + t1 Δ_i, Δ_i = P_{i+1} − P_i,
and cross(A, B) = (t1 − t0)·c_i with c_i = cross(P_i, P_{i+1}); so with f = t1 − t0 and
h = t1² − t0²,

    cross(A, B) = f c_i,     (y_A + y_B) cross(A, B) = c_i (2 Y_i f + ΔY_i h).

An edge lying wholly below the water line has f = h = 1. The chords lie on the water line,
whose points are X = d n + v e_v with e_v = (n_z, −n_y); a chord from X1 to X2 has
cross(X1, X2) = d (v1 − v2). Traversed counter-clockwise, every chord runs from the point
where the outline leaves the water ("exit", wet → dry) to the point where it re-enters
("entry", dry → wet), so sums over chords reduce to signed sums over crossing points,
no pairing needed. With J_k = Σ_exits v^k − Σ_entries v^k:

    b_w = J_1,   I_w = ∫ v² dl = J_3/3,   2 A_S = Σ f c_i + d J_1,
    6 ∫y dA = Σ c_i (2 Y_i f + ΔY_i h) + d (2 d n_y J_1 + n_z J_2),
    6 ∫z dA = Σ c_i (2 Z_i f + ΔZ_i h) + d (2 d n_z J_1 − n_y J_2),
    L_W = Σ f |Δ_i|.

A vertex is wet when n·P < d strictly (the immersed part is the open half-plane), so an
edge changes state only between a wet and a dry vertex, where s = n·P − d changes sign,
and the crossing parameter s_i/(s_i − s_{i+1}) is well defined and in [0, 1].

Implementation: the vertex heights u = n·P for all (pose, vertex) pairs come from one
matrix product, the wet flags from one comparison; every edge whose first vertex is wet is
counted whole by a second matrix product with per-edge constants, and only the few partly
wet edges (two per pose for a convex section) are gathered, corrected (exits: f − 1) or
added (entries), and accumulated with ``bincount``. There is no Python loop over poses or
vertices.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from floatline.sections.base import FloatArray


@dataclass(frozen=True)
class HalfPlaneClip:
    """Integrals of the part of each pose's half-plane inside the polygon (flat arrays).

    Attributes
    ----------
    area : ndarray
        A_S [m^2].
    q_y, q_z : ndarray
        First moments ∫y dA, ∫z dA about the section centre [m^3].
    wetted : ndarray
        Length of the outline strictly inside the half-plane L_W [m].
    waterline : ndarray
        Total chord length b_w [m].
    i_w : ndarray
        ∫ v² dl over the chords [m^3], v measured along the water line from the foot of
        the perpendicular from the section centre.
    submerged : ndarray of bool
        Every vertex strictly below the water line.
    """

    area: FloatArray
    q_y: FloatArray
    q_z: FloatArray
    wetted: FloatArray
    waterline: FloatArray
    i_w: FloatArray
    submerged: NDArray[np.bool_]


class PolygonClipper:
    """Pre-computed edge data of one counter-clockwise simple polygon.

    Parameters
    ----------
    vertices : ndarray
        (N, 2) vertices (y, z) [m], counter-clockwise, not repeated at the end.
    """

    def __init__(self, vertices: FloatArray) -> None:
        v = np.asarray(vertices, dtype=np.float64)
        closed = np.vstack([v, v[:1]])
        y, z = closed[:, 0], closed[:, 1]
        dy, dz = np.diff(y), np.diff(z)
        c = y[:-1] * z[1:] - y[1:] * z[:-1]
        self.n_vertices = v.shape[0]
        #: (2, N + 1) vertex coordinates with the first vertex repeated at the end.
        self.yz = np.ascontiguousarray(closed.T)
        self.y0 = y[:-1].copy()
        self.z0 = z[:-1].copy()
        self.dy = dy
        self.dz = dz
        #: (N, 6) per-edge weights: c, 2cY, 2cZ, |Δ|, cΔY, cΔZ (columns 0–3 go with f,
        #: columns 4–5 with h).
        self.weights = np.column_stack(
            [c, 2.0 * c * y[:-1], 2.0 * c * z[:-1], np.hypot(dy, dz), c * dy, c * dz]
        )
        self.weights_t = np.ascontiguousarray(self.weights.T)
        #: (N + 1, 4) constants of whole edges, indexed by their first vertex (the repeated
        #: last vertex starts no edge): c, c(Y_i + Y_{i+1}), c(Z_i + Z_{i+1}), |Δ|.
        w = self.weights
        self.full_weights = np.vstack(
            [np.column_stack([w[:, 0], w[:, 1] + w[:, 4], w[:, 2] + w[:, 5], w[:, 3]]), np.zeros(4)]
        )

    def clip(self, n_y: FloatArray, n_z: FloatArray, d: FloatArray) -> HalfPlaneClip:
        """Clip by the half-planes n·p < d, one per pose.

        Parameters
        ----------
        n_y, n_z : ndarray
            (P,) unit up-direction in the section plane [-].
        d : ndarray
            (P,) distance of the water line from the section centre along n [m].
        """
        n_poses = n_y.shape[0]
        n_edges = self.n_vertices
        u = np.column_stack([n_y, n_z]) @ self.yz  # (P, N+1) heights above the centre
        wet = u < d[:, None]
        # Sum of the edge constants over every edge whose first vertex is wet; the exits
        # among them (wet → dry) are corrected below to their wet fraction.
        sums = wet.astype(np.float64) @ self.full_weights  # (P, 4)
        w0 = wet[:, :-1]
        # Partly wet edges, one crossing each: flat index k = row·N + edge in (P, N), and
        # k + row in the (P, N+1) vertex arrays.
        k = np.flatnonzero(w0 != wet[:, 1:])
        rows = k // n_edges
        cols = k - rows * n_edges
        kv = k + rows
        d_r = d[rows]
        s_i = u.ravel().take(kv) - d_r
        s_j = u.ravel().take(kv + 1) - d_r
        exits = wet.ravel().take(kv)
        t_x = s_i / (s_i - s_j)
        # f, h of the wet piece, minus 1 for exits (already counted as whole edges above)
        f = np.where(exits, t_x - 1.0, 1.0 - t_x)
        t2 = t_x * t_x
        h = np.where(exits, t2 - 1.0, 1.0 - t2)
        w = self.weights_t
        v_x = n_z.take(rows) * (self.y0.take(cols) + t_x * self.dy.take(cols)) - n_y.take(rows) * (
            self.z0.take(cols) + t_x * self.dz.take(cols)
        )
        sv = np.where(exits, v_x, -v_x)
        sv2 = sv * v_x

        def acc(weights: FloatArray) -> FloatArray:
            return np.asarray(np.bincount(rows, weights=weights, minlength=n_poses), np.float64)

        p_area = acc(f * w[0].take(cols))
        p_y = acc(f * w[1].take(cols) + h * w[4].take(cols))
        p_z = acc(f * w[2].take(cols) + h * w[5].take(cols))
        p_len = acc(f * w[3].take(cols))
        j1 = acc(sv)
        j2 = acc(sv2)
        j3 = acc(sv2 * v_x)
        area = 0.5 * (sums[:, 0] + p_area + d * j1)
        q_y = (sums[:, 1] + p_y + d * (2.0 * d * n_y * j1 + n_z * j2)) / 6.0
        q_z = (sums[:, 2] + p_z + d * (2.0 * d * n_z * j1 - n_y * j2)) / 6.0
        wetted = sums[:, 3] + p_len
        return HalfPlaneClip(
            area=area,
            q_y=q_y,
            q_z=q_z,
            wetted=wetted,
            waterline=j1,
            i_w=j3 / 3.0,
            submerged=np.asarray(wet.all(axis=1)),
        )
