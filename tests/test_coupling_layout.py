"""Consistent integration over sub-elements (seed §6.1, §6.2) against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

from floatline.coupling import SubElementLayout


@pytest.mark.parametrize("n_sub", [1, 3, 4, 7])
def test_uniform_transverse_load_gives_the_consistent_nodal_loads(n_sub: int) -> None:
    """q over a beam: q L/2 at each node and ±q L²/12 end moments (textbook result)."""
    length, q = 7.5, 120.0
    lay = SubElementLayout.build([length], n_sub, "beam")
    f = np.zeros((n_sub, 4))
    f[:, 1] = q  # v-direction (local y)
    f[:, 2] = 2 * q  # w-direction (local z)
    s = lay.integrate_vector(f)[0]
    # Local DOF order u1 v1 w1 thx1 thy1 thz1 u2 v2 w2 thx2 thy2 thz2; v' = thz, w' = -thy.
    expected = np.zeros(12)
    expected[[1, 7]] = q * length / 2
    expected[5], expected[11] = q * length**2 / 12, -q * length**2 / 12
    expected[[2, 8]] = 2 * q * length / 2
    expected[4], expected[10] = -2 * q * length**2 / 12, 2 * q * length**2 / 12
    # Gauss rule exact for cubics: round-off only.
    np.testing.assert_allclose(s, expected, rtol=1e-12, atol=1e-9)


def test_midpoint_rule_is_the_seeds_sum_and_converges_at_second_order() -> None:
    length, q = 10.0, 1.0
    errors = []
    for n_sub in (4, 8, 16):
        lay = SubElementLayout.build([length], n_sub, "beam", rule="midpoint")
        f = np.zeros((n_sub, 4))
        f[:, 1] = q
        s = lay.integrate_vector(f)[0]
        # Seed §6.2 literally: sum of N_v(x_i) f Δx0 at the mid-points.
        assert s[1] == pytest.approx(q * length / 2, rel=1e-12)  # forces are exact
        errors.append(abs(s[5] - q * length**2 / 12))
    slopes = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # Midpoint rule on a cubic: error ~ h², so halving h quarters it (slope 2).
    np.testing.assert_allclose(slopes, 2.0, atol=0.05)


def test_uniform_added_mass_gives_the_consistent_mass_matrix() -> None:
    """m ∫ N_v^T N_v dx equals the textbook consistent beam mass (m L/420)[156 22L ...]."""
    length, m = 4.0, 30.0
    lay = SubElementLayout.build([length], 5, "beam")
    coeff = np.zeros((5, 4, 4))
    coeff[:, 1, 1] = m
    mat = lay.integrate_matrix(coeff)[0]
    v = [1, 5, 7, 11]
    ln = length
    textbook = m * ln / 420 * np.array([
        [156, 22 * ln, 54, -13 * ln],
        [22 * ln, 4 * ln**2, 13 * ln, -3 * ln**2],
        [54, 13 * ln, 156, -22 * ln],
        [-13 * ln, -3 * ln**2, -22 * ln, 4 * ln**2],
    ])
    # Four Gauss points per sub-element are exact for the sextic N^T N: round-off only.
    np.testing.assert_allclose(mat[np.ix_(v, v)], textbook, rtol=1e-12, atol=1e-9)
    # Nothing leaks into other DOF.
    rest = np.ones((12, 12), dtype=bool)
    rest[np.ix_(v, v)] = False
    assert np.all(mat[rest] == 0.0)


def test_elements_may_have_different_numbers_of_sub_elements() -> None:
    lay = SubElementLayout.build([2.0, 3.0, 5.0], [1, 2, 4], "bar")
    assert lay.n_sub == 7
    np.testing.assert_allclose(lay.dx0, [2.0, 1.5, 1.5, 1.25, 1.25, 1.25, 1.25])
    f = np.zeros((7, 4))
    f[:, 2] = 1.0
    s = lay.integrate_vector(f)
    # Bars: linear functions; a uniform load splits half and half.
    np.testing.assert_allclose(s[:, [2, 5]], np.array([[1.0, 1.0], [1.5, 1.5], [2.5, 2.5]]))


def test_bad_layout_input_is_rejected() -> None:
    with pytest.raises(ValueError, match="n_sub"):
        SubElementLayout.build([1.0], 0)
    with pytest.raises(ValueError, match="length0"):
        SubElementLayout.build([-1.0], 2)
    with pytest.raises(ValueError, match="rule"):
        SubElementLayout.build([1.0], 2, rule="simpson")


@pytest.mark.parametrize("lengths", [[3.0] * 5, [4.0, 4.0, 2.5, 4.0, 2.5],
                                     list(np.linspace(1.0, 3.0, 20))])
def test_mass_integration_against_the_textbook_matrix_per_element(lengths) -> None:
    """Elements of one length (one product), of a few lengths (one per length) and of many
    lengths (one per element): each element's block is its own textbook consistent mass,
    with m varying from element to element."""
    n_sub = 3
    lay = SubElementLayout.build(lengths, n_sub, "beam")
    m = 10.0 + np.arange(len(lengths), dtype=float)
    coeff = np.zeros((lay.n_sub, 4, 4))
    coeff[:, 1, 1] = m[lay.element]
    coeff[:, 2, 2] = 2.0 * m[lay.element]
    mats = lay.integrate_matrix(np.stack([coeff, 3.0 * coeff]))
    assert mats.shape == (2, len(lengths), 12, 12)
    v, w = [1, 5, 7, 11], [2, 4, 8, 10]
    for e, ln in enumerate(lengths):
        base = np.array([[156, 22 * ln, 54, -13 * ln], [22 * ln, 4 * ln**2, 13 * ln, -3 * ln**2],
                         [54, 13 * ln, 156, -22 * ln], [-13 * ln, -3 * ln**2, -22 * ln, 4 * ln**2]])
        textbook = m[e] * ln / 420 * base
        np.testing.assert_allclose(mats[0, e][np.ix_(v, v)], textbook, rtol=1e-12, atol=1e-9)
        # w = −θy-signed Hermitian: the same matrix with the slope terms' signs flipped
        flip = np.diag([1.0, -1.0, 1.0, -1.0])
        np.testing.assert_allclose(mats[0, e][np.ix_(w, w)], 2.0 * flip @ textbook @ flip,
                                   rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(mats[1, e], 3.0 * mats[0, e], rtol=1e-13, atol=1e-10)
