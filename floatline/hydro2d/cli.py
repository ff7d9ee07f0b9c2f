"""``floatline coefficients``: a section and frequencies in; a table (CSV, netCDF) and a plot out.

The integrator registers it on the main app with::

    from floatline.hydro2d.cli import coefficients_command
    app.command("coefficients")(coefficients_command)
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import numpy as np
import typer

from floatline.constants import DEFAULTS
from floatline.hydro2d.contour import half_outline_from_closed
from floatline.hydro2d.table import ImmersionTable


def _section(
    circle: float | None, rectangle: tuple[float, float] | None, polygon: Path | None
) -> tuple[object, str]:
    from floatline.sections import Circle, Rectangle, SymmetricPolygon

    given = [x is not None for x in (circle, rectangle, polygon)]
    if sum(given) != 1:
        raise typer.BadParameter(
            "give exactly one of --circle DIAMETER, --rectangle BREADTH HEIGHT, --polygon FILE"
        )
    if circle is not None:
        return Circle(circle), f"circle D = {circle:g} m"
    if rectangle is not None:
        return Rectangle(*rectangle), f"rectangle B = {rectangle[0]:g} m, H = {rectangle[1]:g} m"
    assert polygon is not None
    pts = np.loadtxt(polygon, delimiter=",", ndmin=2, comments="#")
    if pts.ndim != 2 or pts.shape[1] != 2:
        raise typer.BadParameter(f"{polygon}: expected two columns y, z [m]")
    if np.any(pts[:, 0] < 0.0):
        pts = half_outline_from_closed(pts)
    return SymmetricPolygon(pts), f"polygon {polygon.name}"


def coefficients_command(
    circle: Annotated[float | None, typer.Option(help="Circle of this diameter [m].")] = None,
    rectangle: Annotated[
        tuple[float, float] | None, typer.Option(help="Rectangle BREADTH HEIGHT [m].")
    ] = None,
    polygon: Annotated[
        Path | None,
        typer.Option(
            help="CSV of (y, z) [m] from the section centre: the starboard half outline "
            "from keel to top, or a whole closed outline symmetric about y = 0.",
            exists=True,
            dir_okay=False,
        ),
    ] = None,
    omega: Annotated[
        list[float] | None,
        typer.Option("--omega", "-w", help="Wave frequency [rad/s] (repeat for several)."),
    ] = None,
    period: Annotated[
        list[float] | None,
        typer.Option("--period", "-T", help="Wave period [s] (repeat for several)."),
    ] = None,
    omega_range: Annotated[
        tuple[float, float, int] | None,
        typer.Option(help="MIN MAX COUNT: equally spaced frequencies [rad/s]."),
    ] = None,
    rho: Annotated[float, typer.Option(help="Water density [kg/m^3].")] = (
        DEFAULTS.water_density
    ),
    gravity: Annotated[float, typer.Option(help="Gravity [m/s^2].")] = DEFAULTS.gravity,
    segments: Annotated[int, typer.Option(help="Segments on the immersed half contour.")] = 40,
    immersions: Annotated[int, typer.Option(help="Knots in Z_rel, dry to deep.")] = 64,
    output: Annotated[
        Path, typer.Option("--output", "-o", help="Output prefix: writes .csv, .nc, .png.")
    ] = Path("coefficients"),
    cache_dir: Annotated[Path | None, typer.Option(help="Reuse / store tables here.")] = None,
    no_lid: Annotated[
        bool, typer.Option("--no-lid", help="Keep the irregular frequencies (no lid on the "
                           "free surface inside the section; for comparison).")
    ] = False,
) -> None:
    """2D added mass and damping over immersion (Frank close-fit) for a section."""
    section, label = _section(circle, rectangle, polygon)
    omega = list(omega or [])
    period = list(period or [])
    freqs = omega + [2.0 * np.pi / t for t in period if t > 0]
    bad_periods = [t for t in period if not t > 0]
    if bad_periods:
        raise typer.BadParameter(f"--period {bad_periods[0]!r} s: expected a period > 0")
    if omega_range is not None:
        lo, hi, n = omega_range
        if n < 1:
            raise typer.BadParameter(f"--omega-range count {n!r}: expected >= 1")
        freqs += list(np.linspace(lo, hi, int(n)))
    if not freqs:
        raise typer.BadParameter("give at least one --omega, --period or --omega-range")
    try:
        table = ImmersionTable.build(
            section, sorted(set(freqs)), rho=rho, n_segments=segments,
            n_immersions=immersions, cache_dir=cache_dir, g=gravity,
            remove_irregular=not no_lid,
        )
    except ValueError as exc:
        raise typer.BadParameter(str(exc)) from exc
    from floatline.hydro2d.plot import plot_table

    output.parent.mkdir(parents=True, exist_ok=True)
    csv, nc, png = (output.with_suffix(ext) for ext in (".csv", ".nc", ".png"))
    table.to_csv(csv)
    table.to_netcdf(nc)
    from floatline.sections import Circle

    # a circle's roll terms are zero by symmetry (its close-fit values are numerical noise)
    plot_table(table, png, title=f"{label}: 2D added mass and damping (Frank close-fit)",
               roll=not isinstance(section, Circle))
    typer.echo(
        f"{label}: {len(table.omega)} frequencies x {len(table.z_rel)} immersions "
        f"(Z_rel {table.z_rel[0]:.4g} .. {table.z_rel[-1]:.4g} m)"
    )
    for path in (csv, nc, png):
        typer.echo(f"wrote {path}")
