"""3D pictures of a run drawn element by element, with the wave surface of its model.

:func:`floatline.results.plot_snapshot` draws the nodes as one polyline; a model of several
lines (a ring with its mooring lines) needs its elements drawn as segments, which the
results file holds in ``element_nodes``. The wave surface comes from the model text stored in
the file (``model_text``): the sea is rebuilt from it, so the surface is exactly the one the
run used.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
Surface = Callable[[FloatArray, FloatArray, float], Any]


def sea_of(ds: xr.Dataset) -> Any | None:
    """The :class:`floatline.waves.Sea` of the run in ``ds`` (from its stored model text)."""
    text = ds.attrs.get("model_text")
    if not text:
        return None
    from floatline.model.build import make_sea
    from floatline.model.validate import validate_text

    spec, _ = validate_text(str(text), "model_text")
    ramp = float(ds.attrs.get("setting.ramp_duration", 0.0))
    return make_sea(spec, ramp)


def _segments(ds: xr.Dataset, xyz: FloatArray) -> FloatArray:
    if "element_nodes" in ds.variables:
        conn = np.asarray(ds["element_nodes"].values, dtype=np.int64)
        return np.stack([xyz[conn[:, 0]], xyz[conn[:, 1]]], axis=1)
    return np.stack([xyz[:-1], xyz[1:]], axis=1)


def _draw(ax: Any, ds: xr.Dataset, i_time: int, surface: Surface | None, grid: int,
          limits: tuple[FloatArray, FloatArray]) -> None:
    from mpl_toolkits.mplot3d.art3d import Line3DCollection

    t = float(ds["time"].values[i_time])
    xyz = np.asarray(ds["position"].isel(time=i_time).values, dtype=float)
    lo, hi = limits
    ax.cla()
    if surface is not None:
        gx = np.linspace(lo[0], hi[0], grid)
        gy = np.linspace(lo[1], hi[1], grid)
        xx, yy = np.meshgrid(gx, gy)
        eta = np.asarray(surface(xx.ravel(), yy.ravel(), t), dtype=float).reshape(xx.shape)
        ax.plot_surface(xx, yy, eta, cmap="Blues_r", alpha=0.4, lw=0, antialiased=True)
    if "initial_position" in ds.variables:
        x0 = np.asarray(ds["initial_position"].values, dtype=float)
        ax.add_collection3d(Line3DCollection(_segments(ds, x0), colors="0.6", linestyles="--",
                                             linewidths=0.8))
    ax.add_collection3d(Line3DCollection(_segments(ds, xyz), colors="C3", linewidths=2.0))
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    dx, dy = hi[0] - lo[0], hi[1] - lo[1]
    ax.set_box_aspect((1.0, float(np.clip(dy / max(dx, 1e-9), 0.15, 1.0)), 0.4))
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    # drawn height per metre over drawn length per metre (box 1 long, 0.4 high)
    factor = 0.4 * max(dx, 1e-9) / max(float(hi[2] - lo[2]), 1e-9)
    scale = ("vertical and horizontal to the same scale" if factor <= 1.05 else
             f"vertical scale exaggerated {factor:.3g} times")
    ax.set_title(f"t = {t:.4g} s ({scale})", fontsize=9)


def _limits(ds: xr.Dataset) -> tuple[FloatArray, FloatArray]:
    pos = np.asarray(ds["position"].values, dtype=float)
    lo = np.nanmin(pos, axis=(0, 1))
    hi = np.nanmax(pos, axis=(0, 1))
    span = float(max(np.max(hi[:2] - lo[:2]), 1e-6))
    pad = 0.05 * span
    lo = lo - np.array([pad, pad, 0.0])
    hi = hi + np.array([pad, pad, 0.0])
    lo[2] = min(lo[2], -1.0)
    hi[2] = max(hi[2], 1.0)
    return lo, hi


def snapshots(ds: xr.Dataset, times: Sequence[float], out_dir: str | os.PathLike[str],
              stem: str, surface: Surface | None = None, grid: int = 40,
              dpi: int = 110) -> list[Path]:
    """One PNG per time (nearest output step): ``<stem>_snapshot_t<time>.png``."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    limits = _limits(ds)
    tvals = np.asarray(ds["time"].values, dtype=float)
    out = []
    for t in times:
        i = int(np.argmin(np.abs(tvals - t)))
        fig = Figure(figsize=(8.0, 6.0), layout="constrained")
        FigureCanvasAgg(fig)
        ax = fig.add_subplot(projection="3d")
        _draw(ax, ds, i, surface, grid, limits)
        path = Path(out_dir) / f"{stem}_snapshot_t{tvals[i]:g}.png"
        fig.savefig(path, dpi=dpi)
        out.append(path)
    return out


def animation(ds: xr.Dataset, path: str | os.PathLike[str], surface: Surface | None = None,
              max_frames: int = 120, fps: int = 10, grid: int = 30, dpi: int = 80) -> Path:
    """An animated GIF of the run (at most ``max_frames`` evenly spaced output steps)."""
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    n = ds.sizes["time"]
    frames = np.unique(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int))
    limits = _limits(ds)
    fig = Figure(figsize=(7.0, 5.0), layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")

    def frame(i: int) -> list[Any]:
        _draw(ax, ds, int(i), surface, grid, limits)
        return []

    anim = FuncAnimation(fig, frame, frames=frames, blit=False)
    out = Path(path)
    anim.save(str(out), writer=PillowWriter(fps=fps), dpi=dpi)
    return out
