"""Hydrodynamic loads joined to the finite elements (seed §6)."""

from floatline.coupling.hydro import TERMS, HydroCoupling, HydroState
from floatline.coupling.subelements import SubElementLayout

__all__ = ["TERMS", "HydroCoupling", "HydroState", "SubElementLayout"]
