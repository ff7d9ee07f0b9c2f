"""Derived response quantities of a state: rotations, shear, reactions, seabed contact.

Everything here is computed from the solver's state and the structure's public methods,
after a step has converged (output steps only):

- :func:`line_frames` / :func:`rotation_angles` -- the rotation of every node from the static
  equilibrium, as roll, pitch and yaw about the axes of its line at static equilibrium
  (roll about the line's tangent, yaw about the vertical, pitch about the horizontal axis
  across the line) [deg];
- :class:`SupportPoints` -- every point where the structure is held (fixed supports and
  anchors, springs to ground, forced-motion nodes) or where a mooring line pulls on another
  line (fairleads), and the force and moment applied there to the structure [N, N m];
- :func:`seabed_contact` -- the seabed's force on every node [N].
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from floatline.fem.rotations import log_so3

FloatArray = NDArray[np.float64]

#: Names of the rotation components of ``rotation``.
ANGLES = ("roll", "pitch", "yaw")
#: Names of the force and moment components of ``reaction``.
FORCE_COMPONENTS = ("fx", "fy", "fz", "mx", "my", "mz")
#: Kinds of support points.
HELD_KINDS = ("support", "anchor", "spring", "forced_motion")


def line_frames(built: Any, position: FloatArray) -> FloatArray:
    """Axes of every node's line at ``position`` (n_node, 3, 3): rows e1, e2, e3.

    ``e1`` is the line's tangent at the node (mean of its elements' directions), ``e3`` the
    vertical made normal to ``e1`` (global X for a vertical tangent), ``e2 = e3 x e1``.
    """
    mesh = built.mesh
    n = mesh.n_node
    tangent = np.zeros((n, 3))
    for ln in mesh.lines:
        d = position[ln.elements[:, 1]] - position[ln.elements[:, 0]]
        d /= np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-300)
        np.add.at(tangent, ln.elements[:, 0], d)
        np.add.at(tangent, ln.elements[:, 1], d)
    norm = np.linalg.norm(tangent, axis=1, keepdims=True)
    e1 = np.where(norm > 1e-12, tangent / np.maximum(norm, 1e-300), [1.0, 0.0, 0.0])
    up = np.array([0.0, 0.0, 1.0])
    e3 = up - (e1 @ up)[:, None] * e1
    n3 = np.linalg.norm(e3, axis=1, keepdims=True)
    vertical = n3[:, 0] < 1e-6
    e3[vertical] = np.array([1.0, 0.0, 0.0])
    e3 /= np.linalg.norm(e3, axis=1, keepdims=True)
    e2 = np.cross(e3, e1)
    return np.stack([e1, e2, e3], axis=1)


def rotation_angles(rotation: FloatArray, static_rotation: FloatArray, frames: FloatArray,
                    rotation_free: NDArray[np.bool_]) -> FloatArray:
    """Roll, pitch and yaw from the static equilibrium [deg], (n_node, 3).

    The components, on the line axes ``frames`` of :func:`line_frames`, of the rotation
    vector of ``R R_static^T`` (the rotation from the static equilibrium, global axes).
    A single rotation about one axis gives its angle exactly; combined rotations agree
    with Euler angles to second order. Nodes without rotational freedom (cables) give NaN.
    """
    rel = rotation @ np.swapaxes(static_rotation, -1, -2)
    theta = log_so3(rel)
    out = np.degrees(np.einsum("nij,nj->ni", frames, theta))
    out[~rotation_free] = np.nan
    return out


def seabed_contact(system: Any, state: Any, static: bool) -> FloatArray:
    """Force of the seabed on every node (n_node, 3) [N], global axes (zero off the seabed)."""
    n = state.position.shape[0]
    if system.seabed is None:
        return np.zeros((n, 3))
    st = system.structure
    resp = system.seabed.response(
        state.position, None if static else state.velocity[:, :3], system.tributary,
        reference=st.nodes if static else None)
    return np.asarray(resp.force, dtype=float)


@dataclass(frozen=True)
class SupportPoint:
    """A point where the structure is held, or where a mooring line pulls on a line."""

    label: str
    node: int
    kind: str  # one of HELD_KINDS or "fairlead"
    line: str
    #: fairleads: the mooring line's first element (bar index) and the node at its far end
    element: int = -1
    far_node: int = -1


class SupportPoints:
    """The support points of a built model and their reactions at a state."""

    def __init__(self, built: Any) -> None:
        mesh = built.mesh
        sup = built.system.supports
        n_beam = built.structure.beams.n if built.structure.beams is not None else 0
        bar_ends: set[int] = set()
        for ln in built.bar_lines:
            bar_ends.update((int(ln.nodes[0]), int(ln.nodes[-1])))
        owners: dict[int, list[str]] = {}
        for ln in mesh.lines:
            for nd in ln.nodes:
                owners.setdefault(int(nd), []).append(ln.name)
        points: list[SupportPoint] = []

        def name(nd: int) -> str:
            return f"{mesh.node_line[nd]}[{mesh.node_index[nd]}]"

        fixed_nodes = np.flatnonzero(np.any(sup.fixed, axis=1))
        for nd in fixed_nodes:
            nd = int(nd)
            kind = "anchor" if nd in bar_ends and len(owners.get(nd, [])) == 1 else "support"
            points.append(SupportPoint(f"{name(nd)} {kind}", nd, kind, mesh.node_line[nd]))
        for p in sup.prescribed:
            nd = int(p.node)
            points.append(SupportPoint(f"{name(nd)} forced motion", nd, "forced_motion",
                                       mesh.node_line[nd]))
        for nd in np.flatnonzero(np.any(sup.springs > 0.0, axis=1)):
            nd = int(nd)
            points.append(SupportPoint(f"{name(nd)} spring", nd, "spring", mesh.node_line[nd]))
        # fairleads: a bar line's end shared with another line
        bar_offset = n_beam
        for ln in built.bar_lines:
            k0 = self._first_bar(built, ln) + bar_offset
            for end, el, far in ((0, 0, 1), (-1, -1, -2)):
                nd = int(ln.nodes[end])
                if len(owners.get(nd, [])) < 2:
                    continue
                points.append(SupportPoint(
                    f"{ln.name} fairlead at {name(nd)}", nd, "fairlead", ln.name,
                    element=k0 + (el if el >= 0 else len(ln.elements) - 1) - bar_offset,
                    far_node=int(ln.nodes[far])))
        self.points = points
        self.n_beam = n_beam

    @staticmethod
    def _first_bar(built: Any, line: Any) -> int:
        k = 0
        for ln in built.bar_lines:
            if ln is line:
                return k
            k += len(ln.elements)
        raise ValueError(f"line {line.name!r} is not a bar line")  # pragma: no cover

    def __len__(self) -> int:
        return len(self.points)

    def reactions(self, system: Any, state: Any, t: float, static: bool) -> FloatArray:
        """Force and moment applied to the structure at every point (n_point, 6) [N, N m].

        Held DOF (supports, anchors, forced motions): ``M a + C v + f_int - f_ext`` at the
        DOF (static: ``f_int - f_ext``), the force that balances the structure there. Springs:
        ``-k d`` with ``d`` the displacement (and rotation vector) from the model geometry.
        Fairleads: the mooring line's tension along its first element, pulling on the node.
        """
        out = np.zeros((len(self.points), 6))
        held = [i for i, p in enumerate(self.points) if p.kind in ("support", "anchor",
                                                                      "forced_motion")]
        if held and not static and getattr(state, "balance", None) is not None:
            # the time step's own equation of motion: no evaluation of its own
            r = state.balance.forces(system, state.acceleration)
        elif held:
            st = state.copy()
            # forces, mass and damping only: the tangent is not needed for M a + C v + g
            ev = system.evaluate(st, t, 1.0, matrices=not static,
                                 dynamic=not static, mass=not static, tangent=False)
            r = ev.f_int - ev.f_ext
            if not static:
                r = r + system.matvec(ev.mass, state.acceleration.reshape(-1))
                r = r + system.damping_force(ev, state.velocity.reshape(-1))
        if held:
            r6 = np.where(system.constrained, r, 0.0).reshape(-1, 6)
            for i in held:
                p = self.points[i]
                mask = system.supports.fixed[p.node].copy()
                if p.kind == "forced_motion":
                    for pm in system.supports.prescribed:
                        if pm.node == p.node:
                            mask = pm.mask
                out[i] = np.where(mask, r6[p.node], 0.0)
        springs = system.supports.springs
        structure = system.structure
        bars = structure.bars
        tension = None
        for i, p in enumerate(self.points):
            if p.kind == "spring":
                d = np.concatenate([state.position[p.node] - structure.nodes[p.node],
                                    log_so3(state.rotation[p.node])])
                out[i] = -springs[p.node] * d
            elif p.kind == "fairlead" and bars is not None:
                if tension is None:
                    kb = state.bar if state.bar is not None else bars.kinematics(state.position)
                    tension = np.asarray(kb.tension)
                u = state.position[p.far_node] - state.position[p.node]
                u = u / max(float(np.linalg.norm(u)), 1e-300)
                out[i, :3] = tension[p.element] * u
        return out
