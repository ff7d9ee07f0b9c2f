"""The `vs-moordyn` cases written as MoorDyn v2 input files (MoorDyn-C, Python package).

A 100 m floating pipe (D = 0.5 m) is one MoorDyn *line* of 50 segments between two free
points; its ends are held either by soft pretensioned one-segment lines ("pipe alone") or by
four slack chains ("with 4 slack chains"). The waves are one regular component summed at the
nodes (``WaveKin 7``, a ``wave_frequencies.txt`` beside the input file). See the docstring of
``benchmarks/bench_vs_moordyn.py`` for how this differs from the floatline model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

#: Horizontal distance of the fixed ends of the spring lines from the pipe ends [m].
SPRING_LINE_LENGTH = 100.0
#: Pretension stretch of the spring lines [m]: they must stay taut (a MoorDyn line takes no
#: compression), so they pull by k * this at rest.
SPRING_STRETCH = 3.0


@dataclass
class Pipe:
    length: float = 100.0
    diameter: float = 0.5
    mass_per_length: float = 100.6
    ea: float = 6.4e7
    ei: float = 1.7e6
    cd: float = 1.0
    ca: float = 1.0
    cd_axial: float = 0.02
    segments: int = 50
    #: internal (axial) damping, as MoorDyn's -zeta (fraction of a segment's critical)
    damping: float = -0.8


@dataclass
class Chain:
    diameter: float = 0.036
    mass_per_length: float = 8.0
    ea: float = 3.4e7
    cd: float = 2.4
    ca: float = 1.0
    length: float = 110.0
    segments: int = 20
    damping: float = -0.8
    #: (end of the pipe: "A" at x = 0 or "B" at x = L, anchor [x, y, z])
    anchors: list[tuple[str, tuple[float, float, float]]] = field(default_factory=lambda: [
        ("A", (-56.6, -56.6, -50.0)), ("A", (-56.6, 56.6, -50.0)),
        ("B", (156.6, -56.6, -50.0)), ("B", (156.6, 56.6, -50.0)),
    ])


@dataclass
class Case:
    """One benchmark case: the pipe, its restraint, the sea."""

    key: str
    name: str
    pipe: Pipe
    chains: Chain | None = None
    #: soft horizontal spring at each pipe end [N/m] (no chains)
    spring: float = 2.0e3
    height: float = 1.0
    period: float = 6.0
    direction_deg: float = 90.0
    depth: float = 50.0
    gravity: float = 9.80665
    rho: float = 1025.0
    #: seabed contact stiffness per unit length of line [N/m/m] and friction coefficient
    seabed_stiffness: float = 2.0e4
    friction: float = 0.5

    @property
    def spring_transverse(self) -> float:
        """The stiffness across its length that a pretensioned spring line adds at each end
        [N/m], T / L: k s / L sideways from the X-line (tension k s), as much along X from
        the two Y-lines (k s / 2 each)."""
        return self.spring * SPRING_STRETCH / SPRING_LINE_LENGTH

    @property
    def spring_pretension(self) -> float:
        """Axial pull of the x-spring line on each pipe end at rest [N]."""
        return self.spring * SPRING_STRETCH


#: The two cases of the benchmark, by key.
CASES: dict[str, Case] = {
    "pipe": Case("pipe", "pipe alone", Pipe()),
    "chains": Case("chains", "with 4 slack chains", Pipe(), Chain()),
}


def write_input(case: Case, folder: Path, dt: float, tmax_ic: float = 60.0,
                ic_dynamic: bool = True) -> Path:
    """Write ``case`` as a MoorDyn v2 input file (and its wave file) in ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    p = case.pipe
    types = [
        "---------------------- LINE TYPES ----------------------------------------",
        "TypeName Diam Mass/m EA BA/-zeta EI Cd Ca CdAx CaAx",
        "(name) (m) (kg/m) (N) (N-s/-) (N-m^2) (-) (-) (-) (-)",
        f"pipe {p.diameter} {p.mass_per_length} {p.ea:.6g} {p.damping} {p.ei:.6g} {p.cd} "
        f"{p.ca} {p.cd_axial} 0.0",
    ]
    points = [("Free", (0.0, 0.0, 0.0)), ("Free", (p.length, 0.0, 0.0))]
    # lines: (type, attach A, attach B, unstretched length, segments)
    lines: list[tuple[str, int, int, float, int]] = [("pipe", 1, 2, p.length, p.segments)]
    if case.chains is None:
        # Soft horizontal springs: one-segment lines (no nodes of their own) from fixed points,
        # pretensioned so that they never go slack: at each end one along X (outward; the
        # two ends' X-lines together give 2k in surge, like two springs k) and two opposed
        # along Y of k/2 each.
        ell = SPRING_LINE_LENGTH - SPRING_STRETCH  # EA / ell = k
        types.append(f"springx 0.001 0.001 {case.spring * ell:.6g} 0 0 0 0 0 0")
        types.append(f"springy 0.001 0.001 {0.5 * case.spring * ell:.6g} 0 0 0 0 0 0")
        for end, x in ((1, 0.0), (2, p.length)):
            sx = -1.0 if end == 1 else 1.0
            anchors = [("springx", (x + sx * SPRING_LINE_LENGTH, 0.0, 0.0)),
                       ("springy", (x, -SPRING_LINE_LENGTH, 0.0)),
                       ("springy", (x, SPRING_LINE_LENGTH, 0.0))]
            for kind, pos in anchors:
                points.append(("Fixed", pos))
                lines.append((kind, len(points), end, ell, 1))
    else:
        c = case.chains
        types.append(f"chain {c.diameter} {c.mass_per_length} {c.ea:.6g} {c.damping} 0 "
                     f"{c.cd} {c.ca} 0.0 0.0")
        for end, anchor in c.anchors:
            points.append(("Fixed", anchor))
            lines.append(("chain", len(points), 1 if end == "A" else 2, c.length, c.segments))
    out = ["--------------------- MoorDyn Input File ------------------------------------",
           f"floatline benchmark vs-moordyn: {case.name}", *types,
           "---------------------- POINTS ----------------------------------------------",
           "ID Attachment X Y Z Mass Volume CdA Ca",
           "(#) (-) (m) (m) (m) (kg) (m^3) (m^2) (-)"]
    for i, (kind, (x, y, z)) in enumerate(points, start=1):
        out.append(f"{i} {kind} {x:.6g} {y:.6g} {z:.6g} 0 0 0 0")
    out += ["---------------------- LINES -----------------------------------------------",
            "ID LineType AttachA AttachB UnstrLen NumSegs LineOutputs",
            "(#) (name) (#) (#) (m) (-) (-)"]
    for i, (kind, a, b, ell, n) in enumerate(lines, start=1):
        out.append(f"{i} {kind} {a} {b} {ell:.6g} {n} -")
    kbot = case.seabed_stiffness / (case.chains.diameter if case.chains else p.diameter)
    out += ["---------------------- OPTIONS ---------------------------------------------",
            f"{dt:.6g} dtM", "RK2 tScheme",
            f"{case.gravity} g", f"{case.rho} rho", f"{case.depth} WtrDpth",
            f"{kbot:.6g} kBot", "3.0e5 cBot",
            f"{case.friction} FrictionCoefficient",
            "1.0 dtIC", f"{tmax_ic} TmaxIC", "4.0 CdScaleIC", "0.001 threshIC",
            f"{int(ic_dynamic)} ICgenDynamic",
            "7 WaveKin", "0 Currents", "1 disableOutput", "1 disableOutTime", "0 writeLog",
            "------------------------- need this line ----------------------------------"]
    path = folder / "vs_moordyn.txt"
    path.write_text("\n".join(out) + "\n")
    # eta = a sin(w t - k d + phase) in MoorDyn; phase pi/2 gives floatline's a cos(w t - k d)
    omega = 2.0 * math.pi / case.period
    beta = math.radians(case.direction_deg)
    a = 0.5 * case.height
    (folder / "wave_frequencies.txt").write_text(
        f"0.0 0.0 0.0 {beta:.9f}\n{omega:.9f} 0.0 {a:.9f} {beta:.9f}\n")
    return path


@dataclass
class Run:
    """What one MoorDyn run gives back."""

    dt: float
    time: list[float]
    #: positions of the pipe's nodes per output step, (n_out, segments + 1, 3)
    pipe: list[list[list[float]]]
    #: fairlead (end B) tension of the chain lines per output step, (n_out, n_chains)
    fairlead: list[list[float]]
    init_cpu: float
    step_cpu: float
    ok: bool
    error: str = ""


def run(case: Case, folder: Path, dt: float, duration: float, output_interval: float) -> Run:
    """Initialise (MoorDyn's own static solution) and step ``duration`` seconds.

    MoorDyn is stepped in calls of ``output_interval`` (it sub-steps at ``dt`` inside).
    CPU time (``time.process_time``) of the initialisation and of the stepping are kept apart.
    """
    import time

    import moordyn

    path = write_input(case, folder, dt)
    t0 = time.process_time()
    system = moordyn.Create(str(path))
    moordyn.Init(system, [], [])
    init_cpu = time.process_time() - t0
    pipe_line = moordyn.GetLine(system, 1)
    n_nodes = case.pipe.segments + 1
    chains = [moordyn.GetLine(system, 2 + i) for i in range(len(case.chains.anchors))] \
        if case.chains is not None else []
    times: list[float] = []
    pipe: list[list[list[float]]] = []
    fair: list[list[float]] = []

    def sample(t: float) -> None:
        times.append(t)
        pipe.append([list(moordyn.GetLineNodePos(pipe_line, i)) for i in range(n_nodes)])
        fair.append([float(moordyn.GetLineFairTen(c)) for c in chains])

    n_out = int(round(duration / output_interval))
    t = 0.0
    sample(t)
    ok, error = True, ""
    t0 = time.process_time()
    try:
        for k in range(n_out):
            moordyn.Step(system, [], [], t, output_interval)
            t = (k + 1) * output_interval
            sample(t)
            if any(not math.isfinite(v) for v in pipe[-1][n_nodes // 2]):
                ok, error = False, f"NaN at t = {t:g} s"
                break
    except Exception as exc:  # MoorDyn raises on NaN states
        ok, error = False, f"{type(exc).__name__} at t = {t:g} s: {exc}"
    step_cpu = time.process_time() - t0
    moordyn.Close(system)
    return Run(dt, times, pipe, fair, init_cpu, step_cpu, ok, error)
