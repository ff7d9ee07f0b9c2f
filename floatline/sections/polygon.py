"""General cross section symmetric about the local x–z plane, given by half-offsets.

The half outline (y >= 0, z) runs from the keel, on the centre line y = 0, round the
starboard side to the top, again on y = 0 — the form Frank close-fit takes. Mirroring it
about y = 0 gives the full outline, counter-clockwise in (y, z). The origin of the offsets
is the section centre (the principal-axis point the structural model rotates about), which
need not be the centroid.

The immersed geometry is the exact clip of that polygon by the half-plane below the water
line (:mod:`floatline.sections.clip`); non-convex outlines are handled (the water line may
then cut several chords).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from floatline.sections.base import (
    BLOCK_VALUES,
    TINY,
    FloatArray,
    Immersion,
    broadcast_poses,
    clamp,
    darea_from_waterline,
    evaluate,
)
from floatline.sections.clip import PolygonClipper

#: Endpoint offsets |y| below this fraction of the section size are snapped to y = 0.
_AXIS_SNAP = 1e-12


def _orient(
    ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray, cx: FloatArray, cy: FloatArray
) -> FloatArray:
    """Sign of cross(b − a, c − a): +1 left turn, −1 right turn, 0 collinear."""
    return np.sign((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))


def _check_simple(pts: FloatArray) -> None:
    """Raise if two edges of the open half outline touch or cross (other than neighbours)."""
    m = pts.shape[0] - 1  # number of edges
    seg = np.stack([pts[:-1], pts[1:]], axis=1)  # (m, 2, 2)
    d = seg[:, 1] - seg[:, 0]
    # Neighbouring edges must not fold back onto each other.
    cr = d[:-1, 0] * d[1:, 1] - d[:-1, 1] * d[1:, 0]
    dot = np.einsum("ij,ij->i", d[:-1], d[1:])
    fold = (cr == 0.0) & (dot < 0.0)
    if fold.any():
        k = int(np.argmax(fold)) + 1
        raise ValueError(
            f"SymmetricPolygon half_offsets[{k}] = {tuple(pts[k])}: the outline folds back on "
            "itself there; expected a simple (non-self-intersecting) half outline"
        )
    i, j = np.triu_indices(m, k=2)
    if i.size == 0:
        return
    p1, p2, p3, p4 = seg[i, 0], seg[i, 1], seg[j, 0], seg[j, 1]
    o1 = _orient(p1[:, 0], p1[:, 1], p2[:, 0], p2[:, 1], p3[:, 0], p3[:, 1])
    o2 = _orient(p1[:, 0], p1[:, 1], p2[:, 0], p2[:, 1], p4[:, 0], p4[:, 1])
    o3 = _orient(p3[:, 0], p3[:, 1], p4[:, 0], p4[:, 1], p1[:, 0], p1[:, 1])
    o4 = _orient(p3[:, 0], p3[:, 1], p4[:, 0], p4[:, 1], p2[:, 0], p2[:, 1])
    crossing = (o1 * o2 <= 0) & (o3 * o4 <= 0)
    collinear = (o1 == 0) & (o2 == 0)
    # Collinear segments meet only if their bounding boxes overlap.
    lo_a, hi_a = np.minimum(p1, p2), np.maximum(p1, p2)
    lo_b, hi_b = np.minimum(p3, p4), np.maximum(p3, p4)
    overlap = np.all((lo_a <= hi_b) & (lo_b <= hi_a), axis=1)
    hit = np.where(collinear, overlap, crossing)
    if hit.any():
        k = int(np.argmax(hit))
        a, b = int(i[k]), int(j[k])
        raise ValueError(
            f"SymmetricPolygon half_offsets: edge {a}-{a + 1} {tuple(seg[a, 0])}->"
            f"{tuple(seg[a, 1])} meets edge {b}-{b + 1} {tuple(seg[b, 0])}->{tuple(seg[b, 1])}; "
            "expected a simple (non-self-intersecting) half outline"
        )


def _validate_half_offsets(half_offsets: ArrayLike) -> FloatArray:
    try:
        pts = np.array(half_offsets, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"SymmetricPolygon half_offsets = {half_offsets!r}: expected an (n, 2) array of "
            "numbers (y, z) [m]"
        ) from exc
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
        raise ValueError(
            f"SymmetricPolygon half_offsets has shape {pts.shape}: expected (n, 2) with n >= 3 "
            "points (y >= 0, z) from the keel to the top"
        )
    bad = ~np.isfinite(pts).all(axis=1)
    if bad.any():
        k = int(np.argmax(bad))
        raise ValueError(
            f"SymmetricPolygon half_offsets[{k}] = {tuple(pts[k])}: expected finite numbers [m]"
        )
    size = float(np.max(np.abs(pts)))
    if size == 0.0:
        raise ValueError(
            "SymmetricPolygon half_offsets are all zero: expected a section of size > 0"
        )
    for k in (0, -1):
        if abs(pts[k, 0]) <= _AXIS_SNAP * size:
            pts[k, 0] = 0.0
    for k, where in ((0, "first (keel)"), (pts.shape[0] - 1, "last (top)")):
        if pts[k, 0] != 0.0:
            raise ValueError(
                f"SymmetricPolygon half_offsets[{k}] = {tuple(pts[k])}: the {where} point must "
                "lie on the centre line, expected y = 0"
            )
    neg = pts[1:-1, 0] <= 0.0
    if neg.any():
        k = int(np.argmax(neg)) + 1
        raise ValueError(
            f"SymmetricPolygon half_offsets[{k}] = {tuple(pts[k])}: expected y > 0 for every "
            "point between keel and top (y < 0 is not a starboard half; y = 0 would split the "
            "section or make the mirrored outline touch itself)"
        )
    if not pts[0, 1] < pts[-1, 1]:
        raise ValueError(
            f"SymmetricPolygon half_offsets: keel z = {pts[0, 1]!r} is not below top "
            f"z = {pts[-1, 1]!r}; expected the points ordered from the keel (lowest point on "
            "the centre line) round the starboard side to the top"
        )
    step = np.hypot(*np.diff(pts, axis=0).T)
    dup = step == 0.0
    if dup.any():
        k = int(np.argmax(dup))
        raise ValueError(
            f"SymmetricPolygon half_offsets[{k}] and [{k + 1}] are both {tuple(pts[k])}: "
            "expected distinct consecutive points"
        )
    _check_simple(pts)
    return pts


class SymmetricPolygon:
    """Polygonal cross section symmetric about the local x–z plane.

    Parameters
    ----------
    half_offsets : array_like
        (n, 2) points (y, z) [m], n >= 3, from the keel (y = 0) round the starboard side
        (y > 0) to the top (y = 0), the section upright, relative to the section centre.
        The half outline must not touch or cross itself; z need not be monotone.

    Attributes
    ----------
    area : float
        Full area A [m^2].
    breadth : float
        Largest breadth b = 2 max y [m] (Ormberg 1991).
    height : float
        h = max z − min z [m].
    perimeter : float
        Length of the full (mirrored) outline [m].
    centroid : tuple of float
        (0, z_c) [m], centroid of the full section from the section centre.
    vertices : ndarray
        (2n − 2, 2) full outline, counter-clockwise, starting at the keel.
    """

    def __init__(self, half_offsets: ArrayLike) -> None:
        half = _validate_half_offsets(half_offsets)
        mirror = half[-2:0:-1] * np.array([-1.0, 1.0])
        verts = np.vstack([half, mirror])
        self._half = half
        self.vertices = verts
        y, z = verts[:, 0], verts[:, 1]
        y1, z1 = np.roll(y, -1), np.roll(z, -1)
        cross = y * z1 - y1 * z
        self.area = float(0.5 * cross.sum())
        self.centroid = (0.0, float(((z + z1) * cross).sum() / (6.0 * self.area)))
        self.breadth = float(2.0 * half[:, 0].max())
        self.height = float(half[:, 1].max() - half[:, 1].min())
        self.perimeter = float(2.0 * np.hypot(*np.diff(half, axis=0).T).sum())
        self._extent = float(np.max(np.hypot(verts[:, 0], verts[:, 1])))
        self._clipper = PolygonClipper(verts)
        # Keep each (poses, vertices) temporary of a block near 8·BLOCK_VALUES values.
        self._block = max(512, 8 * BLOCK_VALUES // (verts.shape[0] + 1))

    def __repr__(self) -> str:
        return f"SymmetricPolygon(half_offsets=<{self._half.shape[0]} points>)"

    def half_outline(self) -> FloatArray:
        """(n, 2) half-offsets (y >= 0, z) [m] from the keel to the top, as given."""
        return self._half.copy()

    def immersion(self, z_rel: ArrayLike, t23: ArrayLike = 0.0, t33: ArrayLike = 1.0) -> Immersion:
        """Immersed part for poses (broadcast arrays), by exact half-plane clipping.

        Parameters
        ----------
        z_rel : array_like
            Height of the section centre above the local wave surface Z_rel [m].
        t23, t33 : array_like
            Global-Z components of the local axes i2, i3 [-] (norm = cos pitch).
        """
        return evaluate(self._kernel, broadcast_poses(z_rel, t23, t33), self._extent, self._block)

    def _kernel(
        self, c: FloatArray, n_y: FloatArray, n_z: FloatArray, d: FloatArray
    ) -> tuple[FloatArray | float, ...]:
        cl = self._clipper.clip(n_y, n_z, d)
        # Round-off can leave a sliver of −1e−16 A or A (1 + 1e−16); keep 0 <= A_S <= A,
        # and return the section's own A, centroid and perimeter when it is wholly submerged.
        area = clamp(cl.area, 0.0, self.area, out=cl.area)
        area[cl.submerged] = self.area
        inv_area = 1.0 / np.maximum(area, TINY)
        y_b = cl.q_y * inv_area
        z_b = cl.q_z * inv_area
        y_b[cl.submerged] = 0.0
        z_b[cl.submerged] = self.centroid[1]
        wetted = cl.wetted
        wetted[cl.submerged] = self.perimeter
        roll = c * (cl.i_w + n_y * cl.q_y + n_z * cl.q_z)
        return (
            area,
            wetted,
            y_b,
            z_b,
            cl.waterline,
            darea_from_waterline(cl.waterline, c),
            roll,
        )
