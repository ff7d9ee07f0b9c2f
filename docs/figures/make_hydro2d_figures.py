"""Figures of docs/hydro2d.md: ``python docs/figures/make_hydro2d_figures.py``.

Writes PNGs to docs/figures/hydro2d/. Every reference curve comes from an independent
source: Ursell's multipole method (re-implemented in tests/test_hydro2d_ursell.py), the
infinite-fluid coefficients of Wendel (1956) as tabulated in DNV-RP-C205 Table A-1, and the
interior eigenvalues of the rectangle (closed form).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from test_hydro2d_ursell import ursell  # noqa: E402

from floatline.hydro2d import ImmersionTable, frank_coefficients  # noqa: E402
from floatline.hydro2d.irregular import irregular_frequencies  # noqa: E402
from floatline.sections import Circle, Rectangle  # noqa: E402

OUT = Path(__file__).resolve().parent / "hydro2d"
G = 9.81
RHO = 1025.0


def circle_nodes(n: int, radius: float = 1.0) -> np.ndarray:
    th = np.linspace(-np.pi / 2, np.pi / 2, n + 1)
    pts = np.column_stack([radius * np.cos(th), radius * np.sin(th)])
    pts[0, 0] = pts[-1, 0] = 0.0
    return pts


def semicircle_vs_ursell() -> None:
    kr = np.linspace(0.02, 3.5, 260)
    om = np.sqrt(kr * G)
    half = RHO * np.pi / 2
    lid = frank_coefficients(circle_nodes(40), 0.0, om, RHO, G, 40)
    plain = frank_coefficients(circle_nodes(40), 0.0, om, RHO, G, 40, remove_irregular=False)
    kr_u = np.array([0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25,
                     2.5, 2.75, 3.0, 3.25, 3.5])
    uh = np.array([ursell(k, "heave") for k in kr_u])
    us = np.array([ursell(k, "sway") for k in kr_u])
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), constrained_layout=True)
    for ax, mode, ref, a, b in (
        (axes[0], "heave", uh, "a33", "b33"),
        (axes[1], "sway", us, "a22", "b22"),
    ):
        ax.plot(kr, getattr(plain, a) / half, color="0.75", lw=1, label="A, no lid")
        ax.plot(kr, getattr(plain, b) / (half * om), color="0.75", lw=1, ls="--",
                label="B, no lid")
        ax.plot(kr, getattr(lid, a) / half, "C0", label="A/(ρπR²/2), Frank N = 40")
        ax.plot(kr, getattr(lid, b) / (half * om), "C1", label="B/(ρωπR²/2), Frank N = 40")
        ax.plot(kr_u, ref[:, 0], "ko", ms=4, label="Ursell multipoles")
        ax.plot(kr_u, ref[:, 1], "ks", ms=4, mfc="none", label="Ursell multipoles (B)")
        ax.set_title(f"half-immersed circle, {mode}")
        ax.set_xlabel("ω²R/g")
        ax.grid(alpha=0.3)
        ax.set_ylim(0, 2.2 if mode == "heave" else 1.3)
        ax.legend(fontsize=8)
    fig.savefig(OUT / "semicircle_ursell.png", dpi=110)
    plt.close(fig)


def convergence() -> None:
    ns = np.array([8, 10, 14, 20, 28, 40, 56, 80, 113, 160])
    fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
    for kr, marker in ((0.5, "o"), (1.0, "s"), (2.0, "^")):
        om = np.sqrt(kr * G)
        ref_h = ursell(kr, "heave", n_mult=40, n_col=320)
        ref_s = ursell(kr, "sway", n_mult=40, n_col=320)
        half = RHO * np.pi / 2
        err_a, err_b = [], []
        for n in ns:
            c = frank_coefficients(circle_nodes(int(n)), 0.0, om, RHO, G, int(n))
            err_a.append(abs(float(c.a33) / half / ref_h[0] - 1))
            err_b.append(abs(float(c.b33) / (half * om) / ref_h[1] - 1)
                         + abs(float(c.b22) / (half * om) / ref_s[1] - 1))
        ax.loglog(ns, err_b, marker + "-", label=f"|ΔB33| + |ΔB22| (rel.), ω²R/g = {kr}")
        ax.loglog(ns, err_a, marker + ":", alpha=0.6, label=f"|ΔA33| (rel.), ω²R/g = {kr}")
    ax.loglog(ns, 0.15 * (ns / 10.0) ** -2, "k--", lw=0.8, label="N⁻² (slope)")
    ax.loglog(ns, 0.05 * (ns / 10.0) ** -1, "k:", lw=0.8, label="N⁻¹ (slope)")
    ax.axhline(2e-4, color="0.6", lw=0.6)
    ax.text(9, 2.3e-4, "accuracy of the multipole reference", fontsize=7, color="0.4")
    ax.set_xlabel("segments N on the half circle")
    ax.set_ylabel("relative error against Ursell")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.savefig(OUT / "convergence.png", dpi=110)
    plt.close(fig)


def irregular() -> None:
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.4), constrained_layout=True)
    cases = (("half-immersed circle R = 1 m", circle_nodes(40), 1.0),
             ("rectangle B = 2 m, T = 1 m", Rectangle(2.0, 2.0), 1.0))
    for ax, (title, sec, half_breadth) in zip(axes, cases, strict=True):
        first = irregular_frequencies(sec, 0.0, 2.5 / half_breadth, n_segments=40, n_scan=60)[0]
        k = first.k * np.linspace(0.97, 1.03, 241)
        om = np.sqrt(k * G)
        plain = frank_coefficients(sec, 0.0, om, RHO, G, 40, remove_irregular=False)
        lid = frank_coefficients(sec, 0.0, om, RHO, G, 40)
        scale = RHO * np.pi * half_breadth**2 / 2
        x = k * half_breadth
        ax.plot(x, plain.a33 / scale, color="0.6", label="A33, plain source method")
        ax.plot(x, lid.a33 / scale, "C0", label="A33, with impedance lid")
        ax.plot(x, plain.b33 / (scale * om), color="0.6", ls="--", label="B33, plain")
        ax.plot(x, lid.b33 / (scale * om), "C1", label="B33, with lid")
        ax.axvline(first.k * half_breadth, color="C3", lw=0.8)
        ax.set_title(f"{title}: K*·b/2 = {first.k * half_breadth:.4f}")
        ax.set_xlabel("ω²(B/2)/g")
        ax.set_ylabel("A/(ρπ(B/2)²/2), B/(ρωπ(B/2)²/2)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.savefig(OUT / "irregular_frequency.png", dpi=110)
    plt.close(fig)


def rectangle() -> None:
    sec = Rectangle(2.0, 2.0)  # B = 2, T = 1 at Z_rel = 0: B/T = 2
    nu = np.linspace(0.02, 3.0, 150)
    om = np.sqrt(nu * G)
    c = frank_coefficients(sec, 0.0, om, RHO, G, 40)
    c80 = frank_coefficients(sec, 0.0, om[::10], RHO, G, 80)
    scale = RHO * 2.0 * 1.0  # ρ B T
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.4), constrained_layout=True)
    square = 0.5 * 1.51 * RHO * np.pi  # half the square's C_A ρπa² (Wendel/DNV), a = 1
    beta = 0.5 * 0.234 * RHO * np.pi  # half the square's rotational β ρπa⁴ (DNV), a = 1
    for ax, (a, b, lim_a, at, title) in zip(axes, (
        ("a33", "b33", square, "high", "heave"),
        ("a22", "b22", square, "low", "sway"),
        ("a44", "b44", beta, "high", "roll about the water-line centre"),
    ), strict=True):
        s = scale if a != "a44" else scale * 1.0
        ax.plot(nu, getattr(c, a) / s, "C0", label="A, N = 40")
        ax.plot(nu, getattr(c, b) / (s * om), "C1", label="B/ω, N = 40")
        ax.plot(nu[::10], getattr(c80, a) / s, "C0o", ms=3, mfc="none", label="A, N = 80")
        ax.plot(nu[::10], getattr(c80, b) / (s * om[::10]), "C1o", ms=3, mfc="none",
                label="B/ω, N = 80")
        if at == "high":
            ax.axhline(lim_a / s, color="k", ls=":", lw=1,
                       label="K→∞ limit: ½ square (Wendel / DNV-RP-C205)")
        else:
            ax.plot([0.0], [lim_a / s], "k*", ms=12,
                    label="K→0 limit: ½ square (Wendel / DNV-RP-C205)")
        ax.set_title(f"rectangle B/T = 2, {title}")
        ax.set_xlabel("ω²(B/2)/g")
        ax.set_ylabel("A/(ρBT), B/(ρωBT)" + (" (per m²)" if a == "a44" else ""))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    fig.savefig(OUT / "rectangle_bt2.png", dpi=110)
    plt.close(fig)


def circle_drafts() -> None:
    nu = np.linspace(0.02, 3.0, 120)
    om = np.sqrt(nu * G)
    half = RHO * np.pi / 2
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), constrained_layout=True)
    outline = Circle(2.0).half_outline(n=401)
    for draft, color in ((0.5, "C0"), (1.0, "C1"), (1.5, "C2"), (1.9, "C3")):
        c = frank_coefficients(outline, 1.0 - draft, om, RHO, G, 40)
        axes[0].plot(nu, c.a33 / half, color=color, label=f"A33, T/R = {draft}")
        axes[0].plot(nu, c.b33 / (half * om), color=color, ls="--", label=f"B33, T/R = {draft}")
        axes[1].plot(nu, c.a22 / half, color=color, label=f"A22, T/R = {draft}")
        axes[1].plot(nu, c.b22 / (half * om), color=color, ls="--", label=f"B22, T/R = {draft}")
    kr_u = np.array([0.1, 0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0])
    uh = np.array([ursell(k, "heave") for k in kr_u])
    us = np.array([ursell(k, "sway") for k in kr_u])
    axes[0].plot(kr_u, uh[:, 0], "ko", ms=4, label="Ursell, T/R = 1")
    axes[0].plot(kr_u, uh[:, 1], "ks", ms=4, mfc="none")
    axes[1].plot(kr_u, us[:, 0], "ko", ms=4, label="Ursell, T/R = 1")
    axes[1].plot(kr_u, us[:, 1], "ks", ms=4, mfc="none")
    for ax, title in zip(axes, ("heave", "sway"), strict=True):
        ax.axhline(2.0, color="0.5", lw=0.8, ls=":")
        ax.text(2.2, 2.03, "ρπR² (deep)", fontsize=7, color="0.4")
        ax.set_title(f"circle at several drafts, {title}")
        ax.set_xlabel("ω²R/g")
        ax.set_ylabel("A/(ρπR²/2), B/(ρωπR²/2)")
        ax.set_ylim(-0.5, 3.5)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    fig.savefig(OUT / "circle_drafts.png", dpi=110)
    plt.close(fig)


def table() -> None:
    radius = 0.5
    sec = Circle(2 * radius)
    omegas = np.sqrt(np.array([0.25, 1.0, 2.0]) * G / radius)
    t0 = time.perf_counter()
    tab = ImmersionTable.build(sec, omegas)
    elapsed = time.perf_counter() - t0
    z = np.linspace(-3.0 * radius, 1.1 * radius, 800)
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), constrained_layout=True)
    full = RHO * np.pi * radius**2
    for w, color in zip(omegas, ("C0", "C1", "C2"), strict=True):
        c = tab(z, omega=w)
        nu = w * w * radius / G
        axes[0].plot(z / radius, c.a33 / full, color=color, label=f"A33, ω²R/g = {nu:.2f}")
        axes[0].plot(z / radius, c.a22 / full, color=color, ls="--", label=f"A22, ω²R/g = {nu:.2f}")
        axes[1].plot(z / radius, c.b33 / (full * w), color=color, label=f"B33, ω²R/g = {nu:.2f}")
        axes[1].plot(z / radius, c.b22 / (full * w), color=color, ls="--",
                     label=f"B22, ω²R/g = {nu:.2f}")
        knots = tab.z_rel[tab.z_rel > z[0]]
        ck = tab(knots, omega=w)
        axes[0].plot(knots / radius, ck.a33 / full, ".", color=color, ms=4)
        axes[1].plot(knots / radius, ck.b33 / (full * w), ".", color=color, ms=4)
    for ax in axes:
        ax.axvspan(-1.01, -0.99, color="0.92")
        ax.axvline(-1.0, color="0.6", lw=0.8)
        ax.axvline(1.0, color="0.6", lw=0.8)
        ax.set_xlabel("Z_rel / R")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("A/(ρπR²)")
    axes[1].set_ylabel("B/(ρωπR²)")
    fig.suptitle(f"ImmersionTable of a circle D = {2 * radius} m: {tab.z_rel.size} knots x 3 "
                 f"frequencies (built in {elapsed:.2f} s here); dots = knots, grey = bridged "
                 "band")
    fig.savefig(OUT / "table_circle.png", dpi=110)
    plt.close(fig)


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    for make in (semicircle_vs_ursell, convergence, irregular, rectangle, circle_drafts, table):
        t0 = time.perf_counter()
        make()
        print(f"{make.__name__}: {time.perf_counter() - t0:.1f} s")


if __name__ == "__main__":
    main()
