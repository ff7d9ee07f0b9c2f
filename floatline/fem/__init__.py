"""Finite elements for long floating slender structures.

Co-rotated 3D beams (large displacements and rotations, small strains), bars for mooring
lines, supports and prescribed motion, a flat seabed, gravity and point loads, the
extra-terms hook for the hydrodynamic layer, and sparse (banded) assembly on a precomputed
pattern. See ``docs/fem.md`` for the formulation and the conventions.
"""

from floatline.fem.assembly import Assembler, Factorization, SingularMatrixError
from floatline.fem.bar import BarElements, BarKinematics, CollapsedElementError
from floatline.fem.beam import BeamElements, BeamForces, BeamKinematics, section_forces
from floatline.fem.extra_terms import Contribution, ElementMatrices, ExtraTerms
from floatline.fem.loads import Gravity, NodalLoads
from floatline.fem.properties import BeamSection
from floatline.fem.rotations import exp_so3, log_so3, skew
from floatline.fem.seabed import FlatSeabed
from floatline.fem.shape_functions import (
    THETA_X_DOFS,
    U_DOFS,
    V_DOFS,
    W_DOFS,
    frame_transformation,
    global_vector_to_local,
    hermite,
    interpolation_matrix,
    local_to_global,
    local_vector_to_global,
    n_theta_x,
    n_u,
    n_v,
    n_w,
)
from floatline.fem.structure import NDOF, State, Structure, chain, element_frames, line_nodes
from floatline.fem.supports import (
    HarmonicMotion,
    Motion,
    PrescribedMotion,
    Supports,
    TabulatedMotion,
)
from floatline.fem.system import Evaluation, FESystem

__all__ = [
    "NDOF",
    "THETA_X_DOFS",
    "U_DOFS",
    "V_DOFS",
    "W_DOFS",
    "Assembler",
    "BarElements",
    "BarKinematics",
    "BeamElements",
    "BeamForces",
    "BeamKinematics",
    "BeamSection",
    "CollapsedElementError",
    "Contribution",
    "ElementMatrices",
    "Evaluation",
    "ExtraTerms",
    "FESystem",
    "Factorization",
    "FlatSeabed",
    "Gravity",
    "HarmonicMotion",
    "Motion",
    "NodalLoads",
    "PrescribedMotion",
    "SingularMatrixError",
    "State",
    "Structure",
    "Supports",
    "TabulatedMotion",
    "chain",
    "element_frames",
    "exp_so3",
    "frame_transformation",
    "global_vector_to_local",
    "hermite",
    "interpolation_matrix",
    "line_nodes",
    "local_to_global",
    "local_vector_to_global",
    "log_so3",
    "n_theta_x",
    "n_u",
    "n_v",
    "n_w",
    "section_forces",
    "skew",
]
