"""Added mass and damping tabulated over the relative immersion Z_rel (Ormberg 1991).

The load model needs A_ij(Z_rel) and B_ij(Z_rel) at the wave frequency for every
sub-element at every Newton iteration, so they are precomputed once per section and
frequency on a grid of Z_rel and interpolated:

* the grid runs from dry (Z_rel = −z_min, all coefficients zero) to a depth where the free
  surface no longer matters (top of the section ``max(10 a, 2.5/K)`` below the surface,
  at most 50 a, with a the larger half-dimension; there e^{−2Kd} < 1 % and the image
  term 2(a/2h)² < 0.5 %), with knots graded geometrically toward the submergence
  transition Z_rel = −z_max from both sides (:func:`immersion_grid`);
* the transition itself is bridged: where the top of the section meets the surface linear
  theory has no limit (the coefficients stay bounded but oscillate in ln h, h the gap over a
  just-submerged top or the freeboard of a just-piercing one, with a period ≈ 2π/√(2KR)
  measured on a circle), so there are no knots within ``band·height`` (default 0.5 %) of
  it and the interpolant joins the two sides; near it the solutions take up to four times
  the segments (:func:`segments_at`);
* between knots: PCHIP (C¹, no new extrema — an added mass that starts at zero when dry
  stays non-negative); in frequency likewise when several are given;
* outside: dry gives zeros, deeper than the grid gives the deepest row.

Tables are cached on disk (``cache_dir``) under a SHA-256 of everything they depend on
(outline, frequencies, ρ, g, segments, grid, method version), so a second run reuses them.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from floatline.constants import DEFAULTS
from floatline.hydro2d.contour import MIN_SEGMENTS, Wetting, check_half_outline, wet_contour
from floatline.hydro2d.interpolate import cubic_pieces, hermite, pchip_slopes
from floatline.hydro2d.solver import (
    COEFFICIENT_NAMES,
    Coefficients,
    _check_omega,
    _check_positive,
    _outline_of,
    _rankine,
    _solve,
    discretise_contour,
)

FloatArray = NDArray[np.float64]

#: Bump when the numbers a table holds would change for the same inputs.
METHOD_VERSION = "frank-closefit-2"

#: The bridged half-width around the submergence transition (a fraction of the height),
#: the growth of the knot spacing away from it, and how far the graded knots reach.
BAND = 0.005
RATIO = 1.3
GRADED_SHARE = 0.3
#: Share of the remaining knots on the dry side (the rest go to the deep end).
DRY_SHARE = 0.7

UNITS = {
    "a22": "kg/m", "a33": "kg/m", "a44": "kg m", "a24": "kg",
    "b22": "kg/(m s)", "b33": "kg/(m s)", "b44": "kg m/s", "b24": "kg/s",
}
LONG_NAMES = {
    "a22": "sway added mass A22", "a33": "heave added mass A33",
    "a44": "roll added moment of inertia A44 (about the section centre)",
    "a24": "sway-roll added mass A24 = A42 (about the section centre)",
    "b22": "sway potential damping B22", "b33": "heave potential damping B33",
    "b44": "roll potential damping B44 (about the section centre)",
    "b24": "sway-roll potential damping B24 = B42 (about the section centre)",
}


def immersion_grid(
    outline: FloatArray, k_min: float, n_immersions: int, band: float = BAND,
    ratio: float = RATIO,
) -> tuple[FloatArray, float]:
    """Z_rel knots (ascending: deepest first, dry last) [m] and the deep depth of the top [m].

    Around the submergence transition Z_rel = −z_max the knots are geometric in the distance
    h = |Z_rel + z_max| with ``ratio`` q, from ``band``·height (the bridged half-width) to
    0.3·height, on both sides (m knots each: ⌈ln(0.3/band)/ln q⌉ + 1, fewer with a coarser
    ratio when ``n_immersions`` is too small for them); of the rest, 70 % continue to dry
    (clustered toward it, h = 0.3 + 0.7 sin(πv/2) of the height) and 30 % geometrically to
    the deep end (the top of the section max(10 a, 2.5/K) below the surface, at most 50 a).
    The coefficients oscillate in ln h near the transition with a period ≈ 2π/√(2KR)
    (measured on the circle; the just-submerged gap and the just-piercing top alike), which
    the geometric knots follow.
    """
    if int(n_immersions) != n_immersions or n_immersions < 8:
        raise ValueError(
            f"n_immersions = {n_immersions!r}: expected an integer >= 8 (dry, partly and "
            "fully submerged rows)"
        )
    if not (0.0 < band < 0.25):
        raise ValueError(f"band = {band!r}: expected a fraction of the height in (0, 0.25)")
    if not ratio > 1.0:
        raise ValueError(f"ratio = {ratio!r}: expected > 1 (the growth of the knot spacing)")
    n_immersions = int(n_immersions)
    z_min, z_max = float(outline[:, 1].min()), float(outline[:, 1].max())
    height = z_max - z_min
    a = 0.5 * max(2.0 * float(outline[:, 0].max()), height)
    gap = band * height
    depth = float(min(max(10.0 * a, 2.5 / k_min), 50.0 * a))
    h_graded = max(GRADED_SHARE * height, 2.0 * gap)
    m = max(2, int(math.ceil(math.log(h_graded / gap) / math.log(ratio))) + 1)
    m = max(1, min(m, (n_immersions - 4) // 2))  # leave knots for both outer ranges
    geometric = gap * (h_graded / gap) ** np.linspace(0.0, 1.0, m) if m > 1 else np.array([gap])
    rest = n_immersions - 2 * m
    n_dry = int(round(DRY_SHARE * rest))
    n_deep = rest - n_dry
    v = np.linspace(0.0, 1.0, n_dry + 1)[1:]
    to_dry = h_graded + (height - h_graded) * np.sin(0.5 * np.pi * v)
    w = np.linspace(0.0, 1.0, n_deep + 1)[1:]
    to_deep = h_graded * (max(depth, 2.0 * h_graded) / h_graded) ** w
    partial = -z_max + np.concatenate([geometric, to_dry])
    partial[-1] = -z_min  # exactly dry
    deep = -z_max - np.concatenate([geometric, to_deep])
    return np.concatenate([deep[::-1], partial]), depth


def segments_at(z_rel: float, outline: FloatArray, n_segments: int,
                most: float = 4.0) -> int:
    """Segments of the Frank solution at one knot: ``n_segments`` away from the submergence
    transition, up to four times as many within half the height of it,
    n·clip(√(0.5/η), 1, ``most``) with η = |Z_rel + z_max|/height (the just-submerged gap and the
    just-piercing top need them: within 0.05 R of the transition the circle's coefficients
    at 40 segments were up to 3.8 % of ρπR² off those at 640, at 160 up to 0.4 %)."""
    z_min, z_max = float(outline[:, 1].min()), float(outline[:, 1].max())
    eta = abs(z_rel + z_max) / (z_max - z_min)
    factor = min(most, max(1.0, math.sqrt(0.5 / max(eta, 1e-12))))
    return int(round(n_segments * factor))


def _cache_key(payload: dict[str, Any], outline: FloatArray) -> str:
    h = hashlib.sha256()
    h.update(json.dumps(payload, sort_keys=True).encode())
    h.update(np.ascontiguousarray(outline, dtype="<f8").tobytes())
    return h.hexdigest()


@dataclass(frozen=True, eq=False)
class ImmersionTable:
    """A_ij and B_ij per unit length against Z_rel (and ω) for one section.

    Build with :meth:`build`; evaluate with ``table(z_rel)`` (``omega=`` when the table has
    several frequencies). Attributes hold the knots: ``z_rel`` (n_z,) ascending [m],
    ``omega`` (n_w,) ascending [rad/s], ``values`` (n_w, n_z, 8) in the order of
    :data:`~floatline.hydro2d.COEFFICIENT_NAMES` [SI], and the inputs they came from.
    """

    z_rel: FloatArray
    omega: FloatArray
    values: FloatArray
    outline: FloatArray
    rho: float
    g: float
    n_segments: int
    remove_irregular: bool
    key: str
    deep_depth: float

    # ------------------------------------------------------------------ building
    @classmethod
    def build(
        cls,
        section: object,
        omega: float | Sequence[float] | FloatArray,
        rho: float = DEFAULTS.water_density,
        n_segments: int = 40,
        n_immersions: int = 64,
        cache_dir: str | os.PathLike[str] | None = None,
        g: float = DEFAULTS.gravity,
        remove_irregular: bool = True,
        band: float = BAND,
        transition_segments: float = 4.0,
    ) -> ImmersionTable:
        """Compute (or load from ``cache_dir``) the table of a section.

        Parameters
        ----------
        section : Section or array_like (n, 2)
            Anything with ``half_outline()`` (floatline.sections), or the half outline
            itself (y >= 0, z) [m] from keel to top in section coordinates.
        omega : float or 1-D array
            Wave frequency or frequencies ω [rad/s], > 0.
        rho : float
            Water density [kg/m^3].
        n_segments : int
            Segments on the immersed half contour away from the submergence transition
            (>= 4); up to four times as many near it (:func:`segments_at`).
        n_immersions : int
            Knots in Z_rel, including the dry one (>= 8).
        cache_dir : path or None
            Directory for cached tables; None computes without caching.
        g : float
            Gravity [m/s^2].
        remove_irregular : bool
            Use the impedance lid against irregular frequencies (default).
        band : float
            Half-width of the bridged band around the submergence transition, as a
            fraction of the section height [-].
        transition_segments : float
            At most this many times ``n_segments`` near the transition
            (:func:`segments_at`; 1 for none).
        """
        outline = _outline_of(section)
        if not transition_segments >= 1.0:
            raise ValueError(f"transition_segments = {transition_segments!r}: expected >= 1 "
                             "(a factor on n_segments near the submergence transition)")
        om = np.sort(_check_omega(omega))
        if len(np.unique(om)) != len(om):
            raise ValueError(f"omega = {om.tolist()} rad/s: expected distinct frequencies")
        rho = _check_positive("rho", rho, "kg/m^3")
        g = _check_positive("g", g, "m/s^2")
        if int(n_segments) != n_segments or n_segments < MIN_SEGMENTS:
            raise ValueError(
                f"n_segments = {n_segments!r}: expected an integer >= {MIN_SEGMENTS}"
            )
        n_segments = int(n_segments)
        k = om * om / g
        z_grid, depth = immersion_grid(outline, float(k.min()), n_immersions, band)
        payload = {
            "method": METHOD_VERSION,
            "omega": om.tolist(),
            "rho": rho,
            "g": g,
            "n_segments": n_segments,
            "n_immersions": int(n_immersions),
            "remove_irregular": bool(remove_irregular),
            "band": float(band),
            "grid": hashlib.sha256(np.ascontiguousarray(z_grid).tobytes()).hexdigest(),
            "transition_segments": float(transition_segments),
        }
        key = _cache_key(payload, outline)
        path = Path(cache_dir) / f"hydro2d-{key[:24]}.npz" if cache_dir is not None else None
        if path is not None and path.exists():
            loaded = cls.load(path)
            if loaded.key == key:
                return loaded
        values = np.zeros((len(om), len(z_grid), len(COEFFICIENT_NAMES)))
        for iz, z in enumerate(z_grid):
            contour = wet_contour(outline, float(z))
            if contour.wetting is Wetting.DRY:
                continue
            n_seg = segments_at(float(z), outline, n_segments, transition_segments)
            geo = _rankine(discretise_contour(contour, n_seg, remove_irregular))
            for iw in range(len(om)):
                sol = _solve(geo, float(om[iw]), float(k[iw]), rho)
                values[iw, iz] = _symmetrised(sol.coefficients)
        table = cls(z_grid, om, values, outline, rho, g, n_segments, bool(remove_irregular),
                    key, depth)
        if path is not None:
            table.save(path)
        return table

    # ------------------------------------------------------------------ evaluation
    @cached_property
    def _cubics(self) -> FloatArray:
        """Per-interval cubic coefficients (n_z − 1, 4, n_w, 8) in t = (Z − Z_i)/h_i.

        From the PCHIP knots: p(t) = y0 + h d0 t + (3Δ − h(2d0 + d1)) t² + (h(d0 + d1) − 2Δ) t³,
        Δ = y1 − y0; computed once so that a lookup is one gather and a Horner step.
        """
        y = np.moveaxis(self.values, 1, 0)  # (n_z, n_w, 8)
        return cubic_pieces(self.z_rel, y, pchip_slopes(self.z_rel, y))

    def _rows(self, z: FloatArray, derivative: bool) -> FloatArray:
        """Values (n_w, z.size, 8) interpolated in Z_rel for every frequency row."""
        x = self.z_rel
        flat = np.clip(z.reshape(-1), x[0], x[-1])
        i = np.clip(np.searchsorted(x, flat, side="right") - 1, 0, len(x) - 2)
        h = x[i + 1] - x[i]
        t = ((flat - x[i]) / h)[:, None, None]
        c = self._cubics[i]  # (m, 4, n_w, 8)
        if derivative:
            out = (c[:, 1] + t * (2.0 * c[:, 2] + t * 3.0 * c[:, 3])) / h[:, None, None]
            outside = (z.reshape(-1) < x[0]) | (z.reshape(-1) > x[-1])
            out[outside] = 0.0
        else:
            out = c[:, 0] + t * (c[:, 1] + t * (c[:, 2] + t * c[:, 3]))
            out[flat >= x[-1]] = self.values[:, -1]  # exactly the dry row (zeros)
        return np.moveaxis(out, 1, 0)

    def _evaluate(
        self, z_rel: ArrayLike, omega: ArrayLike | None, derivative: bool
    ) -> Coefficients:
        z = np.asarray(z_rel, dtype=float)
        if np.any(np.isnan(z)):
            raise ValueError("z_rel contains NaN: expected heights of the section centre [m]")
        if omega is None:
            if len(self.omega) > 1:
                raise ValueError(
                    f"this table holds {len(self.omega)} frequencies "
                    f"({self.omega.min():.4g}..{self.omega.max():.4g} rad/s): pass omega=..."
                )
            shape = z.shape
            vals = self._rows(z, derivative)[0]
        else:
            w = np.asarray(omega, dtype=float)
            lo, hi = self.omega[0], self.omega[-1]
            tol = 1e-9 * hi
            if np.any(~np.isfinite(w)) or np.any(w < lo - tol) or np.any(w > hi + tol):
                raise ValueError(
                    f"omega = {w!r} rad/s: expected values within the table's range "
                    f"[{lo:.6g}, {hi:.6g}] rad/s"
                )
            z_b, w_b = np.broadcast_arrays(z, w)
            shape = z_b.shape
            rows = self._rows(z_b, derivative)  # (n_w, m, 8)
            if len(self.omega) == 1:
                vals = rows[0]
            else:
                slopes = pchip_slopes(self.omega, rows)
                vals = hermite(self.omega, rows, slopes, w_b.reshape(-1), per_column=True)
        return Coefficients.from_stack(vals.reshape(shape + (len(COEFFICIENT_NAMES),)))

    def __call__(self, z_rel: ArrayLike, omega: ArrayLike | None = None) -> Coefficients:
        """Coefficients at relative immersions ``z_rel`` [m] (any shape) [SI per unit length].

        ``omega`` [rad/s] (broadcasting with ``z_rel``) is needed when the table holds
        several frequencies; it must lie within their range.
        """
        return self._evaluate(z_rel, omega, derivative=False)

    def derivative(self, z_rel: ArrayLike, omega: ArrayLike | None = None) -> Coefficients:
        """d/dZ_rel of the interpolated coefficients [SI per m] (0 outside the grid)."""
        return self._evaluate(z_rel, omega, derivative=True)

    @property
    def z_dry(self) -> float:
        """Z_rel at and above which the section is dry [m]."""
        return float(self.z_rel[-1])

    @property
    def z_submerged(self) -> float:
        """Z_rel at and below which the section is wholly submerged [m]."""
        return float(-self.outline[:, 1].max())

    # ------------------------------------------------------------------ files
    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the table to an ``.npz`` file (atomically)."""
        target = Path(path)
        target.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=target.parent, suffix=".npz.tmp")
        os.close(fd)
        with open(tmp, "wb") as fh:
            np.savez(
                fh, z_rel=self.z_rel, omega=self.omega, values=self.values,
                outline=self.outline,
                meta=np.array(json.dumps({
                    "rho": self.rho, "g": self.g, "n_segments": self.n_segments,
                    "remove_irregular": self.remove_irregular, "key": self.key,
                    "deep_depth": self.deep_depth,
                })),
            )
        os.replace(tmp, target)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> ImmersionTable:
        """Read a table written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as data:
            meta = json.loads(str(data["meta"]))
            return cls(
                np.array(data["z_rel"]), np.array(data["omega"]), np.array(data["values"]),
                check_half_outline(data["outline"]), float(meta["rho"]), float(meta["g"]),
                int(meta["n_segments"]), bool(meta["remove_irregular"]), str(meta["key"]),
                float(meta["deep_depth"]),
            )

    def to_dataset(self) -> Any:
        """The knots as an :class:`xarray.Dataset` (dims ``omega``, ``z_rel``)."""
        import xarray as xr

        from floatline import __version__

        data_vars = {
            name: (("omega", "z_rel"), self.values[:, :, i],
                   {"units": UNITS[name], "long_name": LONG_NAMES[name]})
            for i, name in enumerate(COEFFICIENT_NAMES)
        }
        return xr.Dataset(
            data_vars,
            coords={
                "omega": ("omega", self.omega, {"units": "rad/s", "long_name": "wave frequency"}),
                "z_rel": ("z_rel", self.z_rel, {
                    "units": "m",
                    "long_name": "height of the section centre above the still water line",
                }),
            },
            attrs={
                "title": "2D added mass and potential damping per unit length",
                "method": f"Frank (1967) close-fit source method, {METHOD_VERSION}",
                "irregular_frequency_removal": "impedance lid" if self.remove_irregular
                else "none",
                "rho": self.rho, "g": self.g, "n_segments": self.n_segments,
                "cache_key": self.key, "floatline_version": __version__,
                "sign_convention": "radiation force on the structure = -(A dv/dt + B v)",
            },
        )

    def to_netcdf(self, path: str | os.PathLike[str]) -> None:
        """Write the knots to a netCDF-4 file (h5netcdf)."""
        ds = self.to_dataset()
        ds["outline_y"] = (("outline_point",), self.outline[:, 0], {"units": "m"})
        ds["outline_z"] = (("outline_point",), self.outline[:, 1], {"units": "m"})
        ds.to_netcdf(path, engine="h5netcdf")

    def to_csv(self, path: str | os.PathLike[str]) -> None:
        """Write the knots as CSV: one row per (omega, z_rel), SI units in the header."""
        cols = ["omega [rad/s]", "z_rel [m]"] + [f"{n} [{UNITS[n]}]" for n in COEFFICIENT_NAMES]
        w, z = np.meshgrid(self.omega, self.z_rel, indexing="ij")
        rows = np.column_stack([w.ravel(), z.ravel(), self.values.reshape(-1, 8)])
        np.savetxt(path, rows, delimiter=",", header=",".join(cols), comments="", fmt="%.10g")


def _symmetrised(c: Coefficients) -> FloatArray:
    """Coefficient row with a24 := (A24 + A42)/2, b24 := (B24 + B42)/2."""
    row = c.stack().astype(float)
    names = list(COEFFICIENT_NAMES)
    row[names.index("a24")] = 0.5 * (float(c.a24) + float(c.a42))
    row[names.index("b24")] = 0.5 * (float(c.b24) + float(c.b42))
    return row
