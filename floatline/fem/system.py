"""The FE system: structure + supports + loads + seabed + extra terms, evaluated per iteration.

:meth:`FESystem.evaluate` returns, for one state, everything a Newton iteration needs:
the resisting force ``f_int`` (elements and springs), the external force ``f_ext``
(gravity, point loads, seabed contact, the extra-terms hook), and the batched stiffness,
mass and damping matrices of each element group, ready for the :class:`Assembler` on its
precomputed pattern. No Python loop runs over elements.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, cast

import numpy as np
from numpy.typing import NDArray

from floatline.fem.assembly import NUMBA_AVAILABLE, Assembler, SolverKind, matvec, scatter_vector
from floatline.fem.engine import kernel
from floatline.fem.extra_terms import Contribution, ElementMatrices, ExtraTerms
from floatline.fem.loads import Gravity, NodalLoads
from floatline.fem.rotations import (
    exp_and_tangent,
    exp_so3,
    inverse_tangent_operator,
    log_so3,
)
from floatline.fem.seabed import FlatSeabed
from floatline.fem.shape_functions import ElementArray, FramedMatrices
from floatline.fem.structure import State, Structure
from floatline.fem.supports import Supports, motion_kinematics

FloatArray = NDArray[np.float64]
Parts = list[tuple[str, ElementArray | None]]


def _takes_keyword(func: object, name: str) -> bool:
    """``func`` accepts the keyword argument ``name``."""
    try:
        params = inspect.signature(func).parameters  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return False
    return name in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


@dataclass
class Evaluation:
    """Forces and matrices of one state (global axes, global DOF)."""

    f_int: FloatArray
    f_ext: FloatArray
    stiffness: Parts = field(default_factory=list)
    mass: Parts = field(default_factory=list)
    damping: Parts = field(default_factory=list)
    #: damping that is in the tangent only (its force is already in f_ext): seabed friction
    damping_tangent: Parts = field(default_factory=list)
    #: Sum of the norms of the separate external loads (gravity, point loads, the hook) [N]:
    #: a force scale for convergence checks that does not vanish when the loads balance
    #: each other (a floating body's weight and buoyancy).
    load_norm: float = 0.0
    #: Rayleigh coefficients (a0, a1) and how many of the leading mass and stiffness parts
    #: are the structure's own (the ones they multiply)
    rayleigh: tuple[float, float] = (0.0, 0.0)
    n_structural_mass: int = 0
    n_structural_stiffness: int = 0
    #: some node touched the seabed: its friction tangent (secant or exact) is in the
    #: matrices; without contact both tangents are zero and the same
    seabed_contact: bool = False

    @property
    def residual(self) -> FloatArray:
        """Static out-of-balance force ``f_ext - f_int``."""
        return self.f_ext - self.f_int


class FESystem:
    """A structure with its boundary conditions and loads.

    Parameters
    ----------
    structure : Structure
    supports : Supports or None
        Fixed DOF, springs, prescribed motions.
    gravity : Gravity or None
    loads : sequence of NodalLoads
    seabed : FlatSeabed or None
    extra : ExtraTerms, sequence of ExtraTerms, or None
        The hook for hydrodynamic (or any distributed, state-dependent) terms; several
        hooks (hydrodynamics, buoys, a towing force ...) are evaluated in order and their
        contributions added.
    mass : 'consistent' or 'lumped'
        Beam mass matrices (bars are always lumped unless ``bar_mass='consistent'``).
    rayleigh : (a0, a1)
        Rayleigh damping ``C = a0 M + a1 K`` of the structure (current structural tangent).
    solver : 'auto', 'banded' or 'sparse'
    """

    def __init__(
        self,
        structure: Structure,
        supports: Supports | None = None,
        gravity: Gravity | None = None,
        loads: Sequence[NodalLoads] = (),
        seabed: FlatSeabed | None = None,
        extra: ExtraTerms | Sequence[ExtraTerms] | None = None,
        mass: Literal["consistent", "lumped"] = "consistent",
        bar_mass: Literal["consistent", "lumped"] = "lumped",
        rayleigh: tuple[float, float] = (0.0, 0.0),
        solver: SolverKind = "auto",
    ) -> None:
        if mass not in ("consistent", "lumped"):
            raise ValueError(f"mass = {mass!r}: expected 'consistent' or 'lumped'")
        if bar_mass not in ("consistent", "lumped"):
            raise ValueError(f"bar_mass = {bar_mass!r}: expected 'consistent' or 'lumped'")
        if len(rayleigh) != 2 or min(rayleigh) < 0.0:
            raise ValueError(f"rayleigh = {rayleigh!r}: expected (a0, a1) >= 0")
        self.structure = structure
        n = structure.n_node
        self.supports = supports if supports is not None else Supports(n)
        if self.supports.n_node != n:
            raise ValueError(f"supports are for {self.supports.n_node} nodes: expected {n}")
        self.gravity = gravity
        self.loads = tuple(loads)
        self.seabed = seabed
        self.extra = extra
        if extra is None:
            self.extras: tuple[ExtraTerms, ...] = ()
        elif isinstance(extra, (list, tuple)):
            self.extras = tuple(extra)
        else:
            self.extras = (cast(ExtraTerms, extra),)
        for hook in self.extras:
            if not callable(getattr(hook, "evaluate", None)):
                raise ValueError(
                    f"extra = {hook!r}: expected an object with evaluate(state, t, load_factor)"
                )
        #: hooks whose evaluate takes ``tangent`` (may skip the tangent-only matrices)
        self._hook_tangent_flag = tuple(_takes_keyword(h.evaluate, "tangent") for h in self.extras)
        self.rayleigh = (float(rayleigh[0]), float(rayleigh[1]))
        self.n_dof = structure.n_dof
        cons = self.supports.constrained_dofs().reshape(n, 6)
        cons[~structure.rotation_free, 3:] = True  # bar-only nodes: no rotational stiffness
        self.constrained = cons.reshape(-1)
        self.free = ~self.constrained
        self.free_float = self.free.astype(float)

        groups: dict[str, NDArray[np.int64]] = {}
        if structure.beams is not None:
            groups["beam"] = structure.beams.dofs
        if structure.bars is not None:
            groups["bar"] = structure.bars.dofs
        groups["node"] = 6 * np.arange(n)[:, None] + np.arange(6)
        self.groups = groups
        self.assembler = Assembler(self.n_dof, groups, self.constrained, solver=solver)
        self.beam_mass_local = (
            structure.beams.local_mass(lumped=(mass == "lumped"))
            if structure.beams is not None
            else None
        )
        self.bar_mass = (
            structure.bars.mass(lumped=(bar_mass == "lumped"))
            if structure.bars is not None
            else None
        )
        node_mass = np.zeros((n, 6, 6))
        node_mass[:, np.arange(6), np.arange(6)] = structure.point_mass
        self.node_mass = node_mass
        #: point masses anywhere (else their part, all zero, is neither assembled nor
        #: multiplied)
        self.has_point_mass = bool(np.any(structure.point_mass != 0.0))
        springs = np.zeros((n, 6, 6))
        springs[:, np.arange(6), np.arange(6)] = self.supports.springs
        self.spring_matrix = springs
        self.has_springs = bool(np.any(self.supports.springs > 0.0))
        #: nodes with a spring to ground (only their displacements are needed for it)
        self.spring_nodes = np.flatnonzero(np.any(self.supports.springs > 0.0, axis=1))
        #: the springs of those nodes (n_spring, 6), and whether any resists rotation
        self._spring_k = self.supports.springs[self.spring_nodes]
        self._rotational_springs = bool(np.any(self._spring_k[:, 3:] != 0.0))
        self.tributary = structure.tributary_length()
        self._weight: FloatArray | None = None
        #: the beams' weight per length q (n, 3) and l0²/12 (n,), contiguous: constant
        self._gravity_line: tuple[FloatArray, FloatArray] | None = None
        self._gravity_c_sq: FloatArray | None = None
        self._move_nodes = None

        if NUMBA_AVAILABLE:
            from floatline.fem._beam_kernel import move_nodes

            self._move_nodes = move_nodes
        span = np.asarray(structure.nodes.max(axis=0) - structure.nodes.min(axis=0), dtype=float)
        self.length_scale = max(float(np.linalg.norm(span)), 1e-3)
        #: L / (mean beam length): the scale of the rotation convergence test
        self.rotation_scale = (
            max(1.0, self.length_scale / float(np.mean(structure.beams.length0)))
            if structure.beams is not None and structure.beams.n > 0
            else 1.0
        )

    # ------------------------------------------------------------------ state updates
    def initial_state(self) -> State:
        """Undeformed state at rest."""
        return State.initial(self.structure)

    def apply_increment(self, state: State, du: FloatArray) -> None:
        """``x += du_t``, ``R <- exp(skew(du_r)) R`` for every node (in place)."""
        state.balance = None  # it belonged to the state before the move
        if self._move_nodes is not None:
            flat = np.ascontiguousarray(du, dtype=float).reshape(-1)
            if flat.size != self.n_dof:
                raise ValueError(f"increment of {flat.size} values: expected {self.n_dof}")
            self._move_nodes(state.position, state.rotation, flat)
            return
        d = du.reshape(-1, 6)
        state.position += d[:, :3]
        rot = d[:, 3:]
        moving = np.any(rot != 0.0, axis=1)
        if np.any(moving):
            state.rotation[moving] = exp_so3(rot[moving]) @ state.rotation[moving]

    def update_kinematics(self, state: State) -> None:
        """Set ``state.beam`` and ``state.bar`` (the element kinematics) to the state's
        positions and rotations without evaluating forces."""
        st = self.structure
        if st.beams is not None:
            state.beam = st.beams.kinematics(state.position, state.rotation)
        if st.bars is not None:
            state.bar = st.bars.kinematics(state.position)

    def ensure_kinematics(self, state: State) -> None:
        """:meth:`update_kinematics` where the state has none (a step accepted on its last
        correction leaves them out)."""
        st = self.structure
        if (st.beams is not None and state.beam is None) or (
                st.bars is not None and state.bar is None):
            self.update_kinematics(state)

    def apply_prescribed(
        self, state: State, t: float, scale: float = 1.0, kinematics: bool = True
    ) -> None:
        """Put prescribed nodes at their position (and rotation) of time ``t`` times ``scale``."""
        if self.supports.prescribed:
            state.balance = None  # it belonged to the state before the move
        x0 = self.structure.nodes
        for p in self.supports.prescribed:
            if kinematics:
                d, v, a = motion_kinematics(p.motion, t)
                d, v, a = scale * d, scale * v, scale * a
            else:
                d = scale * np.asarray(p.motion.displacement(t), dtype=float)
            m = p.mask
            state.position[p.node, m[:3]] = x0[p.node, m[:3]] + d[:3][m[:3]]
            rotates = p.rotates
            if rotates:
                state.rotation[p.node], ts = exp_and_tangent(d[3:])
            if kinematics:
                if rotates:
                    # spatial angular velocity of R = exp(skew(theta)): omega = T_s theta';
                    # alpha = T_s theta'' (the term dT_s/dt theta' is second order)
                    v[3:] = ts @ v[3:]
                    a[3:] = ts @ a[3:]
                state.velocity[p.node, m] = v[m]
                state.acceleration[p.node, m] = a[m]

    # ------------------------------------------------------------------ time stepping
    def start_dynamic(self, state: State, t: float) -> None:
        """A dynamic run starts at ``t`` (hooks with a history, the radiation memory, reset)."""
        for hook in self.extras:
            start = getattr(hook, "start_dynamic", None)
            if start is not None:
                start(state, t)

    def accept_step(self, state: State, t: float) -> None:
        """The time integration accepted ``state`` at ``t`` (hooks with a history advance).

        A state accepted on its last correction comes without element kinematics
        (``state.beam``, ``state.bar`` None): a hook that needs them calls
        :meth:`ensure_kinematics`."""
        for hook in self.extras:
            accept = getattr(hook, "accept_step", None)
            if accept is not None:
                accept(state, t)

    def stop_dynamic(self) -> None:
        """The dynamic run ended: hooks with a history forget it (later evaluations, static
        ones say, see none)."""
        for hook in self.extras:
            stop = getattr(hook, "stop_dynamic", None)
            if stop is not None:
                stop()

    # ------------------------------------------------------------------ evaluation
    def evaluate(
        self,
        state: State,
        t: float,
        load_factor: float = 1.0,
        matrices: bool = True,
        dynamic: bool = False,
        mass: bool | None = None,
        tangent: bool = True,
        exact_friction: bool = False,
    ) -> Evaluation:
        """Forces (and with ``matrices`` the batched K, M, C) at ``state``.

        ``dynamic`` adds the velocity-dependent seabed friction; ``mass`` (default: as
        ``dynamic``) the mass (and Rayleigh mass-proportional damping) matrices, which a
        static iteration does not need. ``tangent=False`` (with ``matrices``) leaves out
        what only the tangent needs — stiffness (unless stiffness-proportional Rayleigh
        damping needs the structure's) and the damping tangent — keeping the mass and
        damping of the residual ``M a + C v + f_int - f_ext``: a modified-Newton iteration
        on a kept factorisation needs no more. Sets ``state.beam``, ``state.bar`` (the
        element kinematics) and ``state.time``. ``exact_friction``: the seabed friction's
        exact tangent instead of its secant (see :class:`~floatline.fem.seabed.FlatSeabed`).
        """
        need_mass = matrices and (dynamic if mass is None else mass)
        # the structure's stiffness: for the tangent, or for Rayleigh's a1 K v
        need_k = matrices and (tangent or self.rayleigh[1] > 0.0)
        tangent = matrices and tangent
        st = self.structure
        n_dof = self.n_dof
        f_int = np.zeros(n_dof)
        f_ext = np.zeros(n_dof)
        ev = Evaluation(f_int, f_ext)
        state.time = t
        lf = float(load_factor)
        if st.beams is not None:
            kin, fb, kb = st.beams.internal_force(state.position, state.rotation, tangent=need_k,
                                                  framed=True)
            state.beam = kin
            if NUMBA_AVAILABLE:
                kernel("floatline.fem._fem_kernels", "add_element_vectors")(
                    st.beams.dofs, np.ascontiguousarray(fb), f_int)
            else:
                f_int += scatter_vector(n_dof, st.beams.dofs, fb)
            if need_k:
                ev.stiffness.append(("beam", kb))
            if matrices:
                assert self.beam_mass_local is not None
                if need_mass:
                    ev.mass.append(("beam", FramedMatrices(self.beam_mass_local, kin.frame)))
        if st.bars is not None:
            kin_b, fr, kr = st.bars.internal_force(state.position, tangent=need_k)
            state.bar = kin_b
            f_int += scatter_vector(n_dof, st.bars.dofs, fr)
            if need_k:
                ev.stiffness.append(("bar", kr))
            if matrices:
                if need_mass:
                    ev.mass.append(("bar", self.bar_mass))
        if need_mass and self.has_point_mass:
            ev.mass.append(("node", self.node_mass))
        # Rayleigh damping C = a0 M + a1 K of the structure: kept as coefficients on the
        # structural parts listed so far (see damping_force, effective_tangent)
        if matrices:
            ev.rayleigh = self.rayleigh
            ev.n_structural_mass = len(ev.mass)
            ev.n_structural_stiffness = len(ev.stiffness)
        # springs to ground
        if self.has_springs:
            self._spring_terms(state, f_int, ev, tangent)

        # gravity and point loads
        if self.gravity is not None:
            fg = self.gravity_vector(state)  # a new array: scaled in place
            if lf != 1.0:
                fg *= lf
            f_ext += fg
            ev.load_norm += math.sqrt(float(fg @ fg))
            if tangent and st.beams is not None and self.gravity.consistent_moments:
                kg = self._gravity_moment_stiffness(state)
                if lf != 1.0:
                    kg *= lf
                ev.stiffness.append(("beam", kg))

        for ld in self.loads:
            fl = lf * ld.vector(n_dof, t)
            f_ext += fl
            ev.load_norm += math.sqrt(float(fl @ fl))
        # seabed
        if self.seabed is not None and not self.seabed.clear_of(state.position):
            resp = self.seabed.response(
                state.position, state.velocity[:, :3] if dynamic else None, self.tributary,
                reference=None if dynamic else st.nodes,
                secant=False if exact_friction else None,
            )
            if resp.touching:  # else all zero: nothing to add, scatter or assemble
                ev.seabed_contact = True
                f_ext[self.groups["node"][:, :3].ravel()] += resp.force.ravel()
                if tangent:
                    k6 = np.zeros((st.n_node, 6, 6))
                    k6[:, :3, :3] = resp.stiffness
                    ev.stiffness.append(("node", k6))
                    if dynamic:
                        c6 = np.zeros((st.n_node, 6, 6))
                        c6[:, :3, :3] = resp.damping
                        ev.damping_tangent.append(("node", c6))
        # the hooks
        for hook, takes_flag in zip(self.extras, self._hook_tangent_flag, strict=True):
            if takes_flag:
                contrib = cast(Any, hook).evaluate(state, t, load_factor=lf, tangent=tangent)
            else:
                contrib = hook.evaluate(state, t, load_factor=lf)
            self._add_contribution(ev, contrib, matrices, tangent)
        return ev

    def _spring_terms(self, state: State, f_int: FloatArray, ev: Evaluation,
                      tangent: bool) -> None:
        """Linear springs to ground: ``k d`` on the translations from the initial positions
        and, for rotational springs, ``k θ`` with θ = log(R), whose tangent is
        k T_s^{-1}(θ) (dθ/d(spin)); added to ``f_int`` and, with ``tangent``, to
        ``ev.stiffness``."""
        st = self.structure
        sn = self.spring_nodes
        k_sn = self._spring_k
        rotational = self._rotational_springs
        ks = self.spring_matrix
        if NUMBA_AVAILABLE:  # compiled: a few nodes cost no numpy calls
            if tangent and rotational:
                ks = ks.copy()  # the rotational rows of the spring nodes are the state's
            kernel("floatline.fem._beam_kernel", "spring_terms")(
                state.position, state.rotation, st.nodes, sn, k_sn, rotational, tangent,
                f_int.reshape(-1, 6), ks)
        else:
            disp = np.zeros((sn.size, 6))
            disp[:, :3] = state.position[sn] - st.nodes[sn]
            if rotational:
                disp[:, 3:] = log_so3(state.rotation[sn])
            f_int.reshape(-1, 6)[sn] += k_sn * disp
            if tangent and rotational:
                ks = ks.copy()
                ks[sn, 3:, 3:] = k_sn[:, 3:, None] * inverse_tangent_operator(disp[:, 3:])
        if tangent:
            ev.stiffness.append(("node", ks))

    def _add_contribution(
        self, ev: Evaluation, c: Contribution, matrices: bool, tangent: bool = True
    ) -> None:
        f = np.asarray(c.force, dtype=float)
        if f.shape != (self.n_dof,):
            raise ValueError(f"extra-terms force has shape {f.shape}: expected ({self.n_dof},)")
        ev.f_ext += f
        ev.load_norm += math.sqrt(float(f @ f))
        if not matrices:
            return
        pairs = (
            (ev.stiffness, c.stiffness if tangent else None),
            (ev.mass, c.mass),
            (ev.damping, c.damping),
            (ev.damping_tangent, c.damping_tangent if tangent else None),
        )
        for target, em in pairs:
            if em is None:
                continue
            if not isinstance(em, ElementMatrices):
                raise ValueError(
                    f"extra-terms matrices {type(em).__name__}: expected ElementMatrices"
                )
            for name in ("beam", "bar", "node"):
                m = getattr(em, name)
                if m is not None:
                    if name not in self.groups:
                        raise ValueError(
                            f"extra-terms {name} matrices given but the structure has no {name}s"
                        )
                    target.append((name, m))

    def gravity_vector(self, state: State) -> FloatArray:
        """Weight of beams (consistent, on the current secant), bars and point masses [N]."""
        assert self.gravity is not None
        st = self.structure
        if self._weight is None:
            # the part that does not depend on the state: nodal weights
            gvec = self.gravity.vector
            w = np.zeros(self.n_dof)
            if st.beams is not None:
                b = st.beams
                half = (b.section.mass_per_length * b.length0 / 2.0)[:, None] * gvec
                w += scatter_vector(
                    self.n_dof, b.dofs[:, [0, 1, 2, 6, 7, 8]], np.concatenate([half, half], axis=1)
                )
            if st.bars is not None:
                r = st.bars
                half = (r.mass_per_length * r.length0 / 2.0)[:, None] * gvec
                w += scatter_vector(self.n_dof, r.dofs, np.concatenate([half, half], axis=1))
            w.reshape(-1, 6)[:, :3] += st.point_mass[:, :3] * gvec
            self._weight = w
        out = self._weight.copy()
        if st.beams is not None and self.gravity.consistent_moments:
            b = st.beams
            if self._gravity_line is None:
                self._gravity_line = (
                    np.ascontiguousarray(b.section.mass_per_length[:, None]
                                         * self.gravity.vector),  # N/m
                    np.ascontiguousarray(b.length0**2 / 12.0))
            q, l2_12 = self._gravity_line
            kin = (
                state.beam
                if state.beam is not None
                else b.kinematics(state.position, state.rotation)
            )
            i1 = kin.frame[:, 0]
            if NUMBA_AVAILABLE:
                add_gravity_moments = kernel("floatline.fem._fem_kernels", "add_gravity_moments")

                add_gravity_moments(np.ascontiguousarray(i1), q, l2_12, b.dofs, out)
                return out
            mom = np.empty_like(q)  # i1 × q, written out (np.cross costs 60 µs here)
            mom[:, 0] = i1[:, 1] * q[:, 2] - i1[:, 2] * q[:, 1]
            mom[:, 1] = i1[:, 2] * q[:, 0] - i1[:, 0] * q[:, 2]
            mom[:, 2] = i1[:, 0] * q[:, 1] - i1[:, 1] * q[:, 0]
            mom *= l2_12[:, None]
            out += scatter_vector(
                self.n_dof, b.dofs[:, [3, 4, 5, 9, 10, 11]], np.concatenate([mom, -mom], axis=1)
            )
        return out

    def _gravity_moment_stiffness(self, state: State) -> FloatArray:
        """Load-correction stiffness of the consistent gravity end moments (n_beam, 12, 12).

        ``M1 = c i1 x q = -c skew(q) i1``, ``M2 = -M1``, ``c = l0^2/12``, with
        ``d i1 = (I - i1 i1^T)/l (dx2 - dx1)``; the stiffness is ``-d(f_ext)/du``.
        """
        assert self.gravity is not None and self.structure.beams is not None
        b = self.structure.beams
        kin = state.beam if state.beam is not None else b.kinematics(state.position, state.rotation)
        i1 = kin.frame[:, 0]
        if self._gravity_c_sq is None:  # c skew(q) per element: constant
            q = b.section.mass_per_length[:, None] * self.gravity.vector
            sq = np.zeros((b.n, 3, 3))
            sq[:, 0, 1], sq[:, 0, 2], sq[:, 1, 2] = -q[:, 2], q[:, 1], -q[:, 0]
            sq[:, 1, 0], sq[:, 2, 0], sq[:, 2, 1] = q[:, 2], -q[:, 1], q[:, 0]
            self._gravity_c_sq = np.ascontiguousarray((b.length0**2 / 12.0)[:, None, None] * sq)
        if NUMBA_AVAILABLE:
            gravity_moment_stiffness = kernel("floatline.fem._fem_kernels",
                                              "gravity_moment_stiffness")

            k = np.empty((b.n, 12, 12))
            gravity_moment_stiffness(np.ascontiguousarray(i1), kin.length, self._gravity_c_sq, k)
            return k
        a = (np.eye(3) - i1[:, :, None] * i1[:, None, :]) / kin.length[:, None, None]
        blk = self._gravity_c_sq @ a  # dM1/dx1 = +blk
        k = np.zeros((b.n, 12, 12))
        k[:, 3:6, 0:3] = -blk
        k[:, 3:6, 6:9] = blk
        k[:, 9:12, 0:3] = blk
        k[:, 9:12, 6:9] = -blk
        return k

    # ------------------------------------------------------------------ helpers

    def matvec(self, parts: Parts, x: FloatArray) -> FloatArray:
        """``A x`` for a list of batched matrices (no assembly)."""
        return matvec(self.n_dof, self.groups, parts, x)

    def reactions(self, state: State, t: float | None = None) -> FloatArray:
        """Support reactions (n_node, 6) at a static state: ``f_int - f_ext`` at the
        constrained DOF (the force the supports apply to the structure), zero elsewhere [N, N m].

        Dynamic reactions also carry inertia and damping; they are not computed here.
        """
        st = state.copy()
        ev = self.evaluate(st, state.time if t is None else t, 1.0, matrices=False)
        return np.where(self.constrained, ev.f_int - ev.f_ext, 0.0).reshape(-1, 6)

    def damping_force(self, ev: Evaluation, v: FloatArray) -> FloatArray:
        """``C v`` with ``C = a0 M_s + a1 K_s`` (structure) plus the extra damping [N]."""
        out = self.matvec(ev.damping, v) if ev.damping else np.zeros(self.n_dof)
        a0, a1 = ev.rayleigh
        if a0 > 0.0:
            out += a0 * self.matvec(ev.mass[: ev.n_structural_mass], v)
        if a1 > 0.0:
            out += a1 * self.matvec(ev.stiffness[: ev.n_structural_stiffness], v)
        return out

    def effective_tangent(
        self, ev: Evaluation, c_m: float, c_c: float, c_k: float
    ) -> tuple[Parts, list[float]]:
        """Parts and scales of ``c_m M + c_c (C + C_tangent) + c_k K`` (Rayleigh folded in)."""
        a0, a1 = ev.rayleigh
        parts: Parts = []
        scales: list[float] = []
        for i, p in enumerate(ev.mass):
            parts.append(p)
            scales.append(c_m + (c_c * a0 if i < ev.n_structural_mass else 0.0))
        for p in ev.damping + ev.damping_tangent:
            parts.append(p)
            scales.append(c_c)
        for i, p in enumerate(ev.stiffness):
            parts.append(p)
            scales.append(c_k + (c_c * a1 if i < ev.n_structural_stiffness else 0.0))
        return parts, scales

    def kinetic_energy(self, state: State, ev: Evaluation | None = None) -> float:
        """``1/2 v^T M v`` with the mass matrices of ``ev`` (evaluated here if None) [J]."""
        if ev is None or not ev.mass:
            ev = self.evaluate(state.copy(), state.time, 1.0, matrices=True, mass=True)
        v = state.velocity.reshape(-1)
        return 0.5 * float(v @ self.matvec(ev.mass, v))

    def strain_energy(self, state: State) -> float:
        """Elastic energy of beams, bars and springs [J]."""
        e = 0.0
        st = self.structure
        if st.beams is not None:
            e += float(
                np.sum(st.beams.strain_energy(st.beams.kinematics(state.position, state.rotation)))
            )
        if st.bars is not None:
            e += float(np.sum(st.bars.strain_energy(st.bars.kinematics(state.position))))
        if self.has_springs:
            d = state.displacement(st).reshape(-1)
            e += 0.5 * float(np.sum(self.supports.springs.reshape(-1) * d * d))
        return e

