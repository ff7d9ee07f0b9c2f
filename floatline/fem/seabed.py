"""Flat seabed at ``Z = -depth``: normal penalty contact and regularised Coulomb friction.

Per node ``i`` with tributary length ``l_i`` (half the adjacent element lengths) and
penetration ``p_i = -depth + offset - Z_i`` (positive into the seabed)::

    F_n = k_n l_i p_i                              (upward, where p_i >= 0)
    F_t = -mu F_n v_t / sqrt(|v_t|^2 + v_s^2)      (horizontal, opposing the sliding velocity)

``k_n`` is a stiffness per unit length of line [N/m/m]; ``v_s`` [m/s] regularises the
Coulomb law (full friction ``mu F_n`` when sliding much faster than ``v_s``).

Static analysis has no velocity; there the same regularised law acts on the horizontal
displacement ``d_t`` from the reference (laid-out) position, with a slip distance ``d_s``::

    F_t = -mu F_n d_t / sqrt(|d_t|^2 + d_s^2)        (static)

It is bounded by ``mu F_n`` like the dynamic law, so a line whose tension drags it over
the bed slides; but a length of line lying on the bed with no tension (a slack catenary at
or beyond its taut limit, whose horizontal tension is zero) is held where it was laid, with
the stiffness ``mu F_n / d_s`` per node instead of none (a singular tangent). With the
default ``d_s = 1 m`` a line stretched by a few centimetres under tension sees a few
per cent of ``mu F_n``. Both act at the node: with an offset (a line resting on the bottom
of its section) the moment of the friction about the line axis is left out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from floatline.fem.engine import NUMBA_AVAILABLE, kernel

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SeabedResponse:
    """Nodal seabed forces and their derivatives, for the nodes in contact.

    Attributes
    ----------
    force : (n_node, 3)
        Force on each node [N].
    stiffness : (n_node, 3, 3)
        ``-dF/dx`` [N/m] (enters K).
    damping : (n_node, 3, 3)
        ``-dF/dv`` [N s/m] (enters C of the tangent only; the force is in ``force``).
    touching : bool
        Some node touches the bed; without, all of the above are zero.
    """

    force: FloatArray
    stiffness: FloatArray
    damping: FloatArray
    touching: bool = True


@dataclass(frozen=True, eq=False)
class FlatSeabed:
    """Flat seabed.

    Attributes
    ----------
    depth : float
        Water depth [m]; the seabed is at ``Z = -depth``.
    normal_stiffness : float
        Contact stiffness per unit length of line k_n [N/m^2].
    friction : float
        Coulomb friction coefficient mu [-] (0 for none).
    slip_velocity : float
        Regularisation velocity v_s [m/s].
    offset : float or array (n_node,)
        Height of the node above its contact point, e.g. the pipe radius, so that a line
        rests on the bottom of its section [m]; one value, or one per node.
    static_slip_distance : float
        Slip distance d_s of the static friction law [m] (0: no friction in statics).
    secant_friction_tangent : bool
        Dynamic friction enters the effective tangent as its secant ``mu F_n / s I``
        instead of the exact ``mu F_n (I/s - v v^T/s^3)`` (the force is the same): Newton
        then converges when a sliding node stops or turns, where the exact tangent,
        near zero along a saturated slide, overshoots (measured: 22 % of the time steps of
        a slack-chain model halved with the exact tangent, none with the secant). The
        time stepper still takes the exact tangent near each step's solution, where it
        converges quadratically and no longer overshoots (``NewtonOptions.exact_friction``;
        ``response(..., secant=False)``).
    """

    depth: float
    normal_stiffness: float
    friction: float = 0.0
    slip_velocity: float = 0.01
    offset: float | FloatArray = 0.0
    static_slip_distance: float = 1.0
    secant_friction_tangent: bool = True

    def __post_init__(self) -> None:
        off = np.array(self.offset, dtype=float)  # a copy, read-only below
        if off.ndim > 1 or not np.all(np.isfinite(off)) or np.any(off < 0.0):
            raise ValueError(
                f"offset = {self.offset!r}: expected one height >= 0 [m], or one per node"
            )
        if off.ndim == 1:
            off.setflags(write=False)
            object.__setattr__(self, "offset", off)
        for name in ("depth", "normal_stiffness", "slip_velocity"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0.0):
                raise ValueError(f"{name} = {v!r}: expected a positive number")
        if not (np.isfinite(self.static_slip_distance) and self.static_slip_distance >= 0.0):
            raise ValueError(f"static_slip_distance = {self.static_slip_distance!r}: expected a "
                             "non-negative distance [m]")
        if not (np.isfinite(self.friction) and self.friction >= 0.0):
            raise ValueError(f"friction = {self.friction!r}: expected a non-negative number")

    def clear_of(self, position: FloatArray) -> bool:
        """No node at ``position`` (n, 3) touches the bed: :meth:`response` would be zero
        (its own test, penetration ``−d + offset − z >= 0``, to the last bit)."""
        n = position.shape[0]
        offset = np.asarray(self.offset, dtype=float)
        if (offset.ndim == 1 and offset.shape[0] != n) or n == 0:
            return False  # let response() say what is wrong
        if offset.ndim == 0:  # one offset: the lowest node decides (NaN: not clear)
            z = position[:, 2]
            return bool((-self.depth + float(offset)) - z.min() < 0.0 and z.max() < np.inf)
        pen = (-self.depth + offset) - position[:, 2]
        # every penetration negative (a NaN makes the maximum NaN, an infinite height the
        # minimum -inf: both left to response())
        return bool(pen.max() < 0.0 and pen.min() > -np.inf)

    def response(
        self,
        position: FloatArray,
        velocity: FloatArray | None,
        tributary_length: FloatArray,
        reference: FloatArray | None = None,
        secant: bool | None = None,
    ) -> SeabedResponse:
        """Contact forces for nodes at ``position`` (n, 3) moving at ``velocity`` (n, 3).

        Without a velocity (static analysis) and with ``reference`` positions (n, 3), the
        friction acts on the horizontal displacement from ``reference`` (slip distance
        ``static_slip_distance``). ``secant`` chooses the dynamic friction's tangent for
        this call (None: :attr:`secant_friction_tangent`).
        """
        n = position.shape[0]
        offset = np.asarray(self.offset, dtype=float)
        if offset.ndim == 1 and offset.shape[0] != n:
            raise ValueError(f"offset has {offset.shape[0]} values for {n} nodes")
        if NUMBA_AVAILABLE:
            return self._compiled_response(position, velocity, tributary_length, reference,
                                           secant, offset)
        pen = -self.depth + offset - position[:, 2]
        contact = pen >= 0.0  # touching counts: the normal stiffness is there from the start

        if not contact.any():  # a floating line far above the bed, say
            return SeabedResponse(np.zeros((n, 3)), np.zeros((n, 3, 3)), np.zeros((n, 3, 3)),
                                  touching=False)
        kn = self.normal_stiffness * tributary_length * contact
        fn = kn * pen
        force = np.zeros((n, 3))
        force[:, 2] = fn
        stiff = np.zeros((n, 3, 3))
        stiff[:, 2, 2] = kn
        damp = np.zeros((n, 3, 3))
        static = velocity is None and reference is not None and self.static_slip_distance > 0.0
        if self.friction > 0.0 and (velocity is not None or static):
            if velocity is not None:
                vt = velocity[:, :2]
                reg = self.slip_velocity
            else:
                assert reference is not None
                vt = position[:, :2] - reference[:, :2]
                reg = self.static_slip_distance
            s = np.sqrt(np.einsum("ni,ni->n", vt, vt) + reg**2)
            mu = self.friction
            force[:, :2] = -(mu * fn / s)[:, None] * vt
            # d(F_t)/d(v_t) = -mu F_n (I/s - v v^T/s^3)
            eye = np.eye(2)
            dv = (mu * fn / s)[:, None, None] * (
                eye - np.einsum("ni,nj->nij", vt, vt) / (s**2)[:, None, None]
            )
            if velocity is not None:
                if self.secant_friction_tangent if secant is None else secant:
                    # the secant mu F_n / s I: the friction as a viscous force -c(v) v with
                    # c frozen. Along a fast slide the exact tangent is ~0 (saturated), and a
                    # Newton step from there overshoots the steep S-curve through v = 0 (a
                    # sliding node that stops or turns); the secant never does.
                    dv = (mu * fn / s)[:, None, None] * eye
                damp[:, :2, :2] = dv
            else:  # static: the same law in the displacement, so its derivative is a stiffness
                stiff[:, :2, :2] = dv
            # d(F_t)/dZ = mu kn v_t / s   (F_n falls as Z rises) -> stiffness -dF/dZ
            stiff[:, :2, 2] = -(mu * kn / s)[:, None] * vt
        return SeabedResponse(force, stiff, damp)

    def _compiled_response(
        self, position: FloatArray, velocity: FloatArray | None, tributary_length: FloatArray,
        reference: FloatArray | None, secant: bool | None, offset: FloatArray,
    ) -> SeabedResponse:
        """:meth:`response` by the compiled loop over the nodes (the same arithmetic)."""
        seabed_contact = kernel("floatline.fem._fem_kernels", "seabed_contact")

        n = position.shape[0]
        static = velocity is None and reference is not None and self.static_slip_distance > 0.0
        with_friction = self.friction > 0.0 and (velocity is not None or static)
        if velocity is not None:
            tangential = np.ascontiguousarray(velocity[:, :2], dtype=float)
            reg = self.slip_velocity
        elif static:
            assert reference is not None
            tangential = np.ascontiguousarray(position[:, :2] - reference[:, :2], dtype=float)
            reg = self.static_slip_distance
        else:
            tangential = np.zeros((n, 2))
            reg = 0.0
        force = np.empty((n, 3))
        stiff = np.empty((n, 3, 3))
        damp = np.empty((n, 3, 3))
        use_secant = bool(self.secant_friction_tangent if secant is None else secant)
        touching = seabed_contact(
            np.ascontiguousarray(position, dtype=float), tangential,
            _per_node(tributary_length, n), _per_node(offset, n),
            float(self.depth), float(self.normal_stiffness), float(self.friction), float(reg),
            with_friction, velocity is not None, use_secant, force, stiff, damp)
        return SeabedResponse(force, stiff, damp, touching=bool(touching))


def _per_node(value: FloatArray | float, n: int) -> FloatArray:
    """``value`` as a contiguous float array (n,): itself where it is one already, else
    broadcast (a number for every node) and copied."""
    if (isinstance(value, np.ndarray) and value.shape == (n,) and value.dtype == np.float64
            and value.flags.c_contiguous):
        return value
    return np.ascontiguousarray(np.broadcast_to(value, (n,)), dtype=float)
