"""Airy kinematics checked against a velocity potential written here, independently.

The potential of a sum of Airy components (Z up, Z = 0 still water, seabed at −h):

    Φ = Σ −(g a / ω) cosh(k(Z+h))/cosh(kh) sin θ,   θ = ω t − k (X cos β + Y sin β) + φ

with k from a bracketing root finder (not floatline's). Velocity must be ∇Φ, the dynamic
pressure −ρ ∂Φ/∂t, the acceleration ∂(∇Φ)/∂t and η = −(1/g) ∂Φ/∂t at Z = 0; all derivatives
are taken here by central finite differences of Φ.
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from floatline.waves import Current, Sea, WaveComponents, _kernel

# Every physics check runs on the numpy reference path and, when numba is installed, on the
# compiled kernel.
ENGINES = ["numpy"] + (["numba"] if _kernel.AVAILABLE else [])

G = 9.80665
RHO = 1025.0


@cache
def k_of(omega: float, depth: float) -> float:
    if math.isinf(depth):
        return omega**2 / G
    return brentq(lambda k: G * k * math.tanh(k * depth) - omega**2, 1e-12, 100.0,
                  xtol=1e-300, rtol=1e-15)


def potential(comps: WaveComponents, depth: float, x, y, z, t):
    """Φ [m²/s] at arrays of points, long-hand, one component at a time."""
    out = np.zeros(np.broadcast(x, y, z).shape)
    for a, w, b, ph in zip(comps.amplitude, comps.omega, comps.direction, comps.phase,
                           strict=True):
        k = k_of(w, depth)
        theta = w * t - k * (x * math.cos(b) + y * math.sin(b)) + ph
        if math.isinf(depth):
            ratio = np.exp(k * z)
        else:
            ratio = np.cosh(k * (z + depth)) / math.cosh(k * depth)
        out += -(G * a / w) * ratio * np.sin(theta)
    return out


def fd_gradient(f, x, y, z, t, step):
    return np.stack([
        (f(x + step, y, z, t) - f(x - step, y, z, t)) / (2 * step),
        (f(x, y + step, z, t) - f(x, y - step, z, t)) / (2 * step),
        (f(x, y, z + step, t) - f(x, y, z - step, t)) / (2 * step),
    ], axis=-1)


COMPS = WaveComponents(
    amplitude=np.array([0.8, 0.5, 0.3, 0.2]),
    omega=np.array([0.55, 0.8, 1.1, 1.6]),
    direction=np.array([0.0, 0.7, -2.0, 3.0]),
    phase=np.array([0.1, 2.0, 4.0, 5.5]),
)


def deep_points(n: int = 40, seed: int = 0, zmin: float = -30.0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    # All below the lowest possible trough (Σ a = 1.8 m), so every point is submerged.
    return rng.uniform([-80.0, -80.0, zmin], [80.0, 80.0, -1.9], (n, 3))


@pytest.mark.parametrize("depth", [math.inf, 40.0, 8.0])
@pytest.mark.parametrize("engine", ENGINES)
def test_velocity_pressure_acceleration_from_the_potential(depth: float, engine) -> None:
    sea = Sea(COMPS, depth=depth, wave_zone="airy", water_density=RHO, engine=engine)
    pts = deep_points(zmin=-min(30.0, depth - 0.5))
    t = 13.7
    kin = sea.kinematics(pts, t)
    x, y, z = pts.T

    def phi(x, y, z, t):
        return potential(COMPS, depth, x, y, z, t)

    step = 1e-4
    u_fd = fd_gradient(phi, x, y, z, t, step)
    # Central differences: truncation (k step)²/6 ~ 1e-9 relative, round-off
    # eps |Φ| / step ~ 1e-11 m/s; 1e-7 m/s is far above both and far below |u| ~ 1 m/s.
    np.testing.assert_allclose(kin.velocity, u_fd, atol=1e-7)

    dt = 1e-4
    p_fd = -RHO * (phi(x, y, z, t + dt) - phi(x, y, z, t - dt)) / (2 * dt)
    # Same error budget times rho: 1e-7 * 1025 ~ 1e-4 Pa against p ~ 1e4 Pa.
    np.testing.assert_allclose(kin.dynamic_pressure, p_fd, atol=2e-4)

    acc_fd = (fd_gradient(phi, x, y, z, t + dt, step) - fd_gradient(phi, x, y, z, t - dt, step)) / (
        2 * dt
    )
    # Nested differences: round-off eps |Φ| / (step dt) ~ 1e-7; allow 1e-5 m/s².
    np.testing.assert_allclose(kin.acceleration, acc_fd, atol=1e-5)


@pytest.mark.parametrize("depth", [math.inf, 25.0])
def test_elevation_is_the_free_surface_condition_of_the_potential(depth: float) -> None:
    sea = Sea(COMPS, depth=depth)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-100, 100, (2, 50))
    t, dt = 4.2, 1e-4
    eta_fd = -(potential(COMPS, depth, x, y, 0.0, t + dt)
               - potential(COMPS, depth, x, y, 0.0, t - dt)) / (2 * dt) / G
    # truncation (ω dt)²/6 ~ 1e-9 relative, round-off ~ 1e-11 m.
    np.testing.assert_allclose(sea.elevation(x, y, t), eta_fd, atol=1e-8)
    pts = np.column_stack([x, y, np.full_like(x, -50.0 if math.isinf(depth) else -depth)])
    np.testing.assert_allclose(sea.kinematics(pts, t).elevation, eta_fd, atol=1e-8)


def test_pressure_is_positive_under_a_crest() -> None:
    sea = Sea.regular(2.0, 8.0, depth=30.0)
    kin = sea.kinematics(np.array([[0.0, 0.0, -5.0]]), 0.0)  # phase 0: crest at X = 0
    assert kin.elevation[0] == pytest.approx(1.0, rel=1e-15)
    assert kin.dynamic_pressure[0] > 0.0
    assert kin.velocity[0, 0] > 0.0  # particles move with the wave under the crest


@pytest.mark.parametrize("depth", [math.inf, 15.0])
@pytest.mark.parametrize("engine", ENGINES)
def test_velocity_is_divergence_free(depth: float, engine) -> None:
    sea = Sea(COMPS, depth=depth, wave_zone="airy", engine=engine)
    pts = deep_points(seed=5, zmin=-min(30.0, depth - 0.5))
    t, step = 2.0, 1e-4

    def comp(i):
        def f(x, y, z, t):
            return sea.kinematics(np.column_stack([x, y, z]), t).velocity[:, i]
        return f

    x, y, z = pts.T
    div = sum(fd_gradient(comp(i), x, y, z, t, step)[:, i] for i in range(3))
    # Each term is ~ k |u| ~ 0.3 1/s; central-difference error ~ 1e-9 of that plus
    # round-off eps |u| / step ~ 1e-12: 1e-7 1/s is a strict test.
    np.testing.assert_allclose(div, 0.0, atol=1e-7)


@pytest.mark.parametrize("engine", ENGINES)
def test_seabed_has_no_normal_flow(engine) -> None:
    sea = Sea(COMPS, depth=12.0, wave_zone="wheeler", engine=engine)
    pts = np.column_stack([np.linspace(-50, 50, 30), np.zeros(30), np.full(30, -12.0)])
    w = sea.kinematics(pts, 3.0).velocity[:, 2]
    # sinh(0) = 0; the exponential form leaves at most round-off of the surface scale.
    np.testing.assert_allclose(w, 0.0, atol=1e-14)


@pytest.mark.parametrize("engine", ENGINES)
def test_large_kh_finite_depth_matches_deep_water(engine) -> None:
    # kh ~ 5e3: cosh(k(Z+h)) alone would overflow; the ratios must equal e^{kZ}.
    comps = WaveComponents([0.5, 0.3], [1.2, 2.5], [0.0, 1.0], [0.0, 1.0])
    finite = Sea(comps, depth=3000.0, wave_zone="airy", engine=engine)
    deep = Sea(comps, depth=math.inf, wave_zone="airy", engine=engine)
    pts = np.array([[1.0, 2.0, -0.9], [5.0, -3.0, -20.0], [0.0, 0.0, -2999.0]])
    kf, kd = finite.kinematics(pts, 1.0), deep.kinematics(pts, 1.0)
    assert np.all(np.isfinite(kf.velocity))
    # tanh(kh) = 1 to double precision for kh > 19: identical physics, rounding differences.
    np.testing.assert_allclose(kf.velocity, kd.velocity, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(kf.dynamic_pressure, kd.dynamic_pressure, rtol=1e-12, atol=1e-9)


# ----------------------------------------------------------------------------- wave zone
def airy_at_surface_level(comps, depth, x, y, t):
    """Velocity, acceleration and p_dyn of the potential at Z = 0 (FD, written here)."""
    def phi(x, y, z, t):
        return potential(comps, depth, x, y, z, t)
    step = 1e-4
    z0 = np.zeros_like(x)
    u = fd_gradient(phi, x, y, z0, t, step)
    a_plus = fd_gradient(phi, x, y, z0, t + step, step)
    a = (a_plus - fd_gradient(phi, x, y, z0, t - step, step)) / (2 * step)
    p = -RHO * (phi(x, y, z0, t + step) - phi(x, y, z0, t - step)) / (2 * step)
    return u, a, p


@pytest.mark.parametrize("depth", [math.inf, 20.0])
@pytest.mark.parametrize("engine", ENGINES)
def test_wheeler_at_the_instantaneous_surface_equals_airy_at_still_water_level(
    depth, engine
) -> None:
    sea = Sea(COMPS, depth=depth, wave_zone="wheeler", water_density=RHO, engine=engine)
    rng = np.random.default_rng(7)
    x, y = rng.uniform(-60, 60, (2, 40))
    t = 9.1
    eta = sea.elevation(x, y, t)
    # 1e-12 m below the surface so rounding cannot put a point above it.
    kin = sea.kinematics(np.column_stack([x, y, eta - 1e-12]), t)
    assert kin.submerged.all()
    u, a, p = airy_at_surface_level(COMPS, depth, x, y, t)
    # FD error budgets as in the potential test.
    np.testing.assert_allclose(kin.velocity, u, atol=1e-7)
    np.testing.assert_allclose(kin.acceleration, a, atol=1e-5)
    np.testing.assert_allclose(kin.dynamic_pressure, p, atol=2e-4)
    # and total pressure p_dyn − ρ g Z vanishes at the surface (linear theory)
    np.testing.assert_allclose(kin.dynamic_pressure - RHO * G * eta, 0.0, atol=2e-4)


def test_wheeler_maps_the_seabed_to_itself() -> None:
    depth = 10.0
    wheeler = Sea(COMPS, depth=depth, wave_zone="wheeler")
    airy = Sea(COMPS, depth=depth, wave_zone="airy")
    pts = np.column_stack([np.linspace(-30, 30, 11), np.zeros(11), np.full(11, -depth)])
    # Z' = (Z − η) h/(h + η) = −h at Z = −h: same values as unstretched Airy there.
    np.testing.assert_allclose(wheeler.kinematics(pts, 2.0).velocity,
                               airy.kinematics(pts, 2.0).velocity, atol=1e-13)


def crest_points(sea, n=20, seed=11, t=0.0):
    """Points strictly between Z = 0 and a positive η (in the wave crest)."""
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(-80, 80, (2, 400))
    eta = sea.elevation(x, y, t)
    keep = np.flatnonzero(eta > 0.3)[:n]
    frac = rng.uniform(0.1, 0.9, keep.size)
    return x[keep], y[keep], frac * eta[keep]


@pytest.mark.parametrize("depth", [math.inf, 20.0])
@pytest.mark.parametrize("engine", ENGINES)
def test_vertical_stretching_holds_the_still_water_values(depth, engine) -> None:
    sea = Sea(COMPS, depth=depth, wave_zone="vertical", water_density=RHO, engine=engine)
    x, y, z = crest_points(sea)
    kin = sea.kinematics(np.column_stack([x, y, z]), 0.0)
    u, a, p = airy_at_surface_level(COMPS, depth, x, y, 0.0)
    np.testing.assert_allclose(kin.velocity, u, atol=1e-7)
    np.testing.assert_allclose(kin.acceleration, a, atol=1e-5)
    np.testing.assert_allclose(kin.dynamic_pressure, p, atol=2e-4)


@pytest.mark.parametrize("depth", [math.inf, 20.0])
@pytest.mark.parametrize("engine", ENGINES)
def test_extrapolation_uses_the_vertical_gradient_at_still_water(depth, engine) -> None:
    sea = Sea(COMPS, depth=depth, wave_zone="extrapolated", water_density=RHO, engine=engine)
    x, y, z = crest_points(sea)
    kin = sea.kinematics(np.column_stack([x, y, z]), 0.0)
    # f(Z) = f(0) + Z ∂f/∂Z(0), the gradient by central differences of the potential's
    # velocity about Z = 0 (both sides are analytic continuations of the same formula).
    def phi(x, y, z, t):
        return potential(COMPS, depth, x, y, z, t)
    h = 1e-3

    def u_at(zz):
        return fd_gradient(phi, x, y, np.full_like(x, zz), 0.0, 1e-4)
    u0 = u_at(0.0)
    dudz = (u_at(h) - u_at(-h)) / (2 * h)
    expected = u0 + z[:, None] * dudz
    # error of the Z derivative: (k h)²/6 |u| ~ 1e-7 plus the inner FD's 1e-7/h ~ 1e-4...
    # inner round-off eps |Φ|/1e-4 ~ 1e-11 divided by h gives 1e-8; 1e-6 m/s covers both.
    np.testing.assert_allclose(kin.velocity, expected, atol=1e-6)


def test_airy_mode_grows_exponentially_above_still_water() -> None:
    sea = Sea.regular(2.0, 10.0, wave_zone="airy")
    k = (2 * math.pi / 10.0) ** 2 / G
    kin = sea.kinematics(np.array([[0.0, 0.0, 0.5]]), 0.0)
    # crest at X = 0: u = a ω e^{kZ}, exactly the formula continued above Z = 0
    assert kin.velocity[0, 0] == pytest.approx(1.0 * (2 * math.pi / 10.0) * math.exp(k * 0.5),
                                               rel=1e-14)


@pytest.mark.parametrize("zone", ["wheeler", "vertical", "extrapolated", "airy"])
@pytest.mark.parametrize("engine", ENGINES)
def test_points_above_the_surface_get_zero_kinematics(zone, engine) -> None:
    sea = Sea(COMPS, depth=20.0, wave_zone=zone, current=Current.uniform(1.0), engine=engine)
    rng = np.random.default_rng(2)
    x, y = rng.uniform(-50, 50, (2, 30))
    eta = sea.elevation(x, y, 1.0)
    pts = np.column_stack([x, y, eta + rng.uniform(1e-6, 3.0, 30)])
    kin = sea.kinematics(pts, 1.0)
    assert not kin.submerged.any()
    assert np.all(kin.velocity == 0.0) and np.all(kin.acceleration == 0.0)
    assert np.all(kin.dynamic_pressure == 0.0)
    np.testing.assert_allclose(kin.elevation, eta, atol=1e-13)  # elevation is still given


# ----------------------------------------------------------------------------- ramp
@pytest.mark.parametrize("engine", ENGINES)
def test_ramp_scales_the_waves_and_acceleration_is_the_time_derivative(engine) -> None:
    tr = 20.0
    sea = Sea(COMPS, depth=30.0, ramp_duration=tr, wave_zone="airy", engine=engine)
    full = Sea(COMPS, depth=30.0, wave_zone="airy", engine=engine)
    pts = deep_points(n=10, seed=4)
    t = 7.0
    r = 0.5 * (1 - math.cos(math.pi * t / tr))
    kr, kf = sea.kinematics(pts, t), full.kinematics(pts, t)
    np.testing.assert_allclose(kr.elevation, r * kf.elevation, rtol=1e-14, atol=1e-15)
    np.testing.assert_allclose(kr.dynamic_pressure, r * kf.dynamic_pressure, rtol=1e-13,
                               atol=1e-10)
    dt = 1e-5
    dudt = (sea.kinematics(pts, t + dt).velocity - sea.kinematics(pts, t - dt).velocity) / (2 * dt)
    # central difference in time: (ω dt)² ~ 1e-10 relative, round-off ~ 1e-11 m/s².
    np.testing.assert_allclose(kr.acceleration, dudt, atol=1e-8)
    # before the start nothing moves; after the ramp the full sea
    assert np.all(sea.kinematics(pts, -1.0).velocity == 0.0)
    np.testing.assert_array_equal(sea.kinematics(pts, tr + 1).velocity,
                                  full.kinematics(pts, tr + 1).velocity)


# ----------------------------------------------------------------------------- misc
def test_still_water_has_no_waves_but_keeps_current() -> None:
    sea = Sea.still_water(depth=50.0, current=Current.uniform(0.7, math.pi / 2))
    pts = np.array([[0.0, 0.0, -1.0], [3.0, 4.0, 0.5]])
    kin = sea.kinematics(pts, 5.0)
    assert np.all(kin.elevation == 0.0) and np.all(kin.velocity == 0.0)
    assert list(kin.submerged) == [True, False]
    np.testing.assert_allclose(sea.current_velocity(pts[:, 2]), [[0.0, 0.7, 0], [0.0, 0.7, 0]],
                               atol=1e-16)
    np.testing.assert_array_equal(Sea.still_water().current_velocity([-1.0]), [[0, 0, 0]])


def test_block_processing_matches_a_single_block() -> None:
    import floatline.waves.sea as sea_module

    sea = Sea(COMPS, depth=25.0, engine="numpy")
    pts = deep_points(n=300, seed=9)
    whole = sea.kinematics(pts, 1.0)
    saved = sea_module._BLOCK_ELEMENTS
    try:
        sea_module._BLOCK_ELEMENTS = 7  # one or two points per block
        split = sea.kinematics(pts, 1.0)
    finally:
        sea_module._BLOCK_ELEMENTS = saved
    # Only the summation order of the matrix products differs: rounding of the 1 m/s scale.
    np.testing.assert_allclose(split.velocity, whole.velocity, rtol=0, atol=1e-15)
    # p_dyn sums 10^4-Pa terms: a different summation order moves it by a few ulp of that
    # scale (1.4e-14 relative seen on one machine), hence 1e-13.
    np.testing.assert_allclose(split.dynamic_pressure, whole.dynamic_pressure, rtol=1e-13)


def test_regular_wave_direction_convention() -> None:
    # β = 90°: the wave travels toward +Y; the crest at (0, 0, t=0) arrives at Y = c t.
    T = 9.0
    sea = Sea.regular(1.0, T, direction=math.pi / 2)
    c = G * T / (2 * math.pi)  # deep-water phase speed
    assert sea.elevation(0.0, c * 2.0, 2.0)[0] == pytest.approx(0.5, rel=1e-12)
    assert sea.elevation(c * 2.0, 0.0, 2.0)[0] == pytest.approx(0.5 * math.cos(2 * math.pi / T * 2),
                                                                rel=1e-12)
    u = sea.kinematics(np.array([[0.0, 0.0, -1.0]]), 0.0).velocity[0]
    assert abs(u[0]) < 1e-15 and u[1] > 0.0


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"depth": -1.0}, "depth"),
        ({"wave_zone": "stretchy"}, "wave_zone"),
        ({"ramp_duration": -2.0}, "ramp_duration"),
        ({"gravity": 0.0}, "gravity"),
        ({"water_density": -5.0}, "water_density"),
    ],
)
def test_bad_sea_arguments_are_rejected(kwargs, name) -> None:
    with pytest.raises(ValueError, match=name):
        Sea(COMPS, **kwargs)


def test_bad_points_and_components_are_rejected() -> None:
    sea = Sea(COMPS)
    with pytest.raises(ValueError, match="points"):
        sea.kinematics(np.zeros((4, 2)), 0.0)
    with pytest.raises(ValueError, match="amplitude"):
        WaveComponents(np.array([]), np.array([]), np.array([]), np.array([]))
    with pytest.raises(ValueError, match="omega"):
        WaveComponents([1.0], [0.0], [0.0], [0.0])
    with pytest.raises(ValueError, match="direction"):
        WaveComponents([1.0], [1.0], [float("nan")], [0.0])
    with pytest.raises(ValueError, match="phase"):
        WaveComponents([1.0, 1.0], [1.0, 2.0], [0.0, 0.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="period"):
        Sea.regular(1.0, 0.0)


# ----------------------------------------------------------------------------- property test


@settings(max_examples=60, deadline=None)
@given(
    height=st.floats(0.01, 5.0),
    period=st.floats(2.0, 20.0),
    direction=st.floats(-math.pi, math.pi),
    phase=st.floats(0.0, 2 * math.pi),
    depth=st.floats(2.0, 400.0),
    frac=st.floats(0.05, 1.0),
    x=st.floats(-500.0, 500.0),
    y=st.floats(-500.0, 500.0),
    t=st.floats(0.0, 1000.0),
    engine=st.sampled_from(ENGINES),
)
def test_property_regular_wave_closed_forms(height, period, direction, phase, depth, frac, x, y,
                                            t, engine) -> None:
    """Closed-form Airy values (numpy cosh/sinh, fine for kh < 300) at a point below the
    trough, for random waves over shallow to deep water."""
    height = min(height, 0.5 * depth)  # a trough above the seabed: a <= h/4
    sea = Sea.regular(height, period, direction, phase, depth=depth, wave_zone="airy",
                      water_density=RHO, engine=engine)
    a, w = height / 2, 2 * math.pi / period
    k = k_of(w, depth)
    z = -a - frac * (depth - a)  # between the lowest trough and the seabed: always wet
    th = w * t - k * (x * math.cos(direction) + y * math.sin(direction)) + phase
    ch = math.cosh(k * (z + depth)) / math.sinh(k * depth)
    sh = math.sinh(k * (z + depth)) / math.sinh(k * depth)
    kin = sea.kinematics(np.array([[x, y, z]]), t)
    uh = a * w * ch * math.cos(th)
    expected_u = [uh * math.cos(direction), uh * math.sin(direction), -a * w * sh * math.sin(th)]
    ah = -a * w * w * ch * math.sin(th)
    expected_a = [ah * math.cos(direction), ah * math.sin(direction),
                  -a * w * w * sh * math.cos(th)]
    p = RHO * G * a * math.cosh(k * (z + depth)) / math.cosh(k * depth) * math.cos(th)
    # Phases up to ~1e3 rad: the product k·x carries ~1e-13 rad of rounding; scales a ω <= 8 m/s.
    np.testing.assert_allclose(kin.velocity[0], expected_u, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(kin.acceleration[0], expected_a, rtol=1e-10, atol=1e-12)
    assert kin.dynamic_pressure[0] == pytest.approx(p, rel=1e-10, abs=1e-8)
    assert kin.elevation[0] == pytest.approx(a * math.cos(th), rel=1e-10, abs=1e-12)
