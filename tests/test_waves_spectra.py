"""Spectra, discretisation, spreading and seeds, against closed forms and quadrature."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, special
from scipy.optimize import minimize_scalar

from floatline.waves import (
    CosineSpreading,
    Sea,
    TabulatedSpectrum,
    WaveComponents,
    discretise,
    dnv_gamma,
    jonswap,
    pierson_moskowitz,
    tabulated_spectrum,
    torsethaugen,
)


def m0_quad(spec, upper_factor: float = 60.0) -> float:
    """∫_0^∞ S dω by adaptive quadrature, split at the peaks; the tail beyond is added in
    closed form for an ω^-N tail (N from two evaluations)."""
    wp = spec.peak_frequency
    edges = [0.0, 0.5 * wp, 0.9 * wp, wp, 1.1 * wp, 2 * wp, 5 * wp, upper_factor * wp]
    if hasattr(spec, "peaks"):
        edges = sorted(set(edges + [2 * math.pi / p.tp for p in spec.peaks]))
    total = sum(integrate.quad(spec, a, b, limit=400, epsabs=0, epsrel=1e-12)[0]
                for a, b in zip(edges[:-1], edges[1:], strict=True))
    w1, w2 = upper_factor * wp, 2 * upper_factor * wp
    n = math.log(spec(w1) / spec(w2)) / math.log(2.0)
    return total + spec(w1) * w1 / (n - 1.0)


def pm_reference(w, hs, tp):
    """Pierson–Moskowitz, DNV-RP-C205 form, written out here."""
    wp = 2 * math.pi / tp
    return 5.0 / 16.0 * hs**2 * wp**4 * w**-5.0 * np.exp(-1.25 * (w / wp) ** -4.0)


# ----------------------------------------------------------------------------- spectra
def test_pierson_moskowitz_closed_forms() -> None:
    hs, tp = 3.0, 9.0
    spec = pierson_moskowitz(hs, tp)
    w = np.linspace(0.2, 4.0, 300)
    np.testing.assert_allclose(spec(w), pm_reference(w, hs, tp), rtol=1e-13)
    # ∫ S dω = Hs²/16 exactly (substitute u = 1.25 (ωp/ω)^4); quadrature to 1e-10.
    assert m0_quad(spec) == pytest.approx(hs**2 / 16, rel=1e-9)
    # dS/dω = 0 at ω = ωp, where S = (5/16) Hs² ωp^-1 e^-5/4
    wp = 2 * math.pi / tp
    peak = minimize_scalar(lambda x: -spec(x), bounds=(0.5 * wp, 2 * wp), method="bounded",
                           options={"xatol": 1e-10})
    assert peak.x == pytest.approx(wp, rel=1e-6)  # flat maximum: bounded search to ~1e-6
    assert spec(wp) == pytest.approx(5 / 16 * hs**2 / wp * math.exp(-1.25), rel=1e-14)


@pytest.mark.parametrize("normalisation", ["exact", "dnv"])
def test_jonswap_with_gamma_one_is_pierson_moskowitz(normalisation) -> None:
    w = np.linspace(0.1, 5.0, 500)
    j = jonswap(4.0, 10.0, gamma=1.0, normalisation=normalisation)
    # "exact" A_1 comes from quadrature (1 to ~1e-13); "dnv" is 1 - 0.287 ln 1 = 1 exactly.
    np.testing.assert_allclose(j(w), pm_reference(w, 4.0, 10.0), rtol=1e-11)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0, 7.0])
def test_jonswap_exact_normalisation_gives_hs(gamma) -> None:
    spec = jonswap(2.5, 8.0, gamma=gamma)
    assert m0_quad(spec) == pytest.approx(2.5**2 / 16, rel=1e-9)
    wp = 2 * math.pi / 8.0
    # S(ωp) = A γ S_PM(ωp): the peak factor is γ^exp(0) there.
    assert spec(wp) == pytest.approx(spec.normalising_factor * gamma * pm_reference(wp, 2.5, 8.0),
                                     rel=1e-13)


@pytest.mark.parametrize("gamma", [1.5, 3.3, 5.0])
def test_jonswap_dnv_normalisation_is_close(gamma) -> None:
    spec = jonswap(2.5, 8.0, gamma=gamma, normalisation="dnv")
    assert spec.normalising_factor == pytest.approx(1 - 0.287 * math.log(gamma), rel=1e-15)
    # 1 − 0.287 ln γ is an approximation; within 1 % of Hs²/16 for 1 <= γ <= 5.
    assert m0_quad(spec) == pytest.approx(2.5**2 / 16, rel=1e-2)


def test_dnv_default_gamma() -> None:
    hs = 4.0
    assert dnv_gamma(hs, 3.0 * 2.0) == 5.0           # Tp/√Hs = 3 <= 3.6
    assert dnv_gamma(hs, 4.2 * 2.0) == pytest.approx(math.exp(5.75 - 1.15 * 4.2), rel=1e-15)
    assert dnv_gamma(hs, 5.5 * 2.0) == 1.0           # >= 5
    # The formula meets the plateaus (nearly) continuously: exp(5.75 − 1.15·3.6) = 5.003,
    # exp(5.75 − 1.15·5) = 1.
    assert dnv_gamma(hs, 3.6001 * 2.0) == pytest.approx(5.0, abs=3e-3)
    assert dnv_gamma(hs, 4.9999 * 2.0) == pytest.approx(1.0, abs=1e-3)
    assert jonswap(hs, 8.4).gamma == pytest.approx(math.exp(5.75 - 1.15 * 4.2))


@pytest.mark.parametrize("hs, tp", [(4.0, 7.0), (4.0, 10.0), (4.0, 16.0), (1.0, 4.0), (9.0, 20.0)])
def test_torsethaugen_energy_and_peaks(hs, tp) -> None:
    spec = torsethaugen(hs, tp)
    assert m0_quad(spec) == pytest.approx(hs**2 / 16, rel=1e-6)  # tail closed form ~1e-7
    primary, secondary = spec.peaks
    # the two parts share the energy: H1² + H2² = Hs²
    assert primary.height**2 + secondary.height**2 == pytest.approx(hs**2, rel=1e-14)
    assert primary.tp == tp
    # the primary peak of S is at (or within the peak-factor shift of) 2π/Tp
    wp = 2 * math.pi / tp
    peak = minimize_scalar(lambda x: -spec(x), bounds=(0.85 * wp, 1.15 * wp), method="bounded")
    # the generalised PM shape x^-N e^{-(N/M) x^-M} peaks at x = 1 exactly; the other
    # peak's skirt moves it by less than 3 %
    assert peak.x == pytest.approx(wp, rel=0.03)


def test_torsethaugen_is_continuous_across_the_wind_swell_border() -> None:
    hs = 5.0
    tf = 6.6 * hs ** (1 / 3)
    below, above = torsethaugen(hs, tf * (1 - 1e-9)), torsethaugen(hs, tf * (1 + 1e-9))
    assert below.wind_dominated and not above.wind_dominated
    # at Tp = T_f both branches give a single peak with the same γ; the secondary vanishes.
    assert below.peaks[1].height == pytest.approx(0.0, abs=1e-3)
    assert above.peaks[1].height == pytest.approx(0.0, abs=1e-3)
    assert below.peaks[0].gamma == pytest.approx(above.peaks[0].gamma, rel=1e-6)
    w = np.linspace(0.2, 3.0, 200)
    np.testing.assert_allclose(below(w), above(w), rtol=1e-5, atol=1e-9)


def test_torsethaugen_dnv_normalisation_is_close() -> None:
    spec = torsethaugen(4.0, 14.0, normalisation="dnv")
    # G0 A_γ are fitted approximations: within a few per cent of Hs²/16.
    assert m0_quad(spec) == pytest.approx(1.0, rel=0.04)


def test_tabulated_spectrum_interpolates_and_integrates() -> None:
    w = np.linspace(0.3, 3.0, 400)
    s = pm_reference(w, 2.0, 8.0)
    tab = tabulated_spectrum(w, s)
    mid = 0.5 * (w[10] + w[11])
    assert tab(mid) == pytest.approx(0.5 * (s[10] + s[11]), rel=1e-14)  # linear
    assert tab(0.1) == 0.0 and tab(4.0) == 0.0
    # trapezoid on 400 points and missing tails: Hs within 0.5 %
    assert tab.hs == pytest.approx(2.0, rel=5e-3)
    with pytest.raises(ValueError, match="increasing"):
        TabulatedSpectrum(np.array([1.0, 0.5]), np.array([1.0, 1.0]))


@pytest.mark.parametrize(
    "factory, kwargs, name",
    [
        (jonswap, {"hs": 0.0, "tp": 8.0}, "hs"),
        (jonswap, {"hs": -1.0, "tp": 8.0}, "hs"),
        (pierson_moskowitz, {"hs": 2.0, "tp": 0.0}, "tp"),
        (jonswap, {"hs": 10.0, "tp": 2.0}, "tp"),          # steeper than breaking
        (jonswap, {"hs": 2.0, "tp": 8.0, "gamma": 0.9}, "gamma"),
        (torsethaugen, {"hs": 2.0, "tp": 30.0}, "tp"),     # beyond the model's Tu = 25 s
        (torsethaugen, {"hs": 0.0, "tp": 8.0}, "hs"),
    ],
)
def test_bad_spectrum_parameters_are_rejected(factory, kwargs, name) -> None:
    with pytest.raises(ValueError, match=name):
        factory(**kwargs)


# ----------------------------------------------------------------------------- discretisation
def test_equal_dw_reproduces_m0_and_peak() -> None:
    hs, tp = 3.0, 10.0
    spec = jonswap(hs, tp, gamma=3.3)
    wp = 2 * math.pi / tp
    lo, hi = 0.2 * wp, 15 * wp
    n = 400
    comps = discretise(spec, n, seed=1, omega_range=(lo, hi))
    # The tail above 15 ωp holds (5/4) 15^-4 = 2.5e-5 of m0 (PM tail; γ adds nothing there);
    # below 0.2 ωp nothing (e^-781). Bin integrals are Gauss–Legendre, exact to 1e-12.
    assert comps.m0 == pytest.approx(hs**2 / 16, rel=4e-5)
    assert comps.hs == pytest.approx(hs, rel=2e-5)
    dw = (hi - lo) / n
    s_est = comps.amplitude**2 / (2 * dw)
    j = int(np.argmax(s_est))
    # the largest component sits in the bin that contains ωp
    assert abs(comps.omega[j] - wp) <= dw
    # and its bin-averaged density is the peak value to the bin's curvature error:
    # Δω = 0.023 ωp against the peak width σ ωp = 0.07 ωp gives a few per cent.
    assert s_est[j] == pytest.approx(spec(wp), rel=0.05)
    # frequencies: one per bin, each inside its own bin (random offsets)
    edges = np.linspace(lo, hi, n + 1)
    assert np.all((comps.omega >= edges[:-1]) & (comps.omega <= edges[1:]))
    assert np.std(np.diff(comps.omega)) > 0.1 * dw  # not a regular comb (no early repetition)


def test_equal_energy_components() -> None:
    spec = pierson_moskowitz(2.0, 7.0)
    wp = 2 * math.pi / 7.0
    comps = discretise(spec, 200, seed=3, discretisation="equal_energy",
                       omega_range=(0.3 * wp, 12 * wp))
    assert np.allclose(comps.amplitude, comps.amplitude[0], rtol=1e-15)
    # tail above 12 ωp: (5/4)/12^4 = 6e-5 of m0; cumulative trapezoid error ~1e-7
    assert comps.m0 == pytest.approx(2.0**2 / 16, rel=1e-4)
    # the component at the energy median: F(ω) of PM is exp(−1.25 (ωp/ω)^4) in closed form,
    # so the median is ωp (1.25 / ln 2)^(1/4).
    median = wp * (1.25 / math.log(2.0)) ** 0.25
    assert np.median(comps.omega) == pytest.approx(median, rel=1e-3)


def test_same_seed_same_sea_different_seed_different_sea() -> None:
    spec = jonswap(2.0, 8.0)
    a = discretise(spec, 100, seed=42, spreading=(4.0, 5))
    b = discretise(spec, 100, seed=42, spreading=(4.0, 5))
    c = discretise(spec, 100, seed=43, spreading=(4.0, 5))
    for name in ("amplitude", "omega", "direction", "phase"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    assert not np.allclose(a.phase, c.phase)
    pts = np.array([[0.0, 0.0, -2.0], [30.0, 5.0, -1.0]])
    sa, sb = Sea(a, depth=50.0), Sea(b, depth=50.0)
    sc = Sea(c, depth=50.0)
    np.testing.assert_array_equal(sa.kinematics(pts, 3.0).velocity,
                                  sb.kinematics(pts, 3.0).velocity)
    ts = np.linspace(0, 100, 200)
    ea = np.array([sa.elevation(0.0, 0.0, t)[0] for t in ts])
    ec = np.array([sc.elevation(0.0, 0.0, t)[0] for t in ts])
    assert np.max(np.abs(ea - ec)) > 0.1  # 0.5 m standard deviation: clearly different


def test_phases_are_uniform() -> None:
    comps = discretise(pierson_moskowitz(2.0, 8.0), 4000, seed=0)
    # uniform on [0, 2π): the mean of e^{iφ} of 4000 draws is ~1/√4000 = 0.016
    assert abs(np.mean(np.exp(1j * comps.phase))) < 0.05
    assert comps.phase.min() >= 0.0 and comps.phase.max() < 2 * math.pi


def test_irregular_sea_helper() -> None:
    sea = Sea.irregular(jonswap(3.0, 9.0), 50, seed=7, spreading=(2.0, 3), direction=0.5,
                        depth=80.0)
    assert sea.n_components == 150
    # the spreading is symmetric about the mean direction
    w = sea.components.amplitude**2
    mean_dir = np.sum(w * sea.components.direction) / np.sum(w)
    assert mean_dir == pytest.approx(0.5, abs=1e-12)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        ({"n_components": 0}, "n_components"),
        ({"n_components": 2.5}, "n_components"),
        ({"discretisation": "random"}, "discretisation"),
        ({"omega_range": (2.0, 1.0)}, "omega_range"),
        ({"direction": float("nan")}, "direction"),
        ({"spreading": (0.0, 5)}, "s ="),
        ({"spreading": (2.0, 0)}, "n_directions"),
        ({"spreading": "wide"}, "spreading"),
    ],
)
def test_bad_discretisation_is_rejected(kwargs, name) -> None:
    args = {"n_components": 10, "seed": 1} | kwargs
    with pytest.raises(ValueError, match=name):
        discretise(jonswap(2.0, 8.0), **args)


# ----------------------------------------------------------------------------- spreading
@pytest.mark.parametrize("s", [0.5, 1.0, 2.0, 7.5, 20.0])
def test_spreading_function_and_weights(s) -> None:
    spread = CosineSpreading(s, 9)
    # Normalisation written here: ∫ cos^{2s} over (−π/2, π/2) = √π Γ(s+½)/Γ(s+1).
    c = special.gamma(s + 1) / (math.sqrt(math.pi) * special.gamma(s + 0.5))
    total = integrate.quad(lambda t: c * math.cos(t) ** (2 * s), -math.pi / 2, math.pi / 2,
                           epsabs=0, epsrel=1e-13)[0]
    assert total == pytest.approx(1.0, rel=1e-12)
    dirs, weights = spread.discretise(0.3)
    assert weights.sum() == pytest.approx(1.0, abs=1e-14)
    edges = np.linspace(-math.pi / 2, math.pi / 2, 10)
    ref = [integrate.quad(lambda t: c * math.cos(t) ** (2 * s), a, b, epsabs=0,
                          epsrel=1e-12)[0] for a, b in zip(edges[:-1], edges[1:], strict=True)]
    np.testing.assert_allclose(weights, ref, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(dirs - 0.3, 0.5 * (edges[:-1] + edges[1:]), atol=1e-15)
    np.testing.assert_allclose(spread.density([0.0]), [c], rtol=1e-13)


def test_one_direction_is_long_crested() -> None:
    dirs, weights = CosineSpreading(3.0, 1).discretise(1.0)
    np.testing.assert_array_equal(dirs, [1.0])
    assert weights[0] == pytest.approx(1.0, abs=1e-15)


def test_spreading_keeps_the_energy() -> None:
    spec = jonswap(2.0, 8.0)
    long_crested = discretise(spec, 100, seed=1)
    spread = discretise(spec, 100, seed=1, spreading=(2.0, 7))
    # every direction bin gets the same frequency-bin energies times its weight
    assert spread.m0 == pytest.approx(long_crested.m0, rel=1e-13)


def test_user_components_make_a_sea() -> None:
    comps = WaveComponents([0.5, 0.2], [0.6, 1.3], [0.0, 1.0], [0.0, 0.0])
    sea = Sea(comps, depth=40.0)
    assert sea.elevation(0.0, 0.0, 0.0)[0] == pytest.approx(0.7, rel=1e-15)
