"""The command line, driven through typer's test runner."""

from typer.testing import CliRunner

from floatline import __version__
from floatline.cli import app
from floatline.constants import DEFAULTS

runner = CliRunner()


def test_version_prints_the_package_version() -> None:
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.stdout.strip() == f"floatline {__version__}"


def test_info_lists_dependencies_and_defaults() -> None:
    result = runner.invoke(app, ["info"], env={"COLUMNS": "160"})  # no wrapped table rows
    assert result.exit_code == 0
    for name in ("numpy", "scipy", "xarray", "pydantic"):
        assert name in result.stdout
    assert "gravity" in result.stdout and "9.80665" in result.stdout
    assert "water_density" in result.stdout and "1025" in result.stdout
    from floatline.waves import _kernel

    line = next(ln for ln in result.stdout.splitlines() if "FLOATLINE_THREADS" in ln)
    assert str(_kernel.THREADS) in line.split("FLOATLINE_THREADS", 1)[1]


def test_no_arguments_shows_help() -> None:
    result = runner.invoke(app, [])
    assert "info" in result.output
    assert DEFAULTS.gravity > 0
