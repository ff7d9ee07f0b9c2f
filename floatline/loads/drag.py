"""Cross-flow drag coefficients that depend on the submergence.

The floating element's drag (cross-flow principle, Hoerner 1965) takes constant coefficients
given for the submerged section and scales the reference dimensions by the submerged
fraction:

    f_y = ½ ρ C_Dy (A_S/A) h |u_rn| u_ry,     f_z = ½ ρ C_Dz (A_S/A) b |u_rn| u_rz.

Experiments show that the drag of a section in the free-surface zone depends strongly on its
submergence (Øritsland 1986; the RIFLEX theory manual's floating element leaves it out). A
:class:`SubmergenceDrag` replaces that scaling by measured coefficients C_Dy(s), C_Dz(s),
referred to the whole section's height h and breadth b,

    f_y = ½ ρ C_Dy(s) h |u_rn| u_ry,          f_z = ½ ρ C_Dz(s) b |u_rn| u_rz,

at the submergence s = −Z_rel/(|t'| h): the depth of the section centre below the local
wave surface, in the section plane (as the Frank table reads it), over the section height
(−½ for a centred section touching the surface from above, 0 half-immersed, ½ just
submerged). A vertical member's section plane is level (|t'| = 0): it has no water line,
and wet it takes the deepest coefficients. The coefficients are linear between the given
submergences and constant beyond the first and the last; a dry section has no drag, so a
table whose first value is not zero makes the drag jump there. A table of C_D·(A_S/A)(s)
gives the constant-coefficient model back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SubmergenceDrag:
    """Drag coefficients C_Dy(s), C_Dz(s) at submergences s = −Z_rel/(|t'| h) (module notes).

    Parameters
    ----------
    submergence : array (m,)
        Strictly increasing submergences s [-], m >= 2.
    cd_y, cd_z : array (m,)
        Drag coefficients in local y and z at those submergences, referred to the whole
        section height and breadth [-].
    """

    submergence: FloatArray
    cd_y: FloatArray
    cd_z: FloatArray

    def __post_init__(self) -> None:
        s = np.asarray(self.submergence, dtype=float)
        if s.ndim != 1 or s.size < 2:
            raise ValueError(f"submergence = {self.submergence!r}: expected at least two "
                             "values")
        if not np.all(np.isfinite(s)) or np.any(np.diff(s) <= 0.0):
            raise ValueError(f"submergence = {s.tolist()}: expected finite, strictly "
                             "increasing values")
        for name in ("cd_y", "cd_z"):
            c = np.asarray(getattr(self, name), dtype=float)
            if c.shape != s.shape:
                raise ValueError(f"{name} has {c.size} values: expected one per submergence "
                                 f"({s.size})")
            if not np.all(np.isfinite(c)) or np.any(c < 0.0):
                raise ValueError(f"{name} = {c.tolist()}: expected finite drag "
                                 "coefficients >= 0")
            object.__setattr__(self, name, np.ascontiguousarray(c))
        object.__setattr__(self, "submergence", np.ascontiguousarray(s))

    def coefficients(self, submergence: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """C_Dy and C_Dz at the submergences s (:func:`submergence`) [-]."""
        s = np.asarray(submergence, dtype=float)
        return (np.interp(s, self.submergence, self.cd_y),
                np.interp(s, self.submergence, self.cd_z))

    def slopes(self, submergence: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """dC_Dy/ds and dC_Dz/ds of the piecewise-linear interpolation at s; zero outside
        the table, where :meth:`coefficients` holds its end values [-]."""
        s = np.asarray(submergence, dtype=float)
        knots = self.submergence
        inside = (s >= knots[0]) & (s <= knots[-1])
        i = np.clip(np.searchsorted(knots, np.where(inside, s, knots[0]), side="right") - 1,
                    0, knots.size - 2)
        width = knots[i + 1] - knots[i]
        return tuple(np.where(inside, (c[i + 1] - c[i]) / width, 0.0)  # type: ignore[return-value]
                     for c in (self.cd_y, self.cd_z))


def submergence(z_rel: ArrayLike, up: FloatArray, height: float) -> FloatArray:
    """s = −Z_rel/(|t'| h) of sections at the immersions ``z_rel`` [m] whose local surface is
    seen as ``up`` = t' (n, 2) in their planes; +∞ for a level section plane (|t'| = 0: a
    vertical member, wet through or dry)."""
    norm = np.hypot(up[:, 0], up[:, 1])
    z = np.asarray(z_rel, dtype=float)
    safe = np.where(norm > 0.0, norm, 1.0)
    return np.where(norm > 0.0, -z / (safe * height), math.inf)
