"""Draw the whole-system validation figures of docs/validation.md.

Run from the repository root: ``python docs/validation/make_figures.py [name ...]`` (names
as the functions below, without ``_figure``; all when none is given). Every figure
compares floatline's time-domain chain with a reference computed independently in
``tests/`` (closed forms, a linear frequency-domain model, a damped oscillator).
"""

from __future__ import annotations

import math
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402
from scipy.optimize import brentq  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT))

from floatline.analysis.dynamic import TimeScheme, solve_dynamic  # noqa: E402
from floatline.analysis.static import solve_static  # noqa: E402
from floatline.coupling import HydroCoupling  # noqa: E402
from floatline.fem.loads import Gravity  # noqa: E402
from floatline.fem.properties import BeamSection  # noqa: E402
from floatline.fem.structure import Structure, chain, line_nodes  # noqa: E402
from floatline.fem.supports import Supports  # noqa: E402
from floatline.fem.system import FESystem  # noqa: E402
from floatline.hydro2d import ImmersionTable, frank_coefficients  # noqa: E402
from floatline.loads import ConstantAddedMass, FrankRadiation, HydroProperties  # noqa: E402
from floatline.sections import Circle, Rectangle  # noqa: E402
from floatline.waves import Sea  # noqa: E402
from tests.closed_forms import elastic_catenary, segment_area  # noqa: E402
from tests.test_coupling_frequency_domain import (  # noqa: E402
    _frequency_domain,
    _harmonic,
    run_case,
)
from tests.test_coupling_mooring_motion import LINE, fairlead_reference, surge_case  # noqa: E402

OUT = Path(__file__).resolve().parent
RHO, G = 1025.0, 9.80665
CACHE = Path(tempfile.gettempdir()) / "floatline-validation-tables"


def _pipe(section, mass, n_el=10, length=20.0, inertia_x=1.0, ei=1e6, gj=1e6, soft=None,
          radiation=None, sea=None, rayleigh=(0.0, 0.0)):
    nodes = line_nodes([0.0, 0.0, 0.0], [length, 0.0, 0.0], n_el)
    beam = BeamSection.from_stiffness(mass, 1e8, ei, gj=gj, inertia_x=inertia_x)
    structure = Structure.build(nodes, chain(n_el + 1), beam)
    soft = soft or [10.0, 10.0, 0.0, 10.0, 0.0, 10.0]
    supports = Supports(n_el + 1).spring(0, soft).spring(n_el, soft)
    props = HydroProperties(section, radiation or ConstantAddedMass(1.0, 1.0, rho=RHO),
                            cd_y=0.0, cd_z=0.0, rho=RHO, gravity=G)
    types = np.zeros(n_el, dtype=int)
    calm = FESystem(structure, supports, Gravity(G), extra=HydroCoupling(
        structure, Sea.still_water(), [props], beam_section_type=types))
    wavy = None
    if sea is not None:
        wavy = FESystem(structure, supports, Gravity(G), rayleigh=rayleigh, extra=HydroCoupling(
            structure, sea, [props], beam_section_type=types))
    return nodes, calm, wavy


def draft_figure() -> None:
    radius = 0.25
    ratios = np.linspace(0.1, 0.9, 9)
    fe, ref = [], []
    for r in ratios:
        mass = RHO * segment_area(radius, r * 2 * radius)
        _, calm, _ = _pipe(Circle(2 * radius), mass)
        state = solve_static(calm).state
        fe.append(radius - state.position[5, 2])
        ref.append(brentq(lambda d, m=mass: RHO * segment_area(radius, d) - m, 1e-9,
                          2 * radius - 1e-9))
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot(ratios, np.array(ref) / (2 * radius), "k-", label="circle segment (closed form)")
    ax.plot(ratios, np.array(fe) / (2 * radius), "o", label="floatline static equilibrium")
    ax.set_xlabel("m / (ρ A)")
    ax.set_ylabel("draft / D")
    ax.legend()
    ax.set_title("Static draft of a floating pipe")
    fig.tight_layout()
    fig.savefig(OUT / "draft.png", dpi=120)
    plt.close(fig)


def decay_figure() -> None:
    diameter = 0.5
    section = Circle(diameter)
    mass = RHO * math.pi * diameter**2 / 8
    omega = math.sqrt(RHO * G * diameter / (2 * mass))
    for _ in range(30):
        c = frank_coefficients(section, 0.0, omega, rho=RHO, g=G)
        omega = math.sqrt(RHO * G * diameter / (mass + float(c.a33)))
    c = frank_coefficients(section, 0.0, omega, rho=RHO, g=G)
    a33, b33 = float(c.a33), float(c.b33)
    table = ImmersionTable.build(section, omega, rho=RHO, g=G, cache_dir=CACHE)
    _, calm, _ = _pipe(section, mass, radiation=FrankRadiation(table))
    start = solve_static(calm).state
    lift = 0.002
    start.position[:, 2] += lift
    period = 2 * math.pi / omega
    history = solve_dynamic(calm, 5 * period, period / 80, state=start)
    z = history.position[:, 5, 2] - (start.position[5, 2] - lift)
    zeta = b33 / (2 * (mass + a33) * omega)
    t = history.time
    ref = lift * np.exp(-zeta * omega * t) * (
        np.cos(omega * math.sqrt(1 - zeta**2) * t)
        + zeta / math.sqrt(1 - zeta**2) * np.sin(omega * math.sqrt(1 - zeta**2) * t))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(t, 1e3 * ref, "k-", label="damped oscillator, m + a33(ω_n), B33(ω_n)")
    ax.plot(t, 1e3 * z, "--", label="floatline free decay")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("heave [mm]")
    ax.legend()
    ax.set_title("Heave free decay of a half-immersed pipe, D = 0.5 m")
    fig.tight_layout()
    fig.savefig(OUT / "heave_decay.png", dpi=120)
    plt.close(fig)


def rao_figure() -> None:
    """Heave and sway of a floating pipe in beam seas: time domain vs frequency domain."""
    section = Circle(0.5)
    mass = RHO * math.pi * 0.25**2 / 2
    inertia_x = mass * 0.25**2
    amplitude = 0.005
    periods_fd = np.linspace(1.2, 5.0, 60)
    periods_td = np.array([1.5, 2.0, 2.5, 3.5, 4.5])
    fd = np.array([_frequency_domain(section, "circle", mass, inertia_x, 2 * math.pi / p,
                                     math.pi / 2, amplitude)[0] for p in periods_fd])
    td = []
    for period in periods_td:
        omega = 2 * math.pi / period
        table = ImmersionTable.build(section, omega, rho=RHO, g=G, cache_dir=CACHE)
        sea = Sea.regular(2 * amplitude, period, direction=math.pi / 2,
                          ramp_duration=3 * period, gravity=G, water_density=RHO)
        _, calm, wavy = _pipe(section, mass, n_el=16, length=16.0, inertia_x=inertia_x,
                              ei=20.0, soft=[1e-3, 1e-3, 0.0, 1e6, 0.0, 1e-3],
                              radiation=FrankRadiation(table), sea=sea, rayleigh=(0.0, 0.5))
        start = solve_static(calm).state
        history = solve_dynamic(wavy, 12 * period, period / 32, state=start)
        window = history.time >= 4 * period
        t = history.time[window]
        modes = _frequency_domain(section, "circle", mass, inertia_x, omega, math.pi / 2,
                                  amplitude)[1]
        td.append([abs(_harmonic(t, history.position[window, 8, k] - start.position[8, k],
                                 omega, modes)) for k in (1, 2)])
    td_arr = np.array(td)
    fig, ax = plt.subplots(figsize=(6, 3.8))
    ax.plot(periods_fd, np.abs(fd[:, 1]) / amplitude, "k-", label="heave, frequency domain")
    ax.plot(periods_fd, np.abs(fd[:, 0]) / amplitude, "k--", label="sway, frequency domain")
    ax.plot(periods_td, td_arr[:, 1] / amplitude, "o", label="heave, floatline time domain")
    ax.plot(periods_td, td_arr[:, 0] / amplitude, "s", label="sway, floatline time domain")
    ax.set_xlabel("wave period [s]")
    ax.set_ylabel("response / wave amplitude")
    ax.legend()
    ax.set_title("Floating pipe D = 0.5 m in small beam-sea waves")
    fig.tight_layout()
    fig.savefig(OUT / "rao_pipe_beam.png", dpi=120)
    plt.close(fig)


def catenary_figure() -> None:
    depth, diameter, mass, ea = 120.0, 0.12, 40.0, 5e7
    length, span, rise, n_el = 150.0, 110.0, 70.0, 60
    w_wet = (mass - RHO * math.pi * diameter**2 / 4) * G
    h, v0, shape = elastic_catenary(span, rise, length, w_wet, ea)
    s = np.linspace(0.0, 1.0, n_el + 1)
    guess = np.column_stack([span * s, np.zeros_like(s), rise * s - 30.0 * np.sin(np.pi * s)])
    guess[:, 2] -= depth
    structure = Structure.build(guess, bar_connectivity=chain(n_el + 1), bar_ea=ea,
                                bar_mass_per_length=mass,
                                bar_unstretched_length=np.full(n_el, length / n_el))
    supports = Supports(n_el + 1).fix(0, "translations").fix(n_el, "translations")
    props = HydroProperties(Circle(diameter), ConstantAddedMass(1.0, 1.0, rho=RHO), rho=RHO,
                            gravity=G)
    system = FESystem(structure, supports, Gravity(G), extra=HydroCoupling(
        structure, Sea.still_water(depth=depth), [props],
        bar_section_type=np.zeros(n_el, dtype=int)))
    state = solve_static(system, n_steps=5).state
    x_ref, z_ref = shape(h, v0, np.linspace(0, length, 200))
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(x_ref, z_ref - depth, "k-", label="elastic catenary, wet weight")
    ax.plot(state.position[::3, 0], state.position[::3, 2], "o", ms=4, label="floatline bars")
    ax.set_xlabel("X [m]")
    ax.set_ylabel("Z [m]")
    ax.legend()
    ax.set_title("Submerged mooring line")
    fig.tight_layout()
    fig.savefig(OUT / "catenary.png", dpi=120)
    plt.close(fig)


def mooring_motion_figure() -> None:
    """Fairlead tension under slow forced surge against the instantaneous catenary."""
    system, start, w_wet = surge_case()
    period = LINE["period"]
    times, tension = [], []

    def record(state) -> None:  # noqa: ANN001
        times.append(state.time)
        tension.append(state.bar_kinematics.tension[-1])

    solve_dynamic(system, period, 2.0, state=start, callback=record,
                  scheme=TimeScheme.hht(-0.1))
    ref = [fairlead_reference(ti, w_wet) for ti in times]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(times, np.array(ref) / 1e3, "k-", label="static catenary at the fairlead position")
    ax.plot(times, np.array(tension) / 1e3, "--", label="floatline, forced surge")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("fairlead tension [kN]")
    ax.legend()
    ax.set_title("Mooring line under slow forced surge (6 m, 240 s)")
    fig.tight_layout()
    fig.savefig(OUT / "mooring_forced_surge.png", dpi=120)
    plt.close(fig)


def pontoon_rao_figure() -> None:
    """Roll, heave and sway of a box pontoon in beam seas, 3-40 s: time domain vs frequency
    domain, and roll against the wave slope."""
    section = Rectangle(2.0, 1.0)
    mass = RHO * 2.0 * 0.5
    inertia_x = mass * (2.0**2 + 1.0**2) / 12
    amplitude = 0.01
    periods_fd = np.geomspace(2.0, 40.0, 80)
    fd = np.array([_frequency_domain(section, "box", mass, inertia_x, 2 * math.pi / p,
                                     math.pi / 2, amplitude)[0] for p in periods_fd])
    periods_td = np.array([3.0, 5.0, 8.0, 12.0, 20.0, 40.0])
    td = np.array([run_case("box", p, 90.0, amplitude, CACHE)[0] for p in periods_td])
    slope_fd = (2 * math.pi / periods_fd) ** 2 / G * amplitude
    slope_td = (2 * math.pi / periods_td) ** 2 / G * amplitude
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    ax1.plot(periods_fd, np.abs(fd[:, 1]) / amplitude, "k-", label="heave, frequency domain")
    ax1.plot(periods_fd, np.abs(fd[:, 0]) / amplitude, "k--", label="sway, frequency domain")
    ax1.plot(periods_td, np.abs(td[:, 1]) / amplitude, "o", label="heave, floatline")
    ax1.plot(periods_td, np.abs(td[:, 0]) / amplitude, "s", label="sway, floatline")
    ax1.set_xscale("log")
    ax1.set_xlabel("wave period [s]")
    ax1.set_ylabel("motion / wave amplitude [-]")
    ax1.legend(fontsize=8)
    ax2.plot(periods_fd, np.abs(fd[:, 2]) / slope_fd, "k-", label="|roll| / ka, frequency domain")
    ax2.plot(periods_td, np.abs(td[:, 2]) / slope_td, "o", label="|roll| / ka, floatline")
    phase_fd = np.degrees(np.angle(fd[:, 2] / (-1j * slope_fd)))
    phase_td = np.degrees(np.angle(td[:, 2] / (-1j * slope_td)))
    ax2b = ax2.twinx()
    ax2b.plot(periods_fd, phase_fd, "C3:", label="phase to the slope, frequency domain")
    ax2b.plot(periods_td, phase_td, "C3^", label="phase to the slope, floatline")
    ax2b.set_ylabel("roll phase relative to the wave slope [deg]")
    ax2.set_xscale("log")
    ax2.set_xlabel("wave period [s]")
    ax2.set_ylabel("roll / wave slope [-]")
    ax2.legend(fontsize=8, loc="upper right")
    ax2b.legend(fontsize=8, loc="lower right")
    ax2.set_yscale("log")
    for ax in (ax1, ax2):
        ax.set_xticks([2, 3, 5, 10, 20, 40])
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    fig.suptitle("Box 2 m x 1 m, draft 0.5 m, in small beam-sea waves (a = 1 cm); roll "
                 "resonance at 2.6 s, no drag")
    fig.tight_layout()
    fig.savefig(OUT / "rao_pontoon_beam.png", dpi=120)
    plt.close(fig)


FIGURES = {
    "draft": draft_figure, "catenary": catenary_figure, "decay": decay_figure,
    "mooring_motion": mooring_motion_figure, "rao": rao_figure,
    "pontoon_rao": pontoon_rao_figure,
}


def main() -> None:
    CACHE.mkdir(parents=True, exist_ok=True)
    names = sys.argv[1:] or list(FIGURES)
    for name in names:
        FIGURES[name]()
        print(f"{name}: done")


if __name__ == "__main__":
    main()
