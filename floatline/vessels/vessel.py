"""A vessel moved by its displacement RAOs in a sea, and points fixed to it.

For the sea's components j (amplitude a_j, frequency ω_j, direction β_j, phase φ_j, wave
number k_j) and a vessel of heading ψ with its reference point at rest at (X_r, Y_r, Z_r),
the six first-order motions in vessel axes are

    q(t) = Re{ Σ_j RAO(ω_j, β_j − ψ) a_j e^{i(ω_j t + φ_j − k_j (X_r cos β_j + Y_r sin β_j))} }

(the phase convention of :mod:`floatline.vessels.rao_table`). The translations are turned
into global axes by R_z(ψ); so are the rotations, read as a rotation vector (roll, pitch, yaw
are small and to first order equal to the components of the rotation vector in vessel axes).
The complex amplitudes per component are computed once; a call is one product over the
components, with no Python loop.

The sea's start-up ramp is *not* applied: these are the steady responses. A caller that
wants them faded in wraps a motion in :class:`floatline.model.motion.RampedMotion` (the model
file does so for a forced motion with ``ramp: true``, over the sea's ramp duration), which
ramps the displacement, velocity and acceleration consistently and once.

A point fixed to the vessel at r (from the reference point, global axes at rest) moves by

    u = ξ + (R(θ) − I) r,     R(θ) = exp(skew θ) = I + a(s) S + b(s) S²,

S = skew θ, s = |θ|², a = sin|θ|/|θ|, b = (1 − cos|θ|)/|θ|² (Rodrigues' formula). Its
velocity and acceleration are the exact time derivatives of that expression.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.vessels.rao_table import RaoTable

FloatArray = NDArray[np.float64]

_TWO_PI = 2.0 * math.pi
#: Terms of the series of a(s), b(s): exact to rounding for |θ| up to about 6 rad.
_N_SERIES = 40


def _series(offset: int) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """Coefficients (highest power first, for :func:`_horner`) of
    f(s) = Σ (−s)^n / (2n+offset)! and of its first two derivatives in s."""
    n = np.arange(_N_SERIES, dtype=float)
    c = np.array([(-1.0) ** k / math.factorial(2 * k + offset) for k in range(_N_SERIES)])
    d1 = (n[1:] * c[1:])
    d2 = (n[2:] * (n[2:] - 1.0) * c[2:])
    return (tuple(float(x) for x in c[::-1]), tuple(float(x) for x in d1[::-1]),
            tuple(float(x) for x in d2[::-1]))


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """a × b of two 3-vectors, written out (np.cross's axis handling costs ~10 µs a call).
    The vessels do not import the structure's packages, which have their own
    (floatline.fem.rotations.cross3)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _horner(coefficients: tuple[float, ...], s: float) -> float:
    """The polynomial with ``coefficients`` (highest power first) at ``s`` (np.polyval's
    value, in float arithmetic: np.polyval costs ~50 µs a call on arrays of one)."""
    out = 0.0
    for c in coefficients:
        out = out * s + c
    return out


_A_SERIES = _series(1)  # a(s) = sin x / x, x = √s
_B_SERIES = _series(2)  # b(s) = (1 − cos x) / x²


def _rz(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotated_offset(theta: ArrayLike, r: ArrayLike, rate: ArrayLike | None = None,
                   accel: ArrayLike | None = None) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(R(θ) − I) r and its first two time derivatives, given θ, θ̇, θ̈ (rotation vector [rad],
    [rad/s], [rad/s²]) and a fixed vector r [m]."""
    th = np.asarray(theta, dtype=float)
    rv = np.asarray(r, dtype=float)
    dth = np.zeros(3) if rate is None else np.asarray(rate, dtype=float)
    ddth = np.zeros(3) if accel is None else np.asarray(accel, dtype=float)
    s = float(th @ th)
    s1 = 2.0 * float(th @ dth)
    s2 = 2.0 * (float(dth @ dth) + float(th @ ddth))
    a, a_s, a_ss = (_horner(c, s) for c in _A_SERIES)
    b, b_s, b_ss = (_horner(c, s) for c in _B_SERIES)
    a1, a2 = a_s * s1, a_ss * s1 * s1 + a_s * s2
    b1, b2 = b_s * s1, b_ss * s1 * s1 + b_s * s2
    # c1 = θ × r, c2 = θ × (θ × r) = θ (θ·r) − r s, and their derivatives (r is fixed)
    tr, dtr, ddtr = float(th @ rv), float(dth @ rv), float(ddth @ rv)
    c1, c1d, c1dd = _cross(th, rv), _cross(dth, rv), _cross(ddth, rv)
    c2 = th * tr - rv * s
    c2d = dth * tr + th * dtr - rv * s1
    c2dd = ddth * tr + 2.0 * dth * dtr + th * ddtr - rv * s2
    f = a * c1 + b * c2
    fd = a1 * c1 + a * c1d + b1 * c2 + b * c2d
    fdd = a2 * c1 + 2.0 * a1 * c1d + a * c1dd + b2 * c2 + 2.0 * b1 * c2d + b * c2dd
    return f, fd, fdd


class Vessel:
    """A vessel whose six motions follow its displacement RAOs in ``sea``.

    Parameters
    ----------
    rao : RaoTable
        The vessel's RAOs about its reference point.
    sea : floatline.waves.Sea
        The sea; its components (amplitudes, frequencies, directions, phases) and wave
        numbers are used, not its ramp (see the module notes).
    reference_point : (3,)
        Global position [X, Y, Z] [m] of the reference point at rest.
    heading : float
        ψ [rad], the vessel's x axis from +X toward +Y.

    Raises
    ------
    ValueError
        When the table does not cover a component's frequency or relative heading.
    """

    def __init__(self, rao: RaoTable, sea: Any, reference_point: ArrayLike,
                 heading: float = 0.0) -> None:
        p = np.asarray(reference_point, dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise ValueError(f"reference_point = {reference_point!r}: expected 3 finite "
                             "numbers [m]")
        if not math.isfinite(heading):
            raise ValueError(f"heading = {heading!r}: expected a finite angle [rad]")
        self.rao = rao
        self.sea = sea
        self.reference_point = p
        self.heading = float(heading)
        self.rotation = _rz(self.heading)  # vessel axes -> global axes
        comps = sea.components
        if comps is None:
            self._omega = np.zeros(0)
            self._amp = np.zeros((0, 6), dtype=complex)
            return
        w = np.asarray(comps.omega, dtype=float)
        beta = np.asarray(comps.direction, dtype=float)
        k = np.asarray(sea.wave_numbers, dtype=float)
        h = rao.at(w, beta - self.heading)  # (m, 6), vessel axes
        phase0 = comps.phase - k * (p[0] * np.cos(beta) + p[1] * np.sin(beta))
        c = h * (comps.amplitude * np.exp(1j * phase0))[:, None]
        amp = np.empty_like(c)
        amp[:, :3] = c[:, :3] @ self.rotation.T
        amp[:, 3:] = c[:, 3:] @ self.rotation.T
        self._omega = w
        self._amp = amp  # complex amplitudes (m, 6) in global axes

    def _sum(self, t: float, power: int) -> FloatArray:
        """Re Σ_j (iω_j)^power C_j e^{iω_j t} (6,)."""
        if self._omega.size == 0:
            return np.zeros(6)
        e = np.exp(1j * np.remainder(self._omega * float(t), _TWO_PI))
        if power:
            e = e * (1j * self._omega) ** power
        return np.real(e @ self._amp)

    def motion(self, t: float) -> FloatArray:
        """Displacement [m] of the reference point and rotation vector [rad], global axes (6,)."""
        return self._sum(t, 0)

    def velocity(self, t: float) -> FloatArray:
        """Time derivative of :meth:`motion` [m/s, rad/s] (6,)."""
        return self._sum(t, 1)

    def acceleration(self, t: float) -> FloatArray:
        """Second time derivative of :meth:`motion` [m/s², rad/s²] (6,)."""
        return self._sum(t, 2)

    def point_motion(self, offset_body: ArrayLike) -> VesselPointMotion:
        """The motion of a point fixed to the vessel at ``offset_body`` [m] (vessel axes, from
        the reference point), as a :class:`floatline.fem.supports.Motion`."""
        r = np.asarray(offset_body, dtype=float)
        if r.shape != (3,) or not np.all(np.isfinite(r)):
            raise ValueError(f"offset_body = {offset_body!r}: expected 3 finite numbers [m]")
        return VesselPointMotion(self, self.rotation @ r)

    def offset_of(self, position: ArrayLike) -> FloatArray:
        """The offset in vessel axes [m] of a global rest position from the reference point."""
        return self.rotation.T @ (np.asarray(position, dtype=float) - self.reference_point)

    def __repr__(self) -> str:
        return (f"Vessel({self._omega.size} components, reference_point="
                f"{self.reference_point.tolist()}, heading={math.degrees(self.heading):.6g} deg)")


class VesselPointMotion:
    """Six-DOF motion of a point fixed to a vessel: translation from its rest position [m]
    and the vessel's rotation vector [rad], global axes (the protocol of
    :class:`floatline.fem.supports.Motion`)."""

    def __init__(self, vessel: Vessel, offset_global: FloatArray) -> None:
        self.vessel = vessel
        self.offset = np.asarray(offset_global, dtype=float)
        # the solver asks for displacement, velocity and acceleration at the same time, at
        # every iteration of a step: the three are computed together and kept for that time
        self._time: float | None = None
        self._states: tuple[FloatArray, FloatArray, FloatArray] | None = None

    def _all(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        if self._states is None or self._time != t:
            v = self.vessel
            q, dq, ddq = v.motion(t), v.velocity(t), v.acceleration(t)
            f = rotated_offset(q[3:], self.offset, dq[3:], ddq[3:])
            d0, d1, d2 = (np.concatenate([src[:3] + f[k], src[3:]])
                          for k, src in enumerate((q, dq, ddq)))
            self._time, self._states = t, (d0, d1, d2)
        return self._states

    def displacement(self, t: float) -> FloatArray:
        return self._all(t)[0].copy()

    def velocity(self, t: float) -> FloatArray:
        return self._all(t)[1].copy()

    def acceleration(self, t: float) -> FloatArray:
        return self._all(t)[2].copy()

    def kinematics(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """:meth:`displacement`, :meth:`velocity`, :meth:`acceleration` together."""
        d, v, a = self._all(t)
        return d.copy(), v.copy(), a.copy()


class DriftedPointMotion:
    """A vessel point's first-order wave motion with a slow motion of the vessel added.

    ``drift`` is a :class:`floatline.fem.supports.Motion` of the reference point from its
    rest position: translation d(t) [m] and rotation vector θ_d(t) [rad], global axes (a
    slow drift from a separate analysis, or a constant offset). The point at ``offset``
    (global axes, from the reference point) moves by

        u = u_w + d + (R(θ_d) − I) r,   θ = θ_w + θ_d

    with u_w, θ_w the wave-frequency motion (:class:`VesselPointMotion`). The drift's rigid
    motion is exact; the products of the two (a wave-frequency motion turned by a drift yaw,
    and the change of the wave heading relative to the vessel) are left out, which holds
    while the drift rotation stays small (a few degrees).
    """

    def __init__(self, waves: Any, drift: Any, offset_global: FloatArray) -> None:
        self.waves = waves
        self.drift = drift
        self.offset = np.asarray(offset_global, dtype=float)

    def _drift(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        d = np.asarray(self.drift.displacement(t), dtype=float)
        v = np.asarray(self.drift.velocity(t), dtype=float)
        a = np.asarray(self.drift.acceleration(t), dtype=float)
        f = rotated_offset(d[3:], self.offset, v[3:], a[3:])
        return tuple(  # type: ignore[return-value]
            np.concatenate([src[:3] + f[k], src[3:]]) for k, src in enumerate((d, v, a)))

    def displacement(self, t: float) -> FloatArray:
        return np.asarray(self.waves.displacement(t), dtype=float) + self._drift(t)[0]

    def velocity(self, t: float) -> FloatArray:
        return np.asarray(self.waves.velocity(t), dtype=float) + self._drift(t)[1]

    def acceleration(self, t: float) -> FloatArray:
        return np.asarray(self.waves.acceleration(t), dtype=float) + self._drift(t)[2]
