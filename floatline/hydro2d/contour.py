"""Half contours: checks, the cut at the water line, and the split into segments.

A section symmetric about its local x–z plane is described by its *half outline*: points
(y >= 0, z) [m] in section coordinates (from the section centre, the roll axis) from the
keel (y = 0, z_min) round the starboard side to the top (y = 0, z_max), as returned by
``Section.half_outline()``. Mirrored across y = 0 it closes the outline.

For an upright section at relative immersion ``Z_rel`` the water line is ``z = −Z_rel``.
The solver works in the *water-line frame*, ``z_w = z + Z_rel`` (still water at z_w = 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: Smallest number of segments on the immersed half contour.
MIN_SEGMENTS = 4

#: Turning angle [rad] above which a vertex of the outline is kept as a corner.
CORNER_ANGLE = np.radians(20.0)


class Wetting(Enum):
    """How a section meets the water."""

    DRY = "dry"
    PIERCING = "piercing"  # partly submerged: the contour ends on the free surface
    SUBMERGED = "submerged"  # wholly below the surface: the contour is closed


def check_half_outline(points: ArrayLike, name: str = "half_outline") -> FloatArray:
    """Validate a half outline and return it as a float array (n, 2) [m].

    Raises ValueError when it is not an (n >= 3, 2) array of finite numbers, when a point
    lies on the port side (y < 0: the section is not given as the half of a section
    symmetric about y = 0), when it does not start and end on the centre line (mirrored it
    would not close), or when it has repeated consecutive points or self-crossings.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
        raise ValueError(
            f"{name} has shape {pts.shape}: expected (n, 2) points (y, z) with n >= 3"
        )
    if not np.all(np.isfinite(pts)):
        raise ValueError(f"{name} contains non-finite values: expected finite (y, z) [m]")
    scale = float(np.max(np.abs(pts)))
    if scale <= 0.0:
        raise ValueError(f"{name} is all zeros: expected a section of positive size")
    tol = 1e-9 * scale
    if np.any(pts[:, 0] < -tol):
        i = int(np.argmin(pts[:, 0]))
        raise ValueError(
            f"{name}[{i}] has y = {float(pts[i, 0])!r} < 0: expected the starboard half "
            "(y >= 0) of a section symmetric about its local x-z plane"
        )
    for end, label in ((0, "first (keel)"), (-1, "last (top)")):
        if abs(pts[end, 0]) > tol:
            raise ValueError(
                f"{name}: the {label} point has y = {float(pts[end, 0])!r}: expected y = 0, "
                "so that the outline mirrored across y = 0 is closed"
            )
    if pts[0, 1] >= pts[-1, 1]:
        raise ValueError(
            f"{name} runs from z = {float(pts[0, 1])!r} to z = {float(pts[-1, 1])!r}: "
            "expected it to start at the keel (lowest point) and end at the top"
        )
    seg = np.diff(pts, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    if np.any(length <= tol):
        i = int(np.argmin(length))
        raise ValueError(f"{name}[{i}] and [{i + 1}] coincide: expected distinct points")
    if pts[:, 0].max() <= tol:
        raise ValueError(f"{name} has no breadth: expected some points with y > 0")
    pts = pts.copy()
    pts[:, 0] = np.maximum(pts[:, 0], 0.0)
    pts[0, 0] = pts[-1, 0] = 0.0
    return pts


def half_outline_from_closed(points: ArrayLike, rtol: float = 1e-6) -> FloatArray:
    """Starboard half (y >= 0) of a closed outline (n, 2) [m] symmetric about y = 0.

    The outline may run either way round, with or without the first point repeated, and
    need not have vertices on the centre line (the crossings are inserted). Raises
    ValueError when it is not symmetric or does not enclose the centre line.
    """
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
        raise ValueError(f"outline has shape {pts.shape}: expected (n >= 3, 2) points (y, z)")
    scale = float(np.max(np.abs(pts)))
    tol = rtol * scale
    if np.hypot(*(pts[0] - pts[-1])) <= tol:
        pts = pts[:-1]
    # symmetry: every vertex mirrored across y = 0 lies on the outline
    nxt = np.roll(pts, -1, axis=0)
    mirrored = pts * np.array([-1.0, 1.0])
    d = nxt - pts
    rel = mirrored[:, None, :] - pts[None, :, :]
    t = np.clip(np.sum(rel * d[None], axis=2) / np.sum(d * d, axis=1)[None], 0.0, 1.0)
    foot = pts[None] + t[..., None] * d[None]
    dist = np.hypot(*(mirrored[:, None, :] - foot).transpose(2, 0, 1)).min(axis=1)
    if np.any(dist > 1e3 * tol):
        i = int(np.argmax(dist))
        raise ValueError(
            f"outline point {i} {pts[i].tolist()} has no mirror image across y = 0 "
            f"(the nearest point of the outline is {float(dist[i]):.3g} m away): expected "
            "a section symmetric about its local x-z plane"
        )
    # insert the crossings of y = 0 and keep the part with y >= 0
    out: list[FloatArray] = []
    for p, q in zip(pts, nxt, strict=True):
        out.append(p)
        if (p[0] > tol and q[0] < -tol) or (p[0] < -tol and q[0] > tol):
            f = p[0] / (p[0] - q[0])
            out.append(np.array([0.0, p[1] + f * (q[1] - p[1])]))
    ring = np.array(out)
    on_axis = np.abs(ring[:, 0]) <= 1e3 * tol
    if on_axis.sum() < 2:
        raise ValueError("outline meets the centre line y = 0 fewer than twice: expected a "
                         "closed outline around the section's centre line")
    axis_idx = np.flatnonzero(on_axis)
    keel = int(axis_idx[np.argmin(ring[axis_idx, 1])])
    top = int(axis_idx[np.argmax(ring[axis_idx, 1])])
    n = len(ring)
    for step in (1, -1):
        idx = [(keel + step * i) % n for i in range(n)]
        half = ring[idx[: idx.index(top) + 1]]
        if np.all(half[1:-1, 0] > -1e3 * tol) and np.any(half[:, 0] > 1e3 * tol):
            return check_half_outline(half)
    raise ValueError("outline: no starboard half found between the keel and the top on the "
                     "centre line: expected a simple closed outline")


@dataclass(frozen=True)
class WetContour:
    """The immersed half contour of a section in the water-line frame.

    Attributes
    ----------
    wetting : Wetting
        Dry, piercing the surface, or submerged.
    points : ndarray (m, 2)
        Polyline (y, z_w) [m] of the immersed half contour from the keel: ends at the water
        line (z_w = 0) when piercing, at the top (y = 0) when submerged.
    z_rel : float
        Relative immersion Z_rel [m] (section centre above the water line).
    """

    wetting: Wetting
    points: FloatArray
    z_rel: float

    @property
    def half_waterline(self) -> float:
        """Half the water-line breadth b_w/2 [m] (0 unless piercing)."""
        return float(self.points[-1, 0]) if self.wetting is Wetting.PIERCING else 0.0


def wet_contour(outline: FloatArray, z_rel: float) -> WetContour:
    """Cut a checked half outline at the water line of an upright section at ``z_rel`` [m].

    The immersed part is the part below z = −Z_rel (section coordinates). Raises ValueError
    when the outline leaves the water and re-enters it (more than one wetted piece): Frank's
    method as set up here needs a single wetted arc per side.
    """
    z_w = outline[:, 1] + z_rel
    shifted = np.column_stack([outline[:, 0], z_w])
    if z_w.min() >= 0.0:
        return WetContour(Wetting.DRY, shifted[:1], z_rel)
    if z_w.max() < 0.0:
        return WetContour(Wetting.SUBMERGED, shifted, z_rel)
    above = z_w >= 0.0
    first = int(np.argmax(above))  # first vertex at or above the water line
    if first == 0:
        raise ValueError(
            f"half outline: the keel point is not the lowest point wetted at Z_rel = {z_rel!r}"
        )
    if np.any(~above[first:]):
        raise ValueError(
            f"half outline leaves the water and re-enters it at Z_rel = {z_rel!r} m: expected "
            "a section whose half outline crosses each water line once"
        )
    p0, p1 = shifted[first - 1], shifted[first]
    frac = -p0[1] / (p1[1] - p0[1])
    cut = p0 + frac * (p1 - p0)
    cut[1] = 0.0
    pts = np.vstack([shifted[:first], cut[None, :]])
    # drop a sliver segment left by a vertex lying just under the water line
    if len(pts) > 2 and np.hypot(*(pts[-1] - pts[-2])) < 1e-12 * max(1.0, abs(cut[0])):
        pts = np.delete(pts, -2, axis=0)
    return WetContour(Wetting.PIERCING, pts, z_rel)


def _split_at_corners(points: FloatArray) -> list[FloatArray]:
    """Pieces of a polyline between its corners (turning angle > CORNER_ANGLE)."""
    d = np.diff(points, axis=0)
    ang = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs((np.diff(ang) + np.pi) % (2 * np.pi) - np.pi)
    corners = np.flatnonzero(turn > CORNER_ANGLE) + 1
    bounds = np.concatenate([[0], corners, [len(points) - 1]])
    return [points[i0 : i1 + 1] for i0, i1 in zip(bounds[:-1], bounds[1:], strict=True)]


def _resample(piece: FloatArray, n: int, cluster: float, end_power: float = 1.0) -> FloatArray:
    """n + 1 points along a polyline, by arc length.

    ``cluster`` in [0, 1] blends uniform spacing (0) with cosine spacing toward both ends
    (1); ``end_power`` p > 1 grades toward the end of the piece, u → 1 − (1 − u)^p.
    """
    d = np.diff(piece, axis=0)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(d[:, 0], d[:, 1]))])
    u = np.linspace(0.0, 1.0, n + 1)
    u = (1.0 - cluster) * u + cluster * 0.5 * (1.0 - np.cos(np.pi * u))
    if end_power != 1.0:
        u = 1.0 - (1.0 - u) ** end_power
    target = u * arc[-1]
    return np.column_stack(
        [np.interp(target, arc, piece[:, 0]), np.interp(target, arc, piece[:, 1])]
    )


def waterline_angle(contour: WetContour) -> float:
    """Fluid angle α [rad] at the water line between the free surface and the hull.

    π/2 for a wall-sided hull, < π/2 where the hull leans in above the widest point
    (tumblehome: an acute fluid wedge), > π/2 for flare; π/2 when not piercing.
    """
    if contour.wetting is not Wetting.PIERCING or len(contour.points) < 2:
        return 0.5 * np.pi
    d = contour.points[-2] - contour.points[-1]  # from the water line down the hull
    return float(np.arctan2(-d[1], d[0]))


def end_grading(alpha: float) -> float:
    """Grading power toward the water line for a fluid wedge of angle α [rad].

    With an acute wedge the source density (the jump between the exterior potential and
    the fictitious interior one, whose corner is re-entrant) is singular at the water line
    and uniform segments converge slowly; grading u → 1 − (1 − u)^p with
    p = min(4, 1 + 4 (π/2 − α)/(π/2)) for α < π/2 (continuous in the immersion, 1 for
    wall-sided and flared hulls) was the best measured choice for circles at α = 34° … 84°
    (docs/hydro2d.md).
    """
    return float(min(4.0, 1.0 + 4.0 * max(0.0, (0.5 * np.pi - alpha) / (0.5 * np.pi))))


def discretise(
    points: FloatArray, n_segments: int, cluster: float = 0.0, end_power: float = 1.0
) -> FloatArray:
    """Nodes (n_segments + 1, 2) [m] splitting a polyline into ``n_segments`` segments.

    Corners of the polyline are kept as nodes; the smooth pieces between them get segments
    in proportion to their length (at least one each), equally spaced by arc length
    (``cluster`` > 0 grades them toward the piece ends; uniform spacing was the most
    accurate with the curvature correction for circles and rectangles alike).
    ``end_power`` grades the last piece toward the end of the polyline (the water line).
    """
    if n_segments < MIN_SEGMENTS:
        raise ValueError(
            f"n_segments = {n_segments!r}: expected at least {MIN_SEGMENTS} segments on the "
            "immersed half contour"
        )
    pieces = _split_at_corners(points)
    lengths = np.array([np.hypot(*np.diff(p, axis=0).T).sum() for p in pieces])
    if len(pieces) > n_segments:
        raise ValueError(
            f"n_segments = {n_segments!r} is fewer than the {len(pieces)} straight or smooth "
            "pieces between the corners of the immersed contour: expected at least "
            f"{len(pieces)}"
        )
    share = lengths / lengths.sum() * n_segments
    counts = np.maximum(1, np.floor(share).astype(int))
    while counts.sum() < n_segments:
        counts[np.argmax(share - counts)] += 1
    while counts.sum() > n_segments:
        j = int(np.argmax(np.where(counts > 1, counts - share, -np.inf)))
        counts[j] -= 1
    last = len(pieces) - 1
    parts = [
        _resample(p, int(c), cluster, end_power if i == last else 1.0)
        for i, (p, c) in enumerate(zip(pieces, counts, strict=True))
    ]
    nodes = np.vstack([parts[0]] + [p[1:] for p in parts[1:]])
    return nodes


def lid_nodes(half_waterline: float, n_lid: int) -> FloatArray:
    """Nodes (n_lid + 1, 2) [m] on the interior water line from (b_w/2, 0) to (0, 0).

    Graded toward the body (where the interior potential varies fastest).
    """
    u = np.linspace(0.0, 1.0, n_lid + 1)
    u = 0.5 * u + 0.5 * (1.0 - np.cos(0.5 * np.pi * u))
    return np.column_stack([half_waterline * (1.0 - u), np.zeros(n_lid + 1)])
