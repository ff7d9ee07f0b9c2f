"""The compiled arithmetic of a Newton iteration against its numpy reference."""

from __future__ import annotations

import numpy as np
import pytest

from floatline.analysis import step_arithmetic as sa
from floatline.fem.engine import NUMBA_AVAILABLE

pytestmark = pytest.mark.skipif(not NUMBA_AVAILABLE, reason="numba not installed")


def _vectors(n: int = 60, seed: int = 3) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    free = rng.random(n) > 0.3
    return (free, free.astype(float), *(rng.normal(size=n) * 10.0 ** rng.integers(-3, 6)
                                          for _ in range(6)))


def test_the_compiled_iteration_arithmetic_is_the_numpy_one() -> None:
    """Motion, residual (with its force scale) and masked correction with norms, at 1e-14
    relative (the loops sum in another order than numpy's pairwise sums)."""
    free, freef, a, b, c, d, e, f = _vectors()
    for compiled in (False, True):
        acc, vel = f.copy(), e.copy()
        sa.iterate_motion(a, b, c, 37.5, 0.05, free, acc, vel, compiled=compiled)
        if not compiled:
            ref_motion = acc, vel
        else:
            np.testing.assert_allclose(acc, ref_motion[0], rtol=1e-14, atol=0.0)
            np.testing.assert_allclose(vel, ref_motion[1], rtol=1e-14, atol=0.0)
    # held DOF keep what they had; free ones follow the Newmark relations
    np.testing.assert_array_equal(acc[~free], f[~free])
    np.testing.assert_allclose(acc[free], (a + 37.5 * c)[free], rtol=1e-15)
    np.testing.assert_allclose(vel[free], (b + 0.05 * (a + 37.5 * c))[free], rtol=1e-15)
    ref = sa.step_residual(a, b, c, d, e, -0.1, freef, compiled=False)
    out = sa.step_residual(a, b, c, d, e, -0.1, freef, compiled=True)
    for x, y in zip(ref[:2], out[:2], strict=True):
        np.testing.assert_allclose(y, x, rtol=1e-14, atol=1e-14 * np.abs(x).max())
    assert out[2] == pytest.approx(ref[2], rel=1e-14)
    assert out[3] == pytest.approx(ref[3], rel=1e-14)
    assert not np.any(out[1][~free])
    ref = sa.masked_correction(f, freef, compiled=False)
    out = sa.masked_correction(f, freef, compiled=True)
    np.testing.assert_array_equal(out[0], ref[0])
    assert out[1] == pytest.approx(ref[1], rel=1e-14)
    assert out[2] == pytest.approx(ref[2], rel=1e-14)
