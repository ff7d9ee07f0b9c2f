"""The structure (nodes, beam and bar elements, point masses) and its state arrays.

Every node has six DOF in the order ``ux, uy, uz, thx, thy, thz`` (global axes); node ``i``
owns global DOF ``6 i .. 6 i + 5``. Nodes that only bars reach get their rotations fixed
automatically (:attr:`Structure.rotation_free`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.fem.bar import BarElements, BarKinematics
from floatline.fem.beam import BeamElements, BeamKinematics
from floatline.fem.properties import BeamSection
from floatline.fem.rotations import log_so3
from floatline.fem.shape_functions import ElementArray

FloatArray = NDArray[np.float64]

#: DOF per node.
NDOF = 6


def element_frames(
    nodes: ArrayLike,
    connectivity: ArrayLike,
    up: ArrayLike = (0.0, 0.0, 1.0),
    roll: ArrayLike = 0.0,
) -> FloatArray:
    """Initial element frames ``T0`` (rows i1, i2, i3), shape (n_el, 3, 3).

    i1 along the element; i3 the part of ``up`` normal to i1 (so a horizontal element has
    ``T33 = 1``, the upright section of the theory); i2 = i3 x i1. Where ``up`` is parallel
    to the element the global X axis (then Y) takes its place. ``roll`` [rad] turns i2, i3
    about i1 afterwards.
    """
    x = np.asarray(nodes, dtype=float)
    c = np.asarray(connectivity, dtype=np.int64)
    d = x[c[:, 1]] - x[c[:, 0]]
    e1 = d / np.linalg.norm(d, axis=1)[:, None]
    u = np.broadcast_to(np.asarray(up, dtype=float), e1.shape).copy()
    for alt in (np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])):
        par = np.linalg.norm(np.cross(e1, u), axis=1) < 1e-8
        u[par] = alt
    e3 = u - np.einsum("ni,ni->n", u, e1)[:, None] * e1
    e3 /= np.linalg.norm(e3, axis=1)[:, None]
    e2 = np.cross(e3, e1)
    r = np.broadcast_to(np.asarray(roll, dtype=float), (e1.shape[0],))
    c_, s_ = np.cos(r)[:, None], np.sin(r)[:, None]
    e2r = c_ * e2 + s_ * e3
    e3r = -s_ * e2 + c_ * e3
    return np.stack([e1, e2r, e3r], axis=1)


def line_nodes(start: ArrayLike, end: ArrayLike, n_elements: int) -> FloatArray:
    """Equally spaced nodes (n_elements + 1, 3) on the straight line from start to end [m]."""
    if n_elements < 1:
        raise ValueError(f"n_elements = {n_elements!r}: expected at least 1")
    t = np.linspace(0.0, 1.0, n_elements + 1)[:, None]
    a = np.asarray(start, dtype=float)
    b = np.asarray(end, dtype=float)
    return a + t * (b - a)


def chain(n_nodes: int, first: int = 0) -> NDArray[np.int64]:
    """Connectivity (n_nodes - 1, 2) of consecutive nodes first, first+1, ..."""
    i = np.arange(first, first + n_nodes - 1)
    return np.stack([i, i + 1], axis=1)


@dataclass(frozen=True)
class Structure:
    """Nodes and elements of one FE model (immutable).

    Attributes
    ----------
    nodes : (n_node, 3)
        Initial node positions [m].
    beams : BeamElements or None
    bars : BarElements or None
    point_mass : (n_node, 6)
        Extra nodal mass [kg] (translations) and rotary inertia [kg m^2] (rotations),
        diagonal in global axes.
    """

    nodes: FloatArray
    beams: BeamElements | None = None
    bars: BarElements | None = None
    point_mass: FloatArray = field(default_factory=lambda: np.zeros((0, 6)))

    def __post_init__(self) -> None:
        x = np.asarray(self.nodes, dtype=float)
        if x.ndim != 2 or x.shape[1] != 3:
            raise ValueError(f"nodes has shape {x.shape}: expected (n_node, 3)")
        object.__setattr__(self, "nodes", x)
        pm = np.asarray(self.point_mass, dtype=float)
        if pm.size == 0:
            pm = np.zeros((x.shape[0], 6))
        if pm.shape != (x.shape[0], 6) or np.any(pm < 0.0):
            raise ValueError(f"point_mass has shape {pm.shape}: expected ({x.shape[0]}, 6), >= 0")
        object.__setattr__(self, "point_mass", pm)
        for name, el in (("beam", self.beams), ("bar", self.bars)):
            if el is not None and el.n > 0:
                c = el.connectivity
                if c.min() < 0 or c.max() >= x.shape[0]:
                    raise ValueError(
                        f"{name} connectivity refers to node {int(c.max())}: expected node "
                        f"numbers in [0, {x.shape[0] - 1}]"
                    )

    @classmethod
    def build(
        cls,
        nodes: ArrayLike,
        beam_connectivity: ArrayLike | None = None,
        beam_section: BeamSection | None = None,
        beam_frames: ArrayLike | None = None,
        bar_connectivity: ArrayLike | None = None,
        bar_ea: ArrayLike = 1.0,
        bar_mass_per_length: ArrayLike = 0.0,
        bar_unstretched_length: ArrayLike | None = None,
        bar_no_compression: ArrayLike = False,
        point_mass: ArrayLike | None = None,
        bar_slack_band: float = 0.0,
    ) -> Structure:
        """Assemble a structure from plain arrays.

        ``beam_frames`` defaults to :func:`element_frames` with ``up = Z``; the bars'
        unstretched length defaults to their initial length.
        """
        x = np.asarray(nodes, dtype=float)
        beams = None
        if beam_connectivity is not None:
            if beam_section is None:
                raise ValueError("beam_section is None: expected a BeamSection for the beams")
            bc = np.asarray(beam_connectivity, dtype=np.int64)
            frames = element_frames(x, bc) if beam_frames is None else np.asarray(beam_frames)
            beams = BeamElements(bc, x, beam_section, frames)
        bars = None
        if bar_connectivity is not None:
            rc = np.asarray(bar_connectivity, dtype=np.int64)
            l0 = (
                np.linalg.norm(x[rc[:, 1]] - x[rc[:, 0]], axis=1)
                if bar_unstretched_length is None
                else bar_unstretched_length
            )
            bars = BarElements(rc, bar_ea, bar_mass_per_length, l0, bar_no_compression,
                               slack_band=bar_slack_band)
        pm = np.zeros((x.shape[0], 6)) if point_mass is None else np.asarray(point_mass, float)
        return cls(nodes=x, beams=beams, bars=bars, point_mass=pm)

    @property
    def n_node(self) -> int:
        return int(self.nodes.shape[0])

    @property
    def n_dof(self) -> int:
        return NDOF * self.n_node

    @property
    def rotation_free(self) -> NDArray[np.bool_]:
        """(n_node,) True where a beam element reaches the node (its rotations are active)."""
        out = np.zeros(self.n_node, dtype=bool)
        if self.beams is not None:
            out[self.beams.connectivity.ravel()] = True
        return out

    def tributary_length(self) -> FloatArray:
        """Half the initial length of every element reaching a node, summed per node [m]."""
        out = np.zeros(self.n_node)
        for el in (self.beams, self.bars):
            if el is not None:
                half = np.repeat(el.length0 / 2.0, 2)
                out += np.bincount(el.connectivity.ravel(), weights=half, minlength=self.n_node)
        return out


@dataclass(frozen=True)
class StepBalance:
    """The terms of an accepted time step's equation of motion, kept for its reactions.

    ``g = f_int - f_ext + C v`` and the mass matrices of the step's last evaluation. ``M a +
    g`` is then the out-of-balance force at every DOF: zero (to the Newton tolerance) at the
    free DOF, and at a held DOF the force that its support applies to the structure. When
    the step was accepted on its last correction δ without evaluating the corrected state,
    the evaluation is that of the iterate before (M a is taken at the corrected
    accelerations), and the change of ``g`` over δ is added from the step's tangent:
    ``(c_v C_t + K) δ`` with ``c_v = γ/(β Δt)`` (``correction``: those matrices, their
    scales and δ). What is left is δ times what the tangent leaves out (the change of the
    mass and damping matrices with the position, the hydrodynamic loads' dependence on it
    beyond the water-plane springs) and, when the last iteration was lazy (its tangent that
    of the iterate before), δ times the tangent's change between the two iterates: first
    order in δ, with a small factor.
    """

    mass: list[tuple[str, ElementArray | None]]
    g: FloatArray
    correction: tuple[list[tuple[str, ElementArray | None]], list[float], FloatArray] | None = None

    def forces(self, system: Any, acceleration: FloatArray) -> FloatArray:
        """``M a + g`` (n_dof,) for the accelerations ``acceleration`` (n_node, 6)."""
        out = np.asarray(system.matvec(self.mass, acceleration.reshape(-1)) + self.g)
        if self.correction is not None:
            parts, scales, delta = self.correction
            for part, scale in zip(parts, scales, strict=True):
                out += scale * system.matvec([part], delta)
        return out


@dataclass
class State:
    """The structure's state as arrays (what every other layer reads).

    Attributes
    ----------
    position : (n_node, 3)
        Current node positions [m].
    rotation : (n_node, 3, 3)
        Nodal rotation from the initial configuration, ``R`` (updated as
        ``R <- exp(skew(dtheta)) R``); an element's nodal triad is ``R T0^T``.
    velocity : (n_node, 6)
        Translational [m/s] and angular (spatial, global axes) [rad/s] velocity.
    acceleration : (n_node, 6)
        Translational [m/s^2] and angular [rad/s^2] acceleration.
    time : float
        [s].
    beam : BeamKinematics or None
        Co-rotated frames T (n_el, 3, 3), lengths and local rotations of the beams, as
        computed for the last internal-force evaluation of this state.
    bar : BarKinematics or None
    balance : StepBalance or None
        Set by the time stepping on the state it accepts: the terms of the step's
        equilibrium equation, from which the support reactions follow without another
        evaluation. Void (None) once the state is moved.
    slope_acceleration : (n_node, 6) or None
        Set by the time stepping on its iterates: the acceleration that the slopes of
        added mass with the immersion multiply in the immersion tangent,
        ``((1 − α_m) a + α_m a_n) / (1 + α_f)``, so that the effective tangent's
        ``(1 + α_f)`` on the stiffness leaves the inertia term its own weight; None: the
        state's acceleration.
    """

    position: FloatArray
    rotation: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    time: float = 0.0
    beam: BeamKinematics | None = None
    bar: BarKinematics | None = None
    balance: StepBalance | None = None
    slope_acceleration: FloatArray | None = None

    @classmethod
    def initial(cls, structure: Structure) -> State:
        """The undeformed structure at rest."""
        n = structure.n_node
        return cls(
            position=structure.nodes.copy(),
            rotation=np.broadcast_to(np.eye(3), (n, 3, 3)).copy(),
            velocity=np.zeros((n, NDOF)),
            acceleration=np.zeros((n, NDOF)),
        )

    def copy(self) -> State:
        """A deep copy of the arrays (kinematics are shared; they are never changed in place)."""
        return State(
            self.position.copy(),
            self.rotation.copy(),
            self.velocity.copy(),
            self.acceleration.copy(),
            self.time,
            self.beam,
            self.bar,
            self.balance,
        )

    def displacement(self, structure: Structure) -> FloatArray:
        """(n_node, 6): translations from the initial position and rotation vectors [m, rad]."""
        return np.concatenate([self.position - structure.nodes, log_so3(self.rotation)], axis=1)

    @property
    def inertia_acceleration(self) -> FloatArray:
        """``slope_acceleration`` where the time stepping set it, else ``acceleration``."""
        return self.acceleration if self.slope_acceleration is None else self.slope_acceleration

    @property
    def beam_kinematics(self) -> BeamKinematics:
        if self.beam is None:
            raise ValueError("state.beam is None: the state has not been evaluated with beams")
        return self.beam

    @property
    def bar_kinematics(self) -> BarKinematics:
        if self.bar is None:
            raise ValueError("state.bar is None: the state has not been evaluated with bars")
        return self.bar
