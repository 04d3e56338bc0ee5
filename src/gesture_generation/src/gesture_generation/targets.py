"""Where a gesture aims for a person (ROS-free): the person's face, from fresh tracking only.

A person goal is aimed at face height above the ground position of the person's ``person_<id>``
frame, in the people's reference frame (REP-155's ``/humans/reference_frame``, z up from the
floor); the height depends on the posture, as the LookAt server does it. Only a *fresh* person
counts (``spring_common.ros_people.PeopleListener.persons()``): an id that is unknown, or tracked
but whose frame is stale, is an invalid goal whose message names the id and the fresh ones.

Example::

    heights = FaceHeights(standing_m=1.6, sitting_m=1.2, other_m=1.4)
    x, y, z = person_face("p1", people.persons(), people.tracked_ids(), heights)
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from spring_common.people import FaceHeights, TrackedPerson

from gesture_generation.lifecycle import Code, GoalFailure


def person_face(
    person_id: str,
    persons: Mapping[str, TrackedPerson],
    tracked_ids: Sequence[str],
    heights: FaceHeights,
) -> tuple[float, float, float]:
    """(x, y, z) of the face of the fresh person ``person_id`` in the people's reference frame (m).

    ``persons``: the fresh persons (id -> TrackedPerson); ``tracked_ids``: the ids of the last
    tracked list, fresh or not. Raises :class:`GoalFailure` INVALID_GOAL for an unknown or stale id.
    """
    person = persons.get(person_id)
    fresh = sorted(persons)
    if person is None:
        if person_id in tracked_ids:
            raise GoalFailure(
                Code.INVALID_GOAL,
                f"person '{person_id}' is stale: tracked, but its frame person_{person_id} is "
                f"not fresh; fresh tracked persons: {fresh}",
            )
        raise GoalFailure(
            Code.INVALID_GOAL,
            f"unknown person id '{person_id}': not tracked; tracked persons: {fresh}",
        )
    if not (math.isfinite(person.x) and math.isfinite(person.y)):
        raise GoalFailure(
            Code.INVALID_GOAL, f"person '{person_id}' has no position; tracked persons: {fresh}"
        )
    return (float(person.x), float(person.y), heights.of(person.posture))
