"""The section types of a model file as computing objects: the FE beam section, the
hydrodynamic shape and its Frank (1967) close-fit table of added mass and damping (cached on
disk)."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from floatline.model.schema import GivenStructure, PipeStructure, SectionType


def beam_section(st: SectionType) -> Any:
    """The :class:`floatline.fem.BeamSection` of a section type."""
    from floatline.fem import BeamSection

    s = st.structure
    if isinstance(s, PipeStructure):
        sec = BeamSection.pipe(s.outer_diameter, s.wall_thickness, s.density, s.youngs_modulus,
                               s.poisson_ratio, s.content_density)
        if s.extra_mass_per_length > 0.0:
            sec = BeamSection(**{**{f: getattr(sec, f) for f in sec.__dataclass_fields__},
                                 "mass_per_length": sec.mass_per_length
                                 + s.extra_mass_per_length})
        return sec
    assert isinstance(s, GivenStructure)
    eiy = s.ei if s.ei is not None else s.eiy
    eiz = s.ei if s.ei is not None else s.eiz
    if eiy is None or eiz is None:
        # bars need no bending stiffness; a nominal value keeps the section valid
        eiy = eiz = 1.0
    gj = s.gj if s.gj is not None else 0.5 * (eiy + eiz)
    roll = s.roll_inertia
    if roll is None:
        roll = 0.0
        if st.hydrodynamics is not None:
            shape = _shape(st.hydrodynamics.shape)
            roll = s.mass_per_length * (shape.breadth**2 + shape.height**2) / 16.0
    return BeamSection.from_stiffness(s.mass_per_length, s.ea, eiy, eiz, gj, inertia_x=roll)


def _is_circle(st: SectionType) -> bool:
    """A circular (or no) hydrodynamic section: no roll moment from pressure or weight."""
    h = st.hydrodynamics
    return h is None or getattr(h.shape, "type", None) == "circle"


def _shape(spec: Any) -> Any:
    from floatline.sections import Circle, Rectangle, SymmetricPolygon

    if spec.type == "circle":
        return Circle(spec.diameter)
    if spec.type == "rectangle":
        return Rectangle(spec.breadth, spec.height)
    return SymmetricPolygon(np.asarray(spec.half_offsets, dtype=float))


def memory_radiation(section: Any, rho: float, gravity: float, n_segments: int,
                     n_immersions: int, cache_dir: Path | None) -> Any:
    """:class:`floatline.loads.MemoryRadiation` of a section: its Frank tables over frequency
    (cached on disk by hydro2d), A∞ and the fitted retardation functions."""
    from floatline.hydro2d.memory import RadiationMemory
    from floatline.loads import MemoryRadiation

    memory = RadiationMemory.build(section, rho=rho, g=gravity, n_segments=n_segments,
                                   n_immersions=n_immersions, cache_dir=cache_dir)
    return MemoryRadiation(memory)


def still_water_omega(shape: Any, mass_per_length: float, rho: float, gravity: float,
                      n_segments: int) -> float:
    """The frequency of a section's Frank table in still water [rad/s]: the section's own
    heave natural frequency, floating freely at its draft, with the added mass at that
    frequency (:func:`floatline.hydro2d.natural.heave_natural_frequency`). A section that
    does not float by itself has no heave resonance; it gets √(2 g / b), the estimate of a
    half-immersed section without added mass (its table matters only where it nears the
    surface)."""
    from floatline.hydro2d.natural import heave_natural_frequency

    res = heave_natural_frequency(shape, mass_per_length, rho, gravity, n_segments)
    if res is None:
        return math.sqrt(2.0 * gravity / shape.breadth)
    return res.omega


def default_cache_dir() -> Path:
    """Where Frank tables are cached: ``$FLOATLINE_CACHE`` or ``~/.cache/floatline``."""
    env = os.environ.get("FLOATLINE_CACHE")
    if env:
        return Path(env)
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "floatline"


def frank_table(section: Any, omega: float, rho: float, gravity: float, n_segments: int,
                n_immersions: int, cache_dir: Path | None) -> Any:
    """An :class:`floatline.hydro2d.ImmersionTable` (cached on disk by hydro2d)."""
    from floatline.hydro2d import ImmersionTable

    return ImmersionTable.build(section, omega, rho=rho, n_segments=n_segments,
                                n_immersions=n_immersions, cache_dir=cache_dir, g=gravity)
