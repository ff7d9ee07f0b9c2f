"""Hydrodynamic loads integrated consistently into the finite elements (RIFLEX theory manual).

:class:`HydroCoupling` is an :class:`floatline.fem.ExtraTerms` hook. At every Newton
iteration it

1. places the sub-elements of every hydrodynamic element on the secant of the deformed
   element, with the element's co-rotated frame turned by the interpolated local twist;
2. evaluates the strip-theory loads of :mod:`floatline.loads` at their instantaneous pose
   relative to the wave surface;
3. integrates them with the element's displacement functions (the consistent formulation):

   * hydrodynamic mass ``m^h = Σ N^T Δm N`` and damping ``c^h = Σ N^T Δb N`` over
     (v, w, θx) with ``Δm = A_ij(Z_rel) Δx0``, ``Δb = B_ij(Z_rel) Δx0`` (full model) or
     ``Δm = ρ A_S C_m Δx0`` and no damping (simplified model);
   * the external load vector ``S_v = Σ N_v^T f_y^h Δx0``, ``S_w = Σ N_w^T f_z^h Δx0``,
     ``S_θx = Σ N_θx^T f_θx^h Δx0``, ``S_u = ½ F_x^FK [1, 1] + Σ N_u^T f_x^D Δx0``, so that
     the axial force of the element is the effective tension;
4. adds the water-plane (buoyancy-spring) stiffness as the load-correction
   stiffness: ``k̃_ww = Σ N^T (−∂f̃_Z/∂Z) N Δx0`` in global Z and ``k_θxθx`` in local torsion,
   both with linear displacement functions.

The same hook serves bar elements (mooring lines): linear displacement functions for all
three translations and no rotational DOF.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.coupling.compiled import CircleLinePlan
from floatline.coupling.memory import MemoryStates
from floatline.coupling.sea_cache import StepCachedSea
from floatline.coupling.subelements import SubElementLayout
from floatline.fem.engine import NUMBA_AVAILABLE, kernel
from floatline.fem.extra_terms import Contribution, ElementMatrices
from floatline.fem.shape_functions import ElementArray, FramedMatrices
from floatline.fem.structure import NDOF, State, Structure
from floatline.loads import (
    FrankRadiation,
    HydroProperties,
    MemoryRadiation,
    SubElementLoads,
    ValidityMonitor,
    sub_element_loads,
)
from floatline.loads.end_pressure import element_axial_end_force
from floatline.loads.limits import normal_from_slope
from floatline.loads.strip import SeaState, immersed_points

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

#: Names of the per-term hydrodynamic force output.
TERMS = ("froude_krylov", "diffraction", "radiation", "drag", "end_pressure")


def _vertical_frames(direction: FloatArray) -> FloatArray:
    """Frames (rows i1, i2, i3) with i1 = direction and i3 the part of +Z normal to it."""
    e1 = direction
    up = np.zeros_like(e1)
    up[:, 2] = 1.0
    vertical = np.abs(e1[:, 2]) > 1.0 - 1e-10
    up[vertical] = [1.0, 0.0, 0.0]
    e3 = up - np.einsum("ni,ni->n", up, e1)[:, None] * e1
    e3 /= np.linalg.norm(e3, axis=1)[:, None]
    e2 = np.cross(e3, e1)
    return np.stack([e1, e2, e3], axis=1)


def _rotate_about_i1(frame: FloatArray, angle: FloatArray) -> FloatArray:
    """Frames turned by ``angle`` [rad] about their own i1 (right-handed, i2 toward i3)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    out = frame.copy()
    out[:, 1] = c * frame[:, 1] + s * frame[:, 2]
    out[:, 2] = -s * frame[:, 1] + c * frame[:, 2]
    return out


@dataclass(frozen=True)
class _ElementSet:
    """The hydrodynamic elements of one kind (beams or bars) and their sub-elements."""

    kind: str
    connectivity: IntArray  # (n_el, 2) node numbers
    section_type: IntArray  # (n_el,) index into the properties; -1 = no hydrodynamics
    layout: SubElementLayout
    # (section type, mask over sub-elements, mask over elements) per section type present;
    # a section type that covers every element has slice(None) for both (views, not copies)
    groups: tuple[tuple[int, NDArray[np.bool_] | slice, NDArray[np.bool_] | slice], ...]

    @property
    def n_el(self) -> int:
        return int(self.connectivity.shape[0])

    @property
    def dof_per_node(self) -> int:
        return 6 if self.kind == "beam" else 3

    def global_dofs(self) -> IntArray:
        """(n_el, n_dof_el) global DOF numbers of each element's DOF."""
        k = self.dof_per_node
        local = np.arange(k)
        return np.concatenate(
            [NDOF * self.connectivity[:, [0]] + local, NDOF * self.connectivity[:, [1]] + local],
            axis=1,
        )


def _make_set(
    kind: str, connectivity: ArrayLike, length0: ArrayLike, section_type: ArrayLike,
    n_sub: ArrayLike, n_types: int, rule: str,
) -> _ElementSet:
    conn = np.asarray(connectivity, dtype=np.int64).reshape(-1, 2)
    types = np.broadcast_to(np.asarray(section_type, dtype=np.int64), (conn.shape[0],)).copy()
    if np.any(types >= n_types) or np.any(types < -1):
        raise ValueError(
            f"{kind}_section_type = {section_type!r}: expected indices in [-1, {n_types - 1}] "
            "(-1 for elements without hydrodynamic loads)"
        )
    layout = SubElementLayout.build(length0, n_sub, kind, rule)
    sub_type = types[layout.element]
    groups: tuple[tuple[int, NDArray[np.bool_] | slice, NDArray[np.bool_] | slice], ...]
    if types.size and np.all(types == types[0]) and types[0] >= 0:
        groups = ((int(types[0]), slice(None), slice(None)),)
    else:
        groups = tuple(
            (int(t), sub_type == t, types == t) for t in np.unique(types) if t >= 0
        )
    return _ElementSet(kind, conn, types, layout, groups)


class HydroState:
    """The hydrodynamic state of one kind of element at the last evaluation (for output).

    Attributes
    ----------
    z_rel : (n_sub,)
        Relative immersion of every sub-element [m].
    area : (n_sub,)
        Immersed area of every sub-element [m^2].
    term_forces : dict of name -> (n_el, 3)
        Global resultant per element of each term of :data:`TERMS` [N], computed on first
        access (not in the Newton iterations): Froude–Krylov with buoyancy, diffraction,
        radiation −Σ (A v̈ + B v̇) Δx0 with the state's current velocities and accelerations,
        drag, and the element's end-pressure force along i1.
    """

    def __init__(self, z_rel: FloatArray, area: FloatArray,
                 compute: Callable[[HydroState], dict[str, FloatArray]],
                 sub_frame: FloatArray | None = None, table_z: FloatArray | None = None,
                 wave_velocity: FloatArray | None = None,
                 wave_velocity_global: FloatArray | None = None) -> None:
        self.z_rel = z_rel
        self.area = area
        self._compute = compute
        #: what the radiation memory reads: sub-element frames, the immersion of the
        #: table look-up and the wave's velocity at the buoyancy centres (local axes; from
        #: ``wave_velocity_global`` and the frames on first access where only that is given)
        self.sub_frame = sub_frame
        self.table_z = table_z
        self._wave_velocity = wave_velocity
        self._wave_velocity_global = wave_velocity_global
        #: the radiation memory's force per sub-element (global axes, per unit length), or
        #: None without memory
        self.memory_force: FloatArray | None = None
        #: the water-entry force per sub-element (global axes, per unit length), or None
        self.entry_force: FloatArray | None = None
        #: the wave surface's slope (∂η/∂X, ∂η/∂Y) at the sub-element centres, where the
        #: evaluation had it (the compiled call), else None
        self.surface_slope: FloatArray | None = None
        #: the time of the evaluation [s], where the compiled call kept the surface
        self.time: float | None = None

    @cached_property
    def term_forces(self) -> dict[str, FloatArray]:
        return self._compute(self)

    @property
    def wave_velocity(self) -> FloatArray | None:
        """The wave's velocity at the buoyancy centres, sub-element axes (n_sub, 3)."""
        if (self._wave_velocity is None and self._wave_velocity_global is not None
                and self.sub_frame is not None):
            self._wave_velocity = np.einsum("sij,sj->si", self.sub_frame,
                                            self._wave_velocity_global)
        return self._wave_velocity


@dataclass(frozen=True)
class ElementTerms:
    """The hydrodynamic terms of one element set, per element, before the global sum.

    Attributes
    ----------
    load : (n_el, d)
        S = Σ_i ∫ N^T f^h dx over the sub-elements, plus the end-pressure force on the axial
        DOF, in the element frames [N, N m].
    local_matrices : (k, n_el, d, d)
        In the element frames, named by ``names``: ``mass`` Σ ∫ N^T A N dx (added mass),
        ``damping`` Σ ∫ N^T B N dx (potential damping), ``drag_tangent``
        Σ ∫ N^T ∂f^D/∂u_r N_s dx (N_s the secant's linear functions of the nodal
        translations: the drag sees the secant velocity) and ``roll_stiffness`` (the
        torsional water-plane stiffness).
    buoyancy_spring : (n_el, d, d)
        The water-plane (buoyancy-spring) load-correction stiffness, global axes.
    frame : (n_el, 3, 3)
        Element frames T (rows i1, i2, i3).
    hydro : HydroState
        The state for output.
    names : tuple of str
        What each of ``local_matrices`` is; a term left out is zero (and returned as zeros).
    """

    load: FloatArray
    local_matrices: FloatArray
    buoyancy_spring: FloatArray
    frame: FloatArray
    hydro: HydroState
    names: tuple[str, ...] = ("mass", "damping", "drag_tangent", "roll_stiffness")


class HydroCoupling:
    """Hydrodynamic loads, mass, damping and water-plane stiffness for the FE solvers.

    Parameters
    ----------
    structure : Structure
        The FE model.
    sea : SeaState
        Waves and current (:class:`floatline.waves.Sea`).
    properties : sequence of HydroProperties
        One entry per hydrodynamic section type.
    beam_section_type, bar_section_type : int array
        Per beam (bar) element, the index into ``properties``; -1 for no hydrodynamics.
    beam_n_sub, bar_n_sub : int or int array
        Sub-elements per element.
    end_pressure : bool
        Include the end-pressure forces (effective-tension formulation).
    integration : {"exact", "midpoint"}
        How the shape functions are integrated over a sub-element
        (:class:`~floatline.coupling.SubElementLayout`).
    reuse_kinematics : float or None
        Reuse wave kinematics within a time step while no point has moved more than this
        [m] (:class:`~floatline.coupling.sea_cache.StepCachedSea`); None: a thousandth of
        the shortest wave length; 0: evaluate at every iteration.
    water_plane : {"consistent", "seed"}
        Form of the buoyancy-spring load-correction stiffness (see :meth:`_water_plane`);
        it changes only the rate of convergence, never the solution (RIFLEX theory manual).
    """

    def __init__(
        self,
        structure: Structure,
        sea: SeaState,
        properties: Sequence[HydroProperties],
        beam_section_type: ArrayLike | None = None,
        beam_n_sub: ArrayLike = 4,
        bar_section_type: ArrayLike | None = None,
        bar_n_sub: ArrayLike = 1,
        end_pressure: bool = True,
        integration: str = "exact",
        reuse_kinematics: float | None = None,
        water_plane: str = "consistent",
    ) -> None:
        if water_plane not in ("consistent", "seed"):
            raise ValueError(f"water_plane = {water_plane!r}: expected 'consistent' or 'seed'")
        self.water_plane = water_plane
        self.structure = structure
        self.sea = StepCachedSea(sea, reuse_kinematics)
        self.properties = tuple(properties)
        self.end_pressure = end_pressure
        self.sets: list[_ElementSet] = []
        n_types = len(self.properties)
        if structure.beams is not None and structure.beams.n > 0 and beam_section_type is not None:
            self.sets.append(_make_set("beam", structure.beams.connectivity,
                                       structure.beams.length0, beam_section_type, beam_n_sub,
                                       n_types, integration))
        if structure.bars is not None and structure.bars.n > 0 and bar_section_type is not None:
            self.sets.append(_make_set("bar", structure.bars.connectivity,
                                       structure.bars.length0, bar_section_type, bar_n_sub,
                                       n_types, integration))
        self._dofs = [s.global_dofs() for s in self.sets]
        # Sub-elements of circular sections: their loads do not depend on the section's roll,
        # so they take the frame of their axis with i3 as near vertical as it goes, whatever
        # the structure's twist (a rolled circle keeps its sway and heave axes).
        self._round = {es.kind: self._round_mask(es) for es in self.sets}
        # the compiled evaluation where it applies (lines of one circular section type)
        self._plans = {es.kind: CircleLinePlan.for_set(es, self.properties, water_plane,
                                                       self.sea)
                       for es in self.sets}
        self.last: dict[str, HydroState] = {}
        #: the radiation memory of the sets whose sections have it (one per section type)
        self._memory = {es.kind: self._memory_states(es) for es in self.sets}
        #: per set, (sub-element mask, added-mass table) of the groups with a water-entry force
        self._entry = {es.kind: self._entry_tables(es) for es in self.sets}
        #: per set, (sub-element mask, correction) of the groups with the exact excitation
        self._excitation = {es.kind: self._excitation_corrections(es) for es in self.sets}
        self._contiguous_shapes: dict[str, FloatArray] = {}

    def _memory_states(self, es: _ElementSet) -> list[MemoryStates]:
        out = []
        for type_index, sub_mask, _ in es.groups:
            props = self.properties[type_index]
            if isinstance(props.radiation, MemoryRadiation):
                out.append(MemoryStates(
                    props.radiation.memory, sub_mask, es.layout.n_sub,
                    bool(getattr(props.section, "axisymmetric", False))))
        return out

    def _entry_tables(self, es: _ElementSet) -> list[tuple[NDArray[np.bool_] | slice, object]]:
        from floatline.hydro2d.entry import entry_added_mass

        out: list[tuple[NDArray[np.bool_] | slice, object]] = []
        for type_index, sub_mask, _ in es.groups:
            props = self.properties[type_index]
            if props.water_entry == "off":
                continue
            radiation = props.radiation
            if props.water_entry == "momentum" and isinstance(radiation, MemoryRadiation):
                table = radiation.table  # A∞ already
            else:
                table = entry_added_mass(props.section, props.water_entry, props.rho)
            out.append((sub_mask, table))
        return out

    def _excitation_corrections(self, es: _ElementSet) -> list[tuple[Any, Any]]:
        from floatline.coupling.excitation import ExcitationCorrection

        out: list[tuple[Any, Any]] = []
        for type_index, sub_mask, el_mask in es.groups:
            props = self.properties[type_index]
            if props.excitation == "long_wave":
                continue
            knots, coefficients = _model_coefficients(props)
            correction = ExcitationCorrection(props, self.sea.sea, knots, coefficients)
            # the section planes of the initial geometry: sway axes horizontal, normal to
            # the element axes
            ends = self.structure.nodes[es.connectivity[el_mask]]
            axis = ends[:, 1] - ends[:, 0]
            i2 = np.stack([-axis[:, 1], axis[:, 0], np.zeros(len(axis))], axis=1)
            correction.check_planes(i2)
            out.append((sub_mask, correction))
        return out

    def _excitation_terms(self, es: _ElementSet, state: State, t: float,
                          terms: ElementTerms) -> None:
        """Add the exact excitation's correction to the long-wave one to ``terms.load``."""
        corrections = self._excitation.get(es.kind)
        if not corrections:
            return
        hydro = terms.hydro
        lay = es.layout
        assert hydro.table_z is not None and hydro.sub_frame is not None
        centre, _ = self._sub_points(es, state)
        f_sub = np.zeros((lay.n_sub, 3))
        for sub_mask, correction in corrections:
            f_sub[sub_mask] = correction.force(hydro.table_z[sub_mask], centre[sub_mask],
                                               hydro.sub_frame[sub_mask, 1], t)
        _integrate_section_terms(es, terms, f_sub, None)

    def _entry_terms(self, es: _ElementSet, state: State, terms: ElementTerms,
                     tangent: bool) -> FloatArray | None:
        """Add the water-entry force −(dA/dZ) Ż w (where dA33/dt > 0) to ``terms.load``;
        its damping tangent in the element frames, or None.

        Per sub-element in its frame, w = (w_y, w_z, θ̇_x) the velocity relative to the
        wave and Ż = w_z the rate of immersion change of an upright section: f_i =
        −Σ_j A'_ij w_z w_j with A' = dA/dZ at the table's immersion, while the section goes
        in (w_z < 0), pierces the surface, and A'_33 w_z > 0 (its added mass grows);
        −∂f_i/∂w_j = A'_ij w_z + δ_j3 Σ_k A'_ik w_k (the tangent leaves out the term of
        A'' through the immersion). The rate w_z is that of an upright section: the table is
        entered at Z_rel/cos α for a section plane inclined by α to the vertical, whose rate
        is w_z/cos²α, so an inclined section's force is low by cos²α.
        """
        entries = self._entry.get(es.kind)
        if not entries:
            return None
        hydro = terms.hydro
        lay = es.layout
        assert hydro.table_z is not None and hydro.sub_frame is not None
        w = self._memory_velocity(es, state, hydro)
        f_sub = np.zeros((lay.n_sub, 3))
        d_sub = np.zeros((lay.n_sub, 3, 3))
        for sub_mask, table in entries:
            z_submerged = float(table.z_submerged)  # type: ignore[attr-defined]
            z = np.nan_to_num(hydro.table_z[sub_mask], nan=np.inf)
            c = table.derivative(np.where(np.isfinite(z), z, table.z_rel[-1] + 1.0))  # type: ignore[attr-defined]
            slope = np.zeros((z.size, 3, 3))
            slope[:, 0, 0] = c.a22
            slope[:, 1, 1] = c.a33
            slope[:, 2, 2] = c.a44
            slope[:, 0, 2] = slope[:, 2, 0] = c.a24
            ww = w[sub_mask]
            rate = ww[:, 1]
            # going in (Z_rel falling) while the section pierces the surface and its added
            # mass grows; a submerged section (whose A∞ still grows with depth) gets none
            entering = ((rate < 0.0) & (slope[:, 1, 1] * rate > 0.0) & np.isfinite(z)
                        & (z > z_submerged))
            slope[~entering] = 0.0
            f = -np.einsum("sij,sj->si", slope, ww) * rate[:, None]
            d = slope * rate[:, None, None]
            d[:, :, 1] += np.einsum("sij,sj->si", slope, ww)
            f_sub[sub_mask] = f
            d_sub[sub_mask] = d
        hydro.entry_force, out = _integrate_section_terms(es, terms, f_sub,
                                                          d_sub if tangent else None)
        return out

    # ------------------------------------------------------------------ radiation memory
    def start_dynamic(self, state: State, t: float) -> None:
        """A dynamic run starts at ``t``: the radiation memory begins with no history."""
        for states in self._memory.values():
            for m in states:
                m.start(t)

    def stop_dynamic(self) -> None:
        """The dynamic run ended: later evaluations see no radiation memory."""
        for states in self._memory.values():
            for m in states:
                m.time = None

    def accept_step(self, state: State, t: float) -> None:
        """The time integration accepted ``state`` at ``t``: advance the radiation memory
        with its velocities (the frames and wave velocities of the last evaluation, which
        belong to it or to the iterate one correction before it)."""
        for es in self.sets:
            states = self._memory.get(es.kind)
            if not states or es.kind not in self.last:
                continue
            hydro = self.last[es.kind]
            if all(m.compiled for m in states):
                relative_velocity = kernel("floatline.coupling._memory_kernel", "relative_velocity")

                for m in states:
                    w = np.empty((m.n, 3))
                    relative_velocity(state.velocity, es.connectivity, es.layout.element,
                                      es.layout.xi, m.rows, hydro.sub_frame,
                                      hydro.wave_velocity, es.kind == "beam", w)
                    m.commit(w, t)
                continue
            w_all = self._memory_velocity(es, state, hydro)
            for m in states:
                m.commit(w_all[m.index], t)

    def _memory_velocity(self, es: _ElementSet, state: State, hydro: HydroState) -> FloatArray:
        """w = (v_y − u_y, v_z − u_z, θ̇_x) per sub-element, in its frame: the secant's
        velocity and the linear roll rate, less the wave's velocity."""
        assert hydro.sub_frame is not None and hydro.wave_velocity is not None
        lay = es.layout
        n1 = es.connectivity[lay.element, 0]
        n2 = es.connectivity[lay.element, 1]
        xi = lay.xi[:, None]
        v = (1.0 - xi) * state.velocity[n1] + xi * state.velocity[n2]  # (n_sub, 6)
        frame = hydro.sub_frame
        w = np.empty((lay.n_sub, 3))
        w[:, 0] = np.einsum("sj,sj->s", frame[:, 1], v[:, :3]) - hydro.wave_velocity[:, 1]
        w[:, 1] = np.einsum("sj,sj->s", frame[:, 2], v[:, :3]) - hydro.wave_velocity[:, 2]
        w[:, 2] = np.einsum("sj,sj->s", frame[:, 0], v[:, 3:]) if es.kind == "beam" else 0.0
        return w

    def _memory_terms(self, es: _ElementSet, state: State, t: float, terms: ElementTerms,
                      tangent: bool) -> FloatArray | None:
        """Add the memory's load to ``terms.load``; its damping tangent in the element frames
        (n_el, d, d), or None (no memory, or no tangent asked for)."""
        states = self._memory.get(es.kind)
        if not states:
            return None
        if all(m.compiled for m in states):
            return self._compiled_memory_terms(es, state, t, terms, tangent, states)
        hydro = terms.hydro
        lay = es.layout
        w_all = self._memory_velocity(es, state, hydro)
        f_sub = np.zeros((lay.n_sub, 3))
        d_sub = np.zeros((lay.n_sub, 3, 3))
        assert hydro.table_z is not None and hydro.sub_frame is not None
        for m in states:
            z = hydro.table_z[m.index]
            f, d = m.force(z, w_all[m.index], t)
            f_sub[m.index] = f
            d_sub[m.index] = d
        hydro.memory_force, out = _integrate_section_terms(es, terms, f_sub,
                                                           d_sub if tangent else None)
        return out

    def _compiled_memory_terms(self, es: _ElementSet, state: State, t: float,
                               terms: ElementTerms, tangent: bool,
                               states: list[MemoryStates]) -> FloatArray | None:
        """:meth:`_memory_terms` by the compiled kernels of
        :mod:`floatline.coupling._memory_kernel` (the numpy lines stay the reference)."""
        integrate_memory = kernel("floatline.coupling._memory_kernel", "integrate_memory")
        relative_velocity = kernel("floatline.coupling._memory_kernel", "relative_velocity")

        hydro = terms.hydro
        lay = es.layout
        assert hydro.table_z is not None
        sub_frame = np.ascontiguousarray(hydro.sub_frame)
        wave = np.ascontiguousarray(hydro.wave_velocity)
        frame = np.ascontiguousarray(terms.frame)
        d = terms.load.shape[1]
        tangent_out = np.zeros((es.n_el if tangent else 1, d, d))
        force_global = np.zeros((lay.n_sub, 3))
        beam = es.kind == "beam"
        for m in states:
            w = np.empty((m.n, 3))
            relative_velocity(state.velocity, es.connectivity, lay.element, lay.xi, m.rows,
                              sub_frame, wave, beam, w)
            f, dd = m.force(hydro.table_z[m.rows], w, t)
            integrate_memory(f, dd, m.rows, lay.element, lay.xi, sub_frame, frame,
                             self._vector_shape(es), beam, tangent, terms.load, tangent_out,
                             force_global)
        hydro.memory_force = force_global
        return tangent_out if tangent else None

    def _vector_shape(self, es: _ElementSet) -> FloatArray:
        cached = self._contiguous_shapes.get(es.kind)
        if cached is None:
            cached = np.ascontiguousarray(es.layout.vector_shape)
            self._contiguous_shapes[es.kind] = cached
        return cached

    # ------------------------------------------------------------------ geometry
    def _round_mask(self, es: _ElementSet) -> NDArray[np.bool_] | None:
        """Sub-elements whose section is axisymmetric (None when there are none)."""
        mask = np.zeros(es.layout.n_sub, dtype=bool)
        for type_index, sub_mask, _ in es.groups:
            if getattr(self.properties[type_index].section, "axisymmetric", False):
                mask[sub_mask] = True
        return mask if mask.any() else None

    def _frames(self, es: _ElementSet, state: State) -> tuple[FloatArray, FloatArray]:
        """Element frames and sub-element frames (with the interpolated twist)."""
        frame, sub_frame, _ = self._frames_and_twist(es, state)
        return frame, sub_frame

    def _frames_and_twist(
        self, es: _ElementSet, state: State
    ) -> tuple[FloatArray, FloatArray, FloatArray | None]:
        """Element frames, sub-element frames, and the twist angle of each sub-element frame
        about the element's i1 (None for bars, whose sub-elements share the element frame)."""
        lay = es.layout
        if es.kind == "beam":
            kin = state.beam_kinematics
            frame = kin.frame
            twist = kin.local_rotation[:, :, 0]  # (n_el, 2) θx of the two ends
            angle = (1.0 - lay.xi) * twist[lay.element, 0] + lay.xi * twist[lay.element, 1]
            round_ = self._round.get(es.kind)
            if round_ is not None:
                # the turn about i1 that brings i3 nearest to +Z: tan φ = −i2_Z / i3_Z
                el = frame[lay.element[round_]]
                e2z, e3z = el[:, 1, 2], el[:, 2, 2]
                level = np.arctan2(-e2z, e3z)
                angle = angle.copy()
                angle[round_] = np.where(np.hypot(e2z, e3z) > 1e-12, level, angle[round_])
            return frame, _rotate_about_i1(frame[lay.element], angle), angle
        d = state.position[es.connectivity[:, 1]] - state.position[es.connectivity[:, 0]]
        frame = _vertical_frames(d / np.linalg.norm(d, axis=1)[:, None])
        return frame, frame[lay.element], None

    def _sub_points(self, es: _ElementSet, state: State) -> tuple[FloatArray, FloatArray]:
        """Sub-element mid-points on the deformed secant and their velocities (global)."""
        lay = es.layout
        n1 = es.connectivity[lay.element, 0]
        n2 = es.connectivity[lay.element, 1]
        xi = lay.xi[:, None]
        centre = (1.0 - xi) * state.position[n1] + xi * state.position[n2]
        velocity = (1.0 - xi) * state.velocity[n1, :3] + xi * state.velocity[n2, :3]
        return centre, velocity

    # ------------------------------------------------------------------ evaluation
    def _numpy_terms(self, es: _ElementSet, state: State, t: float) -> ElementTerms:
        """The reference path, stage by stage: poses of the sub-elements on the deformed
        secants; their immersion below the local surface and the strip loads per unit length
        (:mod:`floatline.loads`), in each sub-element's frame; the turn of those to the
        element frame; their consistent integration with the displacement functions
        (:class:`SubElementLayout`); the water-plane stiffness (:meth:`_water_plane`)."""
        lay = es.layout
        frame, sub_frame, twist = self._frames_and_twist(es, state)
        centre, velocity = self._sub_points(es, state)
        n_sub = lay.n_sub
        # per sub-element, in its own frame: (f_x, f_y, f_z, f_θx) per unit length and the
        # 4×4 coefficient matrices over (u, v, w, θx)
        strip_load = np.zeros((n_sub, 4))
        added_mass = np.zeros((n_sub, 4, 4))
        potential_damping = np.zeros((n_sub, 4, 4))
        drag_tangent = np.zeros((n_sub, 4, 4))  # on (u, v, w)
        # their slopes in the immersion Z_rel: of the strip load and of A_ij, B_ij
        load_slope = np.zeros((n_sub, 4))
        mass_slope = np.zeros((n_sub, 4, 4))
        damping_slope = np.zeros((n_sub, 4, 4))
        k_z = np.zeros(n_sub)
        k_roll = np.zeros(n_sub)
        z_rel = np.full(n_sub, np.nan)
        area = np.zeros(n_sub)
        table_z = np.full(n_sub, np.nan)
        wave_velocity = np.zeros((n_sub, 3))
        terms = {name: np.zeros((n_sub, 3)) for name in ("froude_krylov", "diffraction", "drag")}
        end_force = np.zeros(es.n_el)
        for type_index, sub_mask, el_mask in es.groups:
            props = self.properties[type_index]
            n_group = (lay.n_sub if isinstance(sub_mask, slice)
                       else int(np.count_nonzero(sub_mask)))
            # One call to the sections and one to the sea for sub-elements and element ends.
            ends = state.position[es.connectivity[el_mask]]
            end_frames = np.concatenate([frame[el_mask], frame[el_mask]])
            points = immersed_points(
                props,
                np.concatenate([centre[sub_mask], ends[:, 0], ends[:, 1]]),
                np.concatenate([sub_frame[sub_mask], end_frames]),
                self.sea, t,
            )
            loads: SubElementLoads = sub_element_loads(
                props, centre[sub_mask], sub_frame[sub_mask], velocity[sub_mask], self.sea, t,
                points[:n_group], axial_froude_krylov=not self.end_pressure,
            )
            excitation = loads.excitation
            strip_load[sub_mask, :3] = excitation
            strip_load[sub_mask, 3] = loads.moment
            added_mass[sub_mask, 1:, 1:] = loads.radiation.mass_matrix()
            potential_damping[sub_mask, 1:, 1:] = loads.radiation.damping_matrix()
            drag_tangent[sub_mask, :3, :3] = loads.drag_damping
            load_slope[sub_mask] = loads.load_slope
            assert loads.radiation_slope is not None
            mass_slope[sub_mask, 1:, 1:] = loads.radiation_slope.mass_matrix()
            damping_slope[sub_mask, 1:, 1:] = loads.radiation_slope.damping_matrix()
            k_z[sub_mask] = loads.water_plane_stiffness
            k_roll[sub_mask] = loads.roll_stiffness
            z_rel[sub_mask] = loads.z_rel
            area[sub_mask] = loads.immersion.area
            table_z[sub_mask] = loads.table_immersion
            wave_velocity[sub_mask] = loads.wave_velocity
            terms["froude_krylov"][sub_mask] = loads.froude_krylov
            terms["diffraction"][sub_mask] = loads.diffraction
            terms["drag"][sub_mask] = loads.drag
            if self.end_pressure:
                end_force[el_mask] = element_axial_end_force(
                    props, ends[:, 0], ends[:, 1], frame[el_mask], self.sea, t,
                    points[n_group:],
                )

        # From the twisted sub-element frame to the element frame: Q = T_el T_sub^T turns
        # (v, w) by the twist about i1 and leaves u and θx alone.
        coefficients = np.stack([added_mass, potential_damping, drag_tangent])
        slopes = np.stack([mass_slope, damping_slope])
        load_el = strip_load
        if twist is not None:
            load_el = _turn_vw_vector(strip_load, twist)
            load_slope = _turn_vw_vector(load_slope, twist)
            coefficients = _turn_vw_matrix(coefficients, twist)
            slopes = _turn_vw_matrix(slopes, twist)

        load = lay.integrate_vector(load_el)
        load[:, 0] += 0.5 * end_force
        load[:, load.shape[1] // 2] += 0.5 * end_force
        m_local, c_local = lay.integrate_matrix(coefficients[:2])
        d_local = lay.integrate_secant_tangent(coefficients[2])
        rot_t = _block_rotation(frame, load.shape[1] // 3).transpose(0, 2, 1)
        k_z_global, k_roll_local = self._water_plane(
            es, k_roll, k_z, rot_t, frame,
            _ImmersionSlopes(load_slope, slopes[0], slopes[1], state, rot_t))
        hydro = HydroState(z_rel=z_rel, area=area, compute=self._resultants(
            es, state, frame, sub_frame, terms, end_force, added_mass, potential_damping),
            sub_frame=sub_frame, table_z=table_z, wave_velocity=wave_velocity)
        return ElementTerms(load, np.stack([m_local, c_local, d_local, k_roll_local]),
                            k_z_global, frame, hydro)

    def _resultants(
        self, es: _ElementSet, state: State, frame: FloatArray, sub_frame: FloatArray,
        terms: dict[str, FloatArray], end_force: FloatArray, added_mass: FloatArray,
        potential_damping: FloatArray,
    ) -> Callable[[HydroState], dict[str, FloatArray]]:
        """The per-term global resultants per element, computed when asked for (output);
        the function takes the HydroState they belong to (its memory and entry forces:
        passed in rather than held, so that no reference cycle keeps every evaluation's
        arrays alive until the garbage collector's next pass)."""
        lay = es.layout

        def resultants(last: HydroState) -> dict[str, FloatArray]:
            dx0 = lay.dx0[:, None]
            out: dict[str, FloatArray] = {}
            sub_frame_t = sub_frame.transpose(0, 2, 1)
            for name, f in terms.items():
                f_global = (sub_frame_t @ f[:, :, None])[:, :, 0] * dx0
                out[name] = np.asarray(lay.summation @ f_global)
            out["end_pressure"] = end_force[:, None] * frame[:, 0]
            out["radiation"] = self._radiation_resultant(es, state, sub_frame, added_mass,
                                                         potential_damping)
            for extra in (last.memory_force, last.entry_force):
                if extra is not None:
                    out["radiation"] = out["radiation"] + np.asarray(
                        lay.summation @ (extra * dx0))
            return out

        return resultants

    def _radiation_resultant(
        self, es: _ElementSet, state: State, sub_frame: FloatArray, added_mass: FloatArray,
        potential_damping: FloatArray,
    ) -> FloatArray:
        """−Σ (A v̈ + B v̇) Δx0 per element (global translational resultant) for output."""
        lay = es.layout
        n1 = es.connectivity[lay.element, 0]
        n2 = es.connectivity[lay.element, 1]
        xi = lay.xi[:, None]

        def local4(field: FloatArray) -> FloatArray:
            g = (1.0 - xi) * field[n1] + xi * field[n2]
            out = np.zeros((lay.n_sub, 4))
            out[:, :3] = np.einsum("sij,sj->si", sub_frame, g[:, :3])
            out[:, 3] = np.einsum("si,si->s", sub_frame[:, 0], g[:, 3:6])
            return out

        acc = local4(state.acceleration)
        vel = local4(state.velocity)
        f = -(np.einsum("sij,sj->si", added_mass, acc)
              + np.einsum("sij,sj->si", potential_damping, vel))
        f_global = np.einsum("sji,sj->si", sub_frame, f[:, :3]) * lay.dx0[:, None]
        return np.asarray(lay.summation @ f_global)

    def evaluate(self, state: State, t: float, load_factor: float = 1.0, tangent: bool = True
                 ) -> Contribution:
        """The hook: global force, load-correction stiffness, hydrodynamic mass and damping.

        ``tangent=False``: the force, mass and damping only (what the residual needs), not
        the load-correction stiffness and the drag tangent.
        """
        force = np.zeros(self.structure.n_dof)
        mats: dict[str, dict[str, ElementArray]] = {
            "stiffness": {}, "mass": {}, "damping": {}, "damping_tangent": {},
        }
        for es, dofs in zip(self.sets, self._dofs, strict=True):
            plan = self._plans.get(es.kind)
            terms = (self._compiled_terms(plan, es, state, t, tangent) if plan is not None
                     else self._numpy_terms(es, state, t))
            self.last[es.kind] = terms.hydro
            memory_tangent = self._memory_terms(es, state, t, terms, tangent)
            entry_tangent = self._entry_terms(es, state, terms, tangent)
            self._excitation_terms(es, state, t, terms)
            if entry_tangent is not None:
                memory_tangent = (entry_tangent if memory_tangent is None
                                  else memory_tangent + entry_tangent)
            frame, n_el = terms.frame, es.n_el
            d = terms.load.shape[1]
            # S in global axes: T^T on every 3-block of the element vector
            if NUMBA_AVAILABLE:
                scatter_element_loads = kernel("floatline.fem._fem_kernels",
                                               "scatter_element_loads")

                scatter_element_loads(np.ascontiguousarray(terms.load),
                                      np.ascontiguousarray(frame), dofs, float(load_factor),
                                      force)
            else:
                s_global = np.matmul(terms.load.reshape(n_el, d // 3, 3),
                                     frame).reshape(n_el, d)
                force += np.bincount(dofs.ravel(), weights=(load_factor * s_global).ravel(),
                                     minlength=force.size)
            local = terms.local_matrices
            names = terms.names
            # the residual's matrices only without the tangent (views: no copy)
            wanted = [k for k, name in enumerate(names)
                      if tangent or name in ("mass", "damping")]
            if tangent and load_factor != 1.0:  # the load-dependent terms scale with it
                for k, name in enumerate(names):
                    if name in ("drag_tangent", "roll_stiffness"):
                        local[k] *= load_factor
            # kept in element axes: the assembly and the mat-vecs turn them as needed
            framed = np.ascontiguousarray(frame)
            if memory_tangent is not None and tangent:
                k = names.index("drag_tangent")
                local = local.copy()
                local[k] = local[k] + memory_tangent
            rotated = {names[k]: FramedMatrices(local[k], framed) for k in wanted}
            mats["mass"][es.kind] = rotated["mass"]
            # no potential damping (the simplified model): none, rather than zeros to be
            # assembled and multiplied
            if "damping" in rotated:
                mats["damping"][es.kind] = rotated["damping"]
            if not tangent:
                continue
            k_global = (terms.buoyancy_spring if load_factor == 1.0
                        else load_factor * terms.buoyancy_spring)
            if "roll_stiffness" in rotated:
                k_global = k_global + rotated["roll_stiffness"].global_matrices
            mats["damping_tangent"][es.kind] = rotated["drag_tangent"]
            mats["stiffness"][es.kind] = k_global
        return Contribution(
            force=force,
            stiffness=ElementMatrices(**mats["stiffness"]) if tangent else None,
            mass=ElementMatrices(**mats["mass"]),
            damping=ElementMatrices(**mats["damping"]),
            damping_tangent=ElementMatrices(**mats["damping_tangent"]) if tangent else None,
        )

    def _compiled_terms(
        self, plan: CircleLinePlan, es: _ElementSet, state: State, t: float,
        tangent: bool = True,
    ) -> ElementTerms:
        """:meth:`_numpy_terms` by the compiled call (:mod:`floatline.coupling.compiled`):
        the same quantities, to round-off; a circle has no torsional water-plane stiffness.
        ``tangent=False``: the buoyancy springs and the drag tangent are left zero (what
        :meth:`evaluate` leaves out of a residual)."""
        if es.kind == "beam":
            kin = state.beam_kinematics
            frame = kin.frame
            twist: FloatArray | None = kin.local_rotation[:, :, 0]
        else:  # bars: the frames of their chords (compiled, as _vertical_frames), from the
            # directions of the state's bar kinematics
            vertical_frames = kernel("floatline.coupling._circle_kernels", "vertical_frames")

            frame = np.empty((es.n_el, 3, 3))
            vertical_frames(np.ascontiguousarray(state.bar_kinematics.direction), frame)
            twist = None
        computed = plan.terms(es, np.ascontiguousarray(frame), twist, state, self.sea, t,
                              self.end_pressure, tangent)
        if computed is None:  # the sea gives no compiled sums any more
            return self._numpy_terms(es, state, t)
        load, _, _, _, k_z_global, out = computed
        terms = {name: out[name] for name in ("froude_krylov", "diffraction", "drag")}
        sub_frame = out["sub_frame"]
        hydro = HydroState(z_rel=out["z_rel"], area=out["area"], compute=self._resultants(
            es, state, frame, sub_frame, terms, out["end_force"], out["m4"], out["b4"]),
            sub_frame=sub_frame, table_z=out["table_z"],
            wave_velocity_global=out["wave_velocity"])
        hydro.surface_slope = out["surface_slope"]
        hydro.time = float(t)
        # the memory's tables have no potential damping (B = 0): none to assemble
        if plan.use_table and not isinstance(plan.props.radiation, MemoryRadiation):
            return ElementTerms(load, out["stacked"], k_z_global, frame, hydro,
                                ("mass", "drag_tangent", "damping"))
        return ElementTerms(load, out["stacked"][:2], k_z_global, frame, hydro,
                            ("mass", "drag_tangent"))

    def _water_plane(
        self, es: _ElementSet, k_roll: FloatArray, k_z: FloatArray, rot_t: FloatArray,
        frame: FloatArray, slopes: _ImmersionSlopes,
    ) -> tuple[FloatArray, FloatArray]:
        """The water plane: global-Z buoyancy springs (global axes) and the torsional hydrostatic
        stiffness (local axes, linear functions), both (n_el, d, d).

        ``water_plane="seed"``: Σ N^T k_Z N Δx0 with linear N on the two nodal Z (symmetric,
        as the theory). ``"consistent"``: the immersion tangent, the exact derivative with
        respect to the nodal Z of the element's residual terms that depend on the immersion
        Z_rel, the wave field held:

            ∂/∂Z_k [ −Σ ∫ N^T f dx + (Σ ∫ N^T A N dx) r̈ + (Σ ∫ N^T B N dx) ṙ ],

        f the strip load (buoyancy and Froude–Krylov, diffraction, cross-flow drag; see
        ``SubElementLoads.load_slope``), A and B the added mass and potential damping at the
        immersion, r̈ and ṙ the element's accelerations and velocities. The sub-element
        centre moves with the secant (∂Z_rel/∂Z_k linear in the nodal Z) but the loads go
        to all element DOF through the Hermitian functions, end moments included, so the
        matrix is not symmetric. Not differentiated: the wave field along the motion, the
        turn of the element frame, the axial skin friction, the moment's Froude–Krylov and
        drag parts, the end pressures, the water-entry and the memory forces. In a time
        step r̈ is ``State.slope_acceleration`` (the inertia's weights of the step's
        equation). In still water and at rest this is the buoyancy spring
        ρ g dA_S/dZ_rel alone; in waves and in motion the slopes of the other terms make
        Newton's iterations converge faster (their linear rate on a 200 m hose in irregular
        waves fell from 0.010 to 0.0016, the spectral radius of A_eff⁻¹(A_eff − J) against
        the finite-difference Jacobian J).
        """
        lay = es.layout
        d = lay.shape.shape[2]
        half = d // 2
        lin = np.stack([1.0 - lay.xi, lay.xi], axis=1)  # (n_sub, 2)
        nn = (lin[:, :, None] * lin[:, None, :] * lay.dx0[:, None, None]).reshape(-1, 4)
        z_dofs = np.array([2, half + 2])
        k_z_global = np.zeros((es.n_el, d, d))
        if self.water_plane == "consistent":
            # −∫ N^T ∂f/∂Z_rel dx per sub-element, on the secant's (1 − ξ, ξ)
            force = -np.einsum("srd,sr->sd", lay.vector_shape, slopes.load)  # (n_sub, d)
            cols = force[:, :, None] * lin[:, None, :]  # (n_sub, d, 2)
            per_el = np.asarray(lay.summation @ cols.reshape(lay.n_sub, 2 * d)).reshape(-1, d, 2)
            # + (∫ N^T ∂A/∂Z_rel N dx) r̈ + (∫ N^T ∂B/∂Z_rel N dx) ṙ, element axes
            weighted = np.stack([c * lin[:, k, None, None] for c in (slopes.mass, slopes.damping)
                                 for k in range(2)])
            m0, m1, b0, b1 = lay.integrate_matrix(weighted)
            acc, vel = slopes.element_local(es, d)
            per_el[:, :, 0] += (m0 @ acc[:, :, None] + b0 @ vel[:, :, None])[:, :, 0]
            per_el[:, :, 1] += (m1 @ acc[:, :, None] + b1 @ vel[:, :, None])[:, :, 0]
            k_z_global[:, :, z_dofs] = rot_t @ per_el
        else:
            kz_el = np.asarray(lay.summation @ (nn * k_z[:, None])).reshape(-1, 2, 2)
            k_z_global[:, z_dofs[:, None], z_dofs[None, :]] = kz_el
        k_roll_local = np.zeros((es.n_el, d, d))
        if es.kind == "beam":
            kr_el = np.asarray(lay.summation @ (nn * k_roll[:, None])).reshape(-1, 2, 2)
            r_dofs = np.array([3, half + 3])
            k_roll_local[:, r_dofs[:, None], r_dofs[None, :]] = kr_el
        return k_z_global, k_roll_local

    def check_validity(self, state: State, t: float, monitor: ValidityMonitor) -> list[int]:
        """Warn (once per element, through ``monitor``) where a wet sub-element's pitch or
        roll relative to the wave surface exceeds ±30° (Ormberg 1991); returns the beam
        elements newly warned about. Meant for output steps, not every iteration.

        The frames and the surface are the last evaluation's where it kept them at this
        time (the compiled call; the accepted state or, for a step accepted on its last
        correction, the iterate before it), else those of ``state``."""
        new: list[int] = []
        for es in self.sets:
            if es.kind != "beam" or es.kind not in self.last:
                continue
            hydro = self.last[es.kind]
            normal = centre = None
            kept = (hydro.surface_slope is not None and hydro.sub_frame is not None
                    and hydro.time is not None
                    and abs(hydro.time - t) <= 1e-9 * max(1.0, abs(t)))
            if kept:
                assert hydro.surface_slope is not None and hydro.sub_frame is not None
                sub_frame = hydro.sub_frame
                normal = normal_from_slope(hydro.surface_slope[:, 0],
                                           hydro.surface_slope[:, 1])
            else:
                _, sub_frame = self._frames(es, state)
                centre, _ = self._sub_points(es, state)
            wet = hydro.area > 0.0
            # a section whose immersion does not depend on its roll (a circle) has no roll limit
            round_ = self._round.get(es.kind)
            roll_matters = None if round_ is None else ~round_
            new += monitor.check_inclination(es.layout.element, sub_frame, centre, wet,
                                             self.sea, t, roll_matters, normal=normal)
        return new

    def hydro_state(self, kind: str = "beam") -> HydroState:
        """The hydrodynamic state of the last evaluation (z_rel, areas, per-term forces)."""
        if kind not in self.last:
            raise ValueError(f"kind = {kind!r}: no evaluation yet for it; have {sorted(self.last)}")
        return self.last[kind]


def _integrate_section_terms(
    es: _ElementSet, terms: ElementTerms, f_sub: FloatArray, d_sub: FloatArray | None,
) -> tuple[FloatArray, FloatArray | None]:
    """A force per unit length over (y, z, θx) in each sub-element's frame (n_sub, 3), and
    optionally its damping tangent −∂f/∂w (n_sub, 3, 3) on the sub-element's velocity,
    turned to the element frame (Q = T_el T_subᵀ turns (y, z) by the twist about i1 and
    leaves θx alone) and integrated: the load is added to ``terms.load``; returned are the
    force in global axes per sub-element (for the results) and the tangent in the element
    frames (n_el, d, d), Σ ∫ Nᵀ D N_l dx (:meth:`SubElementLayout.integrate_linear_tangent`),
    or None."""
    hydro = terms.hydro
    lay = es.layout
    assert hydro.sub_frame is not None
    q = np.einsum("sij,skj->sik", terms.frame[lay.element], hydro.sub_frame)[:, 1:, 1:]
    f4 = np.zeros((lay.n_sub, 4))
    f4[:, 1:3] = np.einsum("sij,sj->si", q, f_sub[:, :2])
    f4[:, 3] = f_sub[:, 2] if es.kind == "beam" else 0.0
    terms.load[:] += lay.integrate_vector(f4)
    force_global = np.einsum("sji,sj->si", hydro.sub_frame[:, 1:], f_sub[:, :2])
    if d_sub is None:
        return force_global, None
    d4 = np.zeros((lay.n_sub, 4, 4))
    d4[:, 1:3, 1:3] = q @ d_sub[:, :2, :2] @ q.transpose(0, 2, 1)
    d4[:, 1:3, 3] = np.einsum("sij,sj->si", q, d_sub[:, :2, 2])
    d4[:, 3, 1:3] = np.einsum("sij,sj->si", q, d_sub[:, 2, :2])
    d4[:, 3, 3] = d_sub[:, 2, 2]
    return force_global, lay.integrate_linear_tangent(d4)


def _model_coefficients(props: HydroProperties) -> tuple[FloatArray, Callable[..., Any]]:
    """The immersion knots of a section's radiation model and its (A, B) over 22, 33, 44,
    24 at an immersion and frequency: the memory's at that frequency, the table's at its
    own, the simplified model's (no damping) at any."""
    radiation = props.radiation
    if isinstance(radiation, MemoryRadiation):
        memory = radiation.memory
        return np.asarray(memory.z_rel), lambda z, w: memory.coefficients(z, w)
    if isinstance(radiation, FrankRadiation):
        table = radiation.table

        def from_table(z: float, w: float) -> tuple[FloatArray, FloatArray]:
            c: Any = table(z)
            return (np.array([float(c.a22), float(c.a33), float(c.a44), float(c.a24)]),
                    np.array([float(c.b22), float(c.b33), float(c.b44), float(c.b24)]))

        return np.asarray(getattr(table, "z_rel")), from_table  # noqa: B009
    from floatline.hydro2d.table import immersion_grid

    outline = np.asarray(props.section.half_outline(), dtype=float)

    def simplified(z: float, w: float) -> tuple[FloatArray, FloatArray]:
        c = radiation.coefficients(np.array([z]), props.section.immersion(z))
        return np.array([float(c.a22[0]), float(c.a33[0]), 0.0, 0.0]), np.zeros(4)

    return immersion_grid(outline, 1.0, 64)[0], simplified


def _turn_vw_vector(f: FloatArray, angle: FloatArray) -> FloatArray:
    """Q f with Q the rotation by ``angle`` about the first axis, on (..., n, 4) vectors in
    the (u, v, w, θx) order: v' = c v − s w, w' = s v + c w."""
    c, s = np.cos(angle), np.sin(angle)
    out = f.copy()
    out[..., 1] = c * f[..., 1] - s * f[..., 2]
    out[..., 2] = s * f[..., 1] + c * f[..., 2]
    return out


def _turn_vw_matrix(m: FloatArray, angle: FloatArray) -> FloatArray:
    """Q M Q^T for (..., n, 4, 4) matrices (rows, then columns, as :func:`_turn_vw_vector`)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    rows = m.copy()
    rows[..., 1, :] = c * m[..., 1, :] - s * m[..., 2, :]
    rows[..., 2, :] = s * m[..., 1, :] + c * m[..., 2, :]
    out = rows.copy()
    out[..., :, 1] = c * rows[..., :, 1] - s * rows[..., :, 2]
    out[..., :, 2] = s * rows[..., :, 1] + c * rows[..., :, 2]
    return out


@dataclass(frozen=True)
class _ImmersionSlopes:
    """The slopes in Z_rel the immersion tangent needs (element frame, per sub-element):
    of the strip load (n_sub, 4) and of the added mass and potential damping (n_sub, 4, 4);
    with the state and blockdiag(T)^T (n_el, d, d), for the element's motion in its axes."""

    load: FloatArray
    mass: FloatArray
    damping: FloatArray
    state: State
    rot_t: FloatArray

    def element_local(self, es: _ElementSet, d: int) -> tuple[FloatArray, FloatArray]:
        """The element's nodal accelerations and velocities in element axes (n_el, d)."""
        dofs = es.global_dofs()
        acc = self.state.inertia_acceleration.reshape(-1)[dofs]
        vel = self.state.velocity.reshape(-1)[dofs]
        rot = self.rot_t.transpose(0, 2, 1)  # local = blockdiag(T) global
        return (rot @ acc[:, :, None])[:, :, 0], (rot @ vel[:, :, None])[:, :, 0]


def _block_rotation(frame: FloatArray, n_blocks: int) -> FloatArray:
    """blockdiag(T, ..., T) with ``n_blocks`` blocks: local = R @ global."""
    out = np.zeros((frame.shape[0], 3 * n_blocks, 3 * n_blocks))
    for k in range(n_blocks):
        out[:, 3 * k:3 * k + 3, 3 * k:3 * k + 3] = frame
    return out
