"""Parsing and validation errors name the motion, the joint and the point."""

from __future__ import annotations

import copy

import pytest
from gesture_generation.motions import (
    MotionError,
    load_motions_file,
    motions_of_document,
    parse_motion,
    parse_motions,
    validate_motion,
)

GOOD = {
    "joints": ["head_1_joint", "head_2_joint"],
    "points": [
        {"time_from_start": 0.0, "positions": [0.0, 0.0]},
        {"time_from_start": 1.0, "positions": [0.5, 0.1]},
    ],
    "meta": {"name": "Test", "usage": "Test", "description": "a test"},
}


def bad(**change) -> dict:
    data = copy.deepcopy(GOOD)
    data.update(change)
    return data


def test_good_motion_parses(model) -> None:
    motion = parse_motion("m", GOOD)
    assert motion.joints == ("head_1_joint", "head_2_joint")
    assert motion.duration_s == 1.0
    assert motion.final() == {"head_1_joint": 0.5, "head_2_joint": 0.1}
    validate_motion(motion, model)


@pytest.mark.parametrize(
    "data, match",
    [
        ({"points": GOOD["points"]}, r"motion 'm': no 'joints'"),
        (bad(joints=[]), r"motion 'm': joints must be a non-empty list"),
        (bad(joints=["head_1_joint", "head_1_joint"]), r"joints listed twice: head_1_joint"),
        (bad(points=[]), r"points must be a non-empty list"),
        (bad(points=[{"positions": [0, 0]}]), r"motion 'm', point 1: needs time_from_start"),
        (
            bad(points=[{"time_from_start": 0, "positions": [0.0]}]),
            r"point 1: positions: has 1 values, the motion has 2 joints",
        ),
        (
            bad(points=[{"time_from_start": 0, "positions": [0.0, "x"]}]),
            r"point 1: positions\[1\]: 'x' is not a number",
        ),
        (
            bad(points=[{"time_from_start": 0, "positions": [0.0, float("nan")]}]),
            r"point 1: positions\[1\]: nan is not finite",
        ),
        (
            bad(
                points=[
                    {"time_from_start": 1, "positions": [0, 0]},
                    {"time_from_start": 0.5, "positions": [0, 0]},
                ]
            ),
            r"point 2: time_from_start 0.5 s is not after point 1's 1.0 s",
        ),
        (bad(points=[{"time_from_start": -1, "positions": [0, 0]}]), r"point 1: .* is negative"),
        ("not a dict", r"motion 'm': expected a dictionary"),
        (bad(meta={"name": "x", "then back": None}), r"meta 'then back' has no text value"),
    ],
)
def test_malformed_motion_errors(data, match) -> None:
    with pytest.raises(MotionError, match=match):
        parse_motion("m", data)


def test_position_outside_limits_names_motion_joint_and_point(model) -> None:
    data = bad(points=[GOOD["points"][0], {"time_from_start": 1.0, "positions": [0.5, 0.9]}])
    with pytest.raises(
        MotionError,
        match=(
            r"motion 'm', joint 'head_2_joint', point 2: position "
            r"0.9000 rad is outside the limits \[-0.2618, 0.4363\]"
        ),
    ):
        validate_motion(parse_motion("m", data), model)


def test_too_fast_names_motion_joint_and_point(model) -> None:
    data = bad(points=[GOOD["points"][0], {"time_from_start": 0.1, "positions": [1.0, 0.0]}])
    with pytest.raises(
        MotionError,
        match=(
            r"motion 'm', joint 'head_1_joint', point 2: moving from "
            r"point 1 needs 10.000 rad/s, above the limit 3.000"
        ),
    ):
        validate_motion(parse_motion("m", data), model)


def test_unknown_joint_lists_the_known_ones(model) -> None:
    data = bad(joints=["head_1_joint", "torso_lift_joint"])
    with pytest.raises(
        MotionError,
        match=r"motion 'm': unknown joint 'torso_lift_joint'; movable "
        r"joints: .*arm_left_1_joint",
    ):
        validate_motion(parse_motion("m", data), model)


def test_fixed_joint_cannot_move(model) -> None:
    data = bad(joints=["head_1_joint", "sellion_joint"])
    with pytest.raises(MotionError, match=r"joint 'sellion_joint' is a fixed joint"):
        validate_motion(parse_motion("m", data), model)


def test_bad_file_error_names_the_file_and_motion(tmp_path) -> None:
    path = tmp_path / "broken.yaml"
    path.write_text(
        "play_motion:\n  motions:\n    ok: {joints: [head_1_joint], points: "
        "[{time_from_start: 0, positions: [0]}]}\n"
        "    wrong: {joints: [head_1_joint], points: [{time_from_start: 0}]}\n"
    )
    with pytest.raises(MotionError, match=r"broken.yaml: motion 'wrong', point 1: needs"):
        load_motions_file(path)
    path.write_text("motions: [1, 2]\n")
    with pytest.raises(MotionError, match=r"broken.yaml: no 'play_motion: motions:'"):
        load_motions_file(path)
    path.write_text("play_motion: {motions: {a: {joints: [x]\n")
    with pytest.raises(MotionError, match=r"broken.yaml: cannot read motions"):
        load_motions_file(path)


def test_documents_with_and_without_play_motion_root() -> None:
    assert "a" in motions_of_document({"play_motion": {"motions": {"a": GOOD}}})
    assert "a" in motions_of_document({"motions": {"a": GOOD}})
    assert list(parse_motions({"a": GOOD, "b": GOOD})) == ["a", "b"]
    with pytest.raises(MotionError, match="must be a dictionary"):
        parse_motions(["a"])


def test_given_velocities_are_checked(model) -> None:
    data = bad(
        points=[
            {"time_from_start": 0.0, "positions": [0, 0], "velocities": [0, 0]},
            {"time_from_start": 1.0, "positions": [0.5, 0], "velocities": [5.0, 0]},
        ]
    )
    with pytest.raises(MotionError, match=r"joint 'head_1_joint', point 2: velocity 5.000"):
        validate_motion(parse_motion("m", data), model)
