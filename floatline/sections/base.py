"""What every cross section provides, and the preparation of poses shared by all shapes.

Conventions (Ormberg (1991); ``docs/sections.md``)
----------------------------------------------------------
Section coordinates ``(y, z)`` run along the local axes i2 and i3 from the section centre.
A pose is given by ``Z_rel`` (height of the section centre above the local wave surface,
negative below) and the up-direction of the water surface seen in the section plane: in
still water the global-Z components of the local axes, ``T23 = i2·I3`` and ``T33 = i3·I3``
(their norm ``c = sqrt(T23² + T33²)`` is then the cosine of the pitch of the element); in a
wave the load model passes ``t'_j = T_j3 − ∇η·i_j``, which tilts the water line with the
local surface (:mod:`floatline.loads.strip`). The water line in the section plane is

    T23·y + T33·z = −Z_rel,

and the immersed part is the open half-plane ``T23·y + T33·z < −Z_rel``. Dividing by ``c``
gives the unit "up" direction of the section plane, ``n = (T23, T33)/c``, and the signed
distance of the water line from the section centre, ``d = −Z_rel/c``: the immersed part is
``n·p < d``. The horizontal coordinate along the water line is ``v = n_z·y − n_y·z``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: Smallest positive normal double, used to guard divisions by an area or a norm.
TINY = float(np.finfo(np.float64).tiny)


def clamp(x: ArrayLike, lo: ArrayLike, hi: ArrayLike, out: FloatArray | None = None) -> FloatArray:
    """min(max(x, lo), hi) with two ufunc calls (``np.clip`` costs several times more per
    call, which matters for the short arrays of a small model)."""
    res = np.maximum(x, lo, out=out)
    return np.minimum(res, hi, out=res)


@dataclass(frozen=True)
class Immersion:
    """Geometry of the part of a cross section below the local water line.

    Every field is an array of the broadcast shape of ``(z_rel, t23, t33)``.

    Attributes
    ----------
    area : ndarray
        Immersed area A_S [m^2] (Ormberg 1991).
    wetted_perimeter : ndarray
        Wetted part of the outline L_W [m] (Ormberg 1991): the part of the outline strictly
        below the water line.
    y_b, z_b : ndarray
        Centroid of the immersed part (the buoyancy centre r_B of the load model) from the section
        centre, in section coordinates [m]; 0 when the section is dry.
    waterline : ndarray
        b_w, total length of the water line inside the section [m]. Where A_S(d) has a kink
        (a flat face lying exactly on the water line) this is the one-sided value for the
        section rising out of the water, i.e. the length of the water line inside the
        closure of the immersed part: 0 when just dry, the face length when just submerged.
    darea_dzrel : ndarray
        dA_S/dZ_rel = −b_w / sqrt(T23² + T33²) [m] (<= 0), the buoyancy-spring term of
        Ormberg (1991) per unit rho·g.
    roll_stiffness : ndarray
        K = −dM_x/dθ_x / (rho·g) [m^3], the torsional hydrostatic stiffness of Ormberg (1991)
        (M_x per unit length of member is in N·m/m, so rho·g·K is in N·m/m per rad).
        M_x = rho·g·(T33·∫y dA − T23·∫z dA) is the moment about the local x-axis (through
        the section centre) of the buoyancy rho·g·A_S acting vertically through r_B, and
        θ_x a right-handed rotation of the section about its local x-axis at fixed Z_rel
        (which turns (T23, T33) into (T23 cosθ + T33 sinθ, T33 cosθ − T23 sinθ)). The closed
        form is K = c·(I_w + ∫u dA) with I_w = ∫ v² dl over the water-line chord(s) and
        u = n·p the height above the section centre. **K > 0 means restoring** (stable: the
        metacentre lies above the section centre); it enters the tangent stiffness matrix
        with this sign. For an upright circle it is zero.
    """

    area: FloatArray
    wetted_perimeter: FloatArray
    y_b: FloatArray
    z_b: FloatArray
    waterline: FloatArray
    darea_dzrel: FloatArray
    roll_stiffness: FloatArray


@runtime_checkable
class Section(Protocol):
    """A cross section of a slender member, symmetric about its local x–z plane.

    Implementations: :class:`~floatline.sections.Circle`,
    :class:`~floatline.sections.Rectangle`, :class:`~floatline.sections.SymmetricPolygon`.

    Attributes
    ----------
    area : float
        Full cross-section area A [m^2].
    breadth : float
        Characteristic breadth b along local y [m] (Ormberg 1991).
    height : float
        Characteristic height h along local z [m] (Ormberg 1991).
    perimeter : float
        Length of the whole outline [m].
    """

    area: float
    breadth: float
    height: float
    perimeter: float

    def immersion(self, z_rel: ArrayLike, t23: ArrayLike = 0.0, t33: ArrayLike = 1.0) -> Immersion:
        """Immersed geometry for poses ``(z_rel [m], t23 [-], t33 [-])`` (broadcast)."""
        ...

    def half_outline(self) -> FloatArray:
        """(n, 2) points (y >= 0, z) [m] from the keel round the starboard side to the top."""
        ...


#: Poses are evaluated in blocks of about this many values per temporary array: numpy
#: temporaries that stay in the CPU cache are several times faster than 10^5-long ones,
#: while a block must be long enough to amortise numpy's per-call overhead. The shapes
#: scale it (circle ×4, polygon ÷ vertices); the values were tuned on the project machine.
BLOCK_VALUES = 8192

Kernel = Callable[
    [FloatArray, FloatArray, FloatArray, FloatArray],
    tuple[FloatArray | float, ...],
]
#: A kernel on raw poses ``(z_rel, t23, t33)`` writing the seven fields into given views.
RawKernel = Callable[[FloatArray, FloatArray, FloatArray, list[FloatArray]], None]


@dataclass(frozen=True)
class Poses:
    """Checked poses, flattened; an input that was a scalar is kept as a 0-d array.

    Attributes
    ----------
    shape : tuple of int
        Broadcast shape of ``(z_rel, t23, t33)``, the shape of every result.
    size : int
        Number of poses.
    z_rel, t23, t33 : ndarray
        Each of length ``size`` or 0-d [m], [-], [-].
    """

    shape: tuple[int, ...]
    size: int
    z_rel: FloatArray
    t23: FloatArray
    t33: FloatArray

    def block(self, start: int, stop: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The poses ``start:stop`` (0-d inputs are passed through)."""
        return tuple(  # type: ignore[return-value]
            a if a.ndim == 0 else a[start:stop] for a in (self.z_rel, self.t23, self.t33)
        )


def _first_bad(name: str, arr: FloatArray, bad: NDArray[np.bool_], expected: str) -> ValueError:
    idx = np.unravel_index(int(np.argmax(bad)), arr.shape) if arr.ndim else ()
    where = f"[{', '.join(str(int(i)) for i in idx)}]" if idx else ""
    return ValueError(
        f"{name}{where} = {float(arr[idx])!r} ({int(bad.sum())} such value(s)): expected {expected}"
    )


def broadcast_poses(z_rel: ArrayLike, t23: ArrayLike, t33: ArrayLike) -> Poses:
    """Broadcast and check poses.

    Parameters
    ----------
    z_rel : array_like
        Height of the section centre above the local wave surface [m]; ±inf allowed
        (wholly dry / wholly submerged), NaN rejected.
    t23, t33 : array_like
        Global-Z components of the local axes i2 and i3 [-]; must be finite.
    """
    arrays = [np.asarray(a, dtype=np.float64) for a in (z_rel, t23, t33)]
    shapes = {a.shape for a in arrays if a.ndim}
    try:
        if len(shapes) <= 1:  # the usual case: arrays of one shape, and 0-d scalars
            shape = shapes.pop() if shapes else ()
        else:
            shape = np.broadcast_shapes(*(a.shape for a in arrays))
    except ValueError as exc:
        raise ValueError(
            f"z_rel, t23, t33 have shapes {arrays[0].shape}, {arrays[1].shape}, "
            f"{arrays[2].shape}: expected shapes that broadcast together"
        ) from exc
    size = math.prod(shape)
    flat: list[FloatArray] = []
    for a, name in zip(arrays, ("z_rel", "t23", "t33"), strict=True):
        if not np.isfinite(a).all():
            if name == "z_rel":
                bad, expected = np.isnan(a), "a number [m], not NaN"
            else:
                bad, expected = ~np.isfinite(a), "a finite number"
            if bad.any():
                raise _first_bad(name, a, bad, expected)
        if a.size == 1:
            flat.append(a.reshape(()))
        elif a.shape == shape:
            flat.append(a.ravel())
        else:
            flat.append(np.broadcast_to(a, shape).ravel())
    return Poses(shape, size, flat[0], flat[1], flat[2])


def normalise(
    z_rel: FloatArray, t23: FloatArray, t33: FloatArray, extent: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Reduce poses to ``(c, n_y, n_z, d)``.

    Parameters
    ----------
    z_rel, t23, t33 : ndarray
        Poses (broadcastable) [m], [-], [-].
    extent : float
        Largest distance of any point of the section from its centre [m].

    Returns
    -------
    c : ndarray
        sqrt(T23² + T33²), the cosine of the pitch [-].
    n_y, n_z : ndarray
        Unit up-direction in the section plane [-] ((0, 1) where c = 0).
    d : ndarray
        Distance of the water line from the section centre along n [m], clipped to
        [−2·extent, 2·extent] (beyond that the section is wholly dry or wet anyway).

    Notes
    -----
    A vertical element (T23 = T33 = 0) has its section plane horizontal: the section is
    wholly submerged when Z_rel < 0 and wholly dry when Z_rel >= 0 (the immersed part
    ``0 < −Z_rel`` is then all or nothing). Its derivatives with respect to Z_rel are
    returned as zero (the true derivative is a Dirac pulse at Z_rel = 0).
    """
    z_rel, t23, t33 = (np.atleast_1d(a) for a in np.broadcast_arrays(z_rel, t23, t33))
    c = np.sqrt(t23 * t23 + t33 * t33)
    lim = 2.0 * extent
    vertical = c == 0.0
    if vertical.any():
        safe = np.where(vertical, 1.0, c)
        n_y = np.where(vertical, 0.0, t23 / safe)
        n_z = np.where(vertical, 1.0, t33 / safe)
        d = np.where(vertical, np.where(z_rel < 0.0, lim, -lim), -z_rel / safe)
    else:
        inv = 1.0 / c
        n_y = t23 * inv
        n_z = t33 * inv
        d = -z_rel * inv
    clamp(d, -lim, lim, out=d)
    return c, n_y, n_z, d


def evaluate(
    kernel: Kernel | None,
    poses: Poses,
    extent: float,
    block: int = BLOCK_VALUES,
    raw_kernel: RawKernel | None = None,
) -> Immersion:
    """Run a kernel over the poses block by block.

    ``kernel(c, n_y, n_z, d)`` returns the seven :class:`Immersion` fields in declaration
    order, each of the block's length or a scalar; alternatively ``raw_kernel(z_rel, t23,
    t33, out)`` takes the raw poses and writes the fields into the seven views ``out``. The
    loop is over blocks of ``block`` poses, not over poses: every block is one set of
    vectorised numpy operations on cache-sized arrays.
    """
    out = np.empty((7, poses.size))
    step = max(1, int(block))
    for start in range(0, poses.size, step):
        stop = min(start + step, poses.size)
        z, ty, tz = poses.block(start, stop)
        if raw_kernel is not None:
            raw_kernel(z, ty, tz, [row[start:stop] for row in out])
            continue
        assert kernel is not None
        values = kernel(*normalise(z, ty, tz, extent))
        for k, v in enumerate(values):
            out[k, start:stop] = v
    return Immersion(*(row.reshape(poses.shape) for row in out))


def darea_from_waterline(waterline: FloatArray, c: FloatArray) -> FloatArray:
    """dA_S/dZ_rel = −b_w/c [m]; zero for a vertical element (c = 0, where b_w = 0)."""
    return -waterline / np.maximum(c, TINY)


def buoyancy_moment(immersion: Immersion, t23: ArrayLike = 0.0, t33: ArrayLike = 1.0) -> FloatArray:
    """Moment about the local x-axis of the buoyancy, per unit rho·g [m^3].

    M_x / (rho g) = A_S·(y_B·T33 − z_B·T23): the local-x component of r_B × (A_S·I3)
    restricted to the section plane, as in the strip-theory buoyancy (Ormberg 1991),
    f_n^Buoy = rho g A_S (T23 i2 + T33 i3).

    Parameters
    ----------
    immersion : Immersion
        Result of ``section.immersion(z_rel, t23, t33)`` for the same pose.
    t23, t33 : array_like
        The pose's global-Z components of i2 and i3 [-].
    """
    a = immersion.area
    return np.asarray(a * (immersion.y_b * np.asarray(t33) - immersion.z_b * np.asarray(t23)))
