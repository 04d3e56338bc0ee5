"""Personal spaces, group spaces, F_soc and the motion prediction."""

from __future__ import annotations

import math

import numpy as np
import pytest
from social_mpc_nav.social import (
    GroupState,
    PersonState,
    SocialParams,
    group_space,
    in_field_of_view,
    pack_groups,
    pack_people,
    personal_space,
    predict_people,
    social_cost,
    social_grid,
)

P = SocialParams()


def extent(person: PersonState, direction: float, level: float = 0.2) -> float:
    """Distance from the person along ``direction`` (map angle) where the cost falls to
    ``level``."""
    r = np.linspace(0.0, 5.0, 5001)
    x, y = person.x + r * math.cos(direction), person.y + r * math.sin(direction)
    f = personal_space(np, x, y, pack_people([person], 1), P)[:, 0]
    return float(r[np.argmax(f < level)])


def test_personal_space_larger_in_front_than_behind_and_sides():
    p = PersonState(1.0, 2.0, 0.5)
    front, back = extent(p, 0.5), extent(p, 0.5 + math.pi)
    side = extent(p, 0.5 + math.pi / 2)
    assert front > side > back, (front, side, back)


def test_personal_space_stretches_forward_with_speed():
    still = PersonState(0.0, 0.0, 0.0)
    walking = PersonState(0.0, 0.0, 0.0, vx=1.2)
    assert extent(walking, 0.0) > 1.5 * extent(still, 0.0)
    assert extent(walking, math.pi) == pytest.approx(extent(still, math.pi), abs=1e-3)


def test_seated_person_has_a_smaller_space():
    standing, sitting = PersonState(0, 0, 0), PersonState(0, 0, 0, sitting=True)
    for direction in (0.0, math.pi / 2, math.pi):
        assert extent(sitting, direction) < extent(standing, direction)


def test_group_space_is_the_exponential_of_the_distance_to_the_centre():
    members = [PersonState(math.cos(a), math.sin(a), a + math.pi, id=f"m{i}")
               for i, a in enumerate((0.0, 2 * math.pi / 3, 4 * math.pi / 3))]
    g = GroupState.from_members("g", members)
    assert (g.cx, g.cy) == pytest.approx((0.0, 0.0), abs=1e-9)
    assert g.radius_m == pytest.approx(1.0)
    sigma = P.group_sigma_scale * g.radius_m
    d = np.array([0.0, 0.5, 2.0])
    f = group_space(np, d, np.zeros(3), pack_groups([g], 2), P)[:, 0]
    np.testing.assert_allclose(f, P.group_weight * np.exp(-d / (math.sqrt(2) * sigma)), atol=1e-5)


def test_social_cost_is_the_max_of_every_space():
    people = [PersonState(0, 0, 0, id="a"), PersonState(0.8, 0.3, 2.0, id="b")]
    g = GroupState("g", ("x", "y"), 0.4, -0.6, 0.5)
    xs, ys = np.linspace(-1, 2, 50), np.linspace(-1, 1, 50)
    packed_p, packed_g = pack_people(people, 5), pack_groups([g], 3)
    f = social_cost(np, xs, ys, packed_p, packed_g, P)
    each = np.concatenate([personal_space(np, xs, ys, packed_p, P),
                           group_space(np, xs, ys, packed_g, P)], axis=1)
    np.testing.assert_allclose(f, each.max(axis=1))


def test_padding_rows_cost_nothing_and_too_many_people_is_an_error():
    f = social_cost(np, np.zeros(1), np.zeros(1), pack_people([], 4), pack_groups([], 2), P)
    assert f[0] == 0.0
    with pytest.raises(ValueError, match="3 people exceed max_people=2"):
        pack_people([PersonState(0, 0, 0)] * 3, 2)


def test_prediction_constant_velocity_lines_and_arcs():
    line = pack_people([PersonState(1.0, 0.0, 0.0, vx=0.5, vy=-0.2)], 1)
    out = predict_people(np, line, 2.0)[0]
    assert out[:2] == pytest.approx([2.0, -0.4])
    # turning at omega: a circle of radius v / omega, heading turned by omega t
    arc = pack_people([PersonState(0.0, 0.0, 0.0, vx=1.0, omega=math.pi / 2)], 1)
    out = predict_people(np, arc, 1.0)[0]  # a quarter turn of radius 2/pi
    r = 2 / math.pi
    assert out[:3] == pytest.approx([r, r, math.pi / 2], abs=1e-9)
    assert out[3:5] == pytest.approx([0.0, 1.0], abs=1e-9)


def test_social_grid_matches_pointwise_cost():
    people = pack_people([PersonState(0.3, 0.2, 1.0, vx=0.3)], 4)
    groups = pack_groups([GroupState("g", ("a", "b"), -1.0, 0.5, 0.6)], 2)
    grid = social_grid(people, groups, P, -2.0, -2.0, 0.05, (80, 80), cutoff=1e-6)
    xs = -2.0 + (np.arange(80) + 0.5) * 0.05
    gx, gy = np.meshgrid(xs, xs)
    exact = social_cost(np, gx.ravel(), gy.ravel(), people, groups, P).reshape(80, 80)
    np.testing.assert_allclose(grid, exact, atol=1e-5)


def test_field_of_view():
    p = PersonState(0, 0, 0)
    assert in_field_of_view(p, 1.0, 0.9, math.pi)
    assert not in_field_of_view(p, -1.0, 0.1, math.pi)


@pytest.mark.parametrize("name,value", [("sigma_front_m", 0.0), ("sitting_scale", 1.5),
                                        ("group_weight", float("nan"))])
def test_bad_social_params_are_rejected(name, value):
    with pytest.raises(ValueError, match=f"social.{name}"):
        SocialParams(**{name: value})
