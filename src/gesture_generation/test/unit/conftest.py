"""Shared fixture: the workspace's robot description (ROS-free)."""

from __future__ import annotations

from pathlib import Path

import pytest
from spring_common.robot_model import RobotModel

WORKSPACE = Path(__file__).resolve().parents[4]


@pytest.fixture(scope="session")
def model() -> RobotModel:
    urdf = WORKSPACE / "src" / "spring_bringup" / "urdf" / "ari.urdf"
    return RobotModel.from_urdf(urdf.read_text())
