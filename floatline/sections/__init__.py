"""Geometry of cross sections cut by the water line (layer 1; imports only numpy).

For every sub-element and Newton iteration the strip-theory load terms need the part of
the cross section below the local wave surface: its area A_S and wetted perimeter L_W
(buoyancy, drag), its centroid r_B (the moment arm), and the water-plane terms dA_S/dZ_rel
and the torsional hydrostatic stiffness. Each shape here returns all of them, vectorised over poses,
from exact geometry: closed forms for the circle and the rectangle, exact half-plane
clipping for a general symmetric polygon. Conventions and equations: ``docs/sections.md``.
"""

from floatline.sections.base import Immersion, Section, buoyancy_moment
from floatline.sections.circle import Circle
from floatline.sections.polygon import SymmetricPolygon
from floatline.sections.rectangle import Rectangle

__all__ = [
    "Circle",
    "Immersion",
    "Rectangle",
    "Section",
    "SymmetricPolygon",
    "buoyancy_moment",
]
