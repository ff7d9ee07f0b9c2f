"""Hydrodynamic properties of a section type, and its two radiation models (Ormberg 1991).

A section type carries its geometry (:mod:`floatline.sections`), its drag coefficients and one
of two ways of giving the 2D added mass and potential damping per unit length:

* :class:`FrankRadiation` — the full model: A_ij(Z_rel), B_ij(Z_rel) from a
  Frank close-fit :class:`~floatline.hydro2d.ImmersionTable` at the wave frequency;
* :class:`MemoryRadiation` — the full model with radiation memory: A∞(Z_rel) and the
  retardation functions of Cummins' equation from Frank solutions over frequency;
* :class:`ConstantAddedMass` — the simplified approach: A_22 = ρ A_S C_my,
  A_33 = ρ A_S C_mz, no roll terms and no potential damping.

Both return the same :class:`RadiationCoefficients`, so the load model has one code path and
a fully submerged element is simply the limit A_S = A of the same formulas.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.constants import DEFAULTS
from floatline.loads.drag import SubmergenceDrag
from floatline.sections import Immersion, Section

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class RadiationCoefficients:
    """2D added mass and potential damping per unit length at the instantaneous immersion.

    Indices follow the theory: 2 local sway (y), 3 local heave (z), 4 roll about local x through
    the section centre. The coupling terms are symmetric (A42 = A24, B42 = B24).

    Attributes
    ----------
    a22, a33 : ndarray
        Added mass in sway and heave [kg/m].
    a44 : ndarray
        Roll added moment of inertia [kg m].
    a24 : ndarray
        Sway–roll coupling added mass [kg].
    b22, b33, b44, b24 : ndarray
        Potential damping, same indices [kg/(m s)], [kg m/s], [kg/s].
    """

    a22: FloatArray
    a33: FloatArray
    a44: FloatArray
    a24: FloatArray
    b22: FloatArray
    b33: FloatArray
    b44: FloatArray
    b24: FloatArray

    def without_roll(self) -> RadiationCoefficients:
        """The same with the roll terms (44, 24) zero: exact for a circle about its centre,
        whose radiation and diffraction pressures pass through it; a Frank table of the
        inscribed polygon leaves only discretisation noise there."""
        zero = np.zeros_like(self.a44)
        return RadiationCoefficients(self.a22, self.a33, zero, zero,
                                     self.b22, self.b33, zero, zero)

    def mass_matrix(self) -> FloatArray:
        """Added-mass matrices over (v_y, v_z, θ_x), shape ``(..., 3, 3)``."""
        return _matrix(self.a22, self.a33, self.a44, self.a24)

    def damping_matrix(self) -> FloatArray:
        """Potential-damping matrices over (v_y, v_z, θ_x), shape ``(..., 3, 3)``."""
        return _matrix(self.b22, self.b33, self.b44, self.b24)


def _matrix(c22: FloatArray, c33: FloatArray, c44: FloatArray, c24: FloatArray) -> FloatArray:
    shape = np.broadcast(c22, c33, c44, c24).shape
    out = np.zeros((*shape, 3, 3))
    out[..., 0, 0] = c22
    out[..., 1, 1] = c33
    out[..., 2, 2] = c44
    out[..., 0, 2] = c24
    out[..., 2, 0] = c24
    return out


class RadiationModel(Protocol):
    """Gives the 2D radiation coefficients of a section at its instantaneous immersion."""

    def coefficients(self, z_rel: FloatArray, immersion: Immersion) -> RadiationCoefficients:
        """Coefficients for sections at relative immersion ``z_rel`` [m]."""
        ...


class _ImmersionTableLike(Protocol):
    def __call__(self, z_rel: ArrayLike) -> object: ...


@dataclass(frozen=True)
class FrankRadiation:
    """The full model: coefficients interpolated from a Frank table.

    Parameters
    ----------
    table : floatline.hydro2d.ImmersionTable
        A_ij and B_ij versus Z_rel for the section at the wave frequency.
    """

    table: _ImmersionTableLike

    def coefficients(self, z_rel: FloatArray, immersion: Immersion) -> RadiationCoefficients:
        c = self.table(z_rel)
        return RadiationCoefficients(
            *(np.asarray(getattr(c, name), dtype=float) for name in _NAMES)
        )

    def coefficient_slopes(self, z_rel: FloatArray, immersion: Immersion,
                           chain: FloatArray) -> RadiationCoefficients:
        """d/dZ of the coefficients at the table immersions ``z_rel``, times ``chain``
        (dz_rel/dZ): the slopes of the table's interpolant (zero outside its knots; zero
        where the table gives no derivative)."""
        derivative = getattr(self.table, "derivative", None)
        if derivative is None:
            zero = np.zeros_like(np.asarray(z_rel, dtype=float))
            return RadiationCoefficients(*([zero] * 8))
        c = derivative(z_rel)
        return RadiationCoefficients(
            *(np.asarray(getattr(c, name), dtype=float) * chain for name in _NAMES)
        )


_NAMES = ("a22", "a33", "a44", "a24", "b22", "b33", "b44", "b24")


class MemoryRadiation(FrankRadiation):
    """The full model with radiation memory (Cummins 1962): A∞(Z_rel) as the added mass and
    the retardation functions K(τ, Z_rel) for the rest of the radiation force.

    :meth:`coefficients` gives A∞ and no potential damping, so that the strip loads take
    A∞ u̇ as the long-wave diffraction's inertia part and A∞ as the added mass; the memory
    −∫K(τ)(v̇ − u)(t − τ)dτ on the section's velocity relative to the wave's, which is
    B(ω)u − B(ω)v̇ + (A(ω) − A∞)(u̇ − v̈) in the steady state of any frequency, is added by
    the coupling (:mod:`floatline.coupling.memory`).

    Parameters
    ----------
    memory : floatline.hydro2d.memory.RadiationMemory
        A∞ and the fitted K(τ) per immersion.
    """

    def __init__(self, memory: Any) -> None:
        object.__setattr__(self, "table", memory.infinite_table())
        object.__setattr__(self, "memory", memory)

    memory: Any = None


@dataclass(frozen=True)
class ConstantAddedMass:
    """The simplified approach: added mass proportional to the immersed area.

    A_22 = ρ A_S C_my and A_33 = ρ A_S C_mz, with C_my, C_mz referred to the completely
    submerged section; no roll added inertia, no coupling and no potential damping.

    Parameters
    ----------
    cm_y, cm_z : float
        Added-mass coefficients in local y and z [-] (1.0 for a circle).
    rho : float
        Water density [kg/m^3].
    """

    cm_y: float = 1.0
    cm_z: float = 1.0
    rho: float = DEFAULTS.water_density

    def __post_init__(self) -> None:
        for name in ("cm_y", "cm_z"):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0.0:
                raise ValueError(f"{name} = {value!r}: expected a finite number >= 0")
        if not self.rho > 0.0:
            raise ValueError(f"rho = {self.rho!r}: expected a positive density [kg/m^3]")

    def coefficients(self, z_rel: FloatArray, immersion: Immersion) -> RadiationCoefficients:
        area = np.asarray(immersion.area, dtype=float)
        zero = np.zeros_like(area)
        return RadiationCoefficients(
            a22=self.rho * area * self.cm_y,
            a33=self.rho * area * self.cm_z,
            a44=zero,
            a24=zero,
            b22=zero,
            b33=zero,
            b44=zero,
            b24=zero,
        )

    def coefficient_slopes(self, z_rel: FloatArray, immersion: Immersion,
                           chain: FloatArray) -> RadiationCoefficients:
        """d/dZ_rel of the coefficients: ρ C_m dA_S/dZ_rel (``chain`` is not needed)."""
        darea = np.asarray(immersion.darea_dzrel, dtype=float)
        zero = np.zeros_like(darea)
        return RadiationCoefficients(self.rho * darea * self.cm_y, self.rho * darea * self.cm_z,
                                     zero, zero, zero, zero, zero, zero)


@dataclass(frozen=True)
class HydroProperties:
    """Everything the load model needs to know about one section type.

    Parameters
    ----------
    section : Section
        Geometry of the cross section (:mod:`floatline.sections`).
    radiation : RadiationModel
        :class:`FrankRadiation` (full model) or :class:`ConstantAddedMass` (simplified).
    cd_y, cd_z : float
        Cross-flow drag coefficients in local y and z, referred to the submerged section
        (the cross-flow principle, Hoerner 1965) [-].
    cd_x : float
        Axial skin-friction coefficient on the wetted perimeter [-].
    rho : float
        Water density [kg/m^3].
    gravity : float
        Acceleration due to gravity [m/s^2].
    moments : {"pressure", "buoyancy_centre"}
        The moment about the local x-axis. "pressure" (default): each potential term's own
        moment about the section centre — the incident-wave pressure on the wetted outline
        for Froude–Krylov, A42 u̇_y + B42 u_y for diffraction — and the drag through the
        buoyancy centre (through the centre of a circle). "buoyancy_centre": every transverse
        force through the buoyancy centre, r_B × (f^FK + f^S + f^D), as the theory document
        of the floating element writes it (docs/loads.md compares the two).
    water_entry : {"off", "von_karman", "momentum"}
        The water-entry (slamming) force of momentum theory, −(dA/dZ_rel) Ż_rel w on the
        velocity w relative to the wave, while the section goes in, pierces the surface
        and its added mass grows (von Kármán 1929;
        :mod:`floatline.hydro2d.entry`): with von Kármán's flat plate of the water line
        (heave), or with the infinite-frequency added mass of the wetted section (all
        modes). Off by default, as in the theory of the floating element, which leaves the
        term out.
    excitation : {"long_wave", "haskind"}
        The wave excitation: the long-wave approximation of the theory, or, to first order
        in the wave, the exact 2D one (Haskind relation) for waves in the section planes
        (:mod:`floatline.coupling.excitation`).
    drag_submergence : SubmergenceDrag or None
        Cross-flow drag coefficients that depend on the submergence (Øritsland 1986),
        referred to the whole section; they replace ``cd_y``, ``cd_z`` (then not used) and
        the submerged-fraction scaling (:mod:`floatline.loads.drag`).
    """

    section: Section
    radiation: RadiationModel
    cd_y: float = 1.0
    cd_z: float = 1.0
    cd_x: float = 0.0
    rho: float = DEFAULTS.water_density
    gravity: float = DEFAULTS.gravity
    moments: str = "pressure"
    water_entry: str = "off"
    excitation: str = "long_wave"
    drag_submergence: SubmergenceDrag | None = None

    def __post_init__(self) -> None:
        if self.moments not in ("pressure", "buoyancy_centre"):
            raise ValueError(
                f"moments = {self.moments!r}: expected 'pressure' or 'buoyancy_centre'"
            )
        if self.excitation not in ("long_wave", "haskind"):
            raise ValueError(
                f"excitation = {self.excitation!r}: expected 'long_wave' or 'haskind'"
            )
        if self.water_entry not in ("off", "von_karman", "momentum"):
            raise ValueError(
                f"water_entry = {self.water_entry!r}: expected 'off', 'von_karman' or "
                "'momentum'"
            )
        for name in ("cd_y", "cd_z", "cd_x"):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0.0:
                raise ValueError(f"{name} = {value!r}: expected a finite drag coefficient >= 0")
        for name in ("rho", "gravity"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} = {value!r}: expected a positive number")
