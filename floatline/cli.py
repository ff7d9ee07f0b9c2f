"""The ``floatline`` command line (typer)."""

from __future__ import annotations

import platform
from importlib.metadata import PackageNotFoundError, version

import typer
from rich.console import Console
from rich.table import Table

from floatline import __version__
from floatline.constants import DEFAULTS

app = typer.Typer(
    name="floatline",
    help="Hydrodynamic loads and time-domain analysis of long floating slender structures.",
    no_args_is_help=True,
    add_completion=False,
)

_MAIN_DEPENDENCIES = (
    "numpy",
    "scipy",
    "pydantic",
    "pyyaml",
    "xarray",
    "h5netcdf",
    "matplotlib",
    "typer",
    "rich",
    "dask",
    "distributed",
)


def _installed_version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def _version_callback(value: bool) -> None:
    if value:
        typer.echo(f"floatline {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    show_version: bool = typer.Option(
        False,
        "--version",
        callback=_version_callback,
        is_eager=True,
        help="Print the version and exit.",
    ),
) -> None:
    """floatline: strip-theory loads on floating slender structures, in the time domain."""


@app.command()
def info() -> None:
    """Versions of floatline and its main dependencies, and the defaults in force."""
    console = Console()
    versions = Table(title="floatline and its dependencies")
    versions.add_column("package")
    versions.add_column("version")
    versions.add_row("floatline", __version__)
    versions.add_row("python", platform.python_version())
    for name in _MAIN_DEPENDENCIES:
        versions.add_row(name, _installed_version(name))
    console.print(versions)

    defaults = Table(title="defaults in force")
    defaults.add_column("quantity")
    defaults.add_column("value")
    defaults.add_column("unit")
    units = {"gravity": "m/s^2", "water_density": "kg/m^3"}
    for name, value in DEFAULTS.as_dict().items():
        defaults.add_row(name, f"{value:g}", units.get(name, ""))
    console.print(defaults)


if __name__ == "__main__":  # pragma: no cover
    app()
