"""Static equilibrium, dynamic time stepping (Newmark / HHT-alpha) and eigenvalue analysis.

All three work on a :class:`floatline.fem.FESystem`; see ``docs/fem.md``.
"""

from floatline.analysis.dynamic import (
    StepEvent,
    TimeHistory,
    TimeScheme,
    initial_acceleration,
    solve_dynamic,
)
from floatline.analysis.eigen import Modes, natural_modes
from floatline.analysis.newton import ConvergenceError, NewtonOptions
from floatline.analysis.static import StaticResult, solve_static

__all__ = [
    "ConvergenceError",
    "Modes",
    "NewtonOptions",
    "StaticResult",
    "StepEvent",
    "TimeHistory",
    "TimeScheme",
    "initial_acceleration",
    "natural_modes",
    "solve_dynamic",
    "solve_static",
]
