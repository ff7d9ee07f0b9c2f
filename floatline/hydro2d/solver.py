"""Frank's (1967) close-fit source method for one immersion of a symmetric section.

The radiation potential of mode j (unit velocity amplitude, ``Re[φ_j e^{−iωt}]``) is a
distribution of pulsating sources of constant strength σ_k on each of the N straight
segments of the immersed half contour, with their images across the centre line::

    φ_j(P) = Σ_k σ_k [ ∫_k G(P; q) dl + ε ∫_k' G(P; q) dl ],

ε = +1 for heave (symmetric), −1 for sway and roll (antisymmetric), k' the mirror of
segment k, G the deep-water Green function of :mod:`floatline.hydro2d.green`. The body
condition ``∂φ_j/∂n = n_j`` at the segment mid-points (n out of the body into the fluid,
n_2 = n_y, n_3 = n_z, n_4 = y n_z − z n_y about the section centre) gives N complex linear
equations; the self-influence of a segment on its own mid-point is π σ_k (fluid side).

Irregular frequencies (``remove_irregular=True``, the default): when the section pierces
the surface, M further source segments are put on the interior water line (the lid between
the two water-line points, an extended boundary condition in the spirit of Ohmatsu 1975 and
Kleinman 1982) and at their mid-points the interior potential must satisfy the impedance
condition

    ∂φ/∂z − (K + iα w(y)) φ = 0,     α = 2/b_w,  w = 1 − (2y/b_w)²

(equivalently σ_lid = −iαwφ/2π, since (∂/∂z − K)G = −2πδ for a source on z = 0). Green's
identity for a homogeneous interior solution ψ gives ∫|∇ψ|² = ∫_lid (K + iαw)|ψ|²; its
imaginary part forces ψ = 0 and then ∂ψ/∂z = 0 on the lid, so ψ ≡ 0: no interior
eigenvalues remain and the exterior solution is unchanged. w vanishes at the water line,
where the condition therefore matches the hull data and the sources stay regular (a
Dirichlet lid φ = 0 or a rigid lid ∂φ/∂z = 0 do not, and converge badly; docs/hydro2d.md).

The curvature correction of :func:`floatline.hydro2d.influence.curvature_correction` is
added to the hull–hull normal-derivative block; it makes the method second order on smooth
contours.

Pressure ``p = −ρ ∂Φ/∂t = Re[iωρ φ e^{−iωt}]``; the force on the structure in direction i
from mode j is ``F_ij = −∫ p n_i dl = −iωρ ∫ φ_j n_i dl`` (integral over the whole wetted
contour, twice the half contour, one-point rule per segment). With the radiation force
``−(A v̈ + B v̇)`` (Ormberg 1991) this gives

    A_ij = −ρ Re ∫ φ_j n_i dl,        B_ij = −ωρ Im ∫ φ_j n_i dl.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.constants import DEFAULTS
from floatline.hydro2d.contour import (
    CORNER_ANGLE,
    MIN_SEGMENTS,
    WetContour,
    Wetting,
    check_half_outline,
    discretise,
    end_grading,
    lid_nodes,
    waterline_angle,
    wet_contour,
)
from floatline.hydro2d.influence import (
    Segments,
    curvature_correction,
    rankine_influence,
    wave_influence,
)

FloatArray = NDArray[np.float64]
ComplexArray = NDArray[np.complex128]

#: Names of the coefficient fields, in table order.
COEFFICIENT_NAMES: tuple[str, ...] = (
    "a22", "a33", "a44", "a24", "b22", "b33", "b44", "b24",
)

#: Lid segments per hull segment, in proportion of water-line half-breadth to wetted length.
LID_RATIO = 0.5


@dataclass(frozen=True, eq=False)
class Coefficients:
    """2D added mass and potential damping per unit length (Ormberg 1991).

    Radiation force and moment on the structure: ``−(A v̈ + B v̇)`` in local sway (y, i2),
    heave (z, i3) and roll (about local x through the section centre, right-handed y→z).

    Attributes
    ----------
    a22, a33 : ndarray
        Sway and heave added mass [kg/m].
    a44 : ndarray
        Roll added moment of inertia [kg m].
    a24 : ndarray
        Sway force per unit roll acceleration [kg]; a42 is its reciprocal partner (roll
        moment per unit sway acceleration), equal by Green's theorem.
    b22, b33 : ndarray
        Sway and heave potential damping [kg/(m s)].
    b44 : ndarray
        Roll damping [kg m/s].
    b24 : ndarray
        Sway–roll damping coupling [kg/s]; b42 its reciprocal partner.
    """

    a22: FloatArray
    a33: FloatArray
    a44: FloatArray
    a24: FloatArray
    b22: FloatArray
    b33: FloatArray
    b44: FloatArray
    b24: FloatArray
    a42: FloatArray
    b42: FloatArray

    def stack(self) -> FloatArray:
        """The eight coefficients of :data:`COEFFICIENT_NAMES` stacked on a last axis."""
        return np.stack([np.asarray(getattr(self, n), dtype=float) for n in COEFFICIENT_NAMES],
                        axis=-1)

    @classmethod
    def from_stack(cls, values: FloatArray) -> Coefficients:
        """Inverse of :meth:`stack` (a42 = a24, b42 = b24)."""
        fields = {n: values[..., i] for i, n in enumerate(COEFFICIENT_NAMES)}
        return cls(**fields, a42=fields["a24"], b42=fields["b24"])


@dataclass(frozen=True)
class Discretisation:
    """Segments of one immersion, in the water-line frame (z_w = z + Z_rel)."""

    contour: WetContour
    segments: Segments  # hull segments first, then lid segments
    n_hull: int
    points: FloatArray  # collocation mid-points, hull then lid (n, 2)
    normals: FloatArray  # outward normals at the hull mid-points (n_hull, 2)
    lengths: FloatArray  # hull segment lengths (n_hull,)

    @property
    def n_lid(self) -> int:
        return len(self.segments.start) - self.n_hull

    def mode_normals(self) -> FloatArray:
        """Generalised normals (3, n_hull) of sway, heave and roll about the section centre."""
        y = self.points[: self.n_hull, 0]
        z = self.points[: self.n_hull, 1] - self.contour.z_rel  # section coordinates
        ny, nz = self.normals[:, 0], self.normals[:, 1]
        return np.stack([ny, nz, y * nz - z * ny])


def discretise_contour(
    contour: WetContour, n_segments: int, remove_irregular: bool = True
) -> Discretisation:
    """Split an immersed contour into ``n_segments`` hull segments (and a lid if piercing)."""
    hull = discretise(contour.points, n_segments,
                      end_power=end_grading(waterline_angle(contour)))
    if contour.wetting is Wetting.PIERCING:
        hull[-1, 1] = 0.0
    n_hull = len(hull) - 1
    nodes = hull
    start = np.arange(n_hull)
    end = np.arange(1, n_hull + 1)
    d = np.diff(hull, axis=0)
    lengths = np.hypot(d[:, 0], d[:, 1])
    half_wl = contour.half_waterline
    if remove_irregular and contour.wetting is Wetting.PIERCING and half_wl > 1e-9 * lengths.sum():
        n_lid = int(np.clip(round(LID_RATIO * n_hull * half_wl / lengths.sum()), 2, n_hull))
        lid = lid_nodes(half_wl, n_lid)
        nodes = np.vstack([hull, lid[1:]])
        lid_index = np.concatenate([[n_hull], n_hull + 1 + np.arange(n_lid)])
        start = np.concatenate([start, lid_index[:-1]])
        end = np.concatenate([end, lid_index[1:]])
    segments = Segments(nodes, start, end)
    points = 0.5 * (segments.a + segments.b)
    normals = np.column_stack([d[:, 1], -d[:, 0]]) / lengths[:, None]
    return Discretisation(contour, segments, n_hull, points, normals, lengths)


@dataclass(frozen=True)
class _Geometry:
    """Frequency-independent influence (Rankine parts) of one discretisation."""

    disc: Discretisation
    pot_d: FloatArray
    gn_d: FloatArray
    pot_m: FloatArray
    gn_m: FloatArray


def _rankine(disc: Discretisation) -> _Geometry:
    nh = disc.n_hull
    rows = np.arange(nh)
    pot_d, gy_d, gz_d = rankine_influence(disc.points, disc.segments, (rows, rows))
    pot_m, gy_m, gz_m = rankine_influence(disc.points, disc.segments.mirrored())
    ny, nz = disc.normals[:, 0:1], disc.normals[:, 1:2]
    gn_d = np.vstack([ny * gy_d[:nh] + nz * gz_d[:nh], gz_d[nh:]])
    gn_m = np.vstack([ny * gy_m[:nh] + nz * gz_m[:nh], gz_m[nh:]])
    hull = disc.segments.nodes[: nh + 1]
    gn_d[:nh, :nh] += curvature_correction(hull, CORNER_ANGLE)
    return _Geometry(disc, pot_d, gn_d, pot_m, gn_m)


@dataclass(frozen=True, eq=False)
class RadiationSolution:
    """Source strengths and hull potentials of the three modes at one frequency.

    Attributes
    ----------
    disc : Discretisation
        The segments.
    omega : float
        Frequency ω [rad/s]; ``k`` = ω²/g [1/m].
    sigma : ndarray (3, n_hull + n_lid)
        Source strengths of sway, heave, roll [m/s per unit velocity].
    phi : ndarray (3, n_hull)
        Potentials at the hull mid-points [m²/s per unit velocity].
    coefficients : Coefficients
        The added mass and damping (scalars) [SI, per unit length].
    """

    disc: Discretisation
    omega: float
    k: float
    rho: float
    sigma: ComplexArray
    phi: ComplexArray
    coefficients: Coefficients

    def potential(self, points: ArrayLike) -> ComplexArray:
        """φ of sway, heave, roll (3, n) at fluid points (n, 2) in the water-line frame [m]."""
        pts = np.atleast_2d(np.asarray(points, dtype=float))
        segs = self.disc.segments
        out = np.empty((3, len(pts)), dtype=complex)
        mirror = segs.mirrored()
        w_d = wave_influence(pts, segs, self.k, gradient=False)[0]
        w_m = wave_influence(pts, mirror, self.k, gradient=False)[0]
        assert w_d is not None and w_m is not None
        p_d = rankine_influence(pts, segs)[0] + w_d
        p_m = rankine_influence(pts, mirror)[0] + w_m
        for eps, modes in ((-1.0, (0, 2)), (1.0, (1,))):
            mat = p_d + eps * p_m
            for j in modes:
                out[j] = mat @ self.sigma[j]
        return out


def lid_alpha(disc: Discretisation) -> FloatArray:
    """α w(y) [1/m] at the lid mid-points: α = 1/(b_w/2), w = 1 − (2y/b_w)²."""
    y = disc.points[disc.n_hull :, 0]
    half = disc.contour.half_waterline
    if len(y) == 0:
        return np.zeros(0)
    return (1.0 - (y / half) ** 2) / half


def _solve(geo: _Geometry, omega: float, k: float, rho: float) -> RadiationSolution:
    disc = geo.disc
    nh = disc.n_hull
    segs = disc.segments
    wp_d, wy_d, wz_d = wave_influence(disc.points, segs, k)
    wp_m, wy_m, wz_m = wave_influence(disc.points, segs.mirrored(), k)
    assert wp_d is not None and wy_d is not None and wz_d is not None
    assert wp_m is not None and wy_m is not None and wz_m is not None
    ny, nz = disc.normals[:, 0:1], disc.normals[:, 1:2]
    pot_d = geo.pot_d + wp_d
    pot_m = geo.pot_m + wp_m
    # hull rows: normal derivative; lid rows: the impedance condition (∂/∂z − K − iαw)φ = 0
    impedance = k + 1j * lid_alpha(disc)
    gn_d = np.asarray(
        geo.gn_d + np.vstack([ny * wy_d[:nh] + nz * wz_d[:nh], wz_d[nh:]]), dtype=complex
    )
    gn_m = np.asarray(
        geo.gn_m + np.vstack([ny * wy_m[:nh] + nz * wz_m[:nh], wz_m[nh:]]), dtype=complex
    )
    gn_d[nh:] -= impedance[:, None] * pot_d[nh:]
    gn_m[nh:] -= impedance[:, None] * pot_m[nh:]
    normals = disc.mode_normals()
    n_tot = len(segs.start)
    rhs = np.zeros((n_tot, 3), dtype=complex)
    rhs[:nh] = normals.T
    sigma = np.empty((3, n_tot), dtype=complex)
    phi = np.empty((3, nh), dtype=complex)
    for eps, modes in ((-1.0, [0, 2]), (1.0, [1])):
        mat = gn_d + eps * gn_m
        sol = np.linalg.solve(mat, rhs[:, modes])
        sigma[modes] = sol.T
        phi[modes] = ((pot_d + eps * pot_m)[:nh] @ sol).T
    # I[i, j] = ∫ φ_j n_i dl over the whole contour (twice the half).
    integral = 2.0 * (normals * disc.lengths) @ phi.T
    a = -rho * integral.real
    b = -omega * rho * integral.imag
    coeffs = Coefficients(
        a22=a[0, 0], a33=a[1, 1], a44=a[2, 2], a24=a[0, 2],
        b22=b[0, 0], b33=b[1, 1], b44=b[2, 2], b24=b[0, 2],
        a42=a[2, 0], b42=b[2, 0],
    )
    return RadiationSolution(disc, omega, k, rho, sigma, phi, coeffs)


def _check_omega(omega: ArrayLike) -> FloatArray:
    om = np.atleast_1d(np.asarray(omega, dtype=float))
    if om.ndim != 1 or om.size == 0:
        raise ValueError(f"omega has shape {np.shape(omega)}: expected a scalar or 1-D array")
    bad = ~(np.isfinite(om) & (om > 0.0))
    if np.any(bad):
        raise ValueError(
            f"omega = {om[bad][0]!r} rad/s: expected wave frequencies > 0 (and finite)"
        )
    return om


def _check_positive(name: str, value: float, unit: str) -> float:
    if not (np.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} = {value!r} {unit}: expected a positive finite number")
    return float(value)


def _outline_of(section_or_outline: object) -> FloatArray:
    if hasattr(section_or_outline, "half_outline"):
        return check_half_outline(section_or_outline.half_outline())  # type: ignore[attr-defined]
    return check_half_outline(section_or_outline)  # type: ignore[arg-type]


def solve_radiation(
    section_or_outline: object,
    z_rel: float,
    omega: float | Sequence[float] | FloatArray,
    rho: float = DEFAULTS.water_density,
    g: float = DEFAULTS.gravity,
    n_segments: int = 40,
    remove_irregular: bool = True,
) -> list[RadiationSolution]:
    """Solve the radiation problem at one immersion for one or more frequencies.

    Parameters
    ----------
    section_or_outline : Section or array_like (n, 2)
        A section (anything with ``half_outline()``) or its half outline (y >= 0, z) [m]
        from the keel to the top, in section coordinates.
    z_rel : float
        Height of the section centre above the still water line Z_rel [m].
    omega : float or 1-D array
        Wave frequencies ω [rad/s], > 0.
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].
    n_segments : int
        Segments on the immersed half contour (>= 4).
    remove_irregular : bool
        Add the interior water-line lid that removes irregular frequencies.

    Returns
    -------
    list of RadiationSolution, one per frequency; empty when the section is dry.
    """
    outline = _outline_of(section_or_outline)
    om = _check_omega(omega)
    if int(n_segments) != n_segments or n_segments < MIN_SEGMENTS:
        raise ValueError(
            f"n_segments = {n_segments!r}: expected an integer >= {MIN_SEGMENTS}"
        )
    rho = _check_positive("rho", rho, "kg/m^3")
    g = _check_positive("g", g, "m/s^2")
    if not np.isfinite(z_rel):
        raise ValueError(f"z_rel = {z_rel!r} m: expected a finite number")
    contour = wet_contour(outline, float(z_rel))
    if contour.wetting is Wetting.DRY:
        return []
    geo = _rankine(discretise_contour(contour, int(n_segments), remove_irregular))
    return [_solve(geo, float(w), float(w * w / g), rho) for w in om]


def frank_coefficients(
    section_or_outline: object,
    z_rel: float,
    omega: float | Sequence[float] | FloatArray,
    rho: float = DEFAULTS.water_density,
    g: float = DEFAULTS.gravity,
    n_segments: int = 40,
    remove_irregular: bool = True,
) -> Coefficients:
    """Added mass and damping of a section at one immersion (Frank close-fit).

    Same parameters as :func:`solve_radiation`. Each field of the result has the shape of
    ``omega`` (a 0-d array for a scalar); a dry section gives zeros.
    """
    shape = np.shape(omega)
    sols = solve_radiation(
        section_or_outline, z_rel, omega, rho, g, n_segments, remove_irregular
    )
    n = int(np.prod(shape)) if shape else 1
    names = (*COEFFICIENT_NAMES, "a42", "b42")
    if not sols:
        values = {name: np.zeros(shape) for name in names}
    else:
        values = {
            name: np.array([getattr(s.coefficients, name) for s in sols]).reshape(shape)
            for name in names
        }
    assert not sols or len(sols) == n
    return Coefficients(**values)


def _solve_infinite(geo: _Geometry, rho: float) -> Coefficients:
    """Added mass at ω → ∞ from the Rankine parts of one discretisation (no lid).

    As K = ω²/g → ∞ the free-surface condition ∂φ/∂z = Kφ becomes φ = 0 on z = 0, and the
    Green function (1) of :mod:`floatline.hydro2d.green` tends to its Rankine parts
    ln r − ln r' (the wave part vanishes like 1/(K|s|)): the source with its image of
    opposite sign. The potential is then real, so there is no damping.
    """
    disc = geo.disc
    nh = disc.n_hull
    if disc.n_lid:
        raise ValueError("the infinite-frequency problem takes a discretisation without lid")
    normals = disc.mode_normals()
    sigma_phi = np.empty((3, nh))
    for eps, modes in ((-1.0, [0, 2]), (1.0, [1])):
        sol = np.linalg.solve(geo.gn_d + eps * geo.gn_m, normals[modes].T)
        sigma_phi[modes] = ((geo.pot_d + eps * geo.pot_m) @ sol).T
    a = -rho * 2.0 * (normals * disc.lengths) @ sigma_phi.T
    zero = np.zeros(())
    # A24 = A42 by Green's theorem; the discrete pair differs by the discretisation error
    # (most where the coupling itself vanishes), so both get their mean, as in the tables
    a24 = np.asarray(0.5 * (a[0, 2] + a[2, 0]))
    return Coefficients(
        a22=np.asarray(a[0, 0]), a33=np.asarray(a[1, 1]), a44=np.asarray(a[2, 2]),
        a24=a24, b22=zero, b33=zero, b44=zero, b24=zero, a42=a24, b42=zero,
    )


def infinite_frequency_coefficients(
    section_or_outline: object,
    z_rel: float,
    rho: float = DEFAULTS.water_density,
    n_segments: int = 40,
) -> Coefficients:
    """The added mass A_ij(ω → ∞) of a section at one immersion (Frank close-fit with the
    free surface a node of the potential, φ = 0 on z = 0); the damping fields are zero.

    A∞ is the instantaneous part of the radiation force in Cummins' (1962) equation, and the
    added mass whose rate of change gives the water-entry (slamming) force of momentum
    theory (von Kármán 1929). For a half-immersed circle A33∞ = ρπR²/2 exactly (the image
    makes it half a circle translating in unbounded fluid).
    """
    outline = _outline_of(section_or_outline)
    if int(n_segments) != n_segments or n_segments < MIN_SEGMENTS:
        raise ValueError(
            f"n_segments = {n_segments!r}: expected an integer >= {MIN_SEGMENTS}"
        )
    rho = _check_positive("rho", rho, "kg/m^3")
    if not np.isfinite(z_rel):
        raise ValueError(f"z_rel = {z_rel!r} m: expected a finite number")
    contour = wet_contour(outline, float(z_rel))
    if contour.wetting is Wetting.DRY:
        return Coefficients(**{name: np.zeros(()) for name in (*COEFFICIENT_NAMES, "a42", "b42")})
    geo = _rankine(discretise_contour(contour, int(n_segments), remove_irregular=False))
    return _solve_infinite(geo, rho)
