"""Detection of the irregular frequencies of the plain source method.

A source distribution on the hull of a surface-piercing section also generates a potential
inside the section, bounded by the hull (where it equals the exterior potential) and the
interior water line (where G imposes the free-surface condition ∂φ/∂z = Kφ). At the
eigenvalues K* of that interior problem (Dirichlet on the hull, free-surface condition on
the interior water line) a source density with no exterior effect exists and the plain
system matrix is singular: the computed coefficients show spikes there. For a rectangle of
breadth B and draft T the eigenfunctions are sin(nπ(y + B/2)/B) sinh(nπ(z + T)/B), so

    K*_n = (nπ/B) coth(nπT/B),     n = 1, 3, … symmetric (heave), n = 2, 4, … sway/roll.

This module finds them as the minima over K of the smallest singular value of the plain
(lid-free) matrices; :mod:`floatline.hydro2d.solver` removes them with the impedance lid.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from floatline.hydro2d.contour import Wetting, wet_contour
from floatline.hydro2d.influence import wave_influence
from floatline.hydro2d.solver import _Geometry, _outline_of, _rankine, discretise_contour

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class IrregularFrequency:
    """One irregular wave number of the plain source method.

    Attributes
    ----------
    k : float
        Wave number K* = ω*²/g [1/m].
    symmetric : bool
        True for the symmetric (heave) system, False for the antisymmetric (sway, roll) one.
    singular_value : float
        Smallest singular value of the plain matrix there [-] (0 for an exact eigenvalue;
        small but finite with a finite number of segments).
    """

    k: float
    symmetric: bool
    singular_value: float


def _smallest_singular_value(geo: _Geometry, k: float, eps: float) -> float:
    disc = geo.disc
    nh = disc.n_hull
    ny, nz = disc.normals[:, 0:1], disc.normals[:, 1:2]
    _, wy_d, wz_d = wave_influence(disc.points, disc.segments, k, potential=False)
    _, wy_m, wz_m = wave_influence(disc.points, disc.segments.mirrored(), k, potential=False)
    assert wy_d is not None and wz_d is not None and wy_m is not None and wz_m is not None
    mat = (geo.gn_d + ny * wy_d + nz * wz_d) + eps * (geo.gn_m + ny * wy_m + nz * wz_m)
    return float(np.linalg.svd(mat[:nh, :nh], compute_uv=False)[-1])


def irregular_frequencies(
    section_or_outline: object,
    z_rel: float,
    k_max: float,
    n_segments: int = 40,
    n_scan: int = 200,
) -> list[IrregularFrequency]:
    """Irregular wave numbers K* <= ``k_max`` [1/m] of a section piercing the surface.

    Scans the smallest singular value of the plain symmetric and antisymmetric matrices on
    ``n_scan`` wave numbers in (0, k_max], keeps the local minima that are deep (below a
    tenth of the median over the scan) and refines each by a bounded scalar minimisation.
    Returns them sorted by K; empty for a dry or submerged section (a closed contour has
    none).
    """
    from scipy.optimize import minimize_scalar  # here: scipy.optimize costs 0.45 s to import

    outline = _outline_of(section_or_outline)
    contour = wet_contour(outline, float(z_rel))
    if contour.wetting is not Wetting.PIERCING:
        return []
    if not (np.isfinite(k_max) and k_max > 0):
        raise ValueError(f"k_max = {k_max!r} 1/m: expected a positive wave number")
    geo = _rankine(discretise_contour(contour, n_segments, remove_irregular=False))
    ks = np.linspace(k_max / n_scan, k_max, n_scan)
    found: list[IrregularFrequency] = []
    for eps, symmetric in ((1.0, True), (-1.0, False)):
        sv = np.array([_smallest_singular_value(geo, float(k), eps) for k in ks])
        threshold = 0.1 * float(np.median(sv))
        for i in range(1, n_scan - 1):
            if sv[i] < sv[i - 1] and sv[i] <= sv[i + 1] and sv[i] < threshold:
                res = minimize_scalar(
                    lambda k, e=eps: _smallest_singular_value(geo, k, e),
                    bounds=(float(ks[i - 1]), float(ks[i + 1])),
                    method="bounded",
                    options={"xatol": 1e-7 * k_max},
                )
                found.append(IrregularFrequency(float(res.x), symmetric, float(res.fun)))
    return sorted(found, key=lambda f: f.k)
