"""End-pressure forces on the element ends (Hooft 1972; Ormberg 1991).

The axial potential load of a member is the vector sum of the pressure forces on its two end
surfaces, each taken as the total pressure at the centre of the wetted end area times that
area:

    F_x^FK = (p_tot^(a) A_w^(a) − p_tot^(b) A_w^(b)) i1,   p_tot = p_dyn − ρ g Z,

with end (a) at the start of the element (outward normal −i1) and end (b) at its end.
With the normal Froude–Krylov part this completes the buoyancy of a submerged member:
for an inclined member in still water the two add up to ρ g A L, vertical.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from floatline.loads.properties import HydroProperties
from floatline.loads.strip import ImmersedPoints, SeaState, immersed_points

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class EndPressure:
    """Pressure force on end surfaces.

    Attributes
    ----------
    area : ndarray (m,)
        Immersed area of the end surface A_w [m^2].
    pressure : ndarray (m,)
        Total pressure p_dyn − ρ g Z at the centre of the wetted end area [Pa].
    force : ndarray (m,)
        p_tot A_w [N]: the magnitude of the force pushing on the end surface.
    """

    area: FloatArray
    pressure: FloatArray
    force: FloatArray


def end_pressure(
    props: HydroProperties, centre: FloatArray, frame: FloatArray, sea: SeaState, t: float,
    points: ImmersedPoints | None = None,
) -> EndPressure:
    """p_tot A_w on end surfaces with section centres ``centre`` (m, 3) and frames (m, 3, 3).

    ``points`` may carry :func:`~floatline.loads.strip.immersed_points` of these sections;
    the centroid of the wetted end area is their buoyancy centre.
    """
    if points is None:
        points = immersed_points(props, centre, frame, sea, t)
    area = np.asarray(points.immersion.area, dtype=float)
    wet_centre = points.buoyancy_centre
    p_dyn = np.asarray(points.kinematics.dynamic_pressure, dtype=float)
    pressure = np.where(area > 0.0, p_dyn - props.rho * props.gravity * wet_centre[:, 2], 0.0)
    return EndPressure(area=area, pressure=pressure, force=pressure * area)


def element_axial_end_force(
    props: HydroProperties,
    end_a: FloatArray,
    end_b: FloatArray,
    frame: FloatArray,
    sea: SeaState,
    t: float,
    points: ImmersedPoints | None = None,
) -> FloatArray:
    """F_x^FK = p_tot^(a) A_w^(a) − p_tot^(b) A_w^(b) along i1 for each element (Hooft 1972).

    Parameters
    ----------
    end_a, end_b : ndarray (m, 3)
        Global positions of the section centres at the start and at the end of each element.
    frame : ndarray (m, 3, 3)
        Element frames (both ends share the element's secant frame).
    points : ImmersedPoints or None
        Immersed points of ``[end_a; end_b]`` with ``[frame; frame]`` if already evaluated.
    """
    both = np.concatenate([end_a, end_b])
    frames = np.concatenate([frame, frame])
    force = end_pressure(props, both, frames, sea, t, points).force
    m = np.asarray(end_a).shape[0]
    return force[:m] - force[m:]
