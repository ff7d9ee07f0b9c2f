"""`vs-moordyn`: floatline against MoorDyn v2 on the same floating pipe, one core each.

Two cases, each run first in floatline, then in MoorDyn (`moordyn` from PyPI, the optional
extra ``pip install -e ".[peers]"``), each code in a fresh process pinned to one CPU with one
thread (``FLOATLINE_THREADS=1`` and the BLAS/OpenMP/numba thread counts set before anything is
imported; MoorDyn-C has no threads of its own):

1. "pipe alone": a 100 m floating pipe, D = 0.5 m, 50 elements/segments, 100.6 kg/m
   (ρπD²/8: floats at half immersion), EA 6.4e7 N, EI 1.7e6 N m², in a regular beam wave
   H = 1 m, T = 6 s, 50 m of water; each end held by soft horizontal springs, 2 kN/m in X
   and Y.
2. "with 4 slack chains": the same pipe moored by the four slack chains of
   ``tests/models/pipe_4_slack_chains.yaml`` (110 m of 20 mm studless chain, 8 kg/m,
   EA 3.4e7 N, 20 elements, anchors splayed ±45° at 50 m depth, seabed 2e4 N/m/m, μ = 0.5),
   same wave.

60 s simulated. floatline: its model-file layer (``loads_model(...).build()``, ``run_built``),
its default integrator, the simplified load model (Cm = 1, Cd = 1), at the largest Δt of
0.2 and 0.1 s whose agreement figures (below) change by less than 2 % when Δt is halved
(rule 4 of docs/timestep.md; 2 % is how far MoorDyn's own draft, heave and tension move
between the steps it runs at): 0.2 s (T/30) for the pipe alone, 0.1 s (T/60) with the
chains, whose sway and fairlead-tension amplitudes change by about 3 % from 0.2 to 0.1 s.
Each run prints that check: the run at Δt/2 and the largest change. 0.2 s is T/30, coarser
than the T/50 of docs/timestep.md's rule 1: it holds for these figures (means and first
harmonics), not for extremes; docs/benchmarks.md gives the ratio at 0.1 s too. MoorDyn:
RK2 at dtM = 1.5 ms, its largest stable step for these models (2, 3 and 4 ms fail at the
first step; at 1.5, 1 and 0.5 ms draft, heave and mean fairlead tension agree within 2 %; the
sway amplitude scatters by ±25 % with dtM at every step tried: the on/off buoyancy below
makes it erratic), stepped in calls of 0.2 s. The real-time
factor is simulated time over the CPU time (``time.process_time``) of the time stepping only:
floatline's static equilibrium and MoorDyn's initial-condition solve are reported apart.
Medians of ``FLOATLINE_VS_MOORDYN_REPEAT`` (default 3) runs.

Agreement, over the last 30 s (5 wave periods; t = 30-60 s): draft = mean immersion of the
section bottom below the local wave surface (all pipe nodes), heave and sway amplitude of the
mid-line node (first harmonic at the wave frequency, fitted with a mean and a linear drift),
fairlead tension of the chains (mean and first-harmonic amplitude, mean of the four).

How the MoorDyn model differs (it cannot represent these equally):

- The pipe is a MoorDyn *line* (lumped masses at nodes, no torsion). Its buoyancy counts a
  segment as fully submerged when both its nodes are below the surface and not at all when
  both are above (the cross-section immersion is not modelled; only a segment crossing the
  surface is partly buoyant). A horizontal floating line therefore has no hydrostatic
  stiffness of its own: it sits with its axis at the surface, switching buoyancy on and off;
  that is why the pipe floats at half immersion here (at 65 kg/m, as in the model file,
  floatline would float it higher, MoorDyn still at its axis). floatline integrates the
  immersed section.
- Added mass, Froude-Krylov and drag in MoorDyn scale with that on/off submerged length and
  act at the nodes with the wave kinematics at the node (Wheeler-stretched, surface values
  above it); floatline uses the immersed area of each sub-element. No Frank
  (immersion-dependent) added mass or potential damping in either here: floatline's full
  load model has no MoorDyn equivalent, so floatline runs its simplified approach.
- Soft springs: MoorDyn has none, so each pipe end is held by one-segment lines from fixed
  points 100 m away, pretensioned by 3 m of stretch (a line takes no compression): one along
  X (k) and two opposed along Y (k/2 each). floatline gets the linearised equivalent:
  springs k + T/L and the X-lines' pretension (6 kN) as constant end forces.
- Internal damping: MoorDyn lines get 80 % of critical axial damping (``BA = -0.8``), which
  it needs; floatline has no structural damping (its integrator damps the highest modes).
- Seabed: same stiffness per unit length (MoorDyn kBot = 2e4 / d Pa/m), MoorDyn's default
  contact damping 3e5 Pa s/m; friction 0.5 in both (regularised differently).
- Waves: one component summed at the nodes (``WaveKin 7``), no start-up ramp; floatline
  ramps the wave in over two periods (12 s), before the 30 s window. No current (the model
  file has 0.3 m/s), beam waves H = 1 m rather than its 1.5 m at 30°.
"""

from __future__ import annotations

import importlib.util
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.registry import benchmark

DURATION = 60.0
#: floatline's Δt per case [s] (see the module docstring), and the largest change of an
#: agreement figure allowed when it is halved
FLOATLINE_DT = {"pipe": 0.2, "chains": 0.1}
HALVING_LIMIT = 0.02
MOORDYN_DT = float(os.environ.get("FLOATLINE_VS_MOORDYN_DT", "1.5e-3"))
OUTPUT_INTERVAL = 0.2
REPEAT = int(os.environ.get("FLOATLINE_VS_MOORDYN_REPEAT", "3"))
WINDOW = (30.0, 60.0)
HOW_TO_GET = 'MoorDyn missing: pip install -e ".[peers]" (moordyn>=2.3 from PyPI)'


def have_moordyn() -> bool:
    return importlib.util.find_spec("moordyn") is not None


def _worker(code: str, case: str, dt: float, repeat: int) -> dict[str, Any]:
    """Run one code on one case in its own single-core process (benchmarks.peers.worker)."""
    from benchmarks.peers.worker import SINGLE_THREAD_ENV

    root = Path(__file__).resolve().parent.parent
    env = dict(os.environ, **SINGLE_THREAD_ENV)
    env["PYTHONPATH"] = os.pathsep.join([str(root), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    with tempfile.TemporaryDirectory(prefix="vs-moordyn-") as tmp:
        out = Path(tmp) / "out.json"
        cmd = [sys.executable, "-m", "benchmarks.peers.worker", code, case, "--dt", str(dt),
               "--duration", str(DURATION), "--output-interval", str(OUTPUT_INTERVAL),
               "--repeat", str(repeat), "--out", str(out)]
        proc = subprocess.run(cmd, env=env, cwd=root, capture_output=True, text=True)
        if proc.returncode != 0 or not out.exists():
            raise RuntimeError(f"{code} on {case} failed:\n{proc.stderr[-2000:]}")
        return json.loads(out.read_text())


def _harmonic(t: np.ndarray, x: np.ndarray, omega: float) -> tuple[float, float]:
    """Mean (at the window's middle) and first-harmonic amplitude of ``x(t)``: least squares
    on 1, t, cos ωt, sin ωt."""
    tc = t - t.mean()
    a = np.column_stack([np.ones_like(t), tc, np.cos(omega * t), np.sin(omega * t)])
    c, *_ = np.linalg.lstsq(a, x, rcond=None)
    return float(c[0]), float(math.hypot(c[2], c[3]))


def agreement(rec: dict[str, Any], case: Any) -> dict[str, float]:
    """Draft, mid-line heave and sway amplitude, fairlead tension mean and amplitude."""
    from floatline.waves.dispersion import wave_number

    t = np.asarray(rec["time"])
    sel = (t >= WINDOW[0] - 1e-9) & (t <= WINDOW[1] + 1e-9)
    t = t[sel]
    pos = np.asarray(rec["pipe"])[sel]
    omega = 2.0 * math.pi / case.period
    k = float(wave_number(omega, case.depth, case.gravity))
    beta = math.radians(case.direction_deg)
    phase = k * (pos[..., 0] * math.cos(beta) + pos[..., 1] * math.sin(beta))
    eta = 0.5 * case.height * np.cos(omega * t[:, None] - phase)
    draft = float(np.mean(eta - pos[..., 2])) + 0.5 * case.pipe.diameter
    mid = pos[:, pos.shape[1] // 2]
    out = {
        "draft_m": draft,
        "heave_amplitude_m": _harmonic(t, mid[:, 2], omega)[1],
        "sway_amplitude_m": _harmonic(t, mid[:, 1], omega)[1],
    }
    fair = np.asarray(rec["fairlead"])
    if fair.size:
        fits = [_harmonic(t, fair[sel][:, j], omega) for j in range(fair.shape[1])]
        out["fairlead_tension_mean_kN"] = float(np.mean([f[0] for f in fits])) / 1e3
        out["fairlead_tension_amplitude_kN"] = float(np.mean([f[1] for f in fits])) / 1e3
    return out


def compare(case_key: str, repeat: int = REPEAT) -> dict[str, Any]:
    """Both halves of one case; the figures printed by the benchmark."""
    from benchmarks.peers.moordyn_case import CASES

    case = CASES[case_key]
    dt = FLOATLINE_DT[case_key]
    fig: dict[str, Any] = {}
    fl = _worker("floatline", case_key, dt, repeat)
    fl_cpu = statistics.median(fl["step_cpu"])
    fig["floatline_rtf_cpu"] = DURATION / fl_cpu
    fig["floatline_static_cpu_s"] = statistics.median(fl["init_cpu"])
    fl_agree = agreement(fl, case)
    # the time step checked by halving it: the same figures at dt / 2
    half = agreement(_worker("floatline", case_key, dt / 2.0, 1), case)
    changes = {key: abs(fl_agree[key] - half[key]) / abs(half[key]) for key in fl_agree}
    worst = max(changes, key=lambda key: changes[key])
    fig["floatline_dt_s"] = dt
    fig["floatline_dt_halving_change"] = (
        f"{100.0 * changes[worst]:.2f} % ({worst}), at most {100.0 * HALVING_LIMIT:g} % "
        + ("expected: ok" if changes[worst] <= HALVING_LIMIT else "expected: NOT CONVERGED"))
    if not have_moordyn():
        fig["moordyn"] = HOW_TO_GET
        for key, value in fl_agree.items():
            fig[f"floatline_{key}"] = value
        return fig
    md = _worker("moordyn", case_key, MOORDYN_DT, repeat)
    if not md["ok"]:
        fig["moordyn"] = f"dtM = {MOORDYN_DT:g} s failed: {md['error']}"
        return fig
    md_cpu = statistics.median(md["step_cpu"])
    fig["moordyn_rtf_cpu"] = DURATION / md_cpu
    fig["moordyn_ic_cpu_s"] = statistics.median(md["init_cpu"])
    fig["ratio_rtf_floatline_over_moordyn"] = fig["floatline_rtf_cpu"] / fig["moordyn_rtf_cpu"]
    fig["runs"] = f"medians of {len(fl['step_cpu'])} (floatline) / {len(md['step_cpu'])} " \
                  f"(MoorDyn) runs, CPU {fl['cpu']} / {md['cpu']}, threads " \
                  f"{fl['threads']} / {md['threads']}, dt {dt:g} / {MOORDYN_DT:g} s"
    md_agree = agreement(md, case)
    for key in fl_agree:
        fig[key] = f"floatline {fl_agree[key]:.4g}, MoorDyn {md_agree[key]:.4g}"
    return fig


_NOTE = ("60 s of a 100 m pipe in H 1 m T 6 s beam waves, one core each, RTF on CPU time; "
         "MoorDyn: line buoyancy on/off per segment, no Frank added mass (see docstring)")


@benchmark("vs-moordyn", repeat=1, warmup=False, items=DURATION, unit="simulated s",
           note=_NOTE)
def _vs_moordyn() -> object:
    def run() -> dict[str, Any]:
        fig: dict[str, Any] = {}
        if not have_moordyn():
            print(HOW_TO_GET + "; running the floatline half only")
        for key, label in (("pipe", "pipe_alone"), ("chains", "with_4_slack_chains")):
            for name, value in compare(key).items():
                fig[f"{label}.{name}"] = value
        return fig

    return run
