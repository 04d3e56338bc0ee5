"""gaze_control.head_state: the head's latest angles, their age, and the wait for a first one."""

import threading
import time

from gaze_control.geometry import HeadAngles
from gaze_control.head_state import LatestHead


def test_latest_is_none_before_any_state_and_once_stale():
    head = LatestHead()
    assert head.latest(now_s=0.0, max_age_s=0.5) is None
    head.update(HeadAngles(0.1, -0.2), now_s=10.0)
    assert head.latest(now_s=10.4, max_age_s=0.5) == HeadAngles(0.1, -0.2)
    assert head.latest(now_s=10.6, max_age_s=0.5) is None
    assert abs(head.age_s(now_s=10.6) - 0.6) < 1e-9


def test_a_goal_before_the_first_joint_state_waits_for_it():
    """The look_at server's first goal as the robot starts: served once the state comes."""
    head = LatestHead()
    feeder = threading.Timer(0.2, lambda: head.update(HeadAngles(0.3, 0.0), time.monotonic()))
    feeder.start()
    started = time.monotonic()
    assert head.wait(time.monotonic, max_age_s=0.5, wait_s=5.0) == HeadAngles(0.3, 0.0)
    assert 0.15 <= time.monotonic() - started < 2.0  # woken by the state, not the deadline
    feeder.join()


def test_no_state_within_the_wait_gives_none():
    head = LatestHead()
    head.update(HeadAngles(0.3, 0.0), now_s=0.0)
    clock = iter([10.0, 10.0, 10.3, 10.6, 10.6]).__next__  # deadline 10.5: one wait, then none
    assert head.wait(clock, max_age_s=0.5, wait_s=0.5) is None
