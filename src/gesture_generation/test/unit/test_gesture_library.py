"""The shipped gesture library and PAL's ARI v2 motions file load and pass the limit validation."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from gesture_generation.library import LIBRARY_PATH
from gesture_generation.motions import load_motions_file, validate_all, validate_motion
from gesture_generation.planning import plan_motion

REQUIRED = [
    "wave",
    "bow",
    "nod",
    "handshake_right",
    "handshake_left",
    "point_right",
    "point_left",
    "look_around",
    "alive_1",
    "alive_2",
    "alive_3",
    "rest",
]
WORKSPACE = Path(__file__).resolve().parents[4]
# PAL's own ARI v2 motions: external test data, never copied in. SPRING_EXTERNAL_DATA names its
# folder; by default the folder shared/data beside the checkout.
EXTERNAL_DATA = Path(os.environ.get("SPRING_EXTERNAL_DATA") or WORKSPACE.parent / "shared" / "data")
PAL_MOTIONS = EXTERNAL_DATA / "pal_ari" / "ari_v2_motions.yaml"
LIBRARY_MOTIONS = load_motions_file(LIBRARY_PATH)


@pytest.fixture
def pal_motions() -> Path:
    """PAL's motions file; the test is skipped, naming the path, where it is absent."""
    if not PAL_MOTIONS.is_file():
        pytest.skip(f"PAL's ARI v2 motions not found: {PAL_MOTIONS} (SPRING_EXTERNAL_DATA)")
    return PAL_MOTIONS


def test_library_has_every_gesture_of_the_issue() -> None:
    missing = [n for n in REQUIRED if n not in LIBRARY_MOTIONS]
    assert not missing, f"missing motions: {missing}"


@pytest.mark.parametrize("name", sorted(LIBRARY_MOTIONS))
def test_library_motion_within_limits(name: str, model) -> None:
    validate_motion(LIBRARY_MOTIONS[name], model)


@pytest.mark.parametrize("name", sorted(LIBRARY_MOTIONS))
def test_library_motion_has_meta(name: str) -> None:
    meta = LIBRARY_MOTIONS[name].meta
    assert {"name", "usage", "description"} <= set(meta), meta


def test_alive_motions_move_only_the_arms() -> None:
    alive = [m for n, m in LIBRARY_MOTIONS.items() if n.startswith("alive_")]
    assert len(alive) >= 3
    for motion in alive:
        assert all(j.startswith("arm_") for j in motion.joints), (motion.name, motion.joints)
        moving = np.ptp(motion.positions, axis=0) > 1e-6
        assert moving.any(), f"{motion.name} does not move"


def test_pointing_motions_turn_the_head_toward_their_side() -> None:
    right = LIBRARY_MOTIONS["point_right"]
    left = LIBRARY_MOTIONS["point_left"]
    pan = right.joints.index("head_1_joint")
    assert right.positions[1, pan] < -0.3  # REP-103: negative pan turns right
    assert left.positions[1, left.joints.index("head_1_joint")] > 0.3
    assert all(j.startswith("arm_right") or j.startswith("head") for j in right.joints)
    assert all(j.startswith("arm_left") or j.startswith("head") for j in left.joints)


def test_pal_ari_v2_motions_load_as_they_are_and_validate(model, pal_motions) -> None:
    motions = load_motions_file(pal_motions)
    for name in (
        "bow",
        "wave",
        "nod",
        "look_around",
        "show_left",
        "show_right",
        "shake_left",
        "shake_right",
        "head_down",
        "head_up",
        *(f"alive_{k}" for k in range(1, 8)),
    ):
        assert name in motions
    assert validate_all(motions, model) == {}
    # joint order differs between motions (shake_left starts with the right arm): kept as written
    assert motions["shake_left"].joints[0] == "arm_right_1_joint"
    assert motions["head_down"].joints == ("head_2_joint", "head_1_joint")


def test_pal_motions_plan_from_rest(model, pal_motions) -> None:
    rest = {j: model.joint(j).clamp(0.0) for j in model.movable_joints}
    for name, motion in load_motions_file(pal_motions).items():
        plan = plan_motion(motion, rest, model)
        assert plan.duration_s >= motion.duration_s, name
        np.testing.assert_allclose(plan.goal, motion.positions[-1])
        # the approach never asks a joint for more than its velocity limit
        for j, joint in enumerate(plan.joints):
            speed = abs(plan.positions[1, j] - plan.positions[0, j]) / plan.times[1]
            assert speed <= model.joint(joint).max_velocity + 1e-9, (name, joint)
