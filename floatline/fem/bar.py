"""Two-node bar (cable) element for mooring lines: large displacement, axial stiffness EA.

Axial force from the engineering strain relative to the *unstretched* length ``l0``
(the constitutive law of the elastic catenary, Irvine 1981)::

    N = EA (l / l0 - 1),   f = N e [-1, +1],   e = (x2 - x1) / l

Tangent on the translational DOF of both ends, ``K = [[k, -k], [-k, k]]`` with
``k = EA/l0 e e^T + N/l (I - e e^T)``. With ``no_compression`` a bar shorter than ``l0``
is slack: ``N = 0`` and the material term is replaced by ``slack_ratio * EA/l0``, a small
stiffness that keeps a fully slack line solvable.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.fem.engine import NUMBA_AVAILABLE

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
    """

    def __init__(
        self,
        connectivity: ArrayLike,
        ea: ArrayLike,
        mass_per_length: ArrayLike,
        unstretched_length: ArrayLike,
        no_compression: ArrayLike = False,
        slack_ratio: float = 1e-6,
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
        tension = self.ea * (l / self.length0 - 1.0)
        slack = self.no_compression & (tension < 0.0)
        tension = np.where(slack, 0.0, tension)
        return BarKinematics(e, l, self.length0, tension, slack)

    def internal_force(
        self, position: FloatArray, tangent: bool = True, engine: str | None = None
    ) -> tuple[BarKinematics, FloatArray, FloatArray | None]:
        """Resisting force (n_bar, 6) and tangent (n_bar, 6, 6) on (u1, u2).

        ``engine``: 'numpy' (reference), 'numba' (compiled loop) or None for the default.
        """
        eng = self.engine if engine is None else engine
        if eng == "numba":
            from floatline.fem._fem_kernels import bar_kernel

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
                tangent,
                direction,
                length,
                tension,
                slack,
                f,
                k,
            )
            if np.any(length <= 0.0):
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
        kmat = np.where(kin.slack, self.slack_ratio, 1.0) * self.ea / self.length0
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
        """Elastic energy ``EA/(2 l0) (l - l0)^2`` per bar (zero when slack) [J]."""
        ext = kin.length - self.length0
        return np.where(kin.slack, 0.0, 0.5 * self.ea / self.length0 * ext**2)
