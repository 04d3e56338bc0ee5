"""A `Navigator` in closed loop with the unicycle (`model.step`), no ROS, no simulator of people:
how the tests drive it with whatever local controller it has.

Example::

    def observe(t_s, pose):
        return Observation(t_s, pose, {}, {}, mask, obstacles)

    outcome, trace = run_navigator(Navigator(config, bounds), (0.0, 0.0, 0.0),
                                   Goal(Target.POSE, Mode.GO_TO, pose=(2.0, 0.0, 0.0)), observe)
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from social_mpc_nav.model import step
from social_mpc_nav.navigator import Command, Goal, Navigator, Observation, Outcome

Trace = list[tuple[float, float, float, float, Command]]  # (t_s, x, y, yaw, command)


def run_navigator(nav: Navigator, start: tuple[float, float, float], goal: Goal,
                  observe: Callable[[float, tuple[float, float, float]], Observation],
                  steps: int = 400, dt_s: float = 0.1) -> tuple[Outcome | None, Trace]:
    """Start ``goal`` and step ``nav`` every ``dt_s`` (its node rate) for at most ``steps``,
    moving the robot by each command; ``observe(t_s, pose)`` gives what the Navigator sees.
    Returns the outcome (the rejection, the goal's end, or None if still running) and the
    trace of every step before the command was applied."""
    pose, t, trace = np.asarray(start, float), 0.0, []
    rejected = nav.start(goal, observe(t, tuple(float(v) for v in pose)))
    if rejected is not None:
        return rejected, trace
    for _ in range(steps):
        now = tuple(float(v) for v in pose)
        cmd = nav.step(observe(t, now))
        trace.append((t, *now, cmd))
        if cmd.outcome is not None:
            return cmd.outcome, trace
        pose = step(pose, np.array([cmd.v, cmd.omega]), dt_s)
        t += dt_s
    return None, trace
