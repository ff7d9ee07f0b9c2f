"""Bad input raises a ValueError naming the parameter, the value and what was expected."""

from __future__ import annotations

import numpy as np
import pytest

from floatline.hydro2d import ImmersionTable, frank_coefficients
from floatline.hydro2d.contour import half_outline_from_closed

BOX = np.array([[0.0, -0.5], [1.0, -0.5], [1.0, 0.5], [0.0, 0.5]])


def test_outline_on_the_port_side_is_not_symmetric() -> None:
    bad = BOX.copy()
    bad[1, 0] = -0.2
    with pytest.raises(ValueError, match=r"y = -0.2 < 0.*symmetric"):
        frank_coefficients(bad, 0.0, 1.0)


def test_outline_that_does_not_close_on_the_centre_line() -> None:
    with pytest.raises(ValueError, match=r"last \(top\) point has y = 0.5.*closed"):
        frank_coefficients(BOX[:-1].tolist() + [[0.5, 0.5]], 0.0, 1.0)
    with pytest.raises(ValueError, match=r"first \(keel\) point"):
        frank_coefficients(BOX[1:], 0.0, 1.0)


def test_closed_outline_must_be_symmetric() -> None:
    full = np.array([[0.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5], [-1.2, -0.5]])
    with pytest.raises(ValueError, match="no mirror image"):
        half_outline_from_closed(full)
    good = np.array([[0.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5], [-1.0, -0.5]])
    np.testing.assert_allclose(half_outline_from_closed(good),
                               [[0, -0.5], [1, -0.5], [1, 0.5], [0, 0.5]])


@pytest.mark.parametrize("omega", [0.0, -1.0, np.nan, [1.0, 0.0]])
def test_frequency_must_be_positive(omega) -> None:
    with pytest.raises(ValueError, match=r"omega = .* rad/s: expected wave frequencies > 0"):
        frank_coefficients(BOX, 0.0, omega)
    with pytest.raises(ValueError, match=r"omega"):
        ImmersionTable.build(BOX, omega)


@pytest.mark.parametrize("n", [0, 3, 2.5])
def test_too_few_segments(n) -> None:
    with pytest.raises(ValueError, match=r"n_segments = .*: expected an integer >= 4"):
        frank_coefficients(BOX, 0.0, 1.0, n_segments=n)
    with pytest.raises(ValueError, match=r"n_segments"):
        ImmersionTable.build(BOX, 1.0, n_segments=n)


def test_fewer_segments_than_straight_pieces() -> None:
    # four sides immersed when submerged: four segments are the least possible... five
    # corners need at least five segments
    pent = np.array([[0, -1.0], [0.6, -0.8], [1.0, 0.0], [0.6, 0.8], [0.3, 1.0], [0, 1.0]])
    with pytest.raises(ValueError, match=r"n_segments = 4 is fewer than the 5"):
        frank_coefficients(pent, -3.0, 1.0, n_segments=4)


def test_other_parameters() -> None:
    with pytest.raises(ValueError, match=r"rho = -1.0 kg/m\^3"):
        frank_coefficients(BOX, 0.0, 1.0, rho=-1.0)
    with pytest.raises(ValueError, match=r"z_rel = nan"):
        frank_coefficients(BOX, float("nan"), 1.0)
    with pytest.raises(ValueError, match=r"n_immersions = 3"):
        ImmersionTable.build(BOX, 1.0, n_immersions=3)
    with pytest.raises(ValueError, match=r"shape \(3,\)"):
        frank_coefficients(np.array([0.0, 1.0, 2.0]), 0.0, 1.0)


def test_re_entrant_outline_is_refused_where_it_re_enters() -> None:
    # a half outline that dips back below a water line (two wetted pieces)
    hook = np.array([[0, -1.0], [1.0, -1.0], [1.0, 0.5], [0.6, 0.5], [0.6, -0.2],
                     [0.3, -0.2], [0.3, 1.0], [0, 1.0]])
    with pytest.raises(ValueError, match="re-enters"):
        frank_coefficients(hook, -0.2 + 0.1, 1.0)
