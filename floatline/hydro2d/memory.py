"""Radiation with memory: the 2D radiation force of every immersion in Cummins' form.

A section moving with velocity ẋ(t) in the free surface feels the radiation force

    F(t) = −A∞ ẍ(t) − ∫_0^∞ K(τ) ẋ(t − τ) dτ                       (Cummins 1962)

with the infinite-frequency added mass A∞ and the retardation function K(τ), one per pair
of modes (sway 2, heave 3, roll 4; 22, 33, 44 and the coupling 24 = 42). In the frequency
domain (time dependence e^{iωt}) the transfer function of the memory is

    K̂(iω) = ∫_0^∞ K(τ) e^{−iωτ} dτ = B(ω) + iω (A(ω) − A∞)           (Ogilvie 1964)

so that A(ω) − A∞ = −(1/ω) ∫ K sin ωτ dτ and B(ω) = ∫ K cos ωτ dτ: the frequency-dependent
added mass and damping of the Frank solution, at every frequency, are the steady state of
one time-domain model.

Here, for every Z_rel knot of an immersion table:

* A(ω), B(ω) from Frank close-fit solutions at ``n_frequencies`` frequencies log-spaced in
  ξ = ω² a / g (a the larger half-dimension) over ``xi_range``, and A∞ from the
  infinite-frequency solve (:func:`~floatline.hydro2d.solver.infinite_frequency_coefficients`);
* K̂ is fitted by a sum of first-order terms with poles common to all immersions and modes,

      K̂(s) ≈ Σ_k [ r_k / (s − p_k) + r̄_k / (s − p̄_k) ],   K(τ) = Σ_k 2 Re(r_k e^{p_k τ}),

  the poles p_k = |p_k| (−ζ + i√(1 − ζ²)) log-spaced in |p_k| from a fifth of the lowest to
  twice the highest fitted frequency, the residues r_k by least squares on the real and
  imaginary parts (columns scaled to unit norm, a ridge of 1e-9 against cancelling
  residues) with the section's radiation passive: Re K̂(iω) = B_ii(ω) ≥ 0 at 800
  frequencies from a thousandth of the band's start to a hundred times its end, for the
  diagonal modes (least squares with linear inequality constraints, Lawson & Hanson 1974).
  Unconstrained, the fit was free to give negative damping outside the band, and a freely
  floating section's sway grew. Below the band the data are continued with B linear to
  zero and A constant (8 samples from a third to a fiftieth of the band's start), so that
  K̂(0) ≈ 0; there the 2D heave added mass really grows like ln(1/ω), at periods far beyond
  the sea's for any section of a floating line (the band starts at ξ = 0.002). Above the
  band the rational function continues with B → 0 and A → A∞ like 1/ω²;
* the residues are interpolated in Z_rel between the knots by cubic Hermite pieces (the
  poles do not depend
  on Z_rel), so the memory's states do not depend on the immersion at all: per sub-element
  and mode, I_k(t) = ∫_0^∞ e^{p_k τ} ẋ(t − τ) dτ obeys İ_k = p_k I_k + ẋ, and the force is
  −Σ_k 2 Re(r_k(Z_rel) I_k). :func:`recursion_weights` advances the states over a time step.

The fit's accuracy per knot and mode is stored (``fit_error``); the tests hold it and the
Kramers–Kronig consistency of the data (``tests/test_hydro2d_memory.py``).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.constants import DEFAULTS
from floatline.hydro2d.interpolate import cubic_pieces, three_point_slopes
from floatline.hydro2d.solver import _outline_of, infinite_frequency_coefficients
from floatline.hydro2d.table import ImmersionTable

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: The mode pairs, as columns (added mass, damping) of the tables' coefficient order.
MODES = ("22", "33", "44", "24")
_A_COLUMN = (0, 1, 2, 3)
_B_COLUMN = (4, 5, 6, 7)

#: Default band of the fit in ξ = ω² a / g, frequencies, poles and their damping ratio.
XI_RANGE = (0.002, 12.0)
#: The lowest pole and the lowest continuation sample, as fractions of the band's start.
LOWEST_POLE = 0.2
LOW_CONTINUATION = 0.02
N_FREQUENCIES = 64
N_POLES = 24
POLE_DAMPING = 0.5
RIDGE = 1e-9


def _basis(omega: FloatArray, poles: ComplexArray) -> ComplexArray:
    """K̂(iω) per unit Re r_k and per unit Im r_k: (n_w, 2 n_p)."""
    s = 1j * omega[:, None]
    direct = 1.0 / (s - poles[None, :])
    mirror = 1.0 / (s - np.conj(poles)[None, :])
    return np.concatenate([direct + mirror, 1j * (direct - mirror)], axis=1)


def fit_residues(omega: FloatArray, transfer: ComplexArray, poles: ComplexArray,
                 ridge: float = RIDGE) -> tuple[ComplexArray, ComplexArray]:
    """Residues (m, n_p) of the common ``poles`` that fit ``transfer`` (m, n_w) at ``omega``
    (n_w,) by least squares, and the fitted transfer (m, n_w). Each row is scaled by its
    largest modulus (so the ridge acts alike on large and small rows); a zero row gives
    zero residues."""
    phi = _basis(omega, poles)
    mat = np.vstack([phi.real, phi.imag])
    cols = np.linalg.norm(mat, axis=0)
    mn = mat / cols
    normal = mn.T @ mn + ridge * np.eye(mn.shape[1])
    scale = np.max(np.abs(transfer), axis=1)
    safe = np.where(scale > 0.0, scale, 1.0)
    rhs = np.vstack([transfer.real.T, transfer.imag.T]) / safe  # (2 n_w, m)
    x = np.linalg.solve(normal, mn.T @ rhs) / cols[:, None] * safe  # (2 n_p, m)
    x[:, scale == 0.0] = 0.0
    n_p = poles.size
    residues = (x[:n_p] + 1j * x[n_p:]).T
    fitted = (phi @ x).T
    return residues, fitted


def _least_squares_inequality(e: FloatArray, f: FloatArray, g: FloatArray,
                              h: FloatArray) -> FloatArray:
    """min ‖E x − f‖ subject to G x ≥ h, E of full column rank (Lawson & Hanson 1974,
    ch. 23: the problem turned to least distance, solved by non-negative least squares)."""
    from scipy.optimize import nnls

    u, sv, vt = np.linalg.svd(e, full_matrices=False)
    gt = (g @ vt.T) / sv  # G V S⁻¹
    ft = u.T @ f
    ht = h - gt @ ft
    n = gt.shape[1]
    ep = np.vstack([gt.T, ht[None, :]])
    fp = np.zeros(n + 1)
    fp[-1] = 1.0
    coef, _ = nnls(ep, fp, maxiter=20 * ep.shape[1])
    r = ep @ coef - fp
    if abs(r[-1]) < 1e-14:  # pragma: no cover - G x >= 0 always has x = 0
        raise RuntimeError("the passivity constraints of the memory fit are incompatible")
    z = -r[:n] / r[-1]
    return np.asarray(vt.T @ ((z + ft) / sv))


def fit_passive_residues(omega: FloatArray, transfer: ComplexArray, poles: ComplexArray,
                         check: FloatArray, passive: NDArray[np.bool_],
                         ridge: float = RIDGE) -> tuple[ComplexArray, ComplexArray]:
    """As :func:`fit_residues`, with Re K̂(iω) ≥ 0 at the frequencies ``check`` for the rows
    where ``passive`` (the diagonal modes: a section's radiation absorbs energy at every
    frequency, B_ii ≥ 0); least squares with linear inequality constraints."""
    phi = _basis(omega, poles)
    mat = np.vstack([phi.real, phi.imag])
    cols = np.linalg.norm(mat, axis=0)
    n_x = mat.shape[1]
    e = np.vstack([mat / cols, math.sqrt(ridge) * np.eye(n_x)])
    g = _basis(check, poles).real / cols
    n_p = poles.size
    residues = np.zeros((transfer.shape[0], n_p), dtype=complex)
    for row in range(transfer.shape[0]):
        scale = float(np.max(np.abs(transfer[row])))
        if scale == 0.0:
            continue
        f = np.concatenate([transfer[row].real, transfer[row].imag, np.zeros(n_x)]) / scale
        if passive[row]:
            x = _least_squares_inequality(e, f, g, np.zeros(check.size))
        else:
            x = np.linalg.lstsq(e, f, rcond=None)[0]
        x = x / cols * scale
        residues[row] = x[:n_p] + 1j * x[n_p:]
    fitted = np.sum(residues[:, None, :] / (1j * omega[None, :, None] - poles)
                    + np.conj(residues)[:, None, :]
                    / (1j * omega[None, :, None] - np.conj(poles)), axis=-1)
    return residues, fitted


def recursion_weights(poles: ComplexArray, h: float) -> tuple[ComplexArray, ComplexArray,
                                                                ComplexArray]:
    """(e^{p h}, β, α) such that I(t + h) = e^{p h} I(t) + β ẋ(t) + α ẋ(t + h) is exact for
    İ = p I + ẋ with ẋ linear over the step (the trapezoidal velocity of Newmark's rule).

    With E = (e^{ph} − 1)/p: α = (E − h)/(p h), β = E − α (series in ph for |ph| < 1e-2).
    """
    x = poles * h
    e = np.exp(x)
    small = np.abs(x) < 1e-2
    with np.errstate(divide="ignore", invalid="ignore"):
        big_e = np.where(small, 0.0, (e - 1.0) / poles)
        alpha = np.where(small, 0.0, (big_e - h) / x)
    series_e = h * (1.0 + x * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x / 120.0))))
    series_a = h * (0.5 + x * (1.0 / 6.0 + x * (1.0 / 24.0 + x * (1.0 / 120.0 + x / 720.0))))
    big_e = np.where(small, series_e, big_e)
    alpha = np.where(small, series_a, alpha)
    return e, big_e - alpha, alpha


@dataclass(frozen=True, eq=False)
class RadiationMemory:
    """A∞(Z_rel) and the retardation functions K(τ, Z_rel) of one section (module notes).

    Build with :meth:`build`. Attributes: ``z_rel`` (n_z,) knots [m]; ``omega`` (n_w,) the
    fitted frequencies [rad/s]; ``infinite`` (n_z, 4) A∞ of :data:`MODES` [SI];
    ``poles`` (n_p,) [1/s]; ``residues`` (n_z, 4, n_p) [SI/s]; ``fit_error`` (n_z, 4): the
    largest misfit over the fitted frequencies of A and of B, each over its own largest
    value (for 24 over that of √(22·44)); ``data``: the Frank table over frequency.
    """

    z_rel: FloatArray
    omega: FloatArray
    infinite: FloatArray
    poles: ComplexArray
    residues: ComplexArray
    fit_error: FloatArray
    data: ImmersionTable

    @classmethod
    def build(
        cls,
        section: object,
        rho: float = DEFAULTS.water_density,
        g: float = DEFAULTS.gravity,
        n_segments: int = 40,
        n_immersions: int = 64,
        cache_dir: str | os.PathLike[str] | None = None,
        xi_range: tuple[float, float] = XI_RANGE,
        n_frequencies: int = N_FREQUENCIES,
        n_poles: int = N_POLES,
        pole_damping: float = POLE_DAMPING,
    ) -> RadiationMemory:
        """Frank solutions over frequency and immersion (cached on disk as any table), the
        infinite-frequency added mass per knot and the common-pole fit."""
        lo, hi = (float(v) for v in xi_range)
        if not (0.0 < lo < hi):
            raise ValueError(f"xi_range = {xi_range!r}: expected 0 < low < high")
        if int(n_frequencies) != n_frequencies or n_frequencies < 8:
            raise ValueError(f"n_frequencies = {n_frequencies!r}: expected an integer >= 8")
        if int(n_poles) != n_poles or n_poles < 2:
            raise ValueError(f"n_poles = {n_poles!r}: expected an integer >= 2")
        if not 0.0 < pole_damping < 1.0:
            raise ValueError(f"pole_damping = {pole_damping!r}: expected in (0, 1)")
        outline = _outline_of(section)
        a = 0.5 * max(2.0 * float(outline[:, 0].max()), float(np.ptp(outline[:, 1])))
        omega = np.sqrt(np.geomspace(lo, hi, int(n_frequencies)) * g / a)
        # no extra segments near the submergence transition: there the coefficients swing
        # with frequency faster than any fit of the whole band follows (the fit's error is
        # stored), and 64 frequencies of them would cost five times the table
        data = ImmersionTable.build(section, omega, rho=rho, n_segments=n_segments,
                                    n_immersions=n_immersions, cache_dir=cache_dir, g=g,
                                    transition_segments=1.0)
        z = data.z_rel
        infinite = np.zeros((z.size, 4))
        for iz, zk in enumerate(z):
            c = infinite_frequency_coefficients(outline, float(zk), rho, n_segments)
            infinite[iz] = [float(getattr(c, "a" + m)) for m in MODES]
        mags = np.geomspace(LOWEST_POLE * omega[0], 2.0 * omega[-1], int(n_poles))
        poles = mags * (-pole_damping + 1j * math.sqrt(1.0 - pole_damping**2))
        a_w = data.values[:, :, list(_A_COLUMN)]  # (n_w, n_z, 4)
        b_w = data.values[:, :, list(_B_COLUMN)]
        transfer = b_w + 1j * omega[:, None, None] * (a_w - infinite[None])
        # below the band: B linear to zero at ω = 0, A kept at its value at the band's start
        # (the 2D heave added mass grows like ln(1/ω) there, sway's tends to a constant);
        # without these the fit is free below the band and can give negative damping there
        low = omega[0] * np.geomspace(LOW_CONTINUATION, 1.0 / 3.0, 8)
        below = (b_w[0][None] * (low / omega[0])[:, None, None]
                 + 1j * low[:, None, None] * (a_w[0] - infinite)[None])
        w_fit = np.concatenate([low, omega])
        rows = np.moveaxis(np.concatenate([below, transfer]), 0, -1).reshape(-1, w_fit.size)
        check = omega[0] * np.geomspace(1e-3, 100.0 * omega[-1] / omega[0], 800)
        passive = np.tile(np.array([True, True, True, False]), z.size)  # 22, 33, 44; not 24
        residues, fitted = fit_passive_residues(w_fit, rows, poles, check, passive)
        residues = residues.reshape(z.size, 4, -1)
        fitted = fitted.reshape(z.size, 4, -1)[:, :, low.size:]
        error = _fit_error(omega, a_w, b_w, infinite, fitted)
        return cls(z, omega, infinite, poles, residues, error, data)

    # ------------------------------------------------------------------ evaluation
    @cached_property
    def residue_cubics(self) -> ComplexArray:
        """Per-interval cubic pieces of the residues in t = (Z − Z_i)/h_i,
        (n_z − 1, 4 powers, 4 modes, n_p): cubic Hermite with three-point slopes, which are
        linear in the knot values, so that interpolating the residues is interpolating K̂
        itself (a limiter acting on each residue, as PCHIP's, would not be)."""
        return cubic_pieces(self.z_rel, self.residues,
                            three_point_slopes(self.z_rel, self.residues))

    def residues_at(self, z_rel: ArrayLike) -> ComplexArray:
        """r_k of every mode at ``z_rel`` (…, 4, n_p), cubic Hermite between the knots; zero
        dry (and for NaN), the deepest knot's below the grid."""
        z = np.asarray(z_rel, dtype=float)
        x = self.z_rel
        flat = np.clip(z.reshape(-1), x[0], x[-1])
        i = np.clip(np.searchsorted(x, flat, side="right") - 1, 0, x.size - 2)
        t = ((flat - x[i]) / (x[i + 1] - x[i]))[:, None, None]
        c = self.residue_cubics[i]
        r = c[:, 0] + t * (c[:, 1] + t * (c[:, 2] + t * c[:, 3]))
        r[~(z.reshape(-1) < x[-1])] = 0.0  # dry, or NaN (no section): no memory
        return r.reshape(z.shape + self.residues.shape[1:])

    def infinite_at(self, z_rel: ArrayLike) -> FloatArray:
        """A∞ of every mode at ``z_rel`` (…, 4) [SI], from :meth:`infinite_table`."""
        c = self.infinite_table(z_rel)
        return np.stack([np.asarray(getattr(c, "a" + m)) for m in MODES], axis=-1)

    def transfer(self, z_rel: ArrayLike, omega: ArrayLike) -> ComplexArray:
        """The fitted K̂(iω) (…, 4) at immersions and frequencies that broadcast."""
        z, w = np.broadcast_arrays(np.asarray(z_rel, dtype=float),
                                   np.asarray(omega, dtype=float))
        r = self.residues_at(z)  # (…, 4, n_p)
        s = 1j * w[..., None, None]
        p = self.poles
        return np.sum(r / (s - p) + np.conj(r) / (s - np.conj(p)), axis=-1)

    def coefficients(self, z_rel: ArrayLike, omega: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """(A(ω), B(ω)) (…, 4) of the fit: A∞ + Im K̂/ω and Re K̂ [SI]."""
        k = self.transfer(z_rel, omega)
        w = np.asarray(omega, dtype=float)[..., None]
        z = np.broadcast_to(np.asarray(z_rel, dtype=float), k.shape[:-1])
        return self.infinite_at(z) + k.imag / w, k.real

    def kernel(self, z_rel: float, tau: ArrayLike) -> FloatArray:
        """K(τ) (n_τ, 4) at one immersion [SI/s]: Σ_k 2 Re(r_k e^{p_k τ})."""
        r = self.residues_at(float(z_rel))  # (4, n_p)
        tau_a = np.asarray(tau, dtype=float).reshape(-1)
        e = np.exp(np.outer(tau_a, self.poles))  # (n_τ, n_p)
        return 2.0 * np.real(e @ r.T)

    @cached_property
    def _infinite(self) -> ImmersionTable:
        values = np.zeros((1, self.z_rel.size, 8))
        values[0, :, list(_A_COLUMN)] = self.infinite.T
        d = self.data
        return ImmersionTable(self.z_rel, np.array([np.inf]), values, d.outline, d.rho, d.g,
                              d.n_segments, False, d.key + "-infinite", d.deep_depth)

    def infinite_table(self, z_rel: ArrayLike | None = None) -> Any:
        """A∞ (and B = 0) as an :class:`ImmersionTable` on the same knots (PCHIP in Z_rel,
        as every table); with ``z_rel``, its coefficients there."""
        if z_rel is None:
            return self._infinite
        return self._infinite(z_rel)


def _fit_error(omega: FloatArray, a_w: FloatArray, b_w: FloatArray, infinite: FloatArray,
               fitted: ComplexArray) -> FloatArray:
    """Largest misfit of A and of B over frequency, each over its largest value (the 24
    coupling over √(22·44)), per knot and mode (n_z, 4); 0 where the data are zero."""
    a_fit = infinite[:, :, None] + np.moveaxis(fitted.imag, -1, -1) / omega
    b_fit = fitted.real
    a_d = np.moveaxis(a_w, 0, -1)  # (n_z, 4, n_w)
    b_d = np.moveaxis(b_w, 0, -1)
    peak_a = np.max(np.abs(a_d), axis=-1)
    peak_b = np.max(np.abs(b_d), axis=-1)
    peak_a[:, 3] = np.sqrt(peak_a[:, 0] * peak_a[:, 2])
    peak_b[:, 3] = np.sqrt(peak_b[:, 0] * peak_b[:, 2])
    err_a = np.max(np.abs(a_fit - a_d), axis=-1)
    err_b = np.max(np.abs(b_fit - b_d), axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ra = np.where(peak_a > 0.0, err_a / peak_a, 0.0)
        rb = np.where(peak_b > 0.0, err_b / peak_b, 0.0)
    return np.maximum(ra, rb)
