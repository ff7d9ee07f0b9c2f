"""``floatline coefficients`` through typer's test runner (registered here on a bare app)."""

from __future__ import annotations

import numpy as np
import typer
import xarray as xr
from typer.testing import CliRunner

from floatline.hydro2d.cli import coefficients_command

app = typer.Typer()
app.command("coefficients")(coefficients_command)


@app.callback()
def _root() -> None:
    """Root with a callback, so the command keeps its name as on the real app."""


runner = CliRunner()


def test_writes_csv_netcdf_and_png(tmp_path) -> None:
    poly = tmp_path / "hull.csv"
    poly.write_text("# y, z\n0,-0.5\n0.8,-0.5\n1.0,0.0\n1.0,0.5\n0,0.5\n")
    out = tmp_path / "hull"
    result = runner.invoke(app, ["coefficients", "--polygon", str(poly), "-T", "4.0",
                                 "-w", "3.0", "--segments", "12", "--immersions", "10",
                                 "-o", str(out)])
    assert result.exit_code == 0, result.output
    for ext in (".csv", ".nc", ".png"):
        assert out.with_suffix(ext).stat().st_size > 0
    with xr.open_dataset(out.with_suffix(".nc"), engine="h5netcdf") as ds:
        assert ds.sizes["omega"] == 2 and ds.sizes["z_rel"] == 10
        np.testing.assert_allclose(ds["omega"].values, [2 * np.pi / 4.0, 3.0])
    rows = np.loadtxt(out.with_suffix(".csv"), delimiter=",", skiprows=1)
    assert rows.shape == (20, 10)
    assert out.with_suffix(".png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_input_is_reported() -> None:
    result = runner.invoke(app, ["coefficients", "--circle", "1.0", "-w", "-1"])
    assert result.exit_code != 0
    assert "omega" in result.output
    result = runner.invoke(app, ["coefficients", "-w", "1"])
    assert result.exit_code != 0
    assert "exactly one of" in result.output
