"""3D co-rotated two-node beam element (6 DOF per node), vectorised over all elements.

Formulation: Battini & Pacoste (2002), "Co-rotational beam elements with warping effects in
instability problems", CMAME 191, following Crisfield (1997, vol. 2, ch. 17):

* rigid (co-rotated) frame ``R_r = [r1 r2 r3]``: ``r1`` the secant from node 1 to node 2,
  ``r3 = r1 x q / |r1 x q|``, ``r2 = r3 x r1``, with ``q`` the mean of the two nodal triads'
  second axes ``q_i = R_i R_0 e2``, so i2, i3 follow the mean nodal twist about the secant;
* local deformations ``u = l - l0`` and ``th_i = log(R_r^T R_i R_0)`` (i = 1, 2);
* a linear local beam (Euler-Bernoulli, or Timoshenko with the shear factor Phi) in the 7
  local variables; the global internal force ``f = B^T f_l`` and the consistent tangent
  ``K = B^T K_l B + K_h + D N - E Q G^T E^T + E G a r^T`` (Battini & Pacoste eqs. 16-31).
  ``D N`` is the geometric stiffness of the (effective) axial force ``N``.

The global DOF of an element are the nodal translations and the *spatial* incremental
rotations (spins) of both nodes, ``[du1, dw1, du2, dw2]``; nodal rotation matrices are
updated by ``R <- exp(skew(dw)) R``. The frame exposed to other layers is ``T = R_r^T``
(rows i1, i2, i3), the convention of ``docs/architecture.md``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from floatline.fem.engine import NUMBA_AVAILABLE as ENGINE_NUMBA
from floatline.fem.engine import kernel
from floatline.fem.properties import BeamSection
from floatline.fem.rotations import inverse_tangent_operator, log_so3, moment_correction, skew
from floatline.fem.shape_functions import ElementArray, FramedMatrices, hermite, hermite_dx, n_u

FloatArray = NDArray[np.float64]

#: numba is optional (not a declared dependency); with it the element loop is compiled.
NUMBA_AVAILABLE = ENGINE_NUMBA


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross product of (n, 3) arrays (cheaper than numpy.cross for small n)."""
    return np.stack(
        [
            a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0],
        ],
        axis=1,
    )


@dataclass(frozen=True)
class BeamKinematics:
    """The co-rotated description of every beam element in the current state.

    Attributes
    ----------
    frame : (n_el, 3, 3)
        ``T`` with rows i1 (secant, end 1 -> end 2), i2, i3 in global components.
    length : (n_el,)
        Deformed secant length l [m].
    length0 : (n_el,)
        Initial length l0 [m].
    extension : (n_el,)
        Local axial displacement ``l - l0`` [m].
    local_rotation : (n_el, 2, 3)
        Local deformational rotation vectors of the two ends about (i1, i2, i3) [rad].
        In the local DOF order of :mod:`floatline.fem.shape_functions` the deformational
        displacements are ``u2 - u1 = extension``, ``v = w = 0`` at both ends, and
        ``(thx, thy, thz)`` of each end from here.
    end_forces : (n_el, 7) or None
        The local end forces of these deformations (:meth:`BeamElements.local_forces`)
        where the compiled kernel computed them with the kinematics.
    """

    frame: FloatArray
    length: FloatArray
    length0: FloatArray
    extension: FloatArray
    local_rotation: FloatArray
    end_forces: FloatArray | None = None

    def local_dofs(self) -> FloatArray:
        """The 12 local deformational DOF (n_el, 12), node 1 at rest at the local origin."""
        n = self.length.shape[0]
        d = np.zeros((n, 12))
        d[:, 6] = self.extension
        d[:, 3:6] = self.local_rotation[:, 0]
        d[:, 9:12] = self.local_rotation[:, 1]
        return d


@dataclass
class _Work:
    """Intermediate arrays of one evaluation, kept for the tangent."""

    rr: FloatArray  # (n, 3, 3) columns r1 r2 r3
    l: FloatArray
    gt: FloatArray  # (n, 3, 12) local G^T
    p: FloatArray  # (n, 6, 12) local P
    eta: FloatArray
    qloc: FloatArray  # (n, 3, 3): q, q1, q2 in local axes
    ti: FloatArray  # (n, 2, 3, 3) T_s^{-1}(th_i)
    th: FloatArray  # (n, 2, 3)


class BeamElements:
    """A set of co-rotated beam elements sharing nothing but their arrays.

    Parameters
    ----------
    connectivity : (n_el, 2) int
        Node numbers of end 1 and end 2.
    nodes : (n_node, 3)
        Initial node positions [m].
    section : BeamSection
        Properties, broadcast to n_el.
    initial_frames : (n_el, 3, 3)
        Initial element frames ``T0`` (rows i1, i2, i3); i1 must be along the element.
    """

    def __init__(
        self,
        connectivity: NDArray[np.int64],
        nodes: FloatArray,
        section: BeamSection,
        initial_frames: FloatArray,
    ) -> None:
        conn = np.asarray(connectivity, dtype=np.int64)
        if conn.ndim != 2 or conn.shape[1] != 2:
            raise ValueError(f"connectivity has shape {conn.shape}: expected (n_el, 2)")
        self.connectivity = conn
        self.n = conn.shape[0]
        x = np.asarray(nodes, dtype=float)
        d0 = x[conn[:, 1]] - x[conn[:, 0]]
        self.length0 = np.linalg.norm(d0, axis=1)
        if np.any(self.length0 <= 0.0):
            bad = int(np.argmin(self.length0))
            raise ValueError(f"beam element {bad} has zero length: its two nodes coincide")
        t0 = np.asarray(initial_frames, dtype=float)
        if t0.shape != (self.n, 3, 3):
            raise ValueError(f"initial_frames has shape {t0.shape}: expected ({self.n}, 3, 3)")
        self.r0 = t0.transpose(0, 2, 1).copy()  # columns e1 e2 e3
        self.section = section.broadcast(self.n)
        s = self.section
        l0 = self.length0
        self.phi_y = 12.0 * s.eiy / (s.shear_z * l0**2)  # bending about y, shear along z
        self.phi_z = 12.0 * s.eiz / (s.shear_y * l0**2)
        self.k_local = self._local_stiffness()
        dofs = np.concatenate([6 * conn[:, :1] + np.arange(6), 6 * conn[:, 1:] + np.arange(6)], 1)
        self.dofs = dofs
        #: 'numba' when numba is installed (compiled kernel), else 'numpy'
        self.engine = "numba" if NUMBA_AVAILABLE else "numpy"

    # ------------------------------------------------------------------ local model
    def _local_stiffness(self) -> FloatArray:
        """Local 7x7 stiffness on (u, th1x, th1y, th1z, th2x, th2y, th2z)."""
        s, l0 = self.section, self.length0
        k = np.zeros((self.n, 7, 7))
        k[:, 0, 0] = s.ea / l0
        kt = s.gj / l0
        k[:, 1, 1] = k[:, 4, 4] = kt
        k[:, 1, 4] = k[:, 4, 1] = -kt
        for ei, phi, a, b in ((s.eiy, self.phi_y, 2, 5), (s.eiz, self.phi_z, 3, 6)):
            c = ei / (l0 * (1.0 + phi))
            k[:, a, a] = k[:, b, b] = c * (4.0 + phi)
            k[:, a, b] = k[:, b, a] = c * (2.0 - phi)
        return k

    # ------------------------------------------------------------------ kinematics
    def kinematics(self, position: FloatArray, rotation: FloatArray) -> BeamKinematics:
        """Co-rotated frames and local deformations from nodal positions and rotations
        (by the compiled kernel when :attr:`engine` is 'numba', without its tangent)."""
        if self.engine == "numba":
            return self._internal_force_numba(position, rotation, tangent=False)[0]
        return self._kinematics(position, rotation)[0]

    def _kinematics(
        self, position: FloatArray, rotation: FloatArray
    ) -> tuple[BeamKinematics, _Work]:
        c = self.connectivity
        d = position[c[:, 1]] - position[c[:, 0]]
        l = np.linalg.norm(d, axis=1)
        r1 = d / l[:, None]
        q1m = rotation[c[:, 0]] @ self.r0
        q2m = rotation[c[:, 1]] @ self.r0
        q1 = q1m[:, :, 1]
        q2 = q2m[:, :, 1]
        q = 0.5 * (q1 + q2)
        r3 = _cross(r1, q)
        r3 /= np.linalg.norm(r3, axis=1)[:, None]
        r2 = _cross(r3, r1)
        rr = np.stack([r1, r2, r3], axis=2)
        rrt = rr.transpose(0, 2, 1)
        th = np.stack([log_so3(rrt @ q1m), log_so3(rrt @ q2m)], axis=1)
        ql = np.einsum("nij,nj->ni", rrt, q)
        q1l = np.einsum("nij,nj->ni", rrt, q1)
        q2l = np.einsum("nij,nj->ni", rrt, q2)
        eta = ql[:, 0] / ql[:, 1]
        e11, e12 = q1l[:, 0] / ql[:, 1], q1l[:, 1] / ql[:, 1]
        e21, e22 = q2l[:, 0] / ql[:, 1], q2l[:, 1] / ql[:, 1]
        n = self.n
        gt = np.zeros((n, 3, 12))
        gt[:, 0, 2] = eta / l
        gt[:, 0, 3] = e12 / 2.0
        gt[:, 0, 4] = -e11 / 2.0
        gt[:, 0, 8] = -eta / l
        gt[:, 0, 9] = e22 / 2.0
        gt[:, 0, 10] = -e21 / 2.0
        gt[:, 1, 2] = 1.0 / l
        gt[:, 1, 8] = -1.0 / l
        gt[:, 2, 1] = -1.0 / l
        gt[:, 2, 7] = 1.0 / l
        p = np.zeros((n, 6, 12))
        p[:, 0:3, 3:6] = np.eye(3)
        p[:, 3:6, 9:12] = np.eye(3)
        p[:, 0:3] -= gt
        p[:, 3:6] -= gt
        ti = inverse_tangent_operator(th)
        kin = BeamKinematics(
            frame=rrt.copy(),
            length=l,
            length0=self.length0,
            extension=l - self.length0,
            local_rotation=th,
        )
        qloc = np.stack([ql, q1l, q2l], axis=1)
        return kin, _Work(rr=rr, l=l, gt=gt, p=p, eta=eta, qloc=qloc, ti=ti, th=th)

    # ------------------------------------------------------------------ forces, tangent
    def local_forces(self, kin: BeamKinematics) -> FloatArray:
        """Local end forces (n_el, 7): axial force N [N] and end moments m1, m2 [N m]
        (those the compiled kernel computed with ``kin``, where it has them)."""
        if kin.end_forces is not None and kin.length0 is self.length0:
            return kin.end_forces
        pl = np.concatenate([kin.extension[:, None], kin.local_rotation.reshape(-1, 6)], 1)
        return np.einsum("nij,nj->ni", self.k_local, pl)

    def internal_force(
        self,
        position: FloatArray,
        rotation: FloatArray,
        tangent: bool = True,
        engine: str | None = None,
        framed: bool = False,
    ) -> tuple[BeamKinematics, FloatArray, ElementArray | None]:
        """Internal force vectors (n_el, 12) and tangent stiffness (n_el, 12, 12), global.

        The force is the force the element exerts on its nodes, reversed (the resisting
        force): equilibrium is ``f_int = f_ext``.

        ``engine`` is ``'numpy'`` (the reference), ``'numba'`` (the compiled kernel of
        :mod:`floatline.fem._beam_kernel`, same results) or None for :attr:`engine`.
        ``framed``: the compiled kernel's tangent is handed out in element axes with the
        element frames (:class:`~floatline.fem.shape_functions.FramedMatrices`, read as an
        array it is the global tangent), for an assembly that turns it with the other
        matrices in those axes; the numpy path's stays global.
        """
        eng = self.engine if engine is None else engine
        if eng == "numba":
            return self._internal_force_numba(position, rotation, tangent, framed)
        if eng != "numpy":
            raise ValueError(f"engine = {eng!r}: expected 'numpy' or 'numba'")
        return self._internal_force_numpy(position, rotation, tangent)

    def _internal_force_numba(
        self, position: FloatArray, rotation: FloatArray, tangent: bool, framed: bool = False
    ) -> tuple[BeamKinematics, FloatArray, ElementArray | None]:
        beam_kernel = kernel("floatline.fem._beam_kernel", "beam_kernel")

        c = self.connectivity
        n = self.n
        frame = np.empty((n, 3, 3))
        length = np.empty(n)
        theta = np.empty((n, 2, 3))
        fl = np.empty((n, 7))
        fg = np.empty((n, 12))
        k = np.empty((n, 12, 12)) if tangent else np.empty((1, 12, 12))
        beam_kernel(
            np.ascontiguousarray(position),
            np.ascontiguousarray(rotation),
            c,
            self.r0,
            self.length0,
            self.k_local,
            tangent,
            framed,
            frame,
            length,
            theta,
            fl,
            fg,
            k,
        )
        kin = BeamKinematics(
            frame=frame,
            length=length,
            length0=self.length0,
            extension=length - self.length0,
            local_rotation=theta,
            end_forces=fl,
        )
        if not tangent:
            return kin, fg, None
        return kin, fg, (FramedMatrices(k, frame) if framed else k)

    def _internal_force_numpy(
        self, position: FloatArray, rotation: FloatArray, tangent: bool
    ) -> tuple[BeamKinematics, FloatArray, FloatArray | None]:
        kin, w = self._kinematics(position, rotation)
        fl = self.local_forces(kin)
        n = self.n
        m = fl[:, 1:].reshape(n, 2, 3)
        mbar = np.einsum("nkji,nkj->nki", w.ti, m)  # T_s^{-T} m
        rr = w.rr
        r1 = rr[:, :, 0]
        # B_a (7 x 12): first row r^T (global), then P E^T
        ba = np.zeros((n, 7, 12))
        ba[:, 0, 0:3] = -r1
        ba[:, 0, 6:9] = r1
        pb = w.p.reshape(n, 6, 4, 3)
        ba[:, 1:] = np.einsum("nakj,nij->naki", pb, rr).reshape(n, 6, 12)
        fa = np.concatenate([fl[:, :1], mbar.reshape(n, 6)], 1)
        fg = np.einsum("nai,na->ni", ba, fa)
        if not tangent:
            return kin, fg, None
        # K_a = B_l^T K_l B_l + K_h
        bl = np.zeros((n, 7, 7))
        bl[:, 0, 0] = 1.0
        bl[:, 1:4, 1:4] = w.ti[:, 0]
        bl[:, 4:7, 4:7] = w.ti[:, 1]
        ka = bl.transpose(0, 2, 1) @ self.k_local @ bl
        kh = moment_correction(w.th, m) @ w.ti  # (n, 2, 3, 3)
        ka[:, 1:4, 1:4] += kh[:, 0]
        ka[:, 4:7, 4:7] += kh[:, 1]
        k = ba.transpose(0, 2, 1) @ ka @ ba
        # D N: geometric stiffness of the axial force
        dm = (np.eye(3) - np.einsum("ni,nj->nij", r1, r1)) * (fl[:, 0] / w.l)[:, None, None]
        k[:, 0:3, 0:3] += dm
        k[:, 6:9, 6:9] += dm
        k[:, 0:3, 6:9] -= dm
        k[:, 6:9, 0:3] -= dm
        # - E Q G^T E^T, with n = P^T mbar (local) and Q = [skew(n_k)]
        nvec = np.einsum("nai,na->ni", w.p, mbar.reshape(n, 6)).reshape(n, 4, 3)
        qg = skew(nvec) @ w.gt[:, None, :, :]  # (n, 4, 3, 12): Q G^T per block
        # E^T on the right: columns (m, b) -> sum_b' ... * Rr[i, b']
        qg = np.einsum("nkamj,nij->nkami", qg.reshape(n, 4, 3, 4, 3), rr)
        qg = np.einsum("nia,nkamj->nkimj", rr, qg).reshape(n, 12, 12)
        k -= qg
        # + E G a r^T
        ms = mbar[:, 0] + mbar[:, 1]
        a = np.zeros((n, 3))
        a[:, 1] = (w.eta * ms[:, 0] + ms[:, 1]) / w.l
        a[:, 2] = ms[:, 2] / w.l
        ga = np.einsum("nai,na->ni", w.gt, a).reshape(n, 4, 3)
        ega = np.einsum("nij,nkj->nki", rr, ga).reshape(n, 12)
        rvec = ba[:, 0]
        k += np.einsum("ni,nj->nij", ega, rvec)
        k -= self._eta_variation(w, ms[:, 0])
        return kin, fg, k

    @staticmethod
    def _eta_variation(w: _Work, ms0: FloatArray) -> FloatArray:
        """Tangent part from the variation of eta, eta11 ... in G (``E dG m_s``).

        ``d(q_i)_loc = -skew(q_i,loc) P_i E^T dp`` (P_i the rows of P of node i), and the
        eta's are ratios of these components to ``q_y``. Battini & Pacoste neglect this
        term; it makes the tangent exact for large local rotations.
        """
        n = ms0.shape[0]
        ql, q1l, q2l = w.qloc[:, 0], w.qloc[:, 1], w.qloc[:, 2]
        pe = np.einsum("nakj,nij->naki", w.p.reshape(n, 6, 4, 3), w.rr).reshape(n, 6, 12)
        j1 = -skew(q1l) @ pe[:, 0:3]
        j2 = -skew(q2l) @ pe[:, 3:6]
        jq = 0.5 * (j1 + j2)
        qy = ql[:, 1][:, None]
        qy2 = qy * qy

        def ratio(jnum: FloatArray, num: FloatArray) -> FloatArray:
            return (jnum * qy - num[:, None] * jq[:, 1]) / qy2

        d_eta = ratio(jq[:, 0], ql[:, 0])
        d11 = ratio(j1[:, 0], q1l[:, 0])
        d12 = ratio(j1[:, 1], q1l[:, 1])
        d21 = ratio(j2[:, 0], q2l[:, 0])
        d22 = ratio(j2[:, 1], q2l[:, 1])
        c = np.zeros((n, 12, 12))
        c[:, 2] = d_eta / w.l[:, None]
        c[:, 3] = d12 / 2.0
        c[:, 4] = -d11 / 2.0
        c[:, 8] = -d_eta / w.l[:, None]
        c[:, 9] = d22 / 2.0
        c[:, 10] = -d21 / 2.0
        c *= ms0[:, None, None]
        return np.einsum("nia,nkaj->nkij", w.rr, c.reshape(n, 4, 3, 12)).reshape(n, 12, 12)

    # ------------------------------------------------------------------ mass
    def local_mass(self, lumped: bool = False) -> FloatArray:
        """Element mass matrices (n_el, 12, 12) in local axes and local DOF order.

        Consistent: ``M = int N^T m N dx + rho I_x int N_thx^T N_thx dx
        + rho I_z int N_v'^T N_v' dx + rho I_y int N_w'^T N_w' dx`` with the element's own
        displacement functions, by 4-point Gauss quadrature (exact for these
        polynomials). Lumped: half of the mass at each node, with HRZ-scaled rotary inertia
        ``m l^3/78 + rho I l/2`` for bending and ``rho I_x l/2`` for torsion.
        """
        s, l0, n = self.section, self.length0, self.n
        out = np.zeros((n, 12, 12))
        if lumped:
            half = s.mass_per_length * l0 / 2.0
            for base in (0, 6):
                for k in range(3):
                    out[:, base + k, base + k] = half
                out[:, base + 3, base + 3] = s.inertia_x * l0 / 2.0
                out[:, base + 4, base + 4] = (
                    s.mass_per_length * l0**3 / 78.0 + s.inertia_y * l0 / 2.0
                )
                out[:, base + 5, base + 5] = (
                    s.mass_per_length * l0**3 / 78.0 + s.inertia_z * l0 / 2.0
                )
            return out
        gx, gw = np.polynomial.legendre.leggauss(4)
        xi = 0.5 * (gx + 1.0)
        wq = 0.5 * gw
        nu = n_u(xi)  # (4, 2)
        uu = np.einsum("q,qa,qb->ab", wq, nu, nu)
        vd = np.array([1, 5, 7, 11])
        wd = np.array([2, 4, 8, 10])
        sign = np.array([1.0, -1.0, 1.0, -1.0])
        for g, q in zip(xi, wq, strict=True):
            h = hermite(g, l0)  # (n, 4)
            hd = hermite_dx(g, l0)
            hh = np.einsum("na,nb->nab", h, h) * (q * s.mass_per_length * l0)[:, None, None]
            out[:, vd[:, None], vd[None, :]] += hh
            out[:, wd[:, None], wd[None, :]] += hh * np.outer(sign, sign)
            dd = np.einsum("na,nb->nab", hd, hd) * (q * l0)[:, None, None]
            out[:, vd[:, None], vd[None, :]] += dd * s.inertia_z[:, None, None]
            out[:, wd[:, None], wd[None, :]] += (
                dd * np.outer(sign, sign) * s.inertia_y[:, None, None]
            )
        ax = np.array([0, 6])
        tx = np.array([3, 9])
        out[:, ax[:, None], ax[None, :]] += uu * (s.mass_per_length * l0)[:, None, None]
        out[:, tx[:, None], tx[None, :]] += uu * (s.inertia_x * l0)[:, None, None]
        return out

    def strain_energy(self, kin: BeamKinematics) -> FloatArray:
        """Elastic strain energy per element ``1/2 p_l^T K_l p_l`` [J]."""
        pl = np.concatenate([kin.extension[:, None], kin.local_rotation.reshape(-1, 6)], 1)
        return 0.5 * np.einsum("ni,nij,nj->n", pl, self.k_local, pl)


@dataclass(frozen=True)
class BeamForces:
    """Section forces of beam elements in the element frame (sign: force on the + face).

    Attributes
    ----------
    tension : (n_el,)
        Effective axial force N, positive in tension [N].
    shear_y, shear_z : (n_el,)
        Shear forces along i2 and i3 (constant along the element) [N].
    torsion : (n_el,)
        Torsion moment about i1 [N m].
    moment_y, moment_z : (n_el, 2)
        Bending moments about i2 and i3 at end 1 and end 2 [N m]; ``M_z = EI_z v''``,
        ``M_y = -EI_y w''``.
    curvature_y, curvature_z : (n_el, 2)
        ``M_y / EI_y`` and ``M_z / EI_z`` at the two ends [1/m].
    """

    tension: FloatArray
    shear_y: FloatArray
    shear_z: FloatArray
    torsion: FloatArray
    moment_y: FloatArray
    moment_z: FloatArray
    curvature_y: FloatArray
    curvature_z: FloatArray


def section_forces(elements: BeamElements, kin: BeamKinematics) -> BeamForces:
    """Section forces from the local end forces of each element.

    The local end moments ``m1, m2`` (what the nodes apply to the element) give the
    section moments ``M(0) = -m1`` and ``M(l) = +m2``; the shear follows from moment
    equilibrium of the element, ``V_y = -(m1z + m2z)/l`` and ``V_z = (m1y + m2y)/l``.
    """
    fl = elements.local_forces(kin)
    m1 = fl[:, 1:4]
    m2 = fl[:, 4:7]
    l = kin.length
    my = np.stack([-m1[:, 1], m2[:, 1]], axis=1)
    mz = np.stack([-m1[:, 2], m2[:, 2]], axis=1)
    s = elements.section
    return BeamForces(
        tension=fl[:, 0].copy(),
        shear_y=-(m1[:, 2] + m2[:, 2]) / l,
        shear_z=(m1[:, 1] + m2[:, 1]) / l,
        torsion=m2[:, 0].copy(),
        moment_y=my,
        moment_z=mz,
        curvature_y=my / s.eiy[:, None],
        curvature_z=mz / s.eiz[:, None],
    )
