"""Shared fixtures: the robot's limits from the robot description, the waiting-room world."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml
from social_mpc_nav.grid import Grid, obstacle_cost
from spring_common.robot_model import BaseLimits, RobotModel
from spring_common.world import load_world

from social_mpc_nav.config import NavConfig, RobotBounds

BRINGUP = Path(__file__).resolve().parents[3] / "spring_bringup"


@pytest.fixture(scope="session")
def bounds() -> RobotBounds:
    model = RobotModel.from_urdf((BRINGUP / "urdf" / "ari.urdf").read_text())
    base_yaml = (BRINGUP / "config/robot/base.yaml").read_text()
    limits = BaseLimits.from_params(yaml.safe_load(base_yaml))
    return RobotBounds.from_robot(limits, model.base_radius_m)


@pytest.fixture(scope="session")
def config() -> NavConfig:
    return NavConfig()


@pytest.fixture(scope="session")
def waiting_room():
    return load_world(BRINGUP / "worlds" / "waiting_room.yaml")


@pytest.fixture(scope="session")
def room_maps(waiting_room, bounds, config):
    """(obstacle mask, F_obs) of the waiting room."""
    occ = waiting_room.occupancy()
    mask = Grid(occ.data >= 50, occ.origin_x, occ.origin_y, occ.resolution_m)
    cost = obstacle_cost(mask.data, occ.resolution_m, bounds.radius_m + config.mpc.inflation_m)
    return mask, Grid(cost, occ.origin_x, occ.origin_y, occ.resolution_m)


@pytest.fixture(scope="session")
def hall(bounds, config):
    """(mask, F_obs) of an empty 10 m x 8 m hall."""
    mask = _box_world(10.0, 8.0)
    cost = obstacle_cost(mask.data, mask.resolution_m, bounds.radius_m + config.mpc.inflation_m)
    return mask, Grid(cost, mask.origin_x, mask.origin_y, mask.resolution_m)


@pytest.fixture(scope="session")
def box_world():
    """A factory of small test maps (see `_box_world`)."""
    return _box_world


def _box_world(width_m: float = 8.0, height_m: float = 6.0, res: float = 0.05,
              blocks: tuple[tuple[float, float, float, float], ...] = ()) -> Grid:
    """A walled rectangle centred on the origin with filled boxes (x0, y0, x1, y1) inside."""
    h, w = int(round(height_m / res)), int(round(width_m / res))
    mask = np.zeros((h, w), bool)
    mask[:2, :] = mask[-2:, :] = mask[:, :2] = mask[:, -2:] = True
    ox, oy = -width_m / 2, -height_m / 2
    for x0, y0, x1, y1 in blocks:
        rows = slice(int((y0 - oy) / res), int((y1 - oy) / res))
        mask[rows, int((x0 - ox) / res):int((x1 - ox) / res)] = True
    return Grid(mask, ox, oy, res)
