"""Strip-theory loads on sub-elements at their instantaneous position relative to the waves.

Every sub-element is a short piece of a member with constant section. Its loads per unit
length are evaluated at the section's instantaneous pose relative to the local wave surface
and assumed constant along the sub-element. All arrays run over the sub-elements of one
section type at once; nothing here loops over sub-elements. The model is the floating-element
load model of Aarsnes et al. (1988) and Ormberg (1991) (RIFLEX theory manual, floating
elements); where it departs from the theory document's moment, ``docs/loads.md`` says why.

Notation (local frame of the member, ``T`` holds i1, i2, i3 as rows, ``v_loc = T @ v_glob``):

* the local wave surface is the tangent plane Z = η + ∇η·(X − X_c) at the section centre c:
  Z_rel = Z_c − η(X_c, Y_c, t), and a point c + y i2 + z i3 of the section plane is wet when
  t'_2 y + t'_3 z < −Z_rel with the surface's up-direction seen in the section plane
  t'_j = T_j3 − ∇η·i_j (j = 2, 3; ∇η the horizontal slope). In still water t' = (T23, T33);
* A_S, L_W, r_B = (y_B, z_B), b_w and the roll stiffness K: the section cut by that line
  (:mod:`floatline.sections`); kinematics u, u̇ are taken at the buoyancy centre;
* Froude–Krylov with buoyancy (Kaplan & Hue; Dixon et al.): the pressure of the incident
  wave integrated over the immersed part, −∇p = ρ G with the effective gravity
  G = g I3 + u̇, gives f_n^FK = ρ A_S G_n, i.e.
  f_y^FK = ρ A_S (g T23 + u̇_y),  f_z^FK = ρ A_S (g T33 + u̇_z);
  the axial part ρ A_S (g T13 + u̇_x) is left to the end pressures unless they are off;
* its moment about the section centre is that of this pressure on the wetted outline, with
  the pressure zero on the cut: M^FK = ρ A_S (r_B × G) − ρ G_t I_w, G_t = G·e_v the part of G
  along the water line, I_w = ∫v² dl its second moment. On a circle it is zero (the pressure
  passes through the centre); in still water it is the buoyancy moment ρ g A_S (r_B × I3);
* diffraction by the long-wave approximation:
  f_y^S = A22 u̇_y + B22 u_y,  f_z^S = A33 u̇_z + B33 u_z,  f_θx^S = A42 u̇_y + B42 u_y
  (2D potential flow: the moment of the diffraction pressure about the section centre is
  given by the same coefficients); with the simplified model A22 = ρ A_S C_my,
  A33 = ρ A_S C_mz, no roll terms, no damping;
* drag on u_r = u_c + u_w − v̇ (Morison, cross-flow principle):
  f_x^D = ½ ρ C_Dx L_W |u_rx| u_rx,
  f_y^D = ½ ρ C_Dy h_rel |u_rn| u_ry,  f_z^D = ½ ρ C_Dz b_rel |u_rn| u_rz,
  h_rel = (A_S/A) h, b_rel = (A_S/A) b, acting through the buoyancy centre (through the
  centre of a circle, where form drag is a pressure resultant);
* radiation as coefficient matrices over (v_y, v_z, θ_x) about the section centre: the force
  on the structure is −(A v̈ + B v̇), so these go to the left-hand side as mass and damping.
  The Frank table is entered at the immersion measured in the section plane, Z_rel / |t'|;
* water-plane (buoyancy-spring) stiffness: k_Z = −ρ g dA_S/dZ_rel = ρ g b_w/|t'| and the
  torsional hydrostatic stiffness ρ g K.

``moments="buoyancy_centre"`` (:class:`~floatline.loads.HydroProperties`) instead takes the
theory document's f_θx = r_B × (f_n^FK + f_n^S + f_n^D) for every shape.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from floatline.loads.drag import submergence
from floatline.loads.properties import HydroProperties, RadiationCoefficients
from floatline.sections import Immersion

FloatArray = NDArray[np.float64]


class Kinematics(Protocol):
    """Wave kinematics at points (see :mod:`floatline.waves`)."""

    @property
    def elevation(self) -> FloatArray: ...

    @property
    def velocity(self) -> FloatArray: ...

    @property
    def acceleration(self) -> FloatArray: ...

    @property
    def dynamic_pressure(self) -> FloatArray: ...


class SeaState(Protocol):
    """What the load model needs from a sea (:class:`floatline.waves.Sea` provides it)."""

    def elevation(self, x: FloatArray, y: FloatArray, t: float) -> FloatArray: ...

    def kinematics(self, points: FloatArray, t: float) -> Kinematics: ...

    def current_velocity(self, z: FloatArray) -> FloatArray: ...


@dataclass(frozen=True)
class SubElementLoads:
    """Hydrodynamic loads per unit length on a set of sub-elements, each term apart.

    Forces are in the local frame (x along i1, y along i2, z along i3) [N/m]; moments about
    the local x-axis through the section centre [N m/m].

    Attributes
    ----------
    z_rel : ndarray (n,)
        Height of the section centre above the local wave surface [m].
    immersion : Immersion
        Geometry of the immersed part (A_S, L_W, r_B, b_w, ...).
    buoyancy_centre : ndarray (n, 3)
        Global position of the buoyancy centre (the section centre when dry) [m].
    fluid_velocity, fluid_acceleration : ndarray (n, 3)
        Wave (plus current, for the velocity) kinematics at the buoyancy centre, local frame.
    froude_krylov : ndarray (n, 3)
        Froude–Krylov force with buoyancy (axial part only when asked for).
    diffraction : ndarray (n, 3)
        Long-wave diffraction force (no axial part).
    drag : ndarray (n, 3)
        Axial skin friction and cross-flow drag.
    moment : ndarray (n,)
        f_θx^h about the section centre: the sum of the three parts below [N m/m].
    radiation : RadiationCoefficients
        A_ij, B_ij at the instantaneous immersion (roll terms zero on a circle).
    drag_damping : ndarray (n, 3, 3)
        ∂f^D/∂u_r in the local frame [kg/(m s)]: the tangent of the drag with respect to the
        relative velocity, i.e. minus its derivative with respect to the structure velocity,
        usable as a linearised damping in Newton iterations.
    water_plane_stiffness : ndarray (n,)
        −∂f_Z^Buoy/∂Z = −ρ g dA_S/dZ_rel, the buoyancy spring [N/m^2].
    roll_stiffness : ndarray (n,)
        ρ g × ``Immersion.roll_stiffness`` [N m/m per rad] (sign as in
        :mod:`floatline.sections`).
    froude_krylov_moment, diffraction_moment, drag_moment : ndarray (n,)
        The parts of ``moment`` [N m/m]: incident-wave pressure (:func:`froude_krylov_moment`),
        A42 u̇_y + B42 u_y, and the drag through the buoyancy centre (zero on a circle).
    table_immersion : ndarray (n,)
        Z_rel / |t'|, the immersion at which the 2D coefficients were read [m].
    wave_velocity : ndarray (n, 3)
        The wave's velocity (no current) at the buoyancy centre, local frame [m/s]: the u
        of the long-wave diffraction.
    load_slope : ndarray (n, 4)
        ∂f/∂Z_rel of (f_x, f_y, f_z, f_θx) through the immersion alone, the wave field held
        [N/m per m]: ρ (dA_S/dZ_rel) G of the Froude–Krylov force with buoyancy, the slopes
        of A_ij, B_ij times u̇, u in the diffraction, and of the cross-flow drag's
        coefficients times |u_rn| u_r; the moment's Froude–Krylov and drag parts and the
        axial skin friction are not differentiated.
    radiation_slope : RadiationCoefficients
        d/dZ_rel of the coefficients in ``radiation``.
    """

    z_rel: FloatArray
    immersion: Immersion
    buoyancy_centre: FloatArray
    fluid_velocity: FloatArray
    fluid_acceleration: FloatArray
    froude_krylov: FloatArray
    diffraction: FloatArray
    drag: FloatArray
    moment: FloatArray
    radiation: RadiationCoefficients
    drag_damping: FloatArray
    water_plane_stiffness: FloatArray
    roll_stiffness: FloatArray
    froude_krylov_moment: FloatArray | None = None
    diffraction_moment: FloatArray | None = None
    drag_moment: FloatArray | None = None
    table_immersion: FloatArray | None = None
    wave_velocity: FloatArray | None = None
    load_slope: FloatArray | None = None
    radiation_slope: RadiationCoefficients | None = None

    @property
    def excitation(self) -> FloatArray:
        """f^FK + f^S + f^D per unit length, local frame (n, 3) [N/m]."""
        return self.froude_krylov + self.diffraction + self.drag

    def moment_of(self, force: FloatArray) -> FloatArray:
        """Moment about the local x-axis of a force acting through the buoyancy centre."""
        return self.immersion.y_b * force[:, 2] - self.immersion.z_b * force[:, 1]


def _check_pose(centre: FloatArray, frame: FloatArray) -> tuple[FloatArray, FloatArray]:
    centre = np.asarray(centre, dtype=float)
    frame = np.asarray(frame, dtype=float)
    if centre.ndim != 2 or centre.shape[1] != 3:
        raise ValueError(f"centre has shape {centre.shape}: expected (n, 3) global positions")
    if frame.shape != (centre.shape[0], 3, 3):
        raise ValueError(
            f"frame has shape {frame.shape}: expected ({centre.shape[0]}, 3, 3) rotation matrices"
        )
    if not (np.all(np.isfinite(centre)) and np.all(np.isfinite(frame))):
        raise ValueError("centre or frame contains NaN or infinite values: expected finite poses")
    return centre, frame


def relative_immersion(
    sea: SeaState, centre: FloatArray, t: float
) -> tuple[FloatArray, FloatArray]:
    """Z_rel = Z_c − η(X_c, Y_c, t) and η itself, for section centres ``centre`` (n, 3)."""
    eta = np.asarray(sea.elevation(centre[:, 0], centre[:, 1], t), dtype=float)
    return centre[:, 2] - eta, eta


#: Step of the central differences of η where a sea gives no slope of its own [m].
SLOPE_STEP = 0.01


def surface_slope(
    sea: SeaState, x: FloatArray, y: FloatArray, t: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """η and the slopes ∂η/∂X, ∂η/∂Y of the wave surface at (x, y).

    Taken from ``sea.elevation_slope`` (:meth:`floatline.waves.Sea.elevation_slope`, exact)
    when the sea has it, otherwise by central differences of η with a step of
    :data:`SLOPE_STEP` (relative error (k h)²/6, below 2·10⁻⁵ for waves longer than 6 m).
    """
    fn = getattr(sea, "elevation_slope", None)
    if fn is not None:
        eta, gx, gy = fn(x, y, t)
        return (np.asarray(eta, dtype=float), np.asarray(gx, dtype=float),
                np.asarray(gy, dtype=float))
    h = SLOPE_STEP
    eta = np.asarray(sea.elevation(x, y, t), dtype=float)
    gx = (np.asarray(sea.elevation(x + h, y, t)) - np.asarray(sea.elevation(x - h, y, t))) / (2 * h)
    gy = (np.asarray(sea.elevation(x, y + h, t)) - np.asarray(sea.elevation(x, y - h, t))) / (2 * h)
    return eta, gx, gy


@dataclass(frozen=True)
class ImmersedPoints:
    """Sections at their instantaneous pose: immersion and kinematics at the buoyancy centre.

    The first half of every load evaluation, shared by the sub-element loads and the end
    pressures so that one call to the sections and one to the sea serve both.

    Attributes
    ----------
    z_rel : (n,)
        Z_c − η(X_c, Y_c, t) [m].
    immersion : Immersion
        The section cut by the local wave surface (tangent plane) at (Z_rel, t'_2, t'_3).
    buoyancy_centre : (n, 3)
        c + y_B i2 + z_B i3 (the centre itself when dry) [m].
    kinematics : Kinematics
        Waves at the buoyancy centres (velocity, acceleration, dynamic pressure).
    up : (n, 2)
        t' = (t'_2, t'_3): the local surface's up-direction seen in the section plane
        (T_j3 − ∇η·i_j); its norm is 1 for a level member in still water [-].
    """

    z_rel: FloatArray
    immersion: Immersion
    buoyancy_centre: FloatArray
    kinematics: Kinematics
    up: FloatArray

    def __getitem__(self, index: slice) -> ImmersedPoints:
        """The points ``index`` (a slice) of these."""
        imm = self.immersion
        k = self.kinematics
        return ImmersedPoints(
            self.z_rel[index],
            Immersion(*(np.asarray(getattr(imm, f))[index] for f in _IMMERSION_FIELDS)),
            self.buoyancy_centre[index],
            _SlicedKinematics(np.asarray(k.elevation)[index], np.asarray(k.velocity)[index],
                              np.asarray(k.acceleration)[index],
                              np.asarray(k.dynamic_pressure)[index]),
            self.up[index],
        )

    @property
    def table_immersion(self) -> FloatArray:
        """Z_rel / |t'|: the immersion in the section plane, at which 2D coefficients of the
        upright section are read [m] (Z_rel itself for a vertical section, |t'| = 0)."""
        norm = np.hypot(self.up[:, 0], self.up[:, 1])
        return np.divide(self.z_rel, norm, out=self.z_rel.copy(), where=norm > 0.0)


_IMMERSION_FIELDS = ("area", "wetted_perimeter", "y_b", "z_b", "waterline", "darea_dzrel",
                     "roll_stiffness")


@dataclass(frozen=True)
class _SlicedKinematics:
    elevation: FloatArray
    velocity: FloatArray
    acceleration: FloatArray
    dynamic_pressure: FloatArray


def immersed_points(
    props: HydroProperties, centre: FloatArray, frame: FloatArray, sea: SeaState, t: float
) -> ImmersedPoints:
    """Immersion of sections with centres ``centre`` (n, 3) and frames (n, 3, 3) cut by the
    local wave surface, and the wave kinematics at their buoyancy centres.

    The surface near the section is its tangent plane Z = η + ∇η·(X − X_c); in the section
    plane it is the line t'_2 y + t'_3 z = −Z_rel with t'_j = T_j3 − ∇η·i_j, which the sections
    take as their water line. In a wave the cut is tilted with the surface (a section rolled
    with the wave slope is cut level with itself); kinematics are taken at the buoyancy
    centre (Ormberg 1991).
    """
    centre, frame = _check_pose(centre, frame)
    eta, gx, gy = surface_slope(sea, centre[:, 0], centre[:, 1], t)
    z_rel = centre[:, 2] - eta
    up = np.empty((centre.shape[0], 2))
    up[:, 0] = frame[:, 1, 2] - gx * frame[:, 1, 0] - gy * frame[:, 1, 1]
    up[:, 1] = frame[:, 2, 2] - gx * frame[:, 2, 0] - gy * frame[:, 2, 1]
    imm = props.section.immersion(z_rel, up[:, 0], up[:, 1])
    y_b = np.asarray(imm.y_b, dtype=float)
    z_b = np.asarray(imm.z_b, dtype=float)
    buoyancy_centre = centre + y_b[:, None] * frame[:, 1, :] + z_b[:, None] * frame[:, 2, :]
    return ImmersedPoints(z_rel, imm, buoyancy_centre,
                          _wetted_kinematics(sea, buoyancy_centre, eta,
                                             np.asarray(imm.area) > 0.0, t), up)


def _wetted_kinematics(
    sea: SeaState, buoyancy_centre: FloatArray, eta: FloatArray, wet: NDArray[np.bool_], t: float
) -> Kinematics:
    """Kinematics at the buoyancy centres, computed for the wet sections only.

    A dry section (A_S = 0) has its buoyancy centre at its centre, above the surface, where
    the sea gives zero velocity, acceleration and pressure and the elevation is the η already
    found at the centre; the wave sum is skipped for it.
    """
    n = buoyancy_centre.shape[0]
    n_wet = int(np.count_nonzero(wet))
    if n_wet == n:
        return sea.kinematics(buoyancy_centre, t)
    velocity = np.zeros((n, 3))
    acceleration = np.zeros((n, 3))
    pressure = np.zeros(n)
    elevation = eta.copy()
    if n_wet:
        kin = sea.kinematics(buoyancy_centre[wet], t)
        elevation[wet] = kin.elevation
        velocity[wet] = kin.velocity
        acceleration[wet] = kin.acceleration
        pressure[wet] = kin.dynamic_pressure
    return _SlicedKinematics(elevation, velocity, acceleration, pressure)


def sub_element_loads(
    props: HydroProperties,
    centre: FloatArray,
    frame: FloatArray,
    velocity: FloatArray,
    sea: SeaState,
    t: float,
    points: ImmersedPoints | None = None,
    axial_froude_krylov: bool = False,
) -> SubElementLoads:
    """Loads per unit length on sub-elements of one section type.

    Parameters
    ----------
    props : HydroProperties
        Section geometry, radiation model, drag coefficients, ρ and g.
    centre : ndarray (n, 3)
        Global positions of the section centres at the sub-elements' mid-points [m].
    frame : ndarray (n, 3, 3)
        Local frames T (rows i1, i2, i3 in global components).
    velocity : ndarray (n, 3)
        Global translational velocity of the structure at the sub-elements [m/s].
    sea : SeaState
        Waves and current.
    t : float
        Time [s].
    points : ImmersedPoints or None
        :func:`immersed_points` of these sections, when the caller has it already.
    axial_froude_krylov : bool
        Keep the axial part ρ A_S (g T13 + u̇_x) of the Froude–Krylov force on the
        sub-elements: for models without end pressures, where nothing else would carry the
        axial buoyancy of an inclined member.
    """
    centre, frame = _check_pose(centre, frame)
    velocity = np.asarray(velocity, dtype=float)
    if velocity.shape != centre.shape:
        raise ValueError(f"velocity has shape {velocity.shape}: expected {centre.shape}")
    rho, g = props.rho, props.gravity
    if points is None:
        points = immersed_points(props, centre, frame, sea, t)
    z_rel, imm, buoyancy_centre, kin = (points.z_rel, points.immersion,
                                        points.buoyancy_centre, points.kinematics)
    area = np.asarray(imm.area, dtype=float)
    y_b = np.asarray(imm.y_b, dtype=float)
    z_b = np.asarray(imm.z_b, dtype=float)

    u_w = np.einsum("nij,nj->ni", frame, np.asarray(kin.velocity, dtype=float))
    du_w = np.einsum("nij,nj->ni", frame, np.asarray(kin.acceleration, dtype=float))
    u_c = np.einsum(
        "nij,nj->ni", frame, np.asarray(sea.current_velocity(buoyancy_centre[:, 2]), dtype=float)
    )
    v_s = np.einsum("nij,nj->ni", frame, velocity)

    n = centre.shape[0]
    # Froude–Krylov with buoyancy: ρ A_S G, G = g I3 + u̇ in local axes.
    grav = np.empty((n, 3))
    grav[:, 0] = g * frame[:, 0, 2] + du_w[:, 0]
    grav[:, 1] = g * frame[:, 1, 2] + du_w[:, 1]
    grav[:, 2] = g * frame[:, 2, 2] + du_w[:, 2]
    fk = rho * area[:, None] * grav
    if not axial_froude_krylov:
        fk[:, 0] = 0.0

    # Diffraction by the long-wave approximation, coefficients at the section-plane immersion.
    rad = props.radiation.coefficients(points.table_immersion, imm)
    axisymmetric = bool(getattr(props.section, "axisymmetric", False))
    if axisymmetric:
        rad = rad.without_roll()
    diffraction = np.zeros((n, 3))
    diffraction[:, 1] = rad.a22 * du_w[:, 1] + rad.b22 * u_w[:, 1]
    diffraction[:, 2] = rad.a33 * du_w[:, 2] + rad.b33 * u_w[:, 2]

    # Drag on the relative velocity.
    u_r = u_c + u_w - v_s
    drag, drag_damping = _drag(props, imm, u_r, points)

    # The same loads' slopes in the immersion Z_rel (the table is read at Z_rel / |t'|).
    norm = np.hypot(points.up[:, 0], points.up[:, 1])
    chain = np.divide(1.0, norm, out=np.ones_like(norm), where=norm > 0.0)
    rad_slope = radiation_slopes(props.radiation, points.table_immersion, imm, chain)
    if axisymmetric:
        rad_slope = rad_slope.without_roll()
    darea = np.asarray(imm.darea_dzrel, dtype=float)
    dc_y, dc_z = _drag_slopes(props, imm, points, norm)
    speed_n = np.hypot(u_r[:, 1], u_r[:, 2])
    load_slope = np.zeros((n, 4))
    load_slope[:, :3] = rho * darea[:, None] * grav
    if not axial_froude_krylov:
        load_slope[:, 0] = 0.0
    load_slope[:, 1] += (rad_slope.a22 * du_w[:, 1] + rad_slope.b22 * u_w[:, 1]
                         + dc_y * speed_n * u_r[:, 1])
    load_slope[:, 2] += (rad_slope.a33 * du_w[:, 2] + rad_slope.b33 * u_w[:, 2]
                         + dc_z * speed_n * u_r[:, 2])
    if props.moments != "buoyancy_centre":
        load_slope[:, 3] = rad_slope.a24 * du_w[:, 1] + rad_slope.b24 * u_w[:, 1]

    if props.moments == "buoyancy_centre":
        fk_moment = y_b * fk[:, 2] - z_b * fk[:, 1]
        diffraction_moment = y_b * diffraction[:, 2] - z_b * diffraction[:, 1]
        drag_moment = y_b * drag[:, 2] - z_b * drag[:, 1]
    else:
        fk_moment = froude_krylov_moment(imm, points.up, grav, rho)
        diffraction_moment = rad.a24 * du_w[:, 1] + rad.b24 * u_w[:, 1]
        if axisymmetric:
            drag_moment = np.zeros(n)
        else:
            drag_moment = y_b * drag[:, 2] - z_b * drag[:, 1]

    return SubElementLoads(
        z_rel=z_rel,
        immersion=imm,
        buoyancy_centre=buoyancy_centre,
        fluid_velocity=u_w + u_c,
        fluid_acceleration=du_w,
        froude_krylov=fk,
        diffraction=diffraction,
        drag=drag,
        moment=fk_moment + diffraction_moment + drag_moment,
        radiation=rad,
        drag_damping=drag_damping,
        water_plane_stiffness=-rho * g * np.asarray(imm.darea_dzrel, dtype=float),
        roll_stiffness=rho * g * np.asarray(imm.roll_stiffness, dtype=float),
        froude_krylov_moment=fk_moment,
        diffraction_moment=diffraction_moment,
        drag_moment=drag_moment,
        table_immersion=points.table_immersion,
        wave_velocity=u_w,
        load_slope=load_slope,
        radiation_slope=rad_slope,
    )


def radiation_slopes(radiation: object, z_table: FloatArray, imm: Immersion,
                     chain: FloatArray) -> RadiationCoefficients:
    """d/dZ_rel of a radiation model's coefficients: its ``coefficient_slopes`` where it has
    one (:class:`~floatline.loads.FrankRadiation`, :class:`~floatline.loads.
    ConstantAddedMass`), zero otherwise. ``chain`` is dZ_table/dZ_rel (1/|t'|)."""
    slopes = getattr(radiation, "coefficient_slopes", None)
    if slopes is None:
        zero = np.zeros_like(np.asarray(imm.area, dtype=float))
        return RadiationCoefficients(*([zero] * 8))
    out: RadiationCoefficients = slopes(z_table, imm, chain)
    return out


def froude_krylov_moment(
    imm: Immersion, up: FloatArray, grav: FloatArray, rho: float
) -> FloatArray:
    """Moment about the section centre of the incident-wave pressure on the wetted outline
    [N m/m], for a pressure field of uniform gradient −ρ G that is zero on the water line.

    With n = t'/|t'| the water line's up-direction in the section plane, e_v = (n_z, −n_y)
    along it and G_t = G·e_v, Green's theorem over the immersed part closed by its water-line
    chord(s) gives

        M = ρ A_S (r_B × G) − ρ G_t I_w,     I_w = ∫ v² dl over the chord(s),

    with I_w = K/|t'| − A_S u_B from the section's roll stiffness K = |t'| (I_w + ∫u dA)
    (:class:`floatline.sections.Immersion`), u_B = n·r_B. The chord term is what makes the
    moment on a circle vanish for any G (the pressure on a circle passes through its centre),
    and in still water (G_t = 0) M is the buoyancy moment ρ g A_S (r_B × I3).

    Parameters
    ----------
    imm : Immersion
        The section cut by the local surface.
    up : (n, 2)
        t' of :class:`ImmersedPoints`.
    grav : (n, 3)
        G = g I3 + u̇ in local axes [m/s²].
    rho : float
        Water density [kg/m³].
    """
    area = np.asarray(imm.area, dtype=float)
    y_b = np.asarray(imm.y_b, dtype=float)
    z_b = np.asarray(imm.z_b, dtype=float)
    norm = np.hypot(up[:, 0], up[:, 1])
    inv = np.divide(1.0, norm, out=np.zeros_like(norm), where=norm > 0.0)
    n_y = up[:, 0] * inv
    n_z = up[:, 1] * inv
    g_y, g_z = grav[:, 1], grav[:, 2]
    g_t = g_y * n_z - g_z * n_y
    u_b = n_y * y_b + n_z * z_b
    i_w = np.asarray(imm.roll_stiffness, dtype=float) * inv - area * u_b
    i_w = np.where(norm > 0.0, i_w, 0.0)
    return rho * (area * (y_b * g_z - z_b * g_y) - g_t * i_w)


def _drag_slopes(props: HydroProperties, imm: Immersion, points: ImmersedPoints,
                 norm: FloatArray) -> tuple[FloatArray, FloatArray]:
    """d/dZ_rel of the cross-flow drag coefficients ½ ρ C_D h_rel of :func:`_drag`: of the
    submerged fraction A_S/A for constant C_D; of C_D(s), s = −Z_rel/(|t'| h), for
    submergence-dependent ones (none on a dry section or a level section plane)."""
    rho = props.rho
    section = props.section
    if props.drag_submergence is None:
        darea = np.asarray(imm.darea_dzrel, dtype=float) / section.area
        return (0.5 * rho * props.cd_y * section.height * darea,
                0.5 * rho * props.cd_z * section.breadth * darea)
    s_y, s_z = props.drag_submergence.slopes(
        submergence(points.z_rel, points.up, section.height))
    live = (np.asarray(imm.area, dtype=float) > 0.0) & (norm > 0.0)
    ds = -np.divide(1.0, norm * section.height, out=np.zeros_like(norm), where=live)
    return (np.where(live, 0.5 * rho * s_y * section.height * ds, 0.0),
            np.where(live, 0.5 * rho * s_z * section.breadth * ds, 0.0))


def _drag(
    props: HydroProperties, imm: Immersion, u_r: FloatArray, points: ImmersedPoints
) -> tuple[FloatArray, FloatArray]:
    """Morison drag (cross-flow principle) and its tangent ∂f/∂u_r, both in the local frame;
    with submergence-dependent coefficients at the sections' submergence in their planes
    when the section type has them (:mod:`floatline.loads.drag`)."""
    rho = props.rho
    section = props.section
    area = np.asarray(imm.area, dtype=float)
    c_x = 0.5 * rho * props.cd_x * np.asarray(imm.wetted_perimeter, dtype=float)
    if props.drag_submergence is None:
        fraction = area / section.area  # A_S / A
        c_y = 0.5 * rho * props.cd_y * fraction * section.height  # ½ ρ C_Dy h_rel
        c_z = 0.5 * rho * props.cd_z * fraction * section.breadth  # ½ ρ C_Dz b_rel
    else:  # ½ ρ C_D(s) h, none on a dry section
        cd_y, cd_z = props.drag_submergence.coefficients(
            submergence(points.z_rel, points.up, section.height))
        wet = area > 0.0
        c_y = np.where(wet, 0.5 * rho * cd_y * section.height, 0.0)
        c_z = np.where(wet, 0.5 * rho * cd_z * section.breadth, 0.0)

    u_rx, u_ry, u_rz = u_r[:, 0], u_r[:, 1], u_r[:, 2]
    speed_n = np.sqrt(u_ry * u_ry + u_rz * u_rz)  # |u_rn| (speeds far from overflow)
    drag = np.empty_like(u_r)
    drag[:, 0] = c_x * np.abs(u_rx) * u_rx
    drag[:, 1] = c_y * speed_n * u_ry
    drag[:, 2] = c_z * speed_n * u_rz

    # d(|u| u_i)/d u_j = |u| δ_ij + u_i u_j / |u| on the transverse components.
    inv = np.divide(1.0, speed_n, out=np.zeros_like(speed_n), where=speed_n > 0.0)
    tangent = np.empty((u_r.shape[0], 3, 3))
    tangent[:, 0, 1:] = 0.0
    tangent[:, 1:, 0] = 0.0
    tangent[:, 0, 0] = 2.0 * c_x * np.abs(u_rx)
    tangent[:, 1, 1] = c_y * (speed_n + u_ry * u_ry * inv)
    tangent[:, 1, 2] = c_y * u_ry * u_rz * inv
    tangent[:, 2, 1] = c_z * u_ry * u_rz * inv
    tangent[:, 2, 2] = c_z * (speed_n + u_rz * u_rz * inv)
    return drag, tangent
