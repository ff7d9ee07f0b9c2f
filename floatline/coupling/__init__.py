"""Hydrodynamic loads joined to the finite elements (Ormberg 1991; RIFLEX theory manual)."""

from floatline.coupling.hydro import TERMS, HydroCoupling, HydroState
from floatline.coupling.subelements import SubElementLayout

__all__ = ["TERMS", "HydroCoupling", "HydroState", "SubElementLayout"]
