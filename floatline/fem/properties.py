"""Structural section properties of beam and bar elements.

Either given directly (mass per length, EA, EI_y, EI_z, GJ) or derived from a pipe (outer
diameter, wall thickness, material density and Young's modulus, content density).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def _positive(
    name: str, value: ArrayLike, allow_zero: bool = False, allow_inf: bool = False
) -> FloatArray:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    bad = (arr < 0.0) if allow_zero else (arr <= 0.0)
    finite = np.isfinite(arr) | (allow_inf & (arr == np.inf))
    if np.any(bad) or not np.all(finite):
        expected = "non-negative" if allow_zero else "positive"
        raise ValueError(f"{name} = {value!r}: expected {expected} finite value(s)")
    return arr


@dataclass(frozen=True)
class BeamSection:
    """Section properties of beam elements; each field is an array broadcast to (n_el,).

    Attributes
    ----------
    mass_per_length : array
        Structural mass per unit length m, including contents [kg/m].
    ea : array
        Axial stiffness EA [N].
    eiy, eiz : array
        Bending stiffness about local y (bending in the (i1, i3) plane) and about local z
        (bending in the (i1, i2) plane) [N m^2].
    gj : array
        Torsional stiffness GJ [N m^2].
    inertia_x : array
        Polar mass moment of inertia per length about the axis, rho*I_p [kg m].
    inertia_y, inertia_z : array
        Rotary (bending) mass moment of inertia per length about y and z, rho*I [kg m].
    shear_y, shear_z : array or None
        Shear stiffness G*A_s for shear along local y and z [N]; ``None`` (or inf) gives
        Euler-Bernoulli bending, a finite value Timoshenko bending.
    """

    mass_per_length: FloatArray
    ea: FloatArray
    eiy: FloatArray
    eiz: FloatArray
    gj: FloatArray
    inertia_x: FloatArray
    inertia_y: FloatArray
    inertia_z: FloatArray
    shear_y: FloatArray
    shear_z: FloatArray

    @classmethod
    def from_stiffness(
        cls,
        mass_per_length: ArrayLike,
        ea: ArrayLike,
        eiy: ArrayLike,
        eiz: ArrayLike | None = None,
        gj: ArrayLike | None = None,
        inertia_x: ArrayLike = 0.0,
        inertia_y: ArrayLike = 0.0,
        inertia_z: ArrayLike | None = None,
        shear_y: ArrayLike | None = None,
        shear_z: ArrayLike | None = None,
    ) -> BeamSection:
        """Section from given properties; ``eiz`` defaults to ``eiy``, ``gj`` to ``eiy``.

        Parameters are as the attributes: [kg/m], [N], [N m^2], [kg m], [N].
        """
        eiz = eiy if eiz is None else eiz
        gj = eiy if gj is None else gj
        inertia_z = inertia_y if inertia_z is None else inertia_z
        inf = np.inf
        return cls(
            mass_per_length=_positive("mass_per_length", mass_per_length, allow_zero=True),
            ea=_positive("ea", ea),
            eiy=_positive("eiy", eiy),
            eiz=_positive("eiz", eiz),
            gj=_positive("gj", gj),
            inertia_x=_positive("inertia_x", inertia_x, allow_zero=True),
            inertia_y=_positive("inertia_y", inertia_y, allow_zero=True),
            inertia_z=_positive("inertia_z", inertia_z, allow_zero=True),
            shear_y=_positive("shear_y", inf if shear_y is None else shear_y, allow_inf=True),
            shear_z=_positive("shear_z", inf if shear_z is None else shear_z, allow_inf=True),
        )

    @classmethod
    def pipe(
        cls,
        outer_diameter: float,
        wall_thickness: float,
        density: float,
        youngs_modulus: float,
        poisson_ratio: float = 0.3,
        content_density: float = 0.0,
        timoshenko: bool = False,
    ) -> BeamSection:
        """Thin- or thick-walled circular pipe.

        ``A = pi/4 (D^2 - d^2)``, ``I = pi/64 (D^4 - d^4)``, ``J = 2 I``,
        ``m = rho_s A + rho_c pi d^2 / 4``, ``G = E / (2 (1 + nu))``; the contents add mass
        (and translational inertia) but no rotary inertia. Timoshenko shear area of a
        tube ``A_s = A / 2`` (thin-walled limit).

        Parameters
        ----------
        outer_diameter : float
            D [m].
        wall_thickness : float
            t [m], 0 < t <= D/2.
        density : float
            Wall material density rho_s [kg/m^3].
        youngs_modulus : float
            E [Pa].
        poisson_ratio : float
            nu [-], gives G.
        content_density : float
            Density of the contents rho_c [kg/m^3].
        timoshenko : bool
            Include shear deformation.
        """
        d_o = float(_positive("outer_diameter", outer_diameter)[0])
        t = float(_positive("wall_thickness", wall_thickness)[0])
        if t > d_o / 2.0:
            raise ValueError(
                f"wall_thickness = {wall_thickness!r}: expected at most outer_diameter/2 = "
                f"{d_o / 2.0}"
            )
        if not -1.0 < poisson_ratio < 0.5:
            raise ValueError(f"poisson_ratio = {poisson_ratio!r}: expected in (-1, 0.5)")
        e = float(_positive("youngs_modulus", youngs_modulus)[0])
        rho = float(_positive("density", density, allow_zero=True)[0])
        rho_c = float(_positive("content_density", content_density, allow_zero=True)[0])
        d_i = d_o - 2.0 * t
        area = np.pi / 4.0 * (d_o**2 - d_i**2)
        inertia = np.pi / 64.0 * (d_o**4 - d_i**4)
        g = e / (2.0 * (1.0 + poisson_ratio))
        mass = rho * area + rho_c * np.pi * d_i**2 / 4.0
        shear = g * area / 2.0 if timoshenko else None
        return cls.from_stiffness(
            mass_per_length=mass,
            ea=e * area,
            eiy=e * inertia,
            eiz=e * inertia,
            gj=g * 2.0 * inertia,
            inertia_x=rho * 2.0 * inertia,
            inertia_y=rho * inertia,
            inertia_z=rho * inertia,
            shear_y=shear,
            shear_z=shear,
        )

    def broadcast(self, n: int) -> BeamSection:
        """The same section with every field an array of length ``n``."""
        values = {}
        for name in self.__dataclass_fields__:
            arr = np.asarray(getattr(self, name), dtype=float)
            if arr.size not in (1, n):
                raise ValueError(f"section field {name} has {arr.size} values: expected 1 or {n}")
            values[name] = np.broadcast_to(arr.reshape(-1), (n,)).copy()
        return BeamSection(**values)
