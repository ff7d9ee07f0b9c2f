"""The running extremes of a run's summary: several quantities at once, NaN left out."""

from __future__ import annotations

import numpy as np

from floatline.model.run import Extremes


def test_columns_at_once_are_the_columns_one_by_one() -> None:
    """``update_columns`` folds each column as ``update`` would, NaN entries (and a column
    of NaN only) included; the extremes are the values' own, at their arc lengths."""
    rng = np.random.default_rng(1)
    at_once, one_by_one = Extremes(), Extremes()
    s = np.linspace(0.0, 10.0, 7)
    history = []
    for step in range(20):
        d = rng.normal(size=(7, 3))
        if step % 5 == 0:
            d[2, 1] = np.nan
        if step == 7:
            d[:, 2] = np.nan
        history.append(d)
        at_once.update_columns(("x", "y", "z"), "line", d, float(step), s)
        for k, name in enumerate("xyz"):
            one_by_one.update(name, "line", d[:, k], float(step), s)
    assert at_once.values.keys() == one_by_one.values.keys()
    for key, value in at_once.values.items():
        np.testing.assert_array_equal(value, one_by_one.values[key])
    y = np.array([h[:, 1] for h in history])
    lo, t_lo, hi, t_hi, s_lo, s_hi = at_once.values[("y", "line")]
    assert lo == np.nanmin(y) and hi == np.nanmax(y)
    step, node = np.unravel_index(np.nanargmin(y), y.shape)
    assert (t_lo, s_lo) == (float(step), s[node])


def test_a_tension_that_jumps_or_stays_infinite_is_a_jump() -> None:
    """The jump check between output steps: a change beyond the bound, NaN counted as zero,
    and an element infinite at both steps (inf - inf) a jump, not hidden."""
    from floatline.model.quality import RunQuality

    x = np.zeros((3, 3))
    for before, after, jumps in (([0.0, 0.0, 0.0], [0.0, 0.0, 1e6], 1),
                                 ([np.nan, 0.0, 0.0], [np.nan, 10.0, 0.0], 0),
                                 ([np.inf, 0.0, 0.0], [np.inf, 0.0, 0.0], 1),
                                 ([0.0, 0.0, 0.0], [0.0, np.inf, 0.0], 1)):
        q = RunQuality(dt=0.1, speed_bound=1.0, tension_bound=1e5)
        q.check_output(0.0, x, np.array(before))
        q.check_output(0.1, x, np.array(after))
        assert len(q.jumps) == jumps, (before, after, q.jumps)
