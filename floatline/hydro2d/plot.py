"""Plots of an :class:`~floatline.hydro2d.ImmersionTable` (matplotlib, Agg)."""

from __future__ import annotations

import os

import numpy as np

from floatline.hydro2d.table import ImmersionTable


def plot_table(table: ImmersionTable, path: str | os.PathLike[str], title: str = "") -> None:
    """Write a PNG of the table: a and b against Z_rel, and against ω²R/g.

    Non-dimensional as is usual for 2D coefficients: added mass by ρA (A the full section
    area), damping by ρωA, roll terms by ρA R² and ρωA R², R = b/2 the half-breadth.
    Upper row: against Z_rel/R for every frequency, from three heights below the
    submergence transition to dry (the bridged band around the transition shaded; deeper
    rows continue to the deep value). Lower row: against ω²R/g at the still-water immersion
    of a floating section (Z_rel = 0), just submerged and half-way to dry.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    outline = table.outline
    half_breadth = float(outline[:, 0].max())
    y, z = outline[:, 0], outline[:, 1]
    # shoelace over the half outline closed along the centre line, times two
    area = float(abs(np.sum(y[:-1] * z[1:] - y[1:] * z[:-1])))
    rho = table.rho
    height = float(np.ptp(z))
    z_left = max(float(table.z_rel[0]), table.z_submerged - 3.0 * height)
    zr = np.linspace(z_left, table.z_dry + 0.1 * half_breadth, 600)
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), constrained_layout=True)
    colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.9, len(table.omega)))
    names = (("a22", "a33"), ("b22", "b33"), ("a44", "b44", "a24", "b24"))
    for w, color in zip(table.omega, colors, strict=True):
        c = table(zr, omega=w)
        nu = w * w * half_breadth / table.g
        scale: dict[str, float] = {
            "a22": rho * area, "a33": rho * area, "b22": rho * w * area, "b33": rho * w * area,
            "a44": rho * area * half_breadth**2, "b44": rho * w * area * half_breadth**2,
            "a24": rho * area * half_breadth, "b24": rho * w * area * half_breadth,
        }
        styles = {"a22": "-", "a33": "--", "b22": "-", "b33": "--",
                  "a44": "-", "b44": "--", "a24": ":", "b24": "-."}
        for ax, group in zip(axes[0], names, strict=True):
            for name in group:
                label = f"{name}, ω²R/g={nu:.3g}" if len(table.omega) <= 4 else (
                    name if w == table.omega[0] else None)
                ax.plot(zr / half_breadth, getattr(c, name) / scale[name], styles[name],
                        color=color, label=label)
    for ax, ylabel in zip(axes[0], ("A/(ρA)", "B/(ρωA)", "roll: A/(ρAR^n), B/(ρωAR^n)"),
                          strict=True):
        band = 0.05 * height / half_breadth
        ax.axvspan(table.z_submerged / half_breadth - band,
                   table.z_submerged / half_breadth + band, color="0.9")
        ax.axvline(table.z_submerged / half_breadth, color="0.6", lw=0.8)
        ax.axvline(table.z_dry / half_breadth, color="0.6", lw=0.8)
        ax.set_xlabel("Z_rel / R   (R = half-breadth)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    nu = table.omega**2 * half_breadth / table.g
    picks = (0.0, table.z_submerged - 0.1 * np.ptp(z), 0.5 * (table.z_dry + 0.0))
    for z_pick, marker in zip(picks, ("o", "s", "^"), strict=True):
        c = table(np.full(len(table.omega), z_pick), omega=table.omega)
        axes[1, 0].plot(nu, c.a22 / (rho * area), marker + "-", label=f"a22, Z_rel={z_pick:.3g}")
        axes[1, 0].plot(nu, c.a33 / (rho * area), marker + "--", label=f"a33, Z_rel={z_pick:.3g}")
        axes[1, 1].plot(nu, c.b22 / (rho * table.omega * area), marker + "-",
                        label=f"b22, Z_rel={z_pick:.3g}")
        axes[1, 1].plot(nu, c.b33 / (rho * table.omega * area), marker + "--",
                        label=f"b33, Z_rel={z_pick:.3g}")
        axes[1, 2].plot(nu, c.a44 / (rho * area * half_breadth**2), marker + "-",
                        label=f"a44, Z_rel={z_pick:.3g}")
        axes[1, 2].plot(nu, c.b44 / (rho * table.omega * area * half_breadth**2), marker + "--",
                        label=f"b44, Z_rel={z_pick:.3g}")
    for ax, ylabel in zip(axes[1], ("A/(ρA)", "B/(ρωA)", "roll / (ρ(ω)AR²)"), strict=True):
        ax.set_xlabel("ω²R/g")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title or "2D added mass and damping (Frank close-fit)")
    fig.savefig(path, dpi=110)
    plt.close(fig)

