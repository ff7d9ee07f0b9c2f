"""Plots of an :class:`~floatline.hydro2d.ImmersionTable` (matplotlib, Agg)."""

from __future__ import annotations

import os

import numpy as np

from floatline.hydro2d.table import ImmersionTable


def _has_roll(table: ImmersionTable, zr: np.ndarray) -> bool:
    """Whether the section has roll terms at all (a circle's are exactly zero)."""
    for w in table.omega:
        c = table(zr, omega=w)
        if any(np.any(getattr(c, n) != 0.0) for n in ("a44", "b44", "a24", "b24")):
            return True
    return False


def plot_table(table: ImmersionTable, path: str | os.PathLike[str], title: str = "",
               roll: bool | None = None) -> None:
    """Write a PNG of the table: a and b against Z_rel, and against ω²R/g.

    Non-dimensional as is usual for 2D coefficients: added mass by ρA (A the full section
    area), damping by ρωA, roll terms by ρA R² and ρωA R², R = b/2 the half-breadth.
    Upper row: against Z_rel/R over the floating range (from half a section height below
    full submergence to dry), one colour per frequency (colour bar); the band around full
    submergence, where the table bridges the close-fit solution to the deep value, is shaded
    and labelled. Lower row: against ω²R/g at the still-water immersion of a floating section
    (Z_rel = 0), just submerged and half-way to dry. Sections without roll terms (circles:
    exactly zero) get no roll panels.

    ``roll`` False leaves the roll panels out (a circle: the load model sets its roll terms
    to zero, the table's are the close-fit solution's numerical noise); None decides from
    the table.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    outline = table.outline
    half_breadth = float(outline[:, 0].max())
    y, z = outline[:, 0], outline[:, 1]
    # shoelace over the half outline closed along the centre line, times two
    area = float(abs(np.sum(y[:-1] * z[1:] - y[1:] * z[:-1])))
    rho = table.rho
    height = float(np.ptp(z))
    z_left = max(float(table.z_rel[0]), table.z_submerged - 0.5 * height)
    zr = np.linspace(z_left, table.z_dry + 0.1 * half_breadth, 600)
    if roll is None:
        roll = _has_roll(table, zr)
    n_col = 3 if roll else 2
    fig, axes = plt.subplots(2, n_col, figsize=(5.0 * n_col, 8.5), constrained_layout=True)
    cmap = plt.get_cmap("viridis")
    norm = Normalize(float(np.min(table.omega)), float(np.max(table.omega)) + 1e-12)
    names = (("a22", "a33"), ("b22", "b33"), ("a44", "b44", "a24", "b24"))[:n_col]
    styles = {"a22": "-", "a33": "--", "b22": "-", "b33": "--",
              "a44": "-", "b44": "--", "a24": ":", "b24": "-."}
    for k, w in enumerate(table.omega):
        color = cmap(0.9 * norm(w))
        c = table(zr, omega=w)
        scale: dict[str, float] = {
            "a22": rho * area, "a33": rho * area, "b22": rho * w * area, "b33": rho * w * area,
            "a44": rho * area * half_breadth**2, "b44": rho * w * area * half_breadth**2,
            "a24": rho * area * half_breadth, "b24": rho * w * area * half_breadth,
        }
        for ax, group in zip(axes[0], names, strict=True):
            for name in group:
                # line styles name the coefficients; colours the frequencies (colour bar)
                ax.plot(zr / half_breadth, getattr(c, name) / scale[name], styles[name],
                        color=color, label=name if k == 0 else None)
    ylabels = ("added mass A/(ρA) [-]", "damping B/(ρωA) [-]",
               "roll: A/(ρAR^n), B/(ρωAR^n) [-]")
    from floatline.hydro2d.table import BAND

    band = BAND * height / half_breadth
    for ax, ylabel in zip(axes[0], ylabels, strict=False):
        ax.axvspan(table.z_submerged / half_breadth - band,
                   table.z_submerged / half_breadth + band, color="0.9",
                   label="bridged (interpolated across)")
        ax.axvline(table.z_submerged / half_breadth, color="0.6", lw=0.8,
                   label="just submerged")
        ax.axvline(table.z_dry / half_breadth, color="0.3", lw=0.8, ls=":", label="dry")
        ax.set_xlabel("Z_rel / R [-]   (R = half-breadth)")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=list(axes[0]),
                 label="wave frequency ω [rad/s]", shrink=0.9)
    nu = table.omega**2 * half_breadth / table.g
    picks = (0.0, table.z_submerged - 0.1 * np.ptp(z), 0.5 * (table.z_dry + 0.0))
    for z_pick, marker in zip(picks, ("o", "s", "^"), strict=True):
        c = table(np.full(len(table.omega), z_pick), omega=table.omega)
        where = f"Z_rel = {z_pick:.3g} m"
        axes[1, 0].plot(nu, c.a22 / (rho * area), marker + "-", label=f"a22, {where}")
        axes[1, 0].plot(nu, c.a33 / (rho * area), marker + "--", label=f"a33, {where}")
        axes[1, 1].plot(nu, c.b22 / (rho * table.omega * area), marker + "-",
                        label=f"b22, {where}")
        axes[1, 1].plot(nu, c.b33 / (rho * table.omega * area), marker + "--",
                        label=f"b33, {where}")
        if roll:
            axes[1, 2].plot(nu, c.a44 / (rho * area * half_breadth**2), marker + "-",
                            label=f"a44, {where}")
            axes[1, 2].plot(nu, c.b44 / (rho * table.omega * area * half_breadth**2),
                            marker + "--", label=f"b44, {where}")
    lower = ("added mass A/(ρA) [-]", "damping B/(ρωA) [-]", "roll / (ρ(ω)AR²) [-]")
    for ax, ylabel in zip(axes[1], lower, strict=False):
        ax.set_xlabel("ω²R/g [-]")
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title or "2D added mass and damping (Frank close-fit)")
    fig.get_layout_engine().set(h_pad=0.15)  # type: ignore[union-attr, call-arg]
    fig.text(0.01, 0.003, "Just below full submergence the coefficients vary steeply: the "
             "water layer over the section is thin, and a body just under the surface can "
             "have a negative heave added mass at low frequencies (Ogilvie 1963). The table "
             "bridges that range to the deep value in the shaded band.", fontsize=7,
             color="0.3", ha="left", va="bottom")
    fig.savefig(path, dpi=110)
    plt.close(fig)
