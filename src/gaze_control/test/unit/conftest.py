"""Shared fixtures: ARI's head from the shipped robot description."""

from pathlib import Path

import pytest
from gaze_control.control import ControllerConfig, HeadController
from gaze_control.geometry import HeadKinematics
from spring_common.robot_model import RobotModel

URDF = Path(__file__).resolve().parents[3] / "spring_bringup" / "urdf" / "ari.urdf"
CONFIG = Path(__file__).resolve().parents[2] / "config"


@pytest.fixture(scope="session")
def model() -> RobotModel:
    return RobotModel.from_urdf(URDF.read_text())


@pytest.fixture(scope="session")
def kin(model) -> HeadKinematics:
    return HeadKinematics(model)


@pytest.fixture
def controller(kin) -> HeadController:
    return HeadController(kin, ControllerConfig())
