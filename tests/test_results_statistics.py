"""statistics(): closed forms for sampled sines; numpy's nan-reductions as a second method."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import xarray as xr
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from floatline.results import statistics, summary_rows


def _sine_run(n_per_period: int = 64, periods: int = 3) -> tuple[xr.Dataset, float]:
    """x_e(t) = c_e + a_e sin(2 pi t / T), sampled n_per_period times per period."""
    period = 8.0
    t = np.arange(n_per_period * periods) * period / n_per_period
    a = np.array([1.0, 2.5, 0.1])
    c = np.array([100.0, -3.0, 0.0])
    x = c + a * np.sin(2 * np.pi * t / period)[:, None]
    ds = xr.Dataset(
        {"effective_tension": (("time", "element"), x, {"units": "N", "long_name": "T_e"})},
        coords={"time": ("time", t, {"units": "s"})},
    )
    return ds, period


def test_sampled_sine_has_closed_form_statistics() -> None:
    ds, period = _sine_run()
    s = statistics(ds)
    a = np.array([1.0, 2.5, 0.1])
    c = np.array([100.0, -3.0, 0.0])
    stat = s["effective_tension"]
    assert stat.dims == ("statistic", "element")
    assert stat.attrs["units"] == "N"
    # Samples at t = k T/64 include the crest (k = 16) and the trough (k = 48) exactly.
    # Over whole periods, sum(sin) = 0 and sum(sin^2) = N/2 for evenly spaced samples, so the
    # mean is c and the (divisor-N) standard deviation a/sqrt(2). 1e-12 relative: rounding of
    # ~200 terms of size ~100.
    np.testing.assert_allclose(stat.sel(statistic="max"), c + a, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(stat.sel(statistic="min"), c - a, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(stat.sel(statistic="mean"), c, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(stat.sel(statistic="std"), a / np.sqrt(2), rtol=1e-12)
    # The first crest is at T/4, the first trough at 3T/4 (exact sample times).
    np.testing.assert_array_equal(s["effective_tension_time_of_max"], np.full(3, period / 4))
    np.testing.assert_array_equal(s["effective_tension_time_of_min"], np.full(3, 3 * period / 4))
    assert s["effective_tension_time_of_max"].attrs["units"] == "s"


def test_time_range_selects_a_window() -> None:
    ds, period = _sine_run()
    # The second half-period only: sin goes from 0 down to -1 and back, so max is c (at both
    # ends) and min c - a at 3T/4.
    s = statistics(ds, time_range=(period / 2, period))
    stat = s["effective_tension"]
    # Sample values: rounding of one sin evaluation times a, so 1e-12 is ample.
    np.testing.assert_allclose(stat.sel(statistic="min"), [99.0, -5.5, -0.1], rtol=1e-12)
    np.testing.assert_allclose(
        stat.sel(statistic="max"), [100.0, -3.0, 0.0], rtol=1e-12, atol=1e-12
    )
    assert s.attrs["time_start"] == period / 2 and s.attrs["time_end"] == period
    # An open end: from 2T on, the last period alone, which again has mean c.
    tail = statistics(ds, time_range=(2 * period, None))["effective_tension"]
    # Same rounding bound as above (64 terms of size ~100).
    np.testing.assert_allclose(
        tail.sel(statistic="mean"), [100.0, -3.0, 0.0], rtol=1e-12, atol=1e-12
    )


def test_statistics_of_cases_concatenate_along_case() -> None:
    ds, _ = _sine_run()
    s1, s2 = statistics(ds), statistics(2 * ds)
    both = xr.concat([s1, s2], dim="case")
    assert both["effective_tension"].dims == ("case", "statistic", "element")


@settings(max_examples=40, deadline=None)
@given(
    arrays(
        np.float64,
        st.tuples(st.integers(1, 12), st.integers(1, 4), st.integers(1, 3)),
        elements=st.one_of(st.floats(-1e6, 1e6), st.just(np.nan)),
    )
)
def test_matches_numpy_nan_reductions(data: np.ndarray) -> None:
    """Second method: numpy's nanmin/nanmax/nanmean/nanstd/nanargmax on the same samples."""
    n = data.shape[0]
    t = 0.5 * np.arange(n)
    ds = xr.Dataset(
        {"f": (("time", "element", "component"), data, {"units": "N"})}, coords={"time": t}
    )
    s = statistics(ds)["f"]
    out = statistics(ds)
    all_nan = np.isnan(data).all(axis=0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN slices give NaN, as wanted
        expected = {
            "min": np.nanmin(data, axis=0),
            "max": np.nanmax(data, axis=0),
            "mean": np.nanmean(data, axis=0),
            "std": np.nanstd(data, axis=0),
        }
    for name, value in expected.items():
        # Sums of at most 12 values of size 1e6: 1e-9 relative plus 1e-6 absolute is ample.
        np.testing.assert_allclose(s.sel(statistic=name), value, rtol=1e-9, atol=1e-6)
    filled = np.where(np.isnan(data), -np.inf, data)
    tmax = np.where(all_nan, np.nan, t[np.argmax(filled, axis=0)])
    np.testing.assert_array_equal(out["f_time_of_max"].values, tmax)


def test_bad_input() -> None:
    ds, _ = _sine_run()
    with pytest.raises(ValueError, match="nothing"):
        statistics(ds, ["nothing"])
    with pytest.raises(ValueError, match="time_range"):
        statistics(ds, time_range=(5.0, 1.0))
    with pytest.raises(ValueError, match="no samples"):
        statistics(ds, time_range=(1e3, 2e3))
    with pytest.raises(ValueError, match="'time' dimension"):
        statistics(ds.isel(time=0))


def test_statistics_does_not_cache_a_lazy_file_in_memory(tmp_path) -> None:  # type: ignore[no-untyped-def]
    pytest.importorskip("h5py", reason="h5netcdf needs h5py (pyproject: h5netcdf[h5py])")
    from floatline.results import ResultsWriter, open_results

    path = tmp_path / "lazy.nc"
    with ResultsWriter(path, coords={"element": 3},
                       variables=[("effective_tension", ("element",), "N")]) as w:
        for i in range(5):
            w.append(float(i), {"effective_tension": np.full(3, float(i))})
    with open_results(path) as ds:
        s = statistics(ds)
        assert not ds["effective_tension"].variable._in_memory
    # Mean of 0..4 is 2, population std sqrt(2): exact in binary to 1 ulp.
    np.testing.assert_allclose(s["effective_tension"].sel(statistic="mean"), 2.0, rtol=1e-15)
    np.testing.assert_allclose(s["effective_tension"].sel(statistic="std"), np.sqrt(2), rtol=1e-15)


def test_summary_rows_locate_the_overall_extremes() -> None:
    ds, period = _sine_run()
    ds = ds.assign_coords(element=["bow", "mid", "stern"])
    rows = summary_rows(statistics(ds))
    assert len(rows) == 1
    row = rows[0]
    # Largest value c + a over elements: 101 at element "bow"; smallest c - a: -5.5 at "mid".
    assert row["variable"] == "effective_tension" and row["units"] == "N"
    assert row["max"] == pytest.approx(101.0, rel=1e-12)  # one sin() rounding
    assert row["where_max"] == {"element": "bow"}
    assert row["time_of_max"] == period / 4
    assert row["min"] == pytest.approx(-5.5, rel=1e-12)
    assert row["where_min"] == {"element": "mid"}
    assert row["time_of_min"] == 3 * period / 4
