"""The gesture server's goal lifecycle without ROS: requests, claims, scheduling, targets."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest
from gesture_generation.joints import JointPositions
from gesture_generation.library import LIBRARY_PATH
from gesture_generation.lifecycle import (
    TARGET_PERSON,
    TARGET_POINT,
    Code,
    End,
    GestureTask,
    Goal,
    GoalFailure,
    Request,
    Scheduler,
    Stop,
    Tick,
    activity,
    check_controllers,
    check_request,
    claimed_parts,
)
from gesture_generation.motions import load_motions_file
from gesture_generation.planning import TrackingTolerances, plan_motion, pose_motion
from gesture_generation.targets import FaceHeights, person_face
from spring_common.people import Posture, TrackedPerson
from spring_common.robot_model import DEFAULT_CONTROLLERS

from gesture_generation.config import GestureConfig

MOTIONS = load_motions_file(LIBRARY_PATH)
INTERRUPTED = (
    "interrupted: 'wave' was requested; idle motions (alive_*) give way to requested gestures"
)


PARTS_OF = {c: t.part for c, t in DEFAULT_CONTROLLERS.items()}  # controller -> part


@pytest.fixture(scope="module")
def groups(model) -> dict[str, list[str]]:
    return {c: model.joints_of_group(t.joints) for c, t in DEFAULT_CONTROLLERS.items()}


def goal(goal_id: str, name: str, **fields) -> Goal:
    return Goal(goal_id, Request(name, **fields))


# --- requests ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("request_", "code", "message"),
    [
        (Request("nod", timeout_s=math.nan), Code.INVALID_GOAL, "timeout nan s: must be a finite"),
        (Request("nod", timeout_s=-1.0), Code.INVALID_GOAL, "timeout -1.0 s: must be a finite"),
        (Request("nod", timeout_s=math.inf), Code.INVALID_GOAL, "timeout inf s"),
        (Request("nod", target_type=7), Code.INVALID_GOAL, "target_type 7 is not one of"),
        (
            Request("point_left", target_type=TARGET_PERSON, target_id="../p1"),
            Code.INVALID_GOAL,
            "invalid person id '../p1'",
        ),
        (
            Request("point_left", target_type=TARGET_PERSON),
            Code.INVALID_GOAL,
            "invalid person id ''",
        ),
        (
            Request("point_right", target_type=TARGET_POINT, point=(math.nan, 0.0, 1.0)),
            Code.INVALID_GOAL,
            "target point [nan, 0.0, 1.0] is not finite",
        ),
        (
            Request("point_right", target_type=TARGET_POINT, point=(1.0, 0.0, 1.0)),
            Code.INVALID_GOAL,
            "target point has no header.frame_id",
        ),
        (Request("../wave"), Code.MOTION_NOT_FOUND, "'../wave' is not a motion name"),
        (Request(""), Code.MOTION_NOT_FOUND, "'' is not a motion name"),
    ],
)
def test_malformed_requests_are_refused_with_a_readable_reason(request_, code, message) -> None:
    with pytest.raises(GoalFailure, match=None) as caught:
        check_request(request_)
    assert caught.value.code == code
    assert message in caught.value.message


@pytest.mark.parametrize(
    "request_",
    [
        Request("nod"),
        Request("nod", timeout_s=0.0),
        Request("wave", timeout_s=2.5),
        Request("point_left", target_type=TARGET_PERSON, target_id="p1"),
        Request("point_right", target_type=TARGET_POINT, point=(2, -1, 1.2), frame_id="map"),
    ],
)
def test_well_formed_requests_pass(request_) -> None:
    check_request(request_)


def test_joints_of_no_controller_are_a_trajectory_error(groups) -> None:
    check_controllers(MOTIONS["bow"].joints, groups, "bow")
    with pytest.raises(GoalFailure, match="joint 'wheel_left_joint' is driven by none") as caught:
        check_controllers(["head_1_joint", "wheel_left_joint"], groups, "odd")
    assert caught.value.code == Code.TRAJECTORY_ERROR


# --- claims -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "has_target", "parts"),
    [
        ("nod", False, ("head",)),
        ("look_around", False, ("head",)),
        ("bow", False, ("head", "arm_left", "arm_right")),
        ("point_left", True, ("head", "eyes", "arm_left")),
        ("point_right", False, ("head", "arm_right")),
        ("wave", False, ("arm_right",)),
        ("alive_1", False, ("arm_left", "arm_right")),
        ("wave", True, ("eyes", "arm_right")),  # the target goes to the eyes
    ],
)
def test_a_motion_claims_the_parts_it_moves(groups, name, has_target, parts) -> None:
    assert claimed_parts(MOTIONS[name].joints, groups, PARTS_OF, has_target) == parts


def test_alive_motions_leave_the_gaze_alone(groups) -> None:
    for name in (n for n in MOTIONS if n.startswith("alive_")):
        parts = claimed_parts(MOTIONS[name].joints, groups, PARTS_OF, False)
        assert not {"head", "eyes"} & set(parts), (name, parts)


def test_activity_names_the_gesture() -> None:
    assert activity(Request("nod")) == "gesture 'nod'"


# --- scheduling -------------------------------------------------------------------------


def test_preempt_policy_queues_and_preempts() -> None:
    s = Scheduler("preempt", "alive_*")
    assert s.submit(goal("1", "wave")) == []
    assert s.start_next().id == "1"
    assert s.submit(goal("2", "nod")) == []
    assert s.active.preempted_by == "nod" and s.active.interrupted is None
    ended = s.submit(goal("3", "bow"))  # the waiting nod is superseded
    assert [(g.id, o.end, o.code, o.message) for g, o in ended] == [
        ("2", End.CANCELLED, Code.OTHER_ERROR, "superseded by 'bow' before it started")
    ]
    s.finished(s.active)
    assert s.active is None and s.start_next().id == "3"


def test_reject_policy_refuses_a_goal_while_one_plays() -> None:
    s = Scheduler("reject", "alive_*")
    s.submit(goal("1", "look_around"))
    s.start_next()
    new = goal("2", "nod")
    [(ended, outcome)] = s.submit(new)
    assert ended is new
    assert (outcome.end, outcome.code) == (End.ABORTED, Code.CONTROLLER_BUSY)
    assert outcome.message == "busy playing 'look_around' (busy_policy: reject)"
    assert s.active.preempted_by is None and s.pending is None


@pytest.mark.parametrize("policy", ["reject", "preempt"])
def test_an_idle_motion_gives_way_to_a_requested_gesture_at_once(policy) -> None:
    s = Scheduler(policy, "alive_*")
    s.submit(goal("1", "alive_1"))
    idle = s.start_next()
    assert s.submit(goal("2", "wave")) == []
    assert idle.interrupted == INTERRUPTED
    assert s.pending.name == "wave"


def test_a_waiting_idle_motion_gives_way_too() -> None:
    s = Scheduler("reject", "alive_*")
    s.submit(goal("1", "alive_2"))
    [(ended, outcome)] = s.submit(goal("2", "wave"))
    assert ended.id == "1" and outcome.message == INTERRUPTED
    assert s.pending.id == "2"


def test_under_reject_an_idle_motion_does_not_replace_another() -> None:
    s = Scheduler("reject", "alive_*")
    s.submit(goal("1", "alive_1"))
    s.start_next()
    [(_, outcome)] = s.submit(goal("2", "alive_3"))
    assert outcome.code == Code.CONTROLLER_BUSY
    assert s.active.interrupted is None


def test_under_reject_a_requested_gesture_waiting_behind_an_idle_one_keeps_its_place() -> None:
    s = Scheduler("reject", "alive_*")
    s.submit(goal("1", "alive_1"))
    s.start_next()
    s.submit(goal("2", "wave"))
    [(_, outcome)] = s.submit(goal("3", "nod"))
    assert outcome.code == Code.CONTROLLER_BUSY and "busy playing 'wave'" in outcome.message


def test_the_idle_pattern_is_configurable() -> None:
    s = Scheduler("reject", "idle_*")
    s.submit(goal("1", "idle_breathe"))
    idle = s.start_next()
    s.submit(goal("2", "wave"))
    assert idle.interrupted and "idle motions (idle_*)" in idle.interrupted
    s2 = Scheduler("reject", "idle_*")
    s2.submit(goal("1", "alive_1"))
    s2.start_next()
    assert s2.submit(goal("2", "wave"))[0][1].code == Code.CONTROLLER_BUSY


def test_cancel_a_waiting_goal_ends_it_and_a_playing_one_is_flagged() -> None:
    s = Scheduler("preempt", "alive_*")
    s.submit(goal("1", "wave"))
    s.start_next()
    s.submit(goal("2", "nod"))
    [(ended, outcome)] = s.cancel("2")
    assert ended.id == "2" and outcome.message == "cancelled before it started"
    assert s.pending is None
    assert s.cancel("1") == [] and s.active.cancel
    assert s.cancel("unknown") == []


def test_bad_policy_is_refused() -> None:
    with pytest.raises(ValueError, match="busy_policy='wait'"):
        Scheduler("wait", "alive_*")


# --- ticks ------------------------------------------------------------------------------


@pytest.fixture
def nod_task(model):
    motion = MOTIONS["nod"]
    start = {j: 0.0 for j in motion.joints}
    plan = plan_motion(motion, start, model)
    g = goal("1", "nod", timeout_s=0.0)
    return g, plan, GestureTask(g, plan, TrackingTolerances(), started_s=10.0, sent_s=10.5)


def test_a_task_that_follows_its_plan_succeeds(nod_task) -> None:
    _, plan, task = nod_task
    outcome = None
    for t in np.arange(0.0, plan.duration_s + 0.2, 0.05):
        tick = task.tick(10.5 + t, plan.sample(t))
        if tick.outcome is not None:
            outcome = tick.outcome
            break
        assert 0.0 <= tick.progress < 1.0
    assert outcome is not None and outcome.end is End.SUCCEEDED
    assert outcome.code == Code.SUCCEEDED and outcome.stop is Stop.NONE
    assert outcome.message.startswith("'nod' played in")
    assert outcome.duration_s == pytest.approx(0.5 + t)


def test_a_task_that_times_out_holds(model) -> None:
    motion = MOTIONS["look_around"]
    plan = plan_motion(motion, {j: 0.0 for j in motion.joints}, model)
    task = GestureTask(goal("1", "look_around", timeout_s=1.0), plan, TrackingTolerances(), 0, 0)
    assert task.tick(0.9, plan.sample(0.9)).outcome is None
    outcome = task.tick(1.05, plan.sample(1.05)).outcome
    assert (outcome.end, outcome.code, outcome.stop) == (
        End.ABORTED,
        Code.GOAL_NOT_REACHED,
        Stop.HOLD,
    )
    assert outcome.message.startswith("timed out after 1.00 s of ")


def test_interrupted_preempted_and_cancelled_tasks(nod_task) -> None:
    g, plan, task = nod_task
    g.interrupted = INTERRUPTED
    outcome = task.tick(11.0, plan.sample(0.5)).outcome
    assert (outcome.end, outcome.message, outcome.stop) == (End.CANCELLED, INTERRUPTED, Stop.NONE)
    g.interrupted = None
    g.preempted_by = "wave"
    assert task.tick(11.0, None).outcome.message == "preempted by 'wave' after 0.50 s"
    g.preempted_by = None
    g.cancel = True
    outcome = task.tick(11.0, None).outcome
    assert (outcome.end, outcome.code, outcome.stop) == (End.CANCELLED, Code.OTHER_ERROR, Stop.REST)


def test_joints_that_do_not_follow_or_are_not_measured_abort_and_hold(nod_task) -> None:
    _, plan, task = nod_task
    outcome = task.tick(10.5, None, "/joint_states: no position of head_1_joint").outcome
    assert (outcome.code, outcome.stop) == (Code.OTHER_ERROR, Stop.HOLD)
    assert "no position of head_1_joint" in outcome.message
    off = plan.sample(0.5) + 0.7
    outcome = task.tick(11.0, off).outcome
    assert (outcome.code, outcome.stop) == (Code.GOAL_NOT_REACHED, Stop.HOLD)
    assert "rad off the trajectory" in outcome.message


def test_a_trajectory_not_taken_up_is_sent_again_once(model) -> None:
    motion = pose_motion("tilt", {"head_1_joint": 0.0, "head_2_joint": 0.3})
    plan = plan_motion(motion, {j: 0.0 for j in motion.joints}, model)
    task = GestureTask(goal("1", "tilt"), plan, TrackingTolerances(), 0.0, 0.0,
                       columns={"head_controller": [0, 1]})
    still = plan.positions[0]
    assert task.tick(0.1, still).resend == ()  # the plan has not moved them yet
    t = next(t for t in np.arange(0.0, plan.duration_s, 0.02)
             if np.abs(plan.sample(t) - still).max() >= 0.05)
    assert task.tick(t, still) == Tick(resend=("head_controller",))
    task.restart(plan, t)  # sent again at t, and lost again: no third time, the goal ends
    outcome = None
    for now in np.arange(t, t + plan.duration_s + 2.0, 0.05):
        tick = task.tick(now, still)
        assert tick.resend == ()
        if tick.outcome is not None:
            outcome = tick.outcome
            break
    assert (outcome.code, outcome.stop) == (Code.GOAL_NOT_REACHED, Stop.HOLD)


def test_a_task_without_columns_never_resends(nod_task) -> None:
    _, plan, task = nod_task
    assert all(task.tick(10.5 + t, plan.positions[0]).resend == () for t in (0.5, 1.0, 1.5))


def test_joint_positions_missing_or_stale() -> None:
    joints = JointPositions()
    assert not joints.update(["a", "b"], [1.0], now_s=0.0)
    assert joints.update(["a", "b"], [1.0, math.nan], now_s=0.0)
    assert joints.get(["a"], now_s=0.3, max_age_s=0.5) == {"a": 1.0}
    with pytest.raises(GoalFailure, match="no position of b"):
        joints.get(["a", "b"], now_s=0.3, max_age_s=0.5)
    with pytest.raises(GoalFailure, match="a not updated for more than 0.5 s"):
        joints.get(["a"], now_s=1.0, max_age_s=0.5)


def test_joint_positions_wait_for_a_first_message() -> None:
    """A goal before the robot's first /joint_states waits for it, not refused at once."""
    joints = JointPositions()
    feeder = threading.Timer(0.2, joints.update, (["a"], [0.5]), {"now_s": time.monotonic()})
    feeder.start()
    started = time.monotonic()
    assert joints.wait(["a"], time.monotonic, max_age_s=0.5, wait_s=5.0) == {"a": 0.5}
    assert 0.15 <= time.monotonic() - started < 2.0  # woken by the message, not the deadline
    feeder.join()


def test_joint_positions_wait_gives_up_with_the_reason() -> None:
    joints = JointPositions()
    joints.update(["a"], [0.5], now_s=0.0)
    clock = iter([10.0, 10.0, 10.3, 10.6, 10.6]).__next__  # deadline 10.5: one wait, then fails
    with pytest.raises(GoalFailure, match="a not updated for more than 0.5 s"):
        joints.wait(["a"], clock, max_age_s=0.5, wait_s=0.5)
    assert joints.wait(["a"], lambda: 0.2, max_age_s=0.5, wait_s=0.0) == {"a": 0.5}


# --- person targets ---------------------------------------------------------------------


def person(pid: str, posture: Posture = Posture.STANDING) -> TrackedPerson:
    p = TrackedPerson(id=pid, x=2.0, y=1.5, yaw=0.0)
    p.posture = posture
    return p


@pytest.mark.parametrize(
    ("posture", "z"), [(Posture.STANDING, 1.6), (Posture.SITTING, 1.1), (Posture.OTHER, 1.3)]
)
def test_a_fresh_person_is_aimed_at_their_face(posture, z) -> None:
    heights = FaceHeights(standing_m=1.6, sitting_m=1.1, other_m=1.3)
    assert person_face("p1", {"p1": person("p1", posture)}, ["p1"], heights) == (2.0, 1.5, z)


def test_an_unknown_or_stale_person_is_an_invalid_goal_naming_the_tracked_ones() -> None:
    fresh = {"p1": person("p1"), "p3": person("p3")}
    with pytest.raises(GoalFailure) as caught:
        person_face("nobody", fresh, ["p1", "p2", "p3"], FaceHeights())
    assert caught.value.code == Code.INVALID_GOAL
    assert caught.value.message == (
        "unknown person id 'nobody': not tracked; tracked persons: ['p1', 'p3']"
    )
    with pytest.raises(GoalFailure, match=r"person 'p2' is stale: .*\['p1', 'p3'\]") as caught:
        person_face("p2", fresh, ["p1", "p2", "p3"], FaceHeights())
    assert caught.value.code == Code.INVALID_GOAL


# --- configuration ----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("params", "message"),
    [
        ({"idle_motions": ""}, "idle_motions=''"),
        ({"controllers": {"head_controller": "head_"}}, "unknown parameters"),  # /robot's now
        ({"face_height": {"standing_m": 1.6}}, "face_height="),
        (
            {"face_height": {"standing_m": 1.6, "sitting_m": 1.2, "other_m": -1.0}},
            "parameter face_height.other_m: -1.0",
        ),
        ({"person_stale_s": 0}, "person_stale_s=0"),
        ({"person_target_height_m": 1.2}, "unknown parameters"),
    ],
)
def test_bad_lifecycle_parameters_are_named(params, message) -> None:
    with pytest.raises(ValueError, match=None) as caught:
        GestureConfig.from_params(params)
    assert message in str(caught.value)


def test_lifecycle_defaults() -> None:
    cfg = GestureConfig.from_params({})
    assert cfg.idle_motions == "alive_*"
    assert cfg.face_heights == FaceHeights(1.6, 1.2, 1.4)
