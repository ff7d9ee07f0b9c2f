"""The hook for distributed, state-dependent contributions (the hydrodynamic layer).

At every Newton iteration, static and dynamic, the solvers call
``extra.evaluate(state, t, load_factor)`` and add what it returns:

* ``force`` (n_dof,): loads on the structure, added to the external force;
* ``stiffness``: the load-correction stiffness, the tangent of ``-force`` with respect to
  the displacements, added to K;
* ``mass``, ``damping``: extra mass and damping matrices; the dynamic solver puts them in the
  residual (``-M a``, ``-C v``) and in the effective tangent, and they may change every
  iteration (immersion-dependent added mass);
* ``damping_tangent``: the tangent of ``-force`` with respect to the velocities, for
  velocity-dependent loads already in ``force`` (drag): tangent only, not in the residual.

Element matrices are batched in *global* axes and the element's global DOF order: beam
matrices (n_beam, 12, 12), bar matrices (n_bar, 6, 6) on the bars' translational DOF. Build
them in local axes and convert with :func:`floatline.fem.shape_functions.local_to_global`
and ``state.beam.frame``. Nodal matrices (n_node, 6, 6) are also accepted (e.g. a buoy).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from floatline.fem.shape_functions import ElementArray
from floatline.fem.structure import State

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ElementMatrices:
    """Batched matrices per element group, any of them None.

    Attributes
    ----------
    beam : (n_beam, 12, 12) or None
    bar : (n_bar, 6, 6) or None
    node : (n_node, 6, 6) or None
    """

    beam: ElementArray | None = None
    bar: ElementArray | None = None
    node: ElementArray | None = None


@dataclass(frozen=True)
class Contribution:
    """What an :class:`ExtraTerms` adds at one evaluation.

    Attributes
    ----------
    force : (n_dof,)
        Global force on the structure [N, N m].
    stiffness, mass, damping : ElementMatrices or None
        Load-correction stiffness (tangent of ``-force``) [N/m], mass [kg], damping [N s/m].
    damping_tangent : ElementMatrices or None
        Tangent of ``-force`` with respect to the velocities [N s/m] (tangent only).
    """

    force: FloatArray
    stiffness: ElementMatrices | None = None
    mass: ElementMatrices | None = None
    damping: ElementMatrices | None = None
    damping_tangent: ElementMatrices | None = None

    @classmethod
    def zero(cls, n_dof: int) -> Contribution:
        return cls(force=np.zeros(n_dof))


class ExtraTerms(Protocol):
    """Anything that adds state-dependent loads, stiffness, mass and damping."""

    def evaluate(self, state: State, t: float, load_factor: float = 1.0) -> Contribution:
        """Contribution at ``state`` and time ``t`` [s].

        ``load_factor`` in [0, 1] is the static load-stepping parameter (1 in dynamics);
        the hook scales what it adds as it sees fit (e.g. buoyancy and current by it).
        ``state.beam`` / ``state.bar`` hold the element kinematics of this state.
        """
        ...
