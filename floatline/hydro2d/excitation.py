"""The exact linear 2D wave exciting force, from the radiation potentials (Haskind relation).

A deep-water wave of unit amplitude travelling in the section plane, η = Re[e^{i(±K y − ωt)}],
has the incident potential φ_0 = −(i g/ω) e^{Kz} e^{±iKy} (time factor e^{−iωt}, as the
radiation solution of :mod:`floatline.hydro2d.solver`). The force of its pressure
p = iωρ(φ_0 + φ_7) on the section, with the diffraction potential φ_7 never solved for,
follows from the radiation potentials φ_j by Green's theorem (Haskind 1957; Newman 1962):

    X_j = −iωρ ∫_S (φ_0 n_j − φ_j ∂φ_0/∂n) dl,

over the whole wetted contour (the solved starboard half and its mirror, on which φ_j and
n_j of sway and roll change sign), n into the fluid, j = sway, heave, roll about the section
centre. Its Froude–Krylov part is −iωρ ∫ φ_0 n_j dl, the rest the diffraction.

Checks (``tests/test_hydro2d_excitation.py``): the 2D Haskind–Newman relation
B_jj = ω |X_j|² / (ρ g²) for a symmetric section (its damping from the radiation solution,
its exciting force from this integral), and, in long waves, the long-wave approximation
ρ g b_w − ω²(ρA_S + A33) − iωB33 of the heave force.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from floatline.constants import DEFAULTS
from floatline.hydro2d.solver import solve_radiation

ComplexArray = NDArray[np.complex128]
FloatArray = NDArray[np.float64]

#: Parity of the sway, heave and roll potentials and normals on the mirrored half.
_PARITY = np.array([-1.0, 1.0, -1.0])


def exciting_force(
    section_or_outline: object,
    z_rel: float,
    omega: float | Sequence[float] | FloatArray,
    rho: float = DEFAULTS.water_density,
    g: float = DEFAULTS.gravity,
    n_segments: int = 40,
    direction: int = 1,
    froude_krylov: bool = False,
) -> ComplexArray:
    """X_j per unit wave amplitude (n_ω, 3) over (sway, heave, roll) [N/m, N/m, N m/m] of the
    upright section at ``z_rel`` in a wave travelling toward +y (``direction`` 1) or −y (−1)
    in the section plane; the force is Re[X e^{−iωt}] for the elevation Re[e^{i(±Ky − ωt)}]
    at the section centre. ``froude_krylov``: the incident-wave pressure's part alone.
    A dry section gives zeros."""
    if direction not in (1, -1):
        raise ValueError(f"direction = {direction!r}: expected 1 (toward +y) or -1")
    om = np.atleast_1d(np.asarray(omega, dtype=float))
    sols = solve_radiation(section_or_outline, z_rel, om, rho, g, n_segments)
    out = np.zeros((om.size, 3), dtype=complex)
    for iw, sol in enumerate(sols):
        disc = sol.disc
        nh = disc.n_hull
        y, z = disc.points[:nh, 0], disc.points[:nh, 1]  # water-line frame, z <= 0
        ny, nz = disc.normals[:, 0], disc.normals[:, 1]
        normals = disc.mode_normals()
        k, w = sol.k, float(om[iw])
        total = np.zeros(3, dtype=complex)
        for side in (1.0, -1.0):  # the solved half, then its mirror y -> -y
            phi0 = -(1j * g / w) * np.exp(k * z) * np.exp(1j * direction * k * side * y)
            parity = np.ones(3) if side > 0.0 else _PARITY
            integrand = phi0[None] * normals
            if not froude_krylov:
                dphi0 = phi0 * k * (1j * direction * side * ny + nz)
                integrand = integrand - sol.phi * dphi0[None]
            total += parity * (integrand * disc.lengths[None]).sum(axis=1)
        out[iw] = -1j * w * rho * total
    return out
