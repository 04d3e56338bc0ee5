"""Target to pan/tilt geometry on ARI's head chain (from the URDF)."""

import math

import numpy as np
import pytest
from gaze_control.geometry import GazeGeometryError, HeadKinematics, direction_angles
from spring_common.robot_model import RobotModelError


def eye_height(kin) -> float:
    return float(kin.gaze_pose(0.0, 0.0)[2, 3])


def gaze_axis_misalignment(kin, point, pan, tilt) -> float:
    """Angle (rad) between the gaze link's x axis and the direction to the point."""
    pose = kin.gaze_pose(pan, tilt)
    d = np.asarray(point, float) - pose[:3, 3]
    return math.acos(np.clip(pose[:3, 0] @ d / np.linalg.norm(d), -1, 1))


def test_eyes_sit_on_the_head_chain_of_the_description(kin, model):
    # eye height = torso + pan + tilt + sellion offsets of the URDF, not a literal here
    z = sum(j.xyz[2] for j in model.chain("base_footprint", "sellion_link"))
    assert eye_height(kin) == pytest.approx(z)
    assert kin.pan.name == "head_1_joint" and kin.tilt.name == "head_2_joint"


def test_straight_ahead_at_eye_height_is_zero(kin):
    a = kin.solve([3.0, 0.0, eye_height(kin)])
    assert (a.pan, a.tilt) == pytest.approx((0.0, 0.0), abs=1e-9)


def test_left_is_positive_pan_and_below_is_positive_tilt(kin):
    a = kin.solve([1.0, 1.0, eye_height(kin)])
    assert math.degrees(a.pan) == pytest.approx(45.0, abs=0.01)
    low = kin.solve([2.0, 0.0, 0.5])
    assert low.tilt > 0.2
    high = kin.solve([2.0, 0.0, 2.5])
    assert high.tilt < -0.2


@pytest.mark.parametrize("point", [
    [2.0, 0.5, 1.0], [1.0, -1.5, 1.8], [0.8, 0.3, 1.2], [4.0, 2.0, 0.2], [-1.0, 2.0, 1.6],
])
def test_solution_points_the_gaze_axis_at_the_target(kin, point):
    a = kin.solve(point)
    assert gaze_axis_misalignment(kin, point, a.pan, a.tilt) < 1e-6
    assert kin.gaze_error(point, a.pan, a.tilt) == pytest.approx((0.0, 0.0), abs=1e-6)


def test_eye_offset_changes_the_angle_for_near_targets(kin):
    # the eyes sit ahead of the tilt axis: a near low target needs more tilt than the naive angle
    origin = kin.model.transform("base_footprint", "head_2_link")[:3, 3]
    point = [0.6, 0.0, 0.9]
    naive = direction_angles(np.asarray(point) - origin)[1]
    assert kin.solve(point).tilt > naive + 0.02


def test_behind_is_beyond_the_pan_limit_and_clamps_to_it(kin):
    a = kin.solve([-2.0, 0.3, 1.5])
    assert abs(a.pan) > kin.pan.upper
    assert not kin.within_limits(a.pan, a.tilt)
    c = kin.clamp(a.pan, a.tilt)
    assert c.pan == pytest.approx(kin.pan.upper)
    assert kin.clamp(*kin.solve([-2.0, -0.3, 1.5]).__dict__.values()).pan == pytest.approx(
        kin.pan.lower)


@pytest.mark.parametrize("point, match", [
    ([math.nan, 0.0, 1.0], "not three finite numbers"),
    ([0.13, 0.0, 1.52], "closer than"),
])
def test_bad_targets_raise(kin, point, match):
    with pytest.raises(GazeGeometryError, match=match):
        kin.solve(point)


def test_joint_off_the_chain_is_refused(model):
    with pytest.raises(RobotModelError, match="not on the chain"):
        HeadKinematics(model, pan_joint="arm_left_1_joint")


def test_head_joints_are_found_from_the_frame_names(model):
    kin = HeadKinematics.from_links(model, "base_footprint", "head_1_link", "head_2_link",
                                    "sellion_link")
    assert (kin.pan.name, kin.tilt.name) == ("head_1_joint", "head_2_joint")
    with pytest.raises(RobotModelError, match="no joint of the description moves link 'neck'"):
        HeadKinematics.from_links(model, "base_footprint", "neck", "head_2_link", "sellion_link")
