"""The twist between sub-element and element frames, applied without forming Q."""

from __future__ import annotations

import numpy as np

from floatline.coupling.hydro import _rotate_about_i1, _turn_vw_matrix, _turn_vw_vector


def test_turning_v_w_equals_the_frame_product() -> None:
    """Q = T_el T_sub^T for a sub-element frame turned about i1: Q f and Q M Q^T written out
    on (v, w) equal the products with Q formed from the two frames."""
    rng = np.random.default_rng(0)
    n = 9
    frame = np.linalg.qr(rng.standard_normal((n, 3, 3)))[0]
    angle = rng.uniform(-1.0, 1.0, n)
    sub = _rotate_about_i1(frame, angle)
    # the turned frame itself, by Rodrigues' formula about i1 (i2 toward i3)
    for f, s, ang in zip(frame, sub, angle, strict=True):
        axis = f[0]
        k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
        rot = np.eye(3) + np.sin(ang) * k + (1 - np.cos(ang)) * k @ k
        np.testing.assert_allclose(s, (rot @ f.T).T, atol=1e-14)
    q = np.zeros((n, 4, 4))
    q[:, :3, :3] = np.einsum("sij,skj->sik", frame, sub)
    q[:, 3, 3] = 1.0
    m = rng.standard_normal((3, n, 4, 4))
    f = rng.standard_normal((n, 4))
    np.testing.assert_allclose(_turn_vw_matrix(m, angle), q @ m @ q.transpose(0, 2, 1),
                               rtol=0, atol=1e-14)
    np.testing.assert_allclose(_turn_vw_vector(f, angle), (q @ f[:, :, None])[:, :, 0],
                               rtol=0, atol=1e-14)
