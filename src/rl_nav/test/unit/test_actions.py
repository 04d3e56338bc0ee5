"""The action tables: the seed's 28 (v, w) pairs and the continuous scaling within given limits."""

from __future__ import annotations

import numpy as np
import pytest
from rl_nav.actions import (
    N_DISCRETE_ACTIONS,
    continuous_to_velocity,
    discrete_actions,
    discrete_to_velocity,
)

V = [0.0, 0.1, 0.2, 0.4]
W = [-0.4, -0.2, -0.1, 0.0, 0.1, 0.2, 0.4]


def test_discrete_table_is_the_seeds_28_pairs_in_order() -> None:
    table = discrete_actions()
    assert N_DISCRETE_ACTIONS == 28
    assert table.shape == (28, 2)
    expected = np.array([(v, w) for v in V for w in W])
    np.testing.assert_array_equal(table, expected)
    assert len({tuple(row) for row in table}) == 28
    assert table[0].tolist() == [0.0, -0.4]
    assert table[3].tolist() == [0.0, 0.0]  # standing still
    assert table[27].tolist() == [0.4, 0.4]


def test_index_maps_to_the_tables_row() -> None:
    table = discrete_actions()
    for i in range(28):
        assert discrete_to_velocity(i) == tuple(table[i])
    assert discrete_to_velocity(np.int64(10)) == (0.1, 0.0)
    for bad in (-1, 28):
        with pytest.raises(ValueError):
            discrete_to_velocity(bad)


def test_continuous_corners_and_centre() -> None:
    limits = dict(v_min=-0.1, v_max=0.5, w_max=0.8)
    assert continuous_to_velocity((-1.0, -1.0), **limits) == pytest.approx((-0.1, -0.8))
    assert continuous_to_velocity((1.0, 1.0), **limits) == pytest.approx((0.5, 0.8))
    assert continuous_to_velocity((0.0, 0.0), **limits) == pytest.approx((0.2, 0.0))
    assert continuous_to_velocity(np.array([0.5, -0.25]), **limits) == pytest.approx((0.35, -0.2))


def test_continuous_stays_within_the_given_limits() -> None:
    rng = np.random.default_rng(0)
    for v_min, v_max, w_max in [(0.0, 0.4, 0.4), (-0.2, 1.0, 0.55), (0.0, 0.0, 0.0)]:
        for action in rng.normal(scale=3.0, size=(500, 2)):  # often outside [-1, 1]
            v, w = continuous_to_velocity(action, v_min, v_max, w_max)
            assert v_min <= v <= v_max
            assert -w_max <= w <= w_max


def test_continuous_rejects_bad_input() -> None:
    with pytest.raises(ValueError):
        continuous_to_velocity((np.nan, 0.0), 0.0, 0.5, 0.5)
    with pytest.raises(ValueError):
        continuous_to_velocity((0.0, 0.0, 0.0), 0.0, 0.5, 0.5)
    with pytest.raises(ValueError):
        continuous_to_velocity((0.0, 0.0), 0.5, 0.0, 0.5)
    with pytest.raises(ValueError):
        continuous_to_velocity((0.0, 0.0), 0.0, 0.5, -0.1)
