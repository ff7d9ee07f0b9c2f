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
    # the slopes ∂η/∂X = r Σ a k_x sin θ, ∂η/∂Y alike, written out the same way (a slope of
    # up to ~0.5: the same rounding bound)
    kx = [kk * math.cos(b) for kk, b in zip(k, COMPS.direction, strict=True)]
    ky = [kk * math.sin(b) for kk, b in zip(k, COMPS.direction, strict=True)]
    theta = [w * 3.0 - kk * (x * math.cos(b) + y * math.sin(b)) + ph
             for w, kk, b, ph in zip(COMPS.omega, k, COMPS.direction, COMPS.phase, strict=True)]
    sx = r * sum(a * kxj * np.sin(th) for a, kxj, th in zip(COMPS.amplitude, kx, theta,
                                                              strict=True))
    sy = r * sum(a * kyj * np.sin(th) for a, kyj, th in zip(COMPS.amplitude, ky, theta,
                                                              strict=True))
    for sea in (fast, ref):
        e, gx, gy = sea.elevation_slope(x, y, 3.0)
        np.testing.assert_allclose(e, direct, atol=1e-12)
        np.testing.assert_allclose(gx, sx, atol=1e-12)
        np.testing.assert_allclose(gy, sy, atol=1e-12)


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


def _phases(seed: int, n: int = 257) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    k = np.sort(rng.uniform(0.01, 2.5, n))
    heading = rng.uniform(-math.pi, math.pi, n)
    return k * np.cos(heading), k * np.sin(heading), rng.uniform(0.0, 2.0 * math.pi, n), k


@pytest.mark.parametrize("step", [(1e-4, -3e-4), (0.012, 0.007), (-0.02, 0.004),
                                  (0.0175, 0.0074), (0.0255, -0.0014), (0.1, 0.04),
                                  (0.9, -2.3), (40.0, 17.0)])
def test_a_shifted_phase_is_the_phase_at_the_shifted_point(step) -> None:
    """sin θ and cos θ carried from (x, y) to (x + dx, y + dy) by the angle-addition
    formulas (Taylor series of the step's sin and cos below 1/16 rad, the reduced
    polynomials above) against np.sin and np.cos of the shifted phase in extended
    precision: within 4e-16 plus the rounding of the step's own phase k·d in double
    (1.2e-16 of its size; the last two steps are far larger than any use makes them)."""
    pytest.importorskip("numba")
    from floatline.waves._wave_numba import shifted_cos, shifted_sincos

    kx, ky, base, k = _phases(3)
    x, y = 11.3, -4.2
    dx, dy = step
    # steps just below and just above the Taylor series' bound k_max (|dx| + |dy|) = 1/16
    # (k_max = 2.48 rad/m here), and one of 0.35 rad, where the series (to p⁹) would be
    # 1e-12 off: it must not be taken beyond its bound
    theta = base - kx * x - ky * y
    s_ref, c_ref = np.sin(theta), np.cos(theta)
    s, c, c_only = np.empty_like(k), np.empty_like(k), np.empty_like(k)
    shifted_sincos(s_ref, c_ref, dx, dy, kx, ky, float(k.max()), s, c)
    shifted_cos(s_ref, c_ref, dx, dy, kx, ky, float(k.max()), c_only)
    # the shifted phase in extended precision from the same θ (what the carry computes)
    moved = theta.astype(np.longdouble) - (kx.astype(np.longdouble) * dx
                                           + ky.astype(np.longdouble) * dy)
    s_exact = np.sin(moved).astype(float)
    c_exact = np.cos(moved).astype(float)
    tol = 4e-16 + 1.2e-16 * float(np.max(np.abs(kx * dx + ky * dy)))
    assert np.max(np.abs(s - s_exact)) <= tol
    assert np.max(np.abs(c - c_exact)) <= tol
    assert np.max(np.abs(c_only - c_exact)) <= tol


def test_turned_phases_multiply_unit_complex_numbers() -> None:
    """e^{iθ} e^{iψ} by :func:`turned` against sin and cos of θ + ψ, also carried along
    eight steps as the centres of a chord are (each step adds at most a few units in the
    last place)."""
    pytest.importorskip("numba")
    from floatline.waves._wave_numba import turned

    kx, ky, base, k = _phases(4)
    psi = -0.37 * kx + 0.11 * ky
    s, c = np.sin(base), np.cos(base)
    ws, wc = np.sin(psi), np.cos(psi)
    for step in range(1, 9):
        s_new, c_new = np.empty_like(s), np.empty_like(c)
        turned(s, c, ws, wc, s_new, c_new)
        s, c = s_new, c_new
        exact = base.astype(np.longdouble) + step * psi.astype(np.longdouble)
        assert np.max(np.abs(s - np.sin(exact).astype(float))) <= 2e-16 * (step + 1)
        assert np.max(np.abs(c - np.cos(exact).astype(float))) <= 2e-16 * (step + 1)


def test_point_pressure_is_the_pressure_of_the_kinematics() -> None:
    """p_dyn and η summed alone (the element-end pressures) equal those of the full
    kinematics at the same point, in deep and finite water and above and below the mean
    level: η to the bit (the same sum), p_dyn to 1e-15 of the sum of its terms' sizes
    (the two sums take their terms in different orders)."""
    pytest.importorskip("numba")
    from floatline.waves._wave_numba import point_kinematics, point_pressure

    kx, ky, base, k = _phases(5, 64)
    rng = np.random.default_rng(6)
    a = rng.uniform(0.0, 0.2, k.size)
    w = rng.normal(size=(7, k.size))
    s, c = np.sin(base), np.cos(base)
    scratch = (np.empty(k.size), np.empty(k.size), np.empty(k.size, dtype=np.int64))
    for depth, deep in ((0.0, True), (30.0, False)):
        q = np.zeros(k.size) if deep else np.exp(-2.0 * k * depth)
        for z in (-3.0, -0.2, 0.1):
            for mode in (0, 1, 2, 3):
                full = point_kinematics(s, c, z, k, float(k.max()), a, q, w, depth, deep, mode,
                                        0.7, *scratch)
                alone = point_pressure(c, z, k, float(k.max()), a, q, w, depth, deep, mode,
                                       0.7, *scratch)
                assert alone[0] == full[0]
                size = np.sum(np.abs(w[2]) * np.exp(k * max(z, 0.0)) * (1.0 + q))
                assert abs(alone[1] - full[7]) <= 1e-15 * size


def test_near_surface_sums_in_one_pass_equal_the_sums_in_extended_precision() -> None:
    """Deep water near the surface (every |k_j Z_e| <= ln 2 / 2): the one-pass sums, with
    e^{k_j Z_e} by its series in the loop, against the same sums from np.exp in extended
    precision, within 1e-15 of the sum of the terms' sizes (rounding of ~20 operations a
    term and of the summation order); and point_kinematics, which takes them there, equal
    to the three-pass path (depth functions stored, then summed) to the same bound."""
    from floatline.waves import _wave_numba as wn

    kx, ky, base, k = _phases(7, 200)
    rng = np.random.default_rng(8)
    a = rng.uniform(0.0, 0.2, k.size)
    w = rng.normal(size=(7, k.size))
    s, c = np.sin(base), np.cos(base)
    k_max = float(k.max())
    kl = k.astype(np.longdouble)
    for ze in (-0.99 * wn._HALF_LN2 / k_max, -0.05, -1e-3, 0.0):
        got = wn._near_surface_sums(c, s, k, ze, w)
        e = np.exp(kl * ze)
        cl, sl, wl = c.astype(np.longdouble), s.astype(np.longdouble), w.astype(np.longdouble)
        # u_x, u_y, u_z, a_x, a_y, a_z, p_dyn: c e (rows 0, 1, 6, 2) and s e (3, 4, 5)
        exact = [np.sum(cl * e * wl[0]), np.sum(cl * e * wl[1]), np.sum(sl * e * wl[5]),
                 np.sum(sl * e * wl[3]), np.sum(sl * e * wl[4]), np.sum(cl * e * wl[6]),
                 np.sum(cl * e * wl[2])]
        size = float(np.sum(np.abs(w).max(axis=0) * np.exp(k * ze)))
        for g, x in zip(got, exact, strict=True):
            assert abs(g - float(x)) <= 1e-15 * size
        assert abs(wn._near_surface_pressure(c, k, ze, w[2]) - float(exact[6])) <= 1e-15 * size
        # the general path of point_kinematics (stored depth functions) at the same Z_e:
        # forced by a k_max that rules the one-pass sums out (the series and the reduced
        # exp are the same doubles there: test_exp_without_range_reduction...)
        z = ze + 0.7 * float(np.dot(a, c))  # Wheeler: Z_e = Z - η (deep water)
        scratch = (np.empty(k.size), np.empty(k.size), np.empty(k.size, dtype=np.int64))
        one = wn.point_kinematics(s, c, z, k, k_max, a, np.zeros(k.size), w, 0.0, True, 0,
                                  0.7, *scratch)
        three = wn.point_kinematics(s, c, z, k, 1e300, a, np.zeros(k.size), w, 0.0, True,
                                    0, 0.7, *scratch)
        assert one[0] == three[0]
        assert max(abs(x - y) for x, y in zip(one[1:], three[1:], strict=True)) <= 1e-15 * size


def test_the_one_pass_sums_are_taken_near_the_surface_in_deep_water_alone() -> None:
    """point_kinematics and point_pressure take the one-pass sums (their scratch arrays of
    the depth functions left as they were: NaN here) in deep water where every
    |k_j Z_e| <= ln 2 / 2 and there is no extrapolation above the mean level (dz = 0), and
    the stored depth functions otherwise: finite depth, deeper points, and a point between
    the mean level and the crest with the extrapolated wave zone (dz > 0, where the
    factor 1 + k dz must be applied). Each result against the numpy engine at that point."""
    from floatline.waves import _wave_numba as wn
    from floatline.waves._kernel import EXTRAPOLATED, WHEELER

    comps = WaveComponents(amplitude=np.array([0.4, 0.3, 0.1]), omega=np.array([0.6, 0.9, 1.4]),
                           direction=np.array([0.0, 0.5, -0.3]), phase=np.array([0.2, 1.0, 2.0]))
    x, y = 3.0, -2.0
    crest = Sea(comps, engine="numpy")  # a time near a crest there: η > 0.3 m
    t = next(float(tt) for tt in np.arange(0.0, 60.0, 0.05)
             if crest.elevation(np.array([x]), np.array([y]), float(tt))[0] > 0.3)
    for depth, zone, z, one_pass in ((math.inf, "wheeler", -0.1, True),
                                     (math.inf, "wheeler", -5.0, False),
                                     (40.0, "wheeler", -0.1, False),
                                     (math.inf, "extrapolated", None, False)):
        sea = Sea(comps, depth=depth, wave_zone=zone, engine="numba")
        ref = Sea(comps, depth=depth, wave_zone=zone, engine="numpy")
        eta = float(sea.elevation(np.array([x]), np.array([y]), t)[0])
        if z is None:  # between the mean level and the crest: dz = z > 0
            assert eta > 0.3
            z = 0.5 * eta
        sums = sea.compiled_sums(t)
        theta = sums.base - sums.kx * x - sums.ky * y
        s, c = np.sin(theta), np.cos(theta)
        ch, sh = np.full(3, np.nan), np.full(3, np.nan)
        bits = np.zeros(3, dtype=np.int64)
        mode = EXTRAPOLATED if zone == "extrapolated" else WHEELER
        got = wn.point_kinematics(s, c, z, sums.k, float(sums.k.max()), sums.a, sums.q,
                                  sums.weights, sums.depth, sums.deep, mode, 1.0, ch, sh, bits)
        assert np.all(np.isnan(ch)) == one_pass and np.all(np.isnan(sh)) == (
            one_pass or sums.deep)
        ch[:] = np.nan
        pressure = wn.point_pressure(c, z, sums.k, float(sums.k.max()), sums.a, sums.q,
                                     sums.weights, sums.depth, sums.deep, mode, 1.0, ch, sh,
                                     bits)
        assert np.all(np.isnan(ch)) == one_pass
        kin = ref.kinematics(np.array([[x, y, z]]), t)
        np.testing.assert_allclose(got[1:4], kin.velocity[0], rtol=0, atol=1e-13)
        np.testing.assert_allclose(got[4:7], kin.acceleration[0], rtol=0, atol=1e-13)
        np.testing.assert_allclose([got[7], pressure[1]], kin.dynamic_pressure[0], rtol=0,
                                   atol=1e-9)
