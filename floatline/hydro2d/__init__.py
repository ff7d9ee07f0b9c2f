"""2D added mass and potential damping of symmetric cross sections (Frank 1967 close-fit).

Public surface:

* :func:`frank_coefficients` — one immersion, one or more frequencies;
* :func:`solve_radiation` — the same, returning source strengths and potentials;
* :class:`Coefficients` — a22, a33, a44, a24, b22, b33, b44, b24 per unit length [SI];
* :func:`irregular_frequencies` — where the plain source method fails (for checks);
* :class:`ImmersionTable` — coefficients tabulated over the relative immersion Z_rel;
* :func:`~floatline.hydro2d.excitation.exciting_force` — the exact linear exciting force
  (Haskind relation); :mod:`~floatline.hydro2d.memory` — radiation with memory;
  :mod:`~floatline.hydro2d.natural` — the heave natural frequency.

See ``docs/hydro2d.md`` for the method and its validation.
"""

from floatline.hydro2d.irregular import IrregularFrequency, irregular_frequencies
from floatline.hydro2d.solver import (
    COEFFICIENT_NAMES,
    Coefficients,
    RadiationSolution,
    frank_coefficients,
    solve_radiation,
)
from floatline.hydro2d.table import ImmersionTable

__all__ = [
    "COEFFICIENT_NAMES",
    "Coefficients",
    "ImmersionTable",
    "IrregularFrequency",
    "RadiationSolution",
    "frank_coefficients",
    "irregular_frequencies",
    "solve_radiation",
]
