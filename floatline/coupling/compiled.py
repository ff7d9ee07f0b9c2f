"""The compiled evaluation of the hook for lines of one circular section type.

:class:`CircleLinePlan` holds the constants of one element set and runs its hook in one
compiled call (:func:`floatline.coupling._fused_kernel.circle_line_terms`): poses → surface
η, ∇η → immersion → wave kinematics at the wet buoyancy centres → strip loads and their
integration, with the sea's wave sums inside the call. It replaces the numpy path of
:meth:`floatline.coupling.HydroCoupling._numpy_terms` (which stays the reference, and the
path of every other case) for an element set whose elements all carry the same
:class:`~floatline.sections.Circle`, with a single-frequency Frank table or the simplified
model, the pressure moment and the consistent water-plane stiffness, in a
:class:`floatline.waves.Sea` whose sums are compiled. ``FLOATLINE_COMPILED_HOOK=0`` turns it
off.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from floatline.fem.engine import NUMBA_AVAILABLE, kernel
from floatline.hydro2d.solver import COEFFICIENT_NAMES
from floatline.loads import ConstantAddedMass, FrankRadiation, HydroProperties
from floatline.sections import Circle

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


def compiled_hook_enabled() -> bool:
    """numba is there and ``FLOATLINE_COMPILED_HOOK`` is not ``0``."""
    return NUMBA_AVAILABLE and os.environ.get("FLOATLINE_COMPILED_HOOK", "1") != "0"


_NO_DRAG_TABLE = (np.zeros(0), np.zeros(0), np.zeros(0))
#: the columns of the immersion table's coefficients that a circle needs (it has no roll
#: terms), in the order the compiled call reads them
_CIRCLE_COLUMNS = np.array([COEFFICIENT_NAMES.index(n) for n in ("a22", "a33", "b22", "b33")])


@dataclass(frozen=True)
class CircleLinePlan:
    """Constants of one element set for the compiled stages.

    Attributes
    ----------
    props : HydroProperties
        The set's single section type (a circle).
    dof_row : (d,) int
        Row (u, v, w, θx = 0..3) of the displacement functions that moves each local DOF.
    vec_basis : (n_rule, d)
        ∫ N[r(a), a] dx over a sub-element (the vector rule of the layout).
    mat_basis : (n_rule, d, d)
        Σ_g N_g[r(a), a] N_g[r(b), b] (the matrix rule of the layout, weights included).
    rule : (n_sub,) int
        The rules of each sub-element: the distinct rules are kept once.
    knots, cubics : the Frank table's Z_rel knots and the cubic pieces of its columns A22,
        A33, B22, B33 (n_z − 1, 4, 4), or empty arrays with the simplified model.
    """

    props: HydroProperties
    dof_row: IntArray
    vec_basis: FloatArray
    mat_basis: FloatArray
    rule: IntArray
    use_table: bool
    knots: FloatArray
    cubics: FloatArray
    rho_cm: tuple[float, float]
    #: sub-elements and elements of the set that carry the section (the others, e.g. rigid
    #: links, have no hydrodynamic loads)
    active_sub: NDArray[np.bool_]
    active_el: NDArray[np.bool_]
    #: the set's nodes, and where each surface point (sub-element centres, then the element
    #: starts and ends) finds its value among the centres and these nodes: the surface is
    #: evaluated once per node
    end_nodes: IntArray
    surface_index: IntArray
    #: the wave sums kept point by point within a time step
    reuse: PointReuse
    #: every sub-element carries the section (set from ``active_sub``)
    all_active: bool = field(init=False, default=True)

    @classmethod
    def for_set(cls, es: Any, properties: tuple[HydroProperties, ...], water_plane: str,
                sea: Any) -> CircleLinePlan | None:
        """A plan for element set ``es`` in ``sea`` (behind the step cache), or None where the
        numpy path must run."""
        if not compiled_hook_enabled() or water_plane != "consistent" or len(es.groups) != 1:
            return None
        compiled_sums = getattr(getattr(sea, "sea", None), "compiled_sums", None)
        if compiled_sums is None or compiled_sums(0.0) is None:  # sums by numpy
            return None
        type_index, sub_mask, el_mask = es.groups[0]
        lay = es.layout
        if not _centres_at_midpoints(lay.element, lay.xi, es.n_el):
            return None  # the call carries the wave phases along such a layout only
        active_sub = np.ones(lay.n_sub, dtype=bool)
        active_el = np.ones(es.n_el, dtype=bool)
        if not isinstance(sub_mask, slice):  # some elements without hydrodynamics
            active_sub = np.ascontiguousarray(sub_mask, dtype=bool)
            active_el = np.ascontiguousarray(el_mask, dtype=bool)
        props = properties[type_index]
        if not isinstance(props.section, Circle) or props.moments != "pressure":
            return None
        radiation = props.radiation
        if isinstance(radiation, FrankRadiation):
            table = radiation.table
            omega = getattr(table, "omega", None)
            if omega is None or np.size(omega) != 1 or not hasattr(table, "_cubics"):
                return None
            knots = np.ascontiguousarray(getattr(table, "z_rel"), dtype=np.float64)  # noqa: B009
            pieces = np.asarray(table._cubics)[:, :, 0, :]
            cubics = np.ascontiguousarray(pieces[:, :, _CIRCLE_COLUMNS])
            use_table, rho_cm = True, (0.0, 0.0)
        elif isinstance(radiation, ConstantAddedMass):
            knots, cubics = np.zeros(2), np.zeros((1, 4, _CIRCLE_COLUMNS.size))
            use_table = False
            rho_cm = (radiation.rho * radiation.cm_y, radiation.rho * radiation.cm_z)
        else:
            return None
        lay = es.layout
        shape = lay.shape  # (n_sub, 4, d)
        moving = (np.any(lay.vector_shape != 0.0, axis=0) | np.any(shape != 0.0, axis=0)
                  | np.any(lay.matrix_shape != 0.0, axis=(0, 1)))
        if np.any(moving.sum(axis=0) > 1):  # a DOF moved by two rows: not this layout
            return None
        dof_row = np.where(moving.any(axis=0), np.argmax(moving, axis=0), -1).astype(np.int64)
        cols = np.arange(shape.shape[2])
        rows = np.maximum(dof_row, 0)
        vec_basis = np.where(dof_row >= 0, lay.vector_shape[:, rows, cols], 0.0)
        ms = lay.matrix_shape[:, :, rows, cols]  # (n_sub, n_points, d)
        ms = np.where(dof_row >= 0, ms, 0.0)
        mat_basis = np.einsum("sga,sgb->sab", ms, ms)
        # sub-elements of equal length at the same place in equal elements share their
        # rules: each distinct rule kept once (hose-200's 400 sub-elements have 36, whose
        # lengths differ in their last bits: 41 KB read a call instead of 460 KB)
        n_sub_, d_ = vec_basis.shape
        rules, rule = np.unique(np.concatenate([vec_basis, mat_basis.reshape(n_sub_, -1)], 1),
                                axis=0, return_inverse=True)
        vec_basis = rules[:, :d_]
        mat_basis = rules[:, d_:].reshape(-1, d_, d_)
        end_nodes, end_index = np.unique(np.asarray(es.connectivity).T.ravel(),
                                         return_inverse=True)
        return cls(props, dof_row, np.ascontiguousarray(vec_basis),
                   np.ascontiguousarray(mat_basis),
                   np.ascontiguousarray(rule.reshape(-1), dtype=np.int64), use_table, knots,
                   cubics, rho_cm,
                   active_sub, active_el, end_nodes.astype(np.int64),
                   np.concatenate([np.arange(lay.n_sub), lay.n_sub + end_index]),
                   PointReuse(lay.n_sub + end_nodes.size, lay.n_sub + 2 * es.n_el))

    def __post_init__(self) -> None:
        object.__setattr__(self, "all_active", bool(np.all(self.active_sub)))

    @property
    def drag_table(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The submergence-dependent drag coefficients (s, C_Dy, C_Dz), empty arrays for
        constant ones (:mod:`floatline.loads.drag`)."""
        table = self.props.drag_submergence
        if table is None:
            return _NO_DRAG_TABLE
        return table.submergence, table.cd_y, table.cd_z

    def terms(self, es: Any, frame: FloatArray, twist: FloatArray | None, state: Any,
              sea: Any, t: float, end_pressure: bool, tangent: bool = True
              ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
                         dict[str, FloatArray]] | None:
        """Local element vectors and matrices, the buoyancy springs in global axes
        (n_el, d, d), and the per-sub-element arrays the results need (``stacked``: mass,
        drag tangent and damping as one (3, n_el, d, d) array, for one rotation to global
        axes), from one compiled call (:func:`~floatline.coupling._fused_kernel.
        circle_line_terms`); None if the sea no longer gives compiled sums (the caller then
        takes the numpy path). ``tangent=False``: the residual's terms alone, the buoyancy
        springs and the drag tangent left zero."""
        sums = sea.sea.compiled_sums(t)
        if sums is None:
            return None

        lay = es.layout
        props = self.props
        section = props.section
        n_sub, n_el = lay.n_sub, es.n_el
        d = self.dof_row.size
        n = n_sub + 2 * n_el
        z_rel, area = np.empty(n), np.empty(n)
        sub_frame = np.empty((n_sub, 3, 3))
        s_local = np.empty((n_el, d))
        stacked = np.empty((3, n_el, d, d))
        kz_columns = np.empty((n_el, d, 2))
        kz_global = np.empty((n_el, d, d))
        end_force = np.empty(n_el)
        per_sub = np.empty((4, n_sub, 3))  # Froude–Krylov, diffraction, drag, wave velocity
        fk, diff, drag, wave_velocity = per_sub[0], per_sub[1], per_sub[2], per_sub[3]
        slope, table_z = np.empty((n_sub, 2)), np.empty(n_sub)
        m4, b4 = np.empty((n_sub, 4, 4)), np.empty((n_sub, 4, 4))
        tw = twist if twist is not None else np.zeros((n_el, 2))
        rb = self.reuse
        tolerance = float(getattr(sea, "tolerance", 0.0))
        kernel("floatline.coupling._fused_kernel", "circle_line_terms")(
            state.position, state.velocity, state.inertia_acceleration, frame,
            np.ascontiguousarray(tw),
            twist is not None, es.connectivity, lay.element, lay.xi, self.end_nodes,
            self.surface_index, self.vec_basis, self.mat_basis, self.rule, self.dof_row,
            float(t),
            tolerance, sums.kx, sums.ky, sums.base, sums.k, sums.a, sums.akx, sums.aky,
            sums.q, sums.weights, sums.depth, sums.deep, sums.mode, sums.ramp,
            sums.ramp_rate, sums.current_levels, sums.current_speed,
            sums.current_direction, float(section.breadth) / 2.0, props.rho, props.gravity,
            section.area, section.breadth, section.height, props.cd_x, props.cd_y,
            props.cd_z, *self.drag_table, self.use_table, self.knots, self.cubics,
            self.rho_cm[0],
            self.rho_cm[1], end_pressure, self.active_sub, self.active_el, tangent,
            rb.surface_time,
            rb.surface_points, rb.surface_values, rb.surface_valid, rb.kinematics_time,
            rb.kinematics_points, rb.kinematics_values, rb.kinematics_valid, rb.counts,
            z_rel, area, sub_frame, s_local, stacked[0], stacked[2], stacked[1],
            kz_columns, kz_global, end_force, fk, diff, drag, m4, b4, table_z, wave_velocity,
            slope,
        )
        if not self.all_active:  # as the reference path: no immersion without a section
            z_rel[:n_sub][~self.active_sub] = np.nan
            area[:n_sub][~self.active_sub] = 0.0
        out = {"z_rel": z_rel[:n_sub], "area": area[:n_sub], "sub_frame": sub_frame,
               "stacked": stacked, "froude_krylov": fk, "diffraction": diff, "drag": drag,
               "m4": m4, "b4": b4, "end_force": end_force, "table_z": table_z,
               "wave_velocity": wave_velocity, "surface_slope": slope}
        return s_local, stacked[0], stacked[2], stacked[1], kz_global, out


def _centres_at_midpoints(element: IntArray, xi: FloatArray, n_el: int) -> bool:
    """The sub-elements come element by element, each element cut into n equal parts with
    the centres at ξ = (i + ½)/n: the layout along which the compiled call carries the
    wave phases from the start node (:func:`floatline.coupling._fused_kernel._fresh_waves`)."""
    element = np.asarray(element)
    if element.size == 0 or np.any(np.diff(element) < 0) or element[0] < 0 \
            or element[-1] >= n_el:
        return element.size == 0
    first = np.searchsorted(element, element, side="left")
    count = np.bincount(element, minlength=n_el)[element]
    return bool(np.allclose(xi, (np.arange(element.size) - first + 0.5) / count,
                            rtol=0.0, atol=1e-14))


class PointReuse:
    """The compiled call's wave sums kept per point within one time step: for the surface
    (sub-element centres, then the line's nodes) and the kinematics (buoyancy centres of the
    sub-elements, element starts and ends), the time, the points they were summed at, the
    values and which are valid; ``counts`` = surface reused, summed, kinematics reused,
    summed."""

    def __init__(self, n_surface: int, n_kinematics: int) -> None:
        self.surface_time = np.full(1, np.nan)
        self.surface_points = np.zeros((n_surface, 2))
        self.surface_values = np.zeros((n_surface, 3))
        self.surface_valid = np.zeros(n_surface, dtype=bool)
        self.kinematics_time = np.full(1, np.nan)
        self.kinematics_points = np.zeros((n_kinematics, 3))
        self.kinematics_values = np.zeros((n_kinematics, 7))
        self.kinematics_valid = np.zeros(n_kinematics, dtype=bool)
        self.counts = np.zeros(4, dtype=np.int64)
