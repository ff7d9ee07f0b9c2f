"""ImmersionTable: the grid in Z_rel, interpolation, limits, cache and files."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import floatline.hydro2d.table as table_module
from floatline.hydro2d import ImmersionTable, frank_coefficients
from floatline.sections import Circle, Rectangle

sys.path.insert(0, str(Path(__file__).parent))
from test_hydro2d_ursell import ursell  # noqa: E402  (the independent multipole method)

G = 9.81
RHO = 1025.0
R = 0.5
OMEGA = float(np.sqrt(1.0 * G / R))  # ω²R/g = 1


@pytest.fixture(scope="module")
def circle_table() -> ImmersionTable:
    return ImmersionTable.build(Circle(2 * R), OMEGA, rho=RHO, g=G)


def test_grid_runs_from_deep_through_the_transitions_to_dry(circle_table) -> None:
    z = circle_table.z_rel
    assert len(z) == 64 and np.all(np.diff(z) > 0)  # the default grid
    assert z[-1] == pytest.approx(R)  # dry at Z_rel = −z_min
    assert circle_table.z_submerged == pytest.approx(-R)
    # deep end: the top at least 10 R below the surface (free-surface effects < 1 %)
    assert -R - z[0] >= 10 * R - 1e-12
    assert np.all(circle_table.values[0, -1] == 0.0)


def test_dry_gives_zeros_and_deep_gives_the_deepest_row(circle_table) -> None:
    c = circle_table(np.array([R, R + 0.1, 10.0]))
    for name in ("a22", "a33", "a44", "a24", "b22", "b33", "b44", "b24"):
        np.testing.assert_array_equal(getattr(c, name), 0.0)
    deep = circle_table(np.array([-50.0, circle_table.z_rel[0]]))
    np.testing.assert_allclose(deep.a33, circle_table.values[0, 0, 1])


def test_half_immersed_row_matches_ursell(circle_table) -> None:
    # Z_rel = 0 is generally not a knot: interpolation plus discretisation within 2 %.
    c = circle_table(0.0)
    half = RHO * np.pi * R**2 / 2
    a33, b33 = ursell(1.0, "heave")
    a22, b22 = ursell(1.0, "sway")
    assert float(c.a33) / half == pytest.approx(a33, rel=0.02)
    assert float(c.b33) / (half * OMEGA) == pytest.approx(b33, rel=0.02)
    assert float(c.a22) / half == pytest.approx(a22, rel=0.02)
    assert float(c.b22) / (half * OMEGA) == pytest.approx(b22, rel=0.02)


def test_deepest_row_is_the_infinite_fluid_added_mass(circle_table) -> None:
    # ρπR² with vanishing damping once the free surface no longer matters (1 %: image
    # term (R/2h)² < 0.3 % at the deep end, discretisation ~0.1 %).
    c = circle_table(-100.0)
    full = RHO * np.pi * R**2
    assert float(c.a33) / full == pytest.approx(1.0, rel=0.01)
    assert float(c.a22) / full == pytest.approx(1.0, rel=0.01)
    assert float(c.b33) < 0.01 * full * OMEGA


def test_interpolation_between_knots_follows_the_direct_solution(circle_table) -> None:
    # Off-knot immersions (mid-way between knots, away from the transition's band and its
    # graded knots, 0.1 R either side): PCHIP within 3 % of each coefficient's range.
    # (Relative to the local value would be meaningless where B33 passes through its zero
    # near Z_rel = −R/2 and A22 changes sign.)
    z = circle_table.z_rel
    mids = 0.5 * (z[1:] + z[:-1])
    band = 0.05 * 2 * R
    pick = mids[np.abs(mids + R) > 2 * band][::2]
    got = circle_table(pick)
    for name in ("a22", "a33", "b22", "b33"):
        span = np.ptp(circle_table.values[0, :, ["a22", "a33", "a44", "a24", "b22", "b33",
                                                 "b44", "b24"].index(name)])
        for zr, value in zip(pick, getattr(got, name), strict=True):
            ref = float(getattr(frank_coefficients(Circle(2 * R), zr, OMEGA, RHO, G, 40), name))
            assert abs(value - ref) < 0.03 * span, (name, zr, value, ref)


def test_curves_are_finite_and_damping_non_negative(circle_table) -> None:
    # Damping is radiated energy (>= 0) and PCHIP adds no dips below non-negative knots.
    # Added mass may be negative just below and just above the submergence transition
    # (McIver & Evans 1984), so only finiteness is asked of it.
    z = np.linspace(-8.0, 0.6, 3000)
    c = circle_table(z)
    for name in ("a22", "a33", "b22", "b33"):
        v = getattr(c, name)
        assert np.all(np.isfinite(v))
    for name in ("b22", "b33"):
        v = getattr(c, name)
        assert v.min() >= -1e-9 * np.abs(v).max()
    d = circle_table.derivative(z)
    assert np.all(np.isfinite(d.a33))
    # just wet: coefficients grow from zero, continuously
    near_dry = circle_table(np.array([R - 1e-6, R - 1e-3]))
    assert float(near_dry.a33[0]) < 1e-3 * float(circle_table(0.0).a33)


def test_any_shape_of_z_rel(circle_table) -> None:
    z = np.zeros((3, 4, 2))
    c = circle_table(z)
    assert c.a33.shape == (3, 4, 2)
    assert circle_table(0.1).a33.shape == ()


def test_cache_is_reused_and_keyed_by_the_inputs(tmp_path, monkeypatch) -> None:
    sec = Rectangle(1.0, 0.6)
    first = ImmersionTable.build(sec, 2.0, n_immersions=12, n_segments=12, cache_dir=tmp_path)
    assert len(list(tmp_path.glob("hydro2d-*.npz"))) == 1

    def refuse(*args, **kwargs):
        raise AssertionError("the solver ran although a cached table exists")

    monkeypatch.setattr(table_module, "_solve", refuse)
    again = ImmersionTable.build(sec, 2.0, n_immersions=12, n_segments=12, cache_dir=tmp_path)
    np.testing.assert_array_equal(again.values, first.values)
    assert again.key == first.key
    with pytest.raises(AssertionError, match="cached"):
        ImmersionTable.build(sec, 2.0, rho=1000.0, n_immersions=12, n_segments=12,
                             cache_dir=tmp_path)


def test_several_frequencies_interpolate_in_omega() -> None:
    sec = Rectangle(1.0, 1.0)
    omegas = np.array([2.0, 2.5, 3.0, 3.5, 4.0])
    multi = ImmersionTable.build(sec, omegas, n_immersions=12, n_segments=24)
    z = np.array([0.2, 0.0, -0.3])
    # at a knot frequency: the single-frequency table's values
    single = ImmersionTable.build(sec, 3.0, n_immersions=12, n_segments=24)
    np.testing.assert_allclose(multi(z, omega=3.0).a33, single(z).a33, rtol=1e-12)
    # between knots: within 2 % of a direct solve at that frequency (on a knot in Z_rel)
    zk = multi.z_rel[-5]
    ref = frank_coefficients(sec, zk, 2.75, n_segments=24)
    got = multi(zk, omega=2.75)
    assert float(got.a33) == pytest.approx(float(ref.a33), rel=0.02)
    assert float(got.b33) == pytest.approx(float(ref.b33), rel=0.02)
    # per-point frequencies broadcast with z_rel
    assert multi(z, omega=np.array([2.0, 3.0, 4.0])).a22.shape == (3,)
    with pytest.raises(ValueError, match="omega"):
        multi(z)
    with pytest.raises(ValueError, match="range"):
        multi(z, omega=5.0)


def test_files_round_trip(tmp_path) -> None:
    import xarray as xr

    tab = ImmersionTable.build(Rectangle(1.0, 0.5), [2.0, 3.0], n_immersions=10, n_segments=12)
    tab.to_netcdf(tmp_path / "t.nc")
    tab.to_csv(tmp_path / "t.csv")
    with xr.open_dataset(tmp_path / "t.nc", engine="h5netcdf") as ds:
        np.testing.assert_allclose(ds["a33"].values, tab.values[:, :, 1])
        assert ds["a33"].attrs["units"] == "kg/m"
        np.testing.assert_allclose(ds["z_rel"].values, tab.z_rel)
    rows = np.loadtxt(tmp_path / "t.csv", delimiter=",", skiprows=1)
    assert rows.shape == (2 * 10, 10)
    tab.save(tmp_path / "t.npz")
    back = ImmersionTable.load(tmp_path / "t.npz")
    np.testing.assert_array_equal(back.values, tab.values)


def test_interpolant_is_scipys_pchip(circle_table) -> None:
    # The vectorised per-interval cubics reproduce scipy.interpolate.PchipInterpolator on
    # the same knots (an independent implementation of Fritsch-Carlson) to round-off.
    from scipy.interpolate import PchipInterpolator

    ref = PchipInterpolator(circle_table.z_rel, circle_table.values[0], axis=0)
    z = np.linspace(circle_table.z_rel[0], circle_table.z_rel[-1], 1777)
    got = circle_table(z).stack()
    np.testing.assert_allclose(got, ref(z), rtol=1e-9, atol=1e-9 * np.abs(ref(z)).max())
    dgot = circle_table.derivative(z[1:-1]).stack()
    np.testing.assert_allclose(dgot, ref(z[1:-1], 1), rtol=1e-7,
                               atol=1e-7 * np.abs(ref(z, 1)).max())


def test_table_follows_direct_solves_next_to_the_submergence_transition(tmp_path) -> None:
    # The graded grid and the extra segments near the transition: at KR = 1, from 1.2 R to
    # 0.9 R below the centre (the top 0.2 R under water to 0.1 R above it, the bridged band
    # ±0.01 R left out), the table within 0.005 ρπR² (damping: ρπR²ω) of direct solves at
    # 320 segments; 0.0035 found. On the former grid a33 at −1.05 R was 0.12 ρπR² off.
    import math

    radius = 0.25
    section = Circle(2 * radius)
    omega = math.sqrt(9.80665 / radius)
    table = ImmersionTable.build(section, omega, cache_dir=tmp_path)
    scale = 1025.0 * math.pi * radius**2
    for zr in (-1.2, -1.1, -1.07, -1.05, -1.03, -1.015, -0.985, -0.97, -0.95, -0.93, -0.9):
        direct = frank_coefficients(section, zr * radius, omega, n_segments=320)
        got = table(zr * radius)
        for name in ("a22", "a33"):
            assert abs(float(getattr(got, name)) - float(getattr(direct, name))) < 5e-3 * scale
        for name in ("b22", "b33"):
            diff = float(getattr(got, name)) - float(getattr(direct, name))
            assert abs(diff) < 5e-3 * scale * omega, (zr, name)
