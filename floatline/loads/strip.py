"""Strip-theory loads on sub-elements at their instantaneous position (seed §1.2–§4).

Every sub-element is a short piece of a member with constant section. Its loads per unit
length are evaluated at the section's instantaneous pose relative to the local wave surface
and assumed constant along the sub-element, acting through the buoyancy centre. All arrays run
over the sub-elements of one section type at once; nothing here loops over sub-elements.

Notation (local frame of the member, ``T`` holds i1, i2, i3 as rows, ``v_loc = T @ v_glob``):

* relative immersion Z_rel = Z_c − η(X_c, Y_c, t) of the section centre c;
* A_S, L_W, r_B = (y_B, z_B): immersed area, wetted perimeter and buoyancy centre
  (:mod:`floatline.sections`); kinematics u, u̇ are taken at the buoyancy centre;
* Froude–Krylov with buoyancy (§1.2):
  f_y^FK = ρ g A_S T23 + ρ A_S u̇_y,  f_z^FK = ρ g A_S T33 + ρ A_S u̇_z
  (the axial part of the buoyancy is left to the end pressures of §1.1);
* diffraction by the long-wave approximation (§1.3, and §2 for the simplified model):
  f_y^S = A22 u̇_y + B22 u_y,  f_z^S = A33 u̇_z + B33 u_z
  (with the simplified model A22 = ρ A_S C_my, A33 = ρ A_S C_mz and B = 0);
* drag (§3) on u_r = u_c + u_w − v̇:
  f_x^D = ½ ρ C_Dx L_W |u_rx| u_rx,
  f_y^D = ½ ρ C_Dy h_rel |u_rn| u_ry,  f_z^D = ½ ρ C_Dz b_rel |u_rn| u_rz,
  h_rel = (A_S/A) h, b_rel = (A_S/A) b;
* moment about the local x-axis (§4): f_θx = r_B × f_n^h = y_B f_z^h − z_B f_y^h,
  f_n^h = f_n^FK + f_n^S + f_n^D;
* radiation (§1.4) as coefficient matrices over (v_y, v_z, θ_x): the force on the structure
  is −(A v̈ + B v̇), so these go to the left-hand side as mass and damping;
* water-plane (buoyancy-spring) stiffness (§6.3): k_Z = −∂(ρ g A_S)/∂Z = −ρ g dA_S/dZ_rel and
  the torsional hydrostatic stiffness ρ g · (roll stiffness of the section).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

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
        Froude–Krylov force with buoyancy, §1.2 (no axial part).
    diffraction : ndarray (n, 3)
        Long-wave diffraction force, §1.3 / §2 (no axial part).
    drag : ndarray (n, 3)
        Axial skin friction and cross-flow drag, §3.
    moment : ndarray (n,)
        r_B × (f_n^FK + f_n^S + f_n^D), §4.
    radiation : RadiationCoefficients
        A_ij, B_ij at the instantaneous immersion, §1.4.
    drag_damping : ndarray (n, 3, 3)
        ∂f^D/∂u_r in the local frame [kg/(m s)]: the tangent of the drag with respect to the
        relative velocity, i.e. minus its derivative with respect to the structure velocity,
        usable as a linearised damping in Newton iterations.
    water_plane_stiffness : ndarray (n,)
        −∂f_Z^Buoy/∂Z = −ρ g dA_S/dZ_rel, §6.3 [N/m^2].
    roll_stiffness : ndarray (n,)
        ρ g × ``Immersion.roll_stiffness``, §6.3 [N m/m per rad] (sign as in
        :mod:`floatline.sections`).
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
        The immersed part at (Z_rel, T23, T33).
    buoyancy_centre : (n, 3)
        c + y_B i2 + z_B i3 (the centre itself when dry) [m].
    kinematics : Kinematics
        Waves at the buoyancy centres (velocity, acceleration, dynamic pressure).
    """

    z_rel: FloatArray
    immersion: Immersion
    buoyancy_centre: FloatArray
    kinematics: Kinematics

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
        )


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
    """Immersion of sections with centres ``centre`` (n, 3) and frames (n, 3, 3), and the
    wave kinematics at their buoyancy centres (seed: "calculated at the buoyancy center")."""
    centre, frame = _check_pose(centre, frame)
    z_rel, eta = relative_immersion(sea, centre, t)
    imm = props.section.immersion(z_rel, frame[:, 1, 2], frame[:, 2, 2])
    y_b = np.asarray(imm.y_b, dtype=float)
    z_b = np.asarray(imm.z_b, dtype=float)
    buoyancy_centre = centre + y_b[:, None] * frame[:, 1, :] + z_b[:, None] * frame[:, 2, :]
    return ImmersedPoints(z_rel, imm, buoyancy_centre,
                          _wetted_kinematics(sea, buoyancy_centre, eta,
                                             np.asarray(imm.area) > 0.0, t))


def _wetted_kinematics(
    sea: SeaState, buoyancy_centre: FloatArray, eta: FloatArray, wet: NDArray[np.bool_], t: float
) -> Kinematics:
    """Kinematics at the buoyancy centres, computed for the wet sections only.

    A dry section (A_S = 0) has its buoyancy centre at its centre, above the surface, where
    the sea gives zero velocity, acceleration and pressure and the elevation is the η already
    found at the centre; the wave sum is skipped for it.
    """
    if np.all(wet):
        return sea.kinematics(buoyancy_centre, t)
    n = buoyancy_centre.shape[0]
    velocity = np.zeros((n, 3))
    acceleration = np.zeros((n, 3))
    pressure = np.zeros(n)
    elevation = eta.copy()
    if np.any(wet):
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
) -> SubElementLoads:
    """Loads per unit length on sub-elements of one section type (seed §1.2–§4, §6.3).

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
    t23 = frame[:, 1, 2]
    t33 = frame[:, 2, 2]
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
    # §1.2 Froude–Krylov with buoyancy, no axial part.
    fk = np.zeros((n, 3))
    fk[:, 1] = rho * area * (g * t23 + du_w[:, 1])
    fk[:, 2] = rho * area * (g * t33 + du_w[:, 2])

    # §1.3 / §2 diffraction by the long-wave approximation.
    rad = props.radiation.coefficients(z_rel, imm)
    diffraction = np.zeros((n, 3))
    diffraction[:, 1] = rad.a22 * du_w[:, 1] + rad.b22 * u_w[:, 1]
    diffraction[:, 2] = rad.a33 * du_w[:, 2] + rad.b33 * u_w[:, 2]

    # §3 drag on the relative velocity.
    u_r = u_c + u_w - v_s
    drag, drag_damping = _drag(props, imm, u_r)

    # §4 moment about the local x-axis of the excitation acting at r_B.
    f_n = fk + diffraction + drag
    moment = y_b * f_n[:, 2] - z_b * f_n[:, 1]

    return SubElementLoads(
        z_rel=z_rel,
        immersion=imm,
        buoyancy_centre=buoyancy_centre,
        fluid_velocity=u_w + u_c,
        fluid_acceleration=du_w,
        froude_krylov=fk,
        diffraction=diffraction,
        drag=drag,
        moment=moment,
        radiation=rad,
        drag_damping=drag_damping,
        water_plane_stiffness=-rho * g * np.asarray(imm.darea_dzrel, dtype=float),
        roll_stiffness=rho * g * np.asarray(imm.roll_stiffness, dtype=float),
    )


def _drag(
    props: HydroProperties, imm: Immersion, u_r: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Drag (seed §3) and its tangent ∂f/∂u_r, both in the local frame."""
    rho = props.rho
    section = props.section
    fraction = np.asarray(imm.area, dtype=float) / section.area  # A_S / A
    c_x = 0.5 * rho * props.cd_x * np.asarray(imm.wetted_perimeter, dtype=float)
    c_y = 0.5 * rho * props.cd_y * fraction * section.height  # ½ ρ C_Dy h_rel
    c_z = 0.5 * rho * props.cd_z * fraction * section.breadth  # ½ ρ C_Dz b_rel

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
