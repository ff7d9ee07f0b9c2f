"""The compiled kernel (numba, optional) against the numpy reference path, all wave zones."""

import math

import numpy as np
import pytest

from floatline.waves import Sea, WaveComponents, jonswap

pytest.importorskip("numba")

COMPS = WaveComponents(
    amplitude=np.array([0.9, 0.5, 0.3, 0.2, 0.05]),
    omega=np.array([0.5, 0.8, 1.1, 1.6, 3.0]),
    direction=np.array([0.0, 0.7, -2.0, 3.0, 1.0]),
    phase=np.array([0.1, 2.0, 4.0, 5.5, 0.3]),
)


@pytest.mark.parametrize("depth", [math.inf, 30.0, 4.0, 2000.0])
@pytest.mark.parametrize("zone", ["wheeler", "vertical", "extrapolated", "airy"])
def test_numba_equals_numpy(depth, zone) -> None:
    rng = np.random.default_rng(8)
    zmin = -min(40.0, depth + 1.0)  # a few points below a shallow seabed
    pts = rng.uniform([-200.0, -200.0, zmin], [200.0, 200.0, 2.0], (500, 3))
    kw = {"depth": depth, "wave_zone": zone, "ramp_duration": 30.0}
    ref = Sea(COMPS, engine="numpy", **kw).kinematics(pts, 12.0)
    fast = Sea(COMPS, engine="numba", **kw).kinematics(pts, 12.0)
    np.testing.assert_array_equal(fast.submerged, ref.submerged)
    # Same arithmetic, different summation order and fused steps: rounding of the ~1 m/s and
    # ~1e4 Pa scales only.
    np.testing.assert_allclose(fast.elevation, ref.elevation, rtol=0, atol=1e-14)
    np.testing.assert_allclose(fast.velocity, ref.velocity, rtol=0, atol=1e-13)
    np.testing.assert_allclose(fast.acceleration, ref.acceleration, rtol=0, atol=1e-13)
    np.testing.assert_allclose(fast.dynamic_pressure, ref.dynamic_pressure, rtol=0, atol=1e-9)


def test_numba_on_an_irregular_sea() -> None:
    kw = {"depth": 60.0}
    comps = Sea.irregular(jonswap(3.0, 9.0), 200, seed=2, spreading=(3.0, 3)).components
    rng = np.random.default_rng(1)
    pts = rng.uniform([-300.0, -300.0, -20.0], [300.0, 300.0, 2.0], (300, 3))
    ref = Sea(comps, engine="numpy", **kw).kinematics(pts, 100.0)
    fast = Sea(comps, engine="numba", **kw).kinematics(pts, 100.0)
    # 600 components: summation-order rounding grows with the count, still ~1e-14 m/s
    np.testing.assert_allclose(fast.velocity, ref.velocity, rtol=0, atol=1e-12)
    np.testing.assert_allclose(fast.dynamic_pressure, ref.dynamic_pressure, rtol=0, atol=1e-8)


def test_engine_choice() -> None:
    assert Sea(COMPS).engine == "numba"  # "auto" picks the compiled kernel when available
    assert Sea(COMPS, engine="numpy").engine == "numpy"
    with pytest.raises(ValueError, match="engine"):
        Sea(COMPS, engine="fortran")


@pytest.mark.parametrize("depth", [math.inf, 20.0])
def test_elevation_engines_agree_with_kinematics(depth) -> None:
    rng = np.random.default_rng(4)
    x, y = rng.uniform(-500, 500, (2, 400))
    fast = Sea(COMPS, depth=depth, engine="numba", ramp_duration=10.0)
    ref = Sea(COMPS, depth=depth, engine="numpy", ramp_duration=10.0)
    # written out here with numpy's own cos, one component at a time
    k = fast.wave_numbers
    r = 0.5 * (1 - math.cos(math.pi * 3.0 / 10.0))
    direct = r * sum(a * np.cos(w * 3.0 - kk * (x * math.cos(b) + y * math.sin(b)) + ph)
                     for a, w, kk, b, ph in zip(COMPS.amplitude, COMPS.omega, k,
                                                COMPS.direction, COMPS.phase, strict=True))
    # rounding of the ~1 m scale only (phases up to ~1e3 rad lose ~1e-13 in the product k x)
    np.testing.assert_allclose(fast.elevation(x, y, 3.0), direct, atol=1e-12)
    np.testing.assert_allclose(ref.elevation(x, y, 3.0), direct, atol=1e-12)
    pts = np.column_stack([x, y, np.full_like(x, -1.0)])
    np.testing.assert_allclose(fast.kinematics(pts, 3.0).elevation, direct, atol=1e-12)


def _elevation_sum(args) -> float:
    sea, x = args
    return float(sea.elevation(x, x, 1.0).sum())


def test_threaded_kernel_survives_threads_and_fork(monkeypatch) -> None:
    """Large calls are shared among threads; two Python threads calling at once must get the
    serial answers, and a process forked after a shared call must still be able to compute
    (the parent's pool threads do not exist in the child)."""
    import multiprocessing
    from concurrent.futures import ThreadPoolExecutor

    from floatline.waves import _kernel

    sea = Sea.irregular(jonswap(2.0, 8.0), 100, seed=1)
    xs = [np.linspace(0.0, 100.0 * (i + 1), 3000) for i in range(4)]
    monkeypatch.setattr(_kernel, "THREADS", 1)
    expected = [_elevation_sum((sea, x)) for x in xs]
    # shared among 3 threads whatever this machine has (the pool then exists)
    monkeypatch.setattr(_kernel, "THREADS", 3)
    monkeypatch.setattr(_kernel, "MIN_SHARED_WORK", 1)
    monkeypatch.setattr(_kernel, "_pool", None)  # a pool of 2 made by this test
    assert [_elevation_sum((sea, x)) for x in xs] == expected
    assert _kernel._pool is not None
    with ThreadPoolExecutor(4) as pool:
        assert list(pool.map(_elevation_sum, [(sea, x) for x in xs])) == expected
    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork() on this platform")
    with multiprocessing.get_context("fork").Pool(2) as pool:
        result = pool.map_async(_elevation_sum, [(sea, x) for x in xs])
        assert result.get(timeout=120) == expected


def test_sharing_among_threads_changes_no_bit(monkeypatch) -> None:
    """Every point is computed alone, so slicing the points among threads gives the very
    same numbers as one thread."""
    from floatline.waves import _kernel

    sea = Sea.irregular(jonswap(2.0, 8.0), 150, seed=4, depth=40.0)
    rng = np.random.default_rng(3)
    pts = rng.uniform([-100.0, -100.0, -30.0], [100.0, 100.0, 1.0], (2001, 3))
    monkeypatch.setattr(_kernel, "THREADS", 1)
    one = sea.kinematics(pts, 5.0)
    eta_one = sea.elevation(pts[:, 0], pts[:, 1], 5.0)
    monkeypatch.setattr(_kernel, "THREADS", 3)
    monkeypatch.setattr(_kernel, "MIN_SHARED_WORK", 1)
    three = sea.kinematics(pts, 5.0)
    for name in ("elevation", "velocity", "acceleration", "dynamic_pressure"):
        np.testing.assert_array_equal(getattr(three, name), getattr(one, name))
    np.testing.assert_array_equal(sea.elevation(pts[:, 0], pts[:, 1], 5.0), eta_one)


@pytest.mark.parametrize("value", ["0", "two", "-1"])
def test_bad_thread_count_names_the_variable(monkeypatch, value) -> None:
    from floatline.waves import _kernel

    monkeypatch.setenv("FLOATLINE_THREADS", value)
    with pytest.raises(ValueError, match=f"FLOATLINE_THREADS = '{value}'.*>= 1"):
        _kernel._default_threads()


def test_exp_without_range_reduction_is_the_reduced_value_bit_for_bit() -> None:
    """Near the surface e^{kZ} skips the range reduction (n = 0); with a huge k_max the same
    arguments take the reduced path: every value must be the same double."""
    from floatline.waves import _wave_numba

    rng = np.random.default_rng(2)
    k = rng.uniform(0.0, 2.0, 333)
    k_max = float(k.max())
    for ze in rng.uniform(-0.5 * 0.6931 / k_max, 0.0, 40):
        direct, reduced = np.empty(k.size), np.empty(k.size)
        bits = np.empty(k.size, dtype=np.int64)
        _wave_numba._exp_kz(k, k_max, ze, direct, bits)
        _wave_numba._exp_kz(k, 1e300, ze, reduced, bits)
        np.testing.assert_array_equal(direct, reduced)
        # Taylor truncation 6e-18 at |r| = ln2/2; the rest is the rounding of ~15 FMAs and
        # of libm's own exp: two ulps
        np.testing.assert_allclose(direct, np.exp(k * ze), rtol=4e-16)


def test_thread_count_follows_a_container_cpu_limit(tmp_path) -> None:
    from floatline.waves._kernel import _cgroup_cpu_limit

    (tmp_path / "cpu.max").write_text("150000 100000\n")  # cgroup v2: 1.5 CPUs -> 2 threads
    assert _cgroup_cpu_limit(str(tmp_path)) == 2
    (tmp_path / "cpu.max").write_text("max 100000\n")
    assert _cgroup_cpu_limit(str(tmp_path)) is None
    v1 = tmp_path / "v1"
    (v1 / "cpu").mkdir(parents=True)
    (v1 / "cpu" / "cpu.cfs_quota_us").write_text("50000\n")  # cgroup v1: half a CPU
    (v1 / "cpu" / "cpu.cfs_period_us").write_text("100000\n")
    assert _cgroup_cpu_limit(str(v1)) == 1
    (v1 / "cpu" / "cpu.cfs_quota_us").write_text("-1\n")
    assert _cgroup_cpu_limit(str(v1)) is None
    assert _cgroup_cpu_limit(str(tmp_path / "none")) is None
