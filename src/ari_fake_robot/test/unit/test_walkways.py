"""Walkways: a walker's way round walls, through a doorway, straight when nothing is in the way."""

import math

import numpy as np
import pytest
from ari_fake_robot.people_sim import ObstacleField
from ari_fake_robot.walkways import Walkways
from spring_common.world import World

DOOR_Y = (1.0, 2.0)  # the doorway of the dividing wall at x = 0


def two_rooms(door: bool = True) -> World:
    divider = ([{"points": [[0, -5], [0, DOOR_Y[0]]]}, {"points": [[0, DOOR_Y[1]], [0, 5]]}]
               if door else [{"points": [[0, -5], [0, 5]]}])
    return World.from_dict({
        "name": "two rooms", "bounds": [-5, -5, 5, 5],
        "walls": [{"points": [[-5, -5], [5, -5], [5, 5], [-5, 5], [-5, -5]]}, *divider],
        "robot": {"pose": [-4.0, -4.0, 0.0]}, "people": []})


@pytest.fixture(scope="module")
def ways() -> Walkways:
    return Walkways(ObstacleField.from_world(two_rooms(), 0.05), clearance_m=0.25)


def test_the_way_to_the_other_room_goes_through_the_doorway(ways):
    corners = ways.via((-3.0, -3.0), (3.0, -3.0))
    assert corners, "the straight way crosses the wall"
    at_door = [p for p in corners if abs(p[0]) < 0.6]
    assert at_door and all(DOOR_Y[0] + 0.2 < p[1] < DOOR_Y[1] - 0.2 for p in at_door), corners
    legs = [np.array([-3.0, -3.0]), *corners, np.array([3.0, -3.0])]
    assert all(ways.clear(a, b, 0.25) for a, b in zip(legs[:-1], legs[1:], strict=False))


def test_a_clear_way_is_straight(ways):
    assert ways.via((-3.0, -3.0), (-3.0, 3.0)) == []


def test_no_way_or_no_free_end_leaves_the_walk_straight(ways):
    closed = Walkways(ObstacleField.from_world(two_rooms(door=False), 0.05), clearance_m=0.25)
    assert closed.via((-3.0, -3.0), (3.0, -3.0)) == []
    assert ways.via((0.0, -3.0), (3.0, -3.0)) == []  # starts inside the wall
    assert ways.via((-3.0, -3.0), (math.nan, 0.0)) == []


def test_the_arrival_times_to_a_point_are_worked_out_once(ways):
    """A loop's points, a world's resets: the fast marching runs once per goal."""
    first = ways.via((-3.0, -2.0), (3.0, -2.0))
    known = len(ways._times)
    again = ways.via((-3.0, -1.0), (3.0, -2.0))  # from elsewhere, to the same point
    assert len(ways._times) == known and first and again
