"""Two-node bar (cable) element for mooring lines: large displacement, axial stiffness EA.

Axial force from the engineering strain relative to the *unstretched* length ``l0``
(the constitutive law of the elastic catenary, Irvine 1981)::

    N = EA (l / l0 - 1),   f = N e [-1, +1],   e = (x2 - x1) / l

Tangent on the translational DOF of both ends, ``K = [[k, -k], [-k, k]]`` with
``k = dN/dl e e^T + N/l (I - e e^T)``. With ``no_compression`` a bar shorter than ``l0``
is slack: ``N = 0`` and the material term is replaced by ``slack_ratio * EA/l0``, a small
stiffness that keeps a fully slack line solvable. Both terms are then >= 0: the tangent
is positive semi-definite whatever the state.

``slack_band`` (a strain ``delta``, default 0) rounds the corner of the no-compression law
at ``l = l0`` so that the force is continuously differentiable (Newton's iterations then
converge when a bar hovers at the slack limit, where a kinked law makes them cycle
between slack and taut)::

    eps = l / l0 - 1
    N = 0                       eps <= 0          (slack)
    N = EA eps^2 / (4 delta)    0 < eps < 2 delta
    N = EA (eps - delta)        eps >= 2 delta

i.e. beyond the band the bar behaves as one of unstretched length ``l0 (1 + delta)``; a
bar shorter than ``l0`` still carries nothing.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.fem.engine import NUMBA_AVAILABLE, kernel

FloatArray = NDArray[np.float64]


class CollapsedElementError(ValueError):
    """An element's two nodes coincide during the iterations (a diverging Newton step)."""


@dataclass(frozen=True)
class BarKinematics:
    """Current direction, length and axial force of every bar.

    Attributes
    ----------
    direction : (n_bar, 3)
        Unit vector from end 1 to end 2.
    length : (n_bar,)
        Current length l [m].
    length0 : (n_bar,)
        Unstretched length l0 [m].
    tension : (n_bar,)
        Axial force N [N], zero for a slack no-compression bar.
    slack : (n_bar,)
        True where a no-compression bar is slack.
    """

    direction: FloatArray
    length: FloatArray
    length0: FloatArray
    tension: FloatArray
    slack: NDArray[np.bool_]


class BarElements:
    """A set of bar elements.

    Parameters
    ----------
    connectivity : (n_bar, 2) int
        End node numbers.
    ea : array
        Axial stiffness EA [N], broadcast to n_bar.
    mass_per_length : array
        Mass per unstretched length [kg/m].
    unstretched_length : array
        l0 [m] per bar.
    no_compression : bool or array of bool
        Slack behaviour: no axial force when shorter than l0.
    slack_ratio : float
        Residual axial stiffness of a slack bar as a fraction of EA/l0 [-].
    slack_band : float
        Strain ``delta`` over which a no-compression bar's force law is rounded [-].
    """

    def __init__(
        self,
        connectivity: ArrayLike,
        ea: ArrayLike,
        mass_per_length: ArrayLike,
        unstretched_length: ArrayLike,
        no_compression: ArrayLike = False,
        slack_ratio: float = 1e-6,
        slack_band: float = 0.0,
    ) -> None:
        conn = np.asarray(connectivity, dtype=np.int64)
        if conn.ndim != 2 or conn.shape[1] != 2:
            raise ValueError(f"bar connectivity has shape {conn.shape}: expected (n_bar, 2)")
        n = conn.shape[0]
        self.n = n
        self.connectivity = conn

        def field(name: str, value: ArrayLike, positive: bool) -> FloatArray:
            arr = np.broadcast_to(np.asarray(value, dtype=float).reshape(-1), (n,)).copy()
            bad = arr <= 0.0 if positive else arr < 0.0
            if np.any(bad) or not np.all(np.isfinite(arr)):
                raise ValueError(f"bar {name} = {value!r}: expected finite values > 0")
            return arr

        self.ea = field("ea", ea, True)
        self.mass_per_length = field("mass_per_length", mass_per_length, False)
        self.length0 = field("unstretched_length", unstretched_length, True)
        self.no_compression = np.broadcast_to(np.asarray(no_compression, dtype=bool), (n,)).copy()
        if not 0.0 <= slack_ratio < 1.0:
            raise ValueError(f"slack_ratio = {slack_ratio!r}: expected in [0, 1)")
        self.slack_ratio = slack_ratio
        if not (np.isfinite(slack_band) and 0.0 <= slack_band < 0.01):
            raise ValueError(f"slack_band = {slack_band!r}: expected a strain in [0, 0.01)")
        self.slack_band = float(slack_band)
        self.dofs = np.concatenate(
            [6 * conn[:, :1] + np.arange(3), 6 * conn[:, 1:] + np.arange(3)], 1
        )
        #: 'numba' when numba is installed, else 'numpy'
        self.engine = "numba" if NUMBA_AVAILABLE else "numpy"

    def kinematics(self, position: FloatArray) -> BarKinematics:
        """Direction, length, axial force from nodal positions (n_node, 3)."""
        d = position[self.connectivity[:, 1]] - position[self.connectivity[:, 0]]
        l = np.linalg.norm(d, axis=1)
        if np.any(l <= 0.0):
            raise CollapsedElementError("a bar element has collapsed to zero length")
        e = d / l[:, None]
        tension, _ = self._law(l)
        slack = self.no_compression & (l < self.length0)
        return BarKinematics(e, l, self.length0, tension, slack)

    def _law(self, length: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Axial force N and dN/d(strain) of bars of current ``length`` (module docstring)."""
        eps = length / self.length0 - 1.0
        n = self.ea * eps
        dn = self.ea.copy()
        nc = self.no_compression
        band = self.slack_band
        if band > 0.0:
            inner = nc & (eps > 0.0) & (eps < 2.0 * band)
            outer = nc & (eps >= 2.0 * band)
            n = np.where(inner, self.ea * eps**2 / (4.0 * band), n)
            dn = np.where(inner, np.maximum(self.ea * eps / (2.0 * band),
                                            self.slack_ratio * self.ea), dn)
            n = np.where(outer, self.ea * (eps - band), n)
        slack = nc & (eps < 0.0)
        return np.where(slack, 0.0, n), np.where(slack, self.slack_ratio * self.ea, dn)

    def internal_force(
        self, position: FloatArray, tangent: bool = True, engine: str | None = None
    ) -> tuple[BarKinematics, FloatArray, FloatArray | None]:
        """Resisting force (n_bar, 6) and tangent (n_bar, 6, 6) on (u1, u2).

        ``engine``: 'numpy' (reference), 'numba' (compiled loop) or None for the default.
        """
        eng = self.engine if engine is None else engine
        if eng == "numba":
            bar_kernel = kernel("floatline.fem._fem_kernels", "bar_kernel")

            n = self.n
            direction = np.empty((n, 3))
            length = np.empty(n)
            tension = np.empty(n)
            slack = np.empty(n, dtype=np.bool_)
            f = np.empty((n, 6))
            k = np.empty((n, 6, 6)) if tangent else np.empty((1, 6, 6))
            bar_kernel(
                np.ascontiguousarray(position, dtype=float),
                self.connectivity,
                self.ea,
                self.length0,
                self.no_compression,
                self.slack_ratio,
                self.slack_band,
                tangent,
                direction,
                length,
                tension,
                slack,
                f,
                k,
            )
            if length.size and length.min() <= 0.0:
                raise CollapsedElementError("a bar element has collapsed to zero length")
            kin_n = BarKinematics(direction, length, self.length0, tension, slack)
            return kin_n, f, (k if tangent else None)
        if eng != "numpy":
            raise ValueError(f"engine = {eng!r}: expected 'numpy' or 'numba'")
        kin = self.kinematics(position)
        fe = kin.tension[:, None] * kin.direction
        f = np.concatenate([-fe, fe], axis=1)
        if not tangent:
            return kin, f, None
        e = kin.direction
        ee = np.einsum("ni,nj->nij", e, e)
        kmat = self._law(kin.length)[1] / self.length0
        k3 = kmat[:, None, None] * ee + (kin.tension / kin.length)[:, None, None] * (np.eye(3) - ee)
        k = np.zeros((self.n, 6, 6))
        k[:, :3, :3] = k3
        k[:, 3:, 3:] = k3
        k[:, :3, 3:] = -k3
        k[:, 3:, :3] = -k3
        return kin, f, k

    def mass(self, lumped: bool = True) -> FloatArray:
        """Mass matrices (n_bar, 6, 6): lumped ``m l0/2 I`` per end, or consistent."""
        mt = self.mass_per_length * self.length0
        out = np.zeros((self.n, 6, 6))
        eye = np.eye(3)
        if lumped:
            out[:, :3, :3] = out[:, 3:, 3:] = (mt / 2.0)[:, None, None] * eye
        else:
            out[:, :3, :3] = out[:, 3:, 3:] = (mt / 3.0)[:, None, None] * eye
            out[:, :3, 3:] = out[:, 3:, :3] = (mt / 6.0)[:, None, None] * eye
        return out

    def strain_energy(self, kin: BarKinematics) -> FloatArray:
        """Elastic energy ``l0 int N d(eps)`` per bar (zero when slack) [J]:
        ``EA/(2 l0) (l - l0)^2`` without a slack band."""
        eps = kin.length / self.length0 - 1.0
        band = self.slack_band
        lin = 0.5 * self.ea * eps**2
        if band > 0.0:
            inner = self.ea * eps**3 / (12.0 * band)
            outer = self.ea * (0.5 * (eps - band) ** 2 + band**2 / 6.0)
            rounded = np.where(eps < 2.0 * band, inner, outer)
            lin = np.where(self.no_compression, rounded, lin)
        return np.where(kin.slack, 0.0, lin * self.length0)
