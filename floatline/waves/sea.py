"""The sea: Airy components on a given depth, with wave-zone treatment, ramp and current.

For component j with phase θ_j = ω_j t − k_j (X cos β_j + Y sin β_j) + φ_j and depth h the
linear (Airy) potential is

    Φ_j = −(g a_j / ω_j) cosh(k_j (Z + h)) / cosh(k_j h) sin θ_j,

so that η = −(1/g) ∂Φ/∂t at Z = 0 gives η_j = a_j cos θ_j, and

    u_h = a ω cosh(k(Z+h))/sinh(kh) cos θ (cos β, sin β),   u_z = −a ω sinh(k(Z+h))/sinh(kh) sin θ,
    ∂u_h/∂t = −a ω² cosh(k(Z+h))/sinh(kh) sin θ (cos β, sin β),
    ∂u_z/∂t = −a ω² sinh(k(Z+h))/sinh(kh) cos θ,
    p_dyn = −ρ ∂Φ/∂t = ρ g a cosh(k(Z+h))/cosh(kh) cos θ        (positive under a crest).

The depth ratios are evaluated as exponentials, cosh(k(Z+h))/sinh(kh) =
e^{kZ} (1 + e^{−2k(Z+h)}) / (1 − e^{−2kh}), which cannot overflow for any kh; deep water
(h = ∞) uses e^{kZ}. The load model needs "an adequate description of the wave kinematics
in the wave zone": the kinematics at the buoyancy centre of each sub-element.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from enum import StrEnum
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.constants import SEA_WATER_DENSITY, STANDARD_GRAVITY
from floatline.waves import _kernel
from floatline.waves._trig import sincos
from floatline.waves.components import WaveComponents, regular_wave
from floatline.waves.current import Current
from floatline.waves.discretise import Discretisation, discretise
from floatline.waves.dispersion import _check_depth, wave_number
from floatline.waves.spectra import Spectrum
from floatline.waves.spreading import CosineSpreading

_TWO_PI = 2.0 * math.pi
#: Elements of the phase matrix per block of points (keeps the work arrays in cache).
_BLOCK_ELEMENTS = 32768
#: Floor of e^{2kZ} in the finite-depth ratio (far below any value that matters).
_TINY = 1e-300


class WaveZone(StrEnum):
    """Treatment of the kinematics near and above Z = 0.

    WHEELER: evaluate at the stretched height Z' = (Z − η) h/(h + η) (deep water Z − η), so the
    surface values equal Airy's at Z = 0 and the seabed stays at −h.
    VERTICAL: for 0 < Z <= η use the values at Z = 0.
    EXTRAPOLATED: for 0 < Z <= η extend the values at Z = 0 linearly with their vertical
    gradient there.
    AIRY: the linear formulas at Z as they are (exponential growth above Z = 0).

    In every mode a point above the instantaneous surface (Z > η) gets zero wave kinematics
    and zero dynamic pressure.
    """

    WHEELER = "wheeler"
    VERTICAL = "vertical"
    EXTRAPOLATED = "extrapolated"
    AIRY = "airy"


class WaveSums(NamedTuple):
    """What the compiled wave sums of a :class:`Sea` take at one time (see
    :mod:`floatline.waves._wave_numba`): wave-number components, phases ω t + φ mod 2π,
    wave numbers, amplitudes, a k_x and a k_y, e^{−2kh}, the kinematics' weights, depth,
    deep water, the wave-zone code, the ramp factor and its rate, and the current's table
    (levels Z, speeds, directions; empty without current)."""

    kx: NDArray[np.float64]
    ky: NDArray[np.float64]
    base: NDArray[np.float64]
    k: NDArray[np.float64]
    a: NDArray[np.float64]
    akx: NDArray[np.float64]
    aky: NDArray[np.float64]
    q: NDArray[np.float64]
    weights: NDArray[np.float64]
    depth: float
    deep: bool
    mode: int
    ramp: float
    ramp_rate: float
    current_levels: NDArray[np.float64]
    current_speed: NDArray[np.float64]
    current_direction: NDArray[np.float64]


_KERNEL_MODE = {
    WaveZone.WHEELER: _kernel.WHEELER,
    WaveZone.VERTICAL: _kernel.VERTICAL,
    WaveZone.EXTRAPOLATED: _kernel.EXTRAPOLATED,
    WaveZone.AIRY: _kernel.AIRY,
}


@dataclass(frozen=True, eq=False)
class Kinematics:
    """Wave kinematics at n points (current not included).

    Attributes
    ----------
    elevation : ndarray (n,)
        Surface elevation η above each point's (X, Y) [m].
    velocity : ndarray (n, 3)
        Water particle velocity u [m/s], global axes.
    acceleration : ndarray (n, 3)
        Local acceleration ∂u/∂t [m/s²], global axes.
    dynamic_pressure : ndarray (n,)
        p_dyn = −ρ ∂Φ/∂t [Pa] (total pressure is p_dyn − ρ g Z).
    submerged : ndarray (n,) of bool
        Z <= η; where False all the other fields but ``elevation`` are zero.
    """

    elevation: NDArray[np.float64]
    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    dynamic_pressure: NDArray[np.float64]
    submerged: NDArray[np.bool_]


def _kernel_weights(
    w_cos: NDArray[np.float64], w_sin: NDArray[np.float64], w_ss: NDArray[np.float64],
    w_cs: NDArray[np.float64],
) -> NDArray[np.float64]:
    """Weights of the compiled kernel, (7, m) row by row: u_x, u_y, p_dyn (of cos·Ch), a_x,
    a_y (of sin·Ch), u_z (of sin·Sh), a_z (of cos·Sh)."""
    return np.ascontiguousarray(np.vstack([w_cos.T, w_sin.T, w_ss[None, :], w_cs[None, :]]))


def _check_positive(name: str, value: float, unit: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not (
        math.isfinite(value) and value > 0.0
    ):
        raise ValueError(f"{name} = {value!r}: expected a positive number [{unit}]")
    return float(value)


class Sea:
    """Linear waves (a set of Airy components) on water of a given depth, plus current.

    Parameters
    ----------
    components : WaveComponents or None
        The wave components; None for still water.
    depth : float
        Water depth h [m]; ``float('inf')`` for deep water.
    gravity : float
        g [m/s²].
    water_density : float
        ρ [kg/m³] (the dynamic pressure includes it).
    wave_zone : {"wheeler", "vertical", "extrapolated", "airy"}
        Treatment of the kinematics near the surface, see :class:`WaveZone`.
    ramp_duration : float
        T_r [s] >= 0 of the start-up ramp r(t) = ½ (1 − cos(π t/T_r)) for 0 <= t < T_r (0 for
        t < 0, 1 after). η, u and p_dyn are multiplied by r(t); the acceleration is the exact
        time derivative of the ramped velocity, r ∂u/∂t + ṙ u.
    current : Current or None
        Steady current, returned separately by :meth:`current_velocity`.
    engine : {"auto", "numpy", "numba"}
        Evaluation of the kinematics: the vectorised numpy path (the reference), or the fused
        compiled kernel of :mod:`floatline.waves._kernel` (same arithmetic, about twice as
        fast for 1,000 points x 200 components; needs the optional package numba). "auto"
        takes numba when it is installed.
    """

    def __init__(
        self,
        components: WaveComponents | None = None,
        depth: float = math.inf,
        gravity: float = STANDARD_GRAVITY,
        water_density: float = SEA_WATER_DENSITY,
        wave_zone: WaveZone | str = WaveZone.WHEELER,
        ramp_duration: float = 0.0,
        current: Current | None = None,
        engine: str = "auto",
    ) -> None:
        self.depth = _check_depth(depth)
        self.gravity = _check_positive("gravity", gravity, "m/s^2")
        self.water_density = _check_positive("water_density", water_density, "kg/m^3")
        try:
            self.wave_zone = WaveZone(wave_zone)
        except ValueError as exc:
            raise ValueError(
                f"wave_zone = {wave_zone!r}: expected one of "
                f"{', '.join(repr(z.value) for z in WaveZone)}"
            ) from exc
        if not (math.isfinite(ramp_duration) and ramp_duration >= 0.0):
            raise ValueError(f"ramp_duration = {ramp_duration!r}: expected a time >= 0 [s]")
        self.ramp_duration = float(ramp_duration)
        if current is not None and not isinstance(current, Current):
            raise ValueError(f"current = {current!r}: expected a Current or None")
        if components is not None and not isinstance(components, WaveComponents):
            raise ValueError(f"components = {components!r}: expected WaveComponents or None")
        if engine not in ("auto", "numpy", "numba"):
            raise ValueError(f"engine = {engine!r}: expected 'auto', 'numpy' or 'numba'")
        if engine == "numba" and not _kernel.AVAILABLE:
            raise ValueError("engine = 'numba': numba is not installed; use 'numpy' or 'auto'")
        self.engine = "numba" if engine == "auto" and _kernel.AVAILABLE else engine
        self.engine = "numpy" if self.engine == "auto" else self.engine
        self.current = current
        self.components = components
        self.deep = math.isinf(self.depth)

        if components is None:
            a = w = beta = phi = np.zeros(0)
        else:
            a, w = components.amplitude, components.omega
            beta, phi = components.direction, components.phase
        k = wave_number(w, self.depth, self.gravity)
        self.wave_numbers = k
        self._a = np.ascontiguousarray(a)
        self._omega = np.ascontiguousarray(w)
        self._phase = np.ascontiguousarray(phi)
        # (t, ω t + φ mod 2π) of the last time asked, one tuple (see _base_phase)
        self._base_cache: tuple[float, NDArray[np.float64]] = (math.nan, np.zeros(0))
        # (key, the current, the sums) of the last compiled_sums call
        self._sums_cache: tuple[tuple[float, float, WaveZone, float], Current | None,
                                WaveSums] | None = None
        self._k = k
        self._kx, self._ky = k * np.cos(beta), k * np.sin(beta)
        self._neg_kx, self._neg_ky = -self._kx, -self._ky
        self._akx = np.ascontiguousarray(self._a * self._kx)
        self._aky = np.ascontiguousarray(self._a * self._ky)
        cb, sb = np.cos(beta), np.sin(beta)
        rho_g = self.water_density * self.gravity
        aw, aw2 = a * w, a * w * w
        if self.deep:
            # Ch = Sh = Cp = e^{kZ}: cos-products give u_x, u_y, p, a_z; sin-products a_x, a_y, u_z.
            self._w_cos = np.column_stack([aw * cb, aw * sb, rho_g * a, -aw2])
            self._w_sin = np.column_stack([-aw2 * cb, -aw2 * sb, -aw])
            # compiled kernel: the same weights in the finite-depth layout (Ch = Sh = e^{kZ})
            self._kw = _kernel_weights(self._w_cos[:, :3], self._w_sin[:, :2],
                                       self._w_sin[:, 2], self._w_cos[:, 3])
            self._q = np.zeros_like(k)
        else:
            h = self.depth
            tanh_kh = np.tanh(k * h)
            inv_d1 = 1.0 / (-np.expm1(-2.0 * k * h))  # 1 / (1 − e^{−2kh})
            # With Ch_ = e^{kZ} + e^{−k(Z+2h)} and Sh_ = e^{kZ} − e^{−k(Z+2h)}:
            # cosh(k(Z+h))/sinh(kh) = Ch_/D1 and sinh(k(Z+h))/sinh(kh) = Sh_/D1, D1 = 1 − e^{−2kh}.
            self._w_cos = np.column_stack([aw * cb * inv_d1, aw * sb * inv_d1,
                                           rho_g * a * tanh_kh * inv_d1])
            self._w_sin = np.column_stack([-aw2 * cb * inv_d1, -aw2 * sb * inv_d1])
            self._w_ss = -aw * inv_d1    # u_z = −Σ aω Sh sinθ
            self._w_cs = -aw2 * inv_d1   # a_z = −Σ aω² Sh cosθ
            self._q = np.exp(-2.0 * k * h)  # e^{−2kh} (0 when it underflows)
            self._needs_floor = bool(np.any(k * h > 300.0))
            self._kw = _kernel_weights(self._w_cos, self._w_sin, self._w_ss, self._w_cs)

    # ------------------------------------------------------------------ construction helpers
    @classmethod
    def still_water(cls, depth: float = math.inf, **kwargs: object) -> Sea:
        """A sea without waves (current may still be given)."""
        return cls(None, depth, **kwargs)  # type: ignore[arg-type]

    @classmethod
    def regular(
        cls,
        height: float,
        period: float,
        direction: float = 0.0,
        phase: float = 0.0,
        depth: float = math.inf,
        **kwargs: object,
    ) -> Sea:
        """A regular Airy wave of height H [m], period T [s], direction β [rad], phase φ [rad]."""
        return cls(regular_wave(height, period, direction, phase), depth, **kwargs)  # type: ignore[arg-type]

    @classmethod
    def irregular(
        cls,
        spectrum: Spectrum,
        n_components: int,
        seed: int | None,
        spreading: CosineSpreading | tuple[float, int] | None = None,
        discretisation: Discretisation = "equal_dw",
        omega_range: tuple[float, float] | None = None,
        direction: float = 0.0,
        depth: float = math.inf,
        **kwargs: object,
    ) -> Sea:
        """An irregular sea from ``spectrum``; see :func:`floatline.waves.discretise`.

        ``n_components`` is per direction: with spreading ``(s, n_directions)`` the sea has
        ``n_components * n_directions`` components.
        """
        comps = discretise(
            spectrum, n_components, seed, direction=direction, spreading=spreading,
            discretisation=discretisation, omega_range=omega_range,
        )
        return cls(comps, depth, **kwargs)  # type: ignore[arg-type]

    # ------------------------------------------------------------------ evaluation
    @property
    def n_components(self) -> int:
        return int(self._a.size)

    def ramp(self, t: float) -> tuple[float, float]:
        """Ramp factor r(t) and its rate ṙ(t) [1/s]."""
        tr = self.ramp_duration
        if tr == 0.0 or t >= tr:
            return 1.0, 0.0
        if t <= 0.0:
            return 0.0, 0.0
        x = math.pi * t / tr
        return 0.5 * (1.0 - math.cos(x)), 0.5 * math.pi / tr * math.sin(x)

    def _phase_matrix(
        self, x: NDArray[np.float64], y: NDArray[np.float64], t: float
    ) -> NDArray[np.float64]:
        """θ (n, m) = ω t + φ − k_x X − k_y Y, with ω t + φ reduced modulo 2π first."""
        base = self._base_phase(t)
        theta = np.multiply.outer(x, -self._kx)
        theta -= np.multiply.outer(y, self._ky)
        theta += base
        return theta

    def _base_phase(self, t: float) -> NDArray[np.float64]:
        """ω_j t + φ_j reduced modulo 2π (kept for the last time asked: the calls of one
        evaluation, and the iterations of a time step, share it). Read-only; kept as one
        tuple, so that threads evaluating at different times never pair a time with
        another time's phases."""
        cached_t, base = self._base_cache
        if cached_t != t:
            base = np.remainder(self._omega * t + self._phase, _TWO_PI)
            base.flags.writeable = False
            self._base_cache = (t, base)
        return base

    def compiled_sums(self, t: float) -> WaveSums | None:
        """The arrays of the compiled wave sums at time ``t`` (for a compiled consumer that
        evaluates them itself, :mod:`floatline.coupling._fused_kernel`), or None where this
        sea is evaluated by numpy."""
        if self.engine != "numba":
            return None
        t = float(t)
        # the time and what the sums take from the sea's public attributes (the current
        # compared by identity)
        key = (t, self.ramp_duration, self.wave_zone, self.depth)
        kept = self._sums_cache
        if kept is not None and kept[0] == key and kept[1] is self.current:
            return kept[2]
        cur = self.current
        if cur is None:
            levels = speed = direction = np.zeros(0)
        elif not isinstance(cur, Current):  # a current of its own kind: its own method
            return None
        else:
            levels = np.ascontiguousarray(cur.z, dtype=float)
            speed = np.ascontiguousarray(cur.speed, dtype=float)
            direction = np.ascontiguousarray(np.broadcast_to(cur.direction, levels.shape),
                                             dtype=float)
        r, rdot = self.ramp(t)
        sums = WaveSums(self._kx, self._ky, self._base_phase(t), self._k, self._a, self._akx,
                        self._aky, self._q, self._kw, float(self.depth), bool(self.deep),
                        int(_KERNEL_MODE[self.wave_zone]), r, rdot, levels, speed, direction)
        self._sums_cache = (key, cur, sums)  # one tuple: see _base_phase
        return sums

    def _flat_points(
        self, x: ArrayLike, y: ArrayLike, t: float
    ) -> tuple[tuple[int, ...], NDArray[np.float64], NDArray[np.float64], float, float]:
        """(shape, X, Y flattened and contiguous, t, ramp factor r(t)) of a call at points."""
        xa = np.atleast_1d(np.asarray(x, dtype=float))
        ya = np.atleast_1d(np.asarray(y, dtype=float))
        if xa.shape != ya.shape:
            xa, ya = np.broadcast_arrays(xa, ya)
        t = float(t)
        r, _ = self.ramp(t)
        return (xa.shape, np.ascontiguousarray(xa.ravel()), np.ascontiguousarray(ya.ravel()),
                t, r)

    def elevation(self, x: ArrayLike, y: ArrayLike, t: float) -> NDArray[np.float64]:
        """Surface elevation η(X, Y, t) [m] at points (n,) (ramp included)."""
        shape, x1, y1, t, r = self._flat_points(x, y, t)
        eta = np.empty(x1.size)
        if self.engine == "numba" and self.n_components > 0:
            base = self._base_phase(t)
            _kernel.elevation_kernel(x1, y1, self._kx, self._ky, base, self._a, r, eta)
        else:
            rows = max(1, _BLOCK_ELEMENTS // max(1, self.n_components))
            for i0 in range(0, x1.size, rows):
                sl = slice(i0, min(x1.size, i0 + rows))
                _, cos_theta = sincos(self._phase_matrix(x1[sl], y1[sl], t))
                np.matmul(cos_theta, self._a, out=eta[sl])
            eta *= r
        return eta.reshape(shape)

    def elevation_slope(
        self, x: ArrayLike, y: ArrayLike, t: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """η(X, Y, t) and its slopes ∂η/∂X, ∂η/∂Y [m], [-] at points (n,) (ramp included).

        With θ_j = ω_j t + φ_j − k_x,j X − k_y,j Y and η = r Σ a_j cos θ_j, the slope is
        ∂η/∂X = r Σ a_j k_x,j sin θ_j (and the same with k_y in Y): the tangent plane of the
        local wave surface, which the sections are cut by (:mod:`floatline.loads.strip`).
        """
        shape, x1, y1, t, r = self._flat_points(x, y, t)
        eta = np.zeros(x1.size)
        gx = np.zeros(x1.size)
        gy = np.zeros(x1.size)
        if self.n_components == 0:
            pass
        elif self.engine == "numba":
            base = self._base_phase(t)
            _kernel.elevation_slope_kernel(x1, y1, self._kx, self._ky, base, self._a, self._akx,
                                           self._aky, r, eta, gx, gy)
        else:
            rows = max(1, _BLOCK_ELEMENTS // max(1, self.n_components))
            for i0 in range(0, x1.size, rows):
                sl = slice(i0, min(x1.size, i0 + rows))
                sin_theta, cos_theta = sincos(self._phase_matrix(x1[sl], y1[sl], t))
                np.matmul(cos_theta, self._a, out=eta[sl])
                np.matmul(sin_theta, self._akx, out=gx[sl])
                np.matmul(sin_theta, self._aky, out=gy[sl])
            eta *= r
            gx *= r
            gy *= r
        return eta.reshape(shape), gx.reshape(shape), gy.reshape(shape)

    def current_velocity(self, z: ArrayLike) -> NDArray[np.float64]:
        """Current velocity (n, 3) [m/s] at heights Z (n,) [m]; zeros without current."""
        if self.current is None:
            return np.zeros((*np.atleast_1d(np.asarray(z, dtype=float)).shape, 3))
        return self.current.velocity(z)

    def kinematics(self, points: ArrayLike, t: float) -> Kinematics:
        """Wave kinematics at ``points`` (n, 3) [m] (global X, Y, Z) at time ``t`` [s].

        One sin/cos evaluation of the (n, n_components) phase matrix serves η, u, ∂u/∂t and
        p_dyn; the sums over components are matrix products. The points are processed in
        blocks that keep the work arrays in cache. Points below the seabed are evaluated at
        Z = −h.
        """
        p = np.asarray(points, dtype=float)
        if p.ndim != 2 or p.shape[1] != 3:
            raise ValueError(f"points have shape {p.shape}: expected (n, 3) global X, Y, Z [m]")
        t = float(t)
        if not math.isfinite(t):
            raise ValueError(f"t = {t!r}: expected a finite time [s]")
        n = p.shape[0]
        r, rdot = self.ramp(t)
        eta = np.empty(n)
        vel = np.empty((n, 3))
        acc = np.empty((n, 3))
        pdyn = np.empty(n)
        if self.engine == "numba" and self.n_components > 0:
            xyz = np.ascontiguousarray(p.T)
            _kernel.kinematics_kernel(
                xyz[0], xyz[1], xyz[2], self._kx, self._ky, self._base_phase(t), self._k,
                self._a, self._q, self._kw, self.depth, self.deep,
                _KERNEL_MODE[self.wave_zone], r, eta, vel, acc, pdyn,
            )
        else:
            phase_rows = np.empty((3, self.n_components))
            phase_rows[0] = self._neg_kx
            phase_rows[1] = self._neg_ky
            phase_rows[2] = self._base_phase(t)
            rows = max(1, _BLOCK_ELEMENTS // max(1, self.n_components))
            for i0 in range(0, n, rows):
                sl = slice(i0, min(n, i0 + rows))
                self._block(p[sl], phase_rows, r, eta[sl], vel[sl], acc[sl], pdyn[sl])

        if rdot != 0.0:
            acc *= r
            acc += rdot * vel
        elif r != 1.0:
            acc *= r
        if r != 1.0:
            vel *= r
            pdyn *= r
        submerged = p[:, 2] <= eta
        dry = ~submerged
        if not submerged.all():
            vel[dry] = 0.0
            acc[dry] = 0.0
            pdyn[dry] = 0.0
        return Kinematics(eta, vel, acc, pdyn, submerged)

    def _block(
        self,
        p: NDArray[np.float64],
        phase_rows: NDArray[np.float64],
        r: float,
        eta: NDArray[np.float64],
        vel: NDArray[np.float64],
        acc: NDArray[np.float64],
        pdyn: NDArray[np.float64],
    ) -> None:
        """Kinematics of one block of points, unramped except for η (written into the outs)."""
        z = p[:, 2]
        # θ = [X, Y, 1] @ [−k_x; −k_y; ωt + φ]: one matrix product for the whole phase matrix.
        xy1 = np.ones((p.shape[0], 3))
        xy1[:, :2] = p[:, :2]
        s_mat, c_mat = sincos(xy1 @ phase_rows)

        np.matmul(c_mat, self._a, out=eta)
        eta *= r
        h = self.depth
        zc = z if self.deep else np.maximum(z, -h)
        mode = self.wave_zone
        dz: NDArray[np.float64] | None = None
        if mode is WaveZone.WHEELER:
            if self.deep:
                ze = zc - eta
            else:
                ze = (zc - eta) * (h / np.maximum(h + eta, 1e-9 * h))
            ze = np.minimum(ze, 0.0)
        elif mode is WaveZone.AIRY:
            ze = np.minimum(zc, eta)
        else:
            ze = np.minimum(zc, 0.0)
            if mode is WaveZone.EXTRAPOLATED:
                dz = np.clip(np.minimum(zc, eta), 0.0, None)

        k = self._k
        e1 = np.multiply.outer(ze, k)
        np.exp(e1, out=e1)  # E1 = e^{kZ}
        if self.deep:
            if dz is not None:
                e1 *= 1.0 + np.multiply.outer(dz, k)
            c_mat *= e1
            s_mat *= e1
            rc = c_mat @ self._w_cos  # u_x, u_y, p, a_z
            rs = s_mat @ self._w_sin  # a_x, a_y, u_z
            vel[:, 0], vel[:, 1], vel[:, 2] = rc[:, 0], rc[:, 1], rs[:, 2]
            acc[:, 0], acc[:, 1], acc[:, 2] = rs[:, 0], rs[:, 1], rc[:, 3]
            pdyn[:] = rc[:, 2]
            return
        # e^{−k(Z+2h)} = e^{−2kh} / E1 (<= e^{−kh} for Z >= −h). Where e^{−2kh} underflows
        # (kh > ~350) the term is zero; the floor on E1 then keeps 0/0 away.
        if self._needs_floor:
            e3 = np.maximum(e1, _TINY)
            np.divide(self._q, e3, out=e3)
        else:
            e3 = np.divide(self._q, e1)
        e2 = np.subtract(e1, e3)  # Sh_ = e^{kZ} − e^{−k(Z+2h)} = sinh(k(Z+h)) 2 / e^{kh}
        e1 += e3                  # Ch_ = e^{kZ} + e^{−k(Z+2h)} = cosh(k(Z+h)) 2 / e^{kh}
        if dz is not None:
            dzk = np.multiply.outer(dz, k)
            ch = e1 + dzk * e2
            e2 += dzk * e1
            e1 = ch
        ss = s_mat * e2
        e2 *= c_mat           # C Sh_
        s_mat *= e1           # S Ch_
        c_mat *= e1           # C Ch_
        rc = c_mat @ self._w_cos  # u_x, u_y, p
        rs = s_mat @ self._w_sin  # a_x, a_y
        vel[:, 0], vel[:, 1] = rc[:, 0], rc[:, 1]
        np.matmul(ss, self._w_ss, out=vel[:, 2])
        acc[:, 0], acc[:, 1] = rs[:, 0], rs[:, 1]
        np.matmul(e2, self._w_cs, out=acc[:, 2])
        pdyn[:] = rc[:, 2]

    def __repr__(self) -> str:
        return (
            f"Sea({self.n_components} components, depth={self.depth} m, "
            f"wave_zone={self.wave_zone.value!r}, ramp_duration={self.ramp_duration} s, "
            f"current={self.current!r}, engine={self.engine!r})"
        )
