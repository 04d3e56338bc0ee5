"""Fixtures of the fake ARI's unit tests: the robot description and base limits, as shipped."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from spring_common.robot_model import BaseLimits, RobotModel

BRINGUP = Path(__file__).resolve().parents[3] / "spring_bringup"


@pytest.fixture(scope="module")
def model() -> RobotModel:
    return RobotModel.from_urdf((BRINGUP / "urdf" / "ari.urdf").read_text())


@pytest.fixture(scope="module")
def limits() -> BaseLimits:
    return BaseLimits.from_params(yaml.safe_load((BRINGUP / "config/robot/base.yaml").read_text()))
