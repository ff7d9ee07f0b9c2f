"""FlatSeabed.clear_of: the skip of the seabed's response is exactly its own contact test."""

from __future__ import annotations

import numpy as np

from floatline.fem.seabed import FlatSeabed


def test_clear_of_is_the_complement_of_touching() -> None:
    # nodes within a few ulp of the bed, with per-node offsets (the rounding of z − offset
    # and of −d + offset − z differ there): the skip never hides a touching node
    cases = [(421.29590369798035, np.array([0.8572756551529039, 0.1]),
              np.array([-420.4386280428274, 0.0]))]  # z − offset and −d + offset − z round apart
    rng = np.random.default_rng(3)
    for _ in range(2000):
        depth = float(rng.uniform(1.0, 500.0))
        offset = rng.uniform(0.0, 1.0, 2)
        cases.append((depth, offset, -depth + offset + rng.normal(0.0, 1e-13 * depth, 2)))
    for depth, offset, z in cases:
        position = np.column_stack([np.zeros(2), np.zeros(2), z])
        bed = FlatSeabed(depth=depth, normal_stiffness=1e5, offset=offset)
        touching = bed.response(position, None, np.ones(2)).touching
        assert bed.clear_of(position) == (not touching)


def test_clear_of_leaves_bad_input_to_the_response() -> None:
    bed = FlatSeabed(depth=10.0, normal_stiffness=1e5, offset=np.array([0.1]))
    floating = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert not bed.clear_of(floating)  # one offset for two nodes: response() says so
    assert not bed.clear_of(np.array([[0.0, 0.0, np.nan]]))
    # an infinite height, above or below: not clear, left to the response as well
    assert not bed.clear_of(np.array([[0.0, 0.0, np.inf], [1.0, 0.0, 0.0]]))
    assert not bed.clear_of(np.array([[0.0, 0.0, -np.inf], [1.0, 0.0, 0.0]]))
    assert FlatSeabed(depth=10.0, normal_stiffness=1e5).clear_of(floating)
