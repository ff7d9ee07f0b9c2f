"""The extra-terms hook of rigid bodies: inertia, weight, hydrostatics, waves, drag, damping.

:class:`BodyHydro` is an :class:`floatline.fem.ExtraTerms` hook. Every body sits on one FE
node (its origin) with six DOF; at every Newton iteration the hook returns, on that node:

* the **mass** matrix about the node, global axes, with the centre-of-gravity offset
  ``r_G = R c`` (Craig & Kurdila, "Fundamentals of Structural Dynamics", rigid-body mass)::

      M = [[m I,       -m S(r_G)                 ],
           [m S(r_G),  J_G + m (r_G.r_G I - r_G r_G^T)]],   J_G = R J_c R^T,

  plus the added mass ``T A T^T`` (``T = diag(R, R)``, ``A`` in body axes); the velocity
  terms of the rigid body (centripetal ``m w x (w x r_G)`` and gyroscopic ``w x J_G w``)
  go to the force, with their velocity tangent;
* the **weight** ``-m g e_Z`` at the centre of gravity, times the load factor;
* the **hydrostatics** (:class:`~floatline.bodies.CylinderHydrostatics` or
  :class:`~floatline.bodies.LinearHydrostatics`) against the instantaneous wave elevation,
  times the load factor, with their exact tangent stiffness (the cylinder's heave
  stiffness ``rho g A_wp / e_z``, the moments of buoyancy and weight at their rotating
  points, the water-plane moment);
* the **wave inertia** of a small body, long-wave Morison (Faltinsen 1990, "Sea loads on
  ships and offshore structures", ch. 4; DNV-RP-C205 sec. 6): ``rho V u' + A u'`` at the
  centre of buoyancy, ``u'`` the water's acceleration there. With the hydrostatics taken
  to the instantaneous surface, ``rho V u'_z`` is the first-order correction of the
  Froude–Krylov heave force for the decay of the pressure with depth;
* **drag** ``1/2 rho C_D,j A_j |u_r,j| u_r,j`` per body axis on the relative velocity at the
  centre of buoyancy (wave + current - body), its velocity tangent as damping tangent;
* **damping** per DOF in body axes: linear ``-b1 v`` (a damping matrix) and quadratic
  ``-b2 |v| v`` (a force, with its velocity tangent).

There is no radiation memory (frequency-independent added mass and damping) and no
second-order wave force.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.bodies.body import Body, CylinderHydrostatics, LinearHydrostatics
from floatline.constants import SEA_WATER_DENSITY, STANDARD_GRAVITY
from floatline.fem.extra_terms import Contribution, ElementMatrices
from floatline.fem.rotations import cross3, inverse_tangent_operator, log_so3
from floatline.fem.structure import State, Structure

FloatArray = NDArray[np.float64]

#: Tangent-only rotational stiffness added on every body node, as a fraction of
#: ``m g L`` (L the body's size) [-]. A body on a cable has no stiffness in yaw (and a
#: body on one link none about the link), which makes the static tangent singular; this
#: regularises it without changing the force, so the converged equilibrium is unchanged.
ROTATION_REGULARISATION = 1e-6
#: Smallest axis component e_z of a tilted cylinder used in its immersion [-].
_MIN_AXIS_Z = 1e-3
_EZ = np.array([0.0, 0.0, 1.0])


def _skew(v: FloatArray) -> FloatArray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


@dataclass(frozen=True)
class BodyResponse:
    """A body's hydrostatic state at the last evaluation (for output).

    Attributes
    ----------
    immersion : float
        Cylinder: the immersed length along its axis d [m]; linear: NaN.
    volume : float
        Displaced volume V [m^3].
    wave_elevation : float
        eta at the body (the cylinder's axis at the surface, else the node) [m].
    force : (6,)
        Everything the hook applies to the body node (weight included), global [N, N m].
    """

    immersion: float
    volume: float
    wave_elevation: float
    force: FloatArray


class BodyHydro:
    """Rigid bodies on FE nodes, as one extra-terms hook.

    Parameters
    ----------
    structure_or_n_node : Structure or int
        The FE model (its node positions are the bodies' rest positions), or its node count
        (then ``rest_positions`` gives them where a body has linear hydrostatics).
    sea : floatline.waves.Sea or any SeaState
        Waves and current; ``elevation_slope`` is used where the sea has it.
    bodies : sequence of Body
    rest_positions : (n_node, 3) or None
    gravity, water_density : float or None
        g [m/s^2] and rho [kg/m^3]; None: the sea's (else the standard values).
    """

    def __init__(self, structure_or_n_node: Structure | int, sea: Any, bodies: Sequence[Body],
                 rest_positions: ArrayLike | None = None, gravity: float | None = None,
                 water_density: float | None = None) -> None:
        if isinstance(structure_or_n_node, Structure):
            self.n_node = structure_or_n_node.n_node
            x0: FloatArray | None = structure_or_n_node.nodes
        else:
            self.n_node = int(structure_or_n_node)
            x0 = None
        if rest_positions is not None:
            x0 = np.asarray(rest_positions, dtype=float)
            if x0.shape != (self.n_node, 3):
                raise ValueError(f"rest_positions has shape {x0.shape}: expected "
                                 f"({self.n_node}, 3)")
        self.rest_positions = x0
        self.sea = sea
        self.bodies = tuple(bodies)
        seen: set[int] = set()
        for b in self.bodies:
            if not isinstance(b, Body):
                raise ValueError(f"bodies contains {b!r}: expected Body objects")
            if not 0 <= b.node < self.n_node:
                raise ValueError(f"body node {b.node}: expected a node in [0, {self.n_node - 1}]")
            if b.node in seen:
                raise ValueError(f"two bodies on node {b.node}: expected one body per node")
            seen.add(b.node)
            if isinstance(b.hydrostatics, LinearHydrostatics) and x0 is None:
                raise ValueError("a body with linear hydrostatics needs its rest position: "
                                 "pass the Structure or rest_positions")
        self.gravity = float(gravity if gravity is not None
                             else getattr(sea, "gravity", STANDARD_GRAVITY))
        self.water_density = float(water_density if water_density is not None
                                   else getattr(sea, "water_density", SEA_WATER_DENSITY))
        self.last: list[BodyResponse] = []

    # ------------------------------------------------------------------ the sea
    def _surface(self, x: float, y: float, t: float) -> tuple[float, float, float]:
        """eta and its slopes d eta/dX, d eta/dY at (x, y)."""
        slope = getattr(self.sea, "elevation_slope", None)
        if slope is not None:
            eta, gx, gy = slope(np.array([x]), np.array([y]), t)
            return float(eta[0]), float(gx[0]), float(gy[0])
        return float(self.sea.elevation(np.array([x]), np.array([y]), t)[0]), 0.0, 0.0

    # ------------------------------------------------------------------ evaluation
    def evaluate(self, state: State, t: float, load_factor: float = 1.0,
                 tangent: bool = True) -> Contribution:
        """Force, mass, damping and (with ``tangent``) stiffness and damping tangent of every
        body at ``state`` and time ``t`` (see the module docstring)."""
        n = self.n_node
        lf = float(load_factor)
        force = np.zeros(6 * n)
        mass = np.zeros((n, 6, 6))
        damping = np.zeros((n, 6, 6))
        stiffness = np.zeros((n, 6, 6)) if tangent else None
        damping_t = np.zeros((n, 6, 6)) if tangent else None
        any_damping = False
        last = []
        for b in self.bodies:
            k = b.node
            f = np.zeros(6)
            kk = np.zeros((6, 6))
            ct = np.zeros((6, 6))
            resp = self._body(b, state, t, lf, f, mass[k], damping[k], kk, ct, tangent)
            any_damping |= bool(np.any(damping[k] != 0.0))
            force[6 * k:6 * k + 6] = f
            if stiffness is not None and damping_t is not None:
                stiffness[k] = kk
                damping_t[k] = ct
            last.append(resp)
        self.last = last
        return Contribution(
            force=force,
            stiffness=ElementMatrices(node=stiffness) if stiffness is not None else None,
            mass=ElementMatrices(node=mass),
            damping=ElementMatrices(node=damping) if any_damping else None,
            damping_tangent=ElementMatrices(node=damping_t) if damping_t is not None else None,
        )

    def _body(self, b: Body, state: State, t: float, lf: float, f: FloatArray,
              m6: FloatArray, c6: FloatArray, k6: FloatArray, ct6: FloatArray,
              tangent: bool) -> BodyResponse:
        """One body's terms, added into f, m6, c6, k6 and ct6 (all global, about the node)."""
        g, rho = self.gravity, self.water_density
        k = b.node
        rot = state.rotation[k]
        x = state.position[k]
        v = state.velocity[k, :3]
        w = state.velocity[k, 3:]
        t6 = np.zeros((6, 6))
        t6[:3, :3] = rot
        t6[3:, 3:] = rot
        # ---- rigid-body mass about the node, and added mass
        m = b.mass
        r_g = rot @ b.centre_of_gravity
        s_g = _skew(r_g)
        j_g = rot @ b.inertia @ rot.T
        m6[:3, :3] += m * np.eye(3)
        m6[:3, 3:] += -m * s_g
        m6[3:, :3] += m * s_g
        m6[3:, 3:] += j_g + m * (float(r_g @ r_g) * np.eye(3) - np.outer(r_g, r_g))
        a6 = t6 @ b.added_mass_matrix @ t6.T
        m6 += a6
        # velocity terms of the rigid body (centripetal and gyroscopic)
        if np.any(w != 0.0):
            cen = m * cross3(w, cross3(w, r_g))
            f[:3] -= cen
            f[3:] -= cross3(r_g, cen) + cross3(w, j_g @ w)
            if tangent:  # their velocity tangent
                s_w = _skew(w)
                d_cen = -m * (_skew(cross3(w, r_g)) + s_w @ s_g)
                ct6[:3, 3:] += d_cen
                ct6[3:, 3:] += s_g @ d_cen + s_w @ j_g - _skew(j_g @ w)
        # ---- weight at the centre of gravity
        weight = np.array([0.0, 0.0, -lf * m * g])
        f[:3] += weight
        f[3:] += cross3(r_g, weight)
        if tangent:
            k6[3:, 3:] += -_skew(weight) @ s_g
        # ---- hydrostatics
        hs = b.hydrostatics
        volume = 0.0
        immersion = math.nan
        eta = math.nan
        r_b = np.zeros(3)
        area = b.drag_area
        size = 1.0
        if isinstance(hs, CylinderHydrostatics):
            size = max(hs.diameter, hs.height)
            r_k = rot @ hs.keel
            e = rot[:, 2]
            ez = max(float(e[2]), _MIN_AXIS_Z)
            p_k = x + r_k
            p_w = p_k + (-p_k[2] / ez) * e  # the axis at the still-water level
            eta, gx, gy = self._surface(float(p_w[0]), float(p_w[1]), t)
            d_raw = (eta - p_k[2]) / ez
            d = min(max(d_raw, 0.0), hs.height)
            immersion = d
            volume = hs.area * d
            r_b = r_k + 0.5 * d * e
            f_b = np.array([0.0, 0.0, lf * rho * g * volume])
            f[:3] += f_b
            f[3:] += cross3(r_b, f_b)
            normal = np.array([-gx, -gy, 1.0]) / math.sqrt(1.0 + gx * gx + gy * gy)
            piercing = 0.0 < d_raw < hs.height
            if piercing:
                f[3:] += -lf * rho * g * hs.water_plane_inertia * cross3(normal, e)
            if tangent:
                k6[3:, 3:] += -_skew(f_b) @ _skew(r_b)
                if piercing:
                    c = lf * rho * g * hs.area / ez
                    wv = cross3(r_k + d * e, _EZ)
                    # d d = (-dZ + slope . (dX, dY) - w . dtheta) / e_z (the wave slope
                    # moves eta with the axis; the rest of the sea's gradient is left out)
                    dz = np.array([-gx, -gy, 1.0])
                    k6[:3, :3] += c * np.outer(_EZ, dz)
                    k6[:3, 3:] += c * np.outer(_EZ, wv)
                    k6[3:, :3] += c * np.outer(wv, dz)
                    k6[3:, 3:] += c * np.outer(wv, wv)
                    k6[3:, 3:] += lf * rho * g * hs.water_plane_inertia * (
                        float(normal @ e) * np.eye(3) - np.outer(e, normal))
            if area is None:
                area = np.array([hs.diameter * d, hs.diameter * d, hs.area if d > 0 else 0.0])
        elif isinstance(hs, LinearHydrostatics):
            assert self.rest_positions is not None
            eta, gx, gy = self._surface(float(x[0]), float(x[1]), t)
            theta = log_so3(rot[None])[0]
            q = np.concatenate([x - self.rest_positions[k], theta])
            q_w = np.array([0.0, 0.0, eta, gy, -gx, 0.0])
            f_b = np.array([0.0, 0.0, lf * hs.buoyancy])
            f[:3] += f_b
            f[3:] += cross3(hs.centre_of_buoyancy, f_b)
            f -= lf * (hs.stiffness @ (q - q_w))
            if tangent:
                kc = lf * hs.stiffness.copy()
                kc[:, 3:] = kc[:, 3:] @ inverse_tangent_operator(theta[None])[0]
                k6 += kc
            volume = hs.buoyancy / (rho * g)
            r_b = rot @ hs.centre_of_buoyancy
        # ---- wave inertia and drag at the centre of buoyancy
        if volume > 0.0:
            p_b = x + r_b
            kin = self.sea.kinematics(p_b[None], t)
            u = np.asarray(kin.velocity, dtype=float)[0]
            acc = np.asarray(kin.acceleration, dtype=float)[0]
            u = u + np.asarray(self.sea.current_velocity(np.array([p_b[2]])), dtype=float)[0]
            if np.any(acc != 0.0):
                f_i = lf * rho * volume * acc
                f[:3] += f_i
                if isinstance(hs, LinearHydrostatics):
                    # -C (q - q_w) already holds the moment of the horizontal pressure
                    # gradient (the rho g V z_B slope of C44, C55): only the vertical part's
                    # moment here, else the long-wave pitch and roll moment counts twice
                    f[3:] += cross3(r_b, np.array([0.0, 0.0, f_i[2]]))
                else:
                    f[3:] += cross3(r_b, f_i)
                f += lf * (a6[:, :3] @ acc)
            cd = b.drag_coefficient
            if area is not None and np.any(cd > 0.0):
                kd = 0.5 * rho * cd * area
                v_b = v + cross3(w, r_b)
                u_r = rot.T @ (u - v_b)
                if isinstance(hs, CylinderHydrostatics):
                    # a vertical circular cylinder: cross-flow drag on the in-plane relative
                    # velocity, |u_xy| u_xy (the same whatever its direction), axial apart
                    speed = math.hypot(float(u_r[0]), float(u_r[1]))
                    mag = np.array([speed, speed, abs(float(u_r[2]))])
                    f_local = kd * mag * u_r
                    dloc = np.diag(kd * mag)
                    if speed > 0.0:  # d(|u| u_i)/d u_j = |u| δ_ij + u_i u_j / |u|
                        uv = u_r[:2]
                        dloc[:2, :2] += (kd[:2, None] * np.outer(uv, uv)) / speed
                    dloc[2, 2] = 2.0 * kd[2] * abs(float(u_r[2]))
                else:
                    f_local = kd * np.abs(u_r) * u_r
                    dloc = np.diag(2.0 * kd * np.abs(u_r))
                f_d = lf * (rot @ f_local)
                f[:3] += f_d
                f[3:] += cross3(r_b, f_d)
                if tangent:
                    gmat = np.hstack([np.eye(3), -_skew(r_b)])  # v_B = G (v, w)
                    dmat = rot @ (lf * dloc) @ rot.T
                    ct6 += gmat.T @ dmat @ gmat
        # ---- damping per DOF in body axes
        if np.any(b.linear_damping > 0.0):
            c6 += t6 @ np.diag(b.linear_damping) @ t6.T
        if np.any(b.quadratic_damping > 0.0):
            vb = t6.T @ state.velocity[k]
            f -= t6 @ (b.quadratic_damping * np.abs(vb) * vb)
            if tangent:
                ct6 += t6 @ np.diag(2.0 * b.quadratic_damping * np.abs(vb)) @ t6.T
        if tangent:
            k6[3:, 3:] += ROTATION_REGULARISATION * m * g * size * np.eye(3)
        return BodyResponse(immersion, volume, eta, f.copy())
