"""check_robot's rules: every verdict from an observation of a robot, against the shipped
interfaces.yaml, frames.yaml and ari.urdf (the node's single source of truth)."""

import dataclasses
from pathlib import Path

import pytest
import yaml
from spring_common.robot_check import Observation, Requirements, RobotCheckError, TopicSeen

from spring_common import robot_check as rc

BRINGUP = Path(__file__).resolve().parents[3] / "spring_bringup"
CONFIG = BRINGUP / "config" / "robot"
URDF = (BRINGUP / "urdf" / "ari.urdf").read_text()
FRAMES = yaml.safe_load((CONFIG / "frames.yaml").read_text())
INTERFACES = yaml.safe_load((CONFIG / "interfaces.yaml").read_text())
BASE = yaml.safe_load((CONFIG / "base.yaml").read_text())


def read(urdf: str):
    """A file reader giving ``urdf`` for the reference description the file names."""
    def reader(path: str) -> str:
        assert path == INTERFACES["description"]["reference"]
        return urdf
    return reader


def requirements(data=None, urdf: str = URDF) -> Requirements:
    return Requirements.from_config(INTERFACES if data is None else data, FRAMES, read(urdf))


REQ = requirements()
MD5 = {need.type: f"md5-of-{need.type}" for need in REQ.topics}


def good() -> Observation:
    """A robot offering everything, one person (id p1) tracked."""
    topics = {}
    for need in REQ.topics:
        name = rc.resolved(need).name.replace("{id}", "p1")
        if need.robot == "publishes":
            topics[name] = TopicSeen(need.type, publishers=("/robot",), md5=MD5[need.type])
        else:
            topics[name] = TopicSeen(need.type, subscribers=("/robot",))
    parents = {FRAMES["odom"]: FRAMES["map"], FRAMES["base"]: FRAMES["odom"]}
    for key in ("head_pan", "head_tilt", "camera", "eyes", "gaze_target"):
        parents[FRAMES[key]] = FRAMES["base"]
    parents[FRAMES["camera_optical"]] = FRAMES["camera"]
    return Observation(topics=topics, tf_parents=parents, robot_description=URDF,
                       base_limits=BASE)


def rows_of(seen: Observation):
    rows = rc.check(REQ, seen, MD5)
    return rows, {r.name: r for r in rows}


def with_topic(name: str, topic: TopicSeen | None) -> Observation:
    topics = dict(good().topics)
    if topic is None:
        del topics[name]
    else:
        topics[name] = topic
    return dataclasses.replace(good(), topics=topics)


def test_a_complete_robot_is_all_ok():
    rows, by_name = rows_of(good())
    assert [r for r in rows if r.verdict != rc.OK] == []
    assert rc.exit_status(rows) == 0
    # every requirement of the files has its line: topics, frames, the chain, joints, params
    assert "/humans/persons/{id}/body_id" in by_name and "map -> odom" in by_name
    assert {"head_1_joint", "arm_right_5_joint", "wheel_left_joint"} <= set(by_name)
    assert "ids p1" in by_name["/humans/persons/{id}/voice_id"].detail
    assert "0 failed" in rc.format_table(rows)


@pytest.mark.parametrize("name, topic, verdict, detail", [
    ("/joint_states", None, rc.MISSING, "not on the master"),
    ("/joint_states", TopicSeen("std_msgs/String", publishers=("/r",)), rc.WRONG_TYPE,
     "std_msgs/String, wants sensor_msgs/JointState"),
    ("/humans/persons/tracked", TopicSeen("hri_msgs/IdsList", publishers=("/r",), md5="abc"),
     rc.WRONG_MD5, "md5 abc"),
    ("/map", TopicSeen("nav_msgs/OccupancyGrid", subscribers=("/stack",)), rc.NO_PUBLISHER,
     "only subscribers"),
    ("/map", TopicSeen("nav_msgs/OccupancyGrid", publishers=("/r",)), rc.NO_ANSWER,
     "no md5sum from /r"),
    ("/nav_vel", TopicSeen("geometry_msgs/Twist", publishers=("/stack",)), rc.NO_SUBSCRIBER,
     "nothing of the robot listens"),
])
def test_topic_verdicts_fail_with_advice(name, topic, verdict, detail):
    rows, by_name = rows_of(with_topic(name, topic))
    row = by_name[name]
    assert (row.verdict, row.mark) == (verdict, "FAIL")
    assert detail in row.detail
    assert row.advice, "a failing line says what to do"
    assert rc.exit_status(rows) == 1
    assert f"FAIL topic {name} ({verdict}): {row.advice}" in rc.format_table(rows)


def test_relative_names_resolve_in_the_namespace():
    topics = dict(good().topics)
    topics["/robot1/nav_vel"] = topics.pop("/nav_vel")
    rows, by_name = rows_of(dataclasses.replace(good(), topics=topics))
    assert by_name["/nav_vel"].verdict == rc.MISSING
    rows = rc.check(REQ, dataclasses.replace(good(), topics=topics), MD5, namespace="/robot1/")
    assert {r.name: r.verdict for r in rows}["/robot1/nav_vel"] == rc.OK


def test_per_id_topics():
    template = "/humans/persons/{id}/voice_id"
    topics = {n: t for n, t in good().topics.items() if not n.startswith("/humans/persons/p1/")}
    rows, by_name = rows_of(dataclasses.replace(good(), topics=topics))
    assert by_name[template].verdict == rc.NOT_SEEN and by_name[template].mark == "warn"
    assert rc.exit_status(rows) == 0, "nobody tracked is a warning, not a failure"
    # a person lost while the stack still listens: no publisher, no requirement
    topics["/humans/persons/p9/voice_id"] = TopicSeen("std_msgs/String", subscribers=("/stack",))
    rows, by_name = rows_of(dataclasses.replace(good(), topics=topics))
    assert by_name[template].verdict == rc.NOT_SEEN
    topics["/humans/persons/p1/voice_id"] = TopicSeen("std_msgs/String", ("/r",), md5="x")
    topics["/humans/persons/p2/voice_id"] = good().topics["/humans/persons/p1/voice_id"]
    rows, by_name = rows_of(dataclasses.replace(good(), topics=topics))
    assert by_name["/humans/persons/p1/voice_id"].verdict == rc.WRONG_MD5
    assert template not in by_name and "/humans/persons/p2/voice_id" not in by_name
    assert rc.exit_status(rows) == 1


def test_optional_topic_is_a_warning():
    name = "/humans/bodies/{id}/posture"
    rows, by_name = rows_of(with_topic(name.replace("{id}", "p1"),
                                       TopicSeen("std_msgs/String", publishers=("/r",))))
    assert by_name[name.replace("{id}", "p1")].mark == "warn"
    assert rc.exit_status(rows) == 0


# what the learned perception nodes read: the fake ARI publishes it only with its camera on
CAMERA_TOPICS = ("/head_front_camera/color/image_raw", "/head_front_camera/color/camera_info",
                 "/humans/bodies/{id}/roi", "/humans/bodies/{id}/skeleton2d",
                 "/humans/faces/{id}/roi")


def test_the_camera_entries_ok_with_the_camera_and_warnings_without():
    needs = {n.name: n for n in REQ.topics}
    assert set(CAMERA_TOPICS) <= set(needs)
    assert not any(needs[name].required for name in CAMERA_TOPICS)
    advice = needs["/head_front_camera/color/image_raw"].advice
    assert "camera:=true" in advice and "perception:=true" in advice
    # the camera on (the fake ARI with camera:=true, a person p1 in view): each line ok
    rows, by_name = rows_of(good())
    for name in CAMERA_TOPICS:
        assert by_name[name].verdict == rc.OK, by_name[name]
    assert "hri_msgs/NormalizedRegionOfInterest2D, ids p1" in by_name[
        "/humans/bodies/{id}/roi"].detail
    optical = by_name[FRAMES["camera_optical"]]
    assert (optical.verdict, optical.detail) == (rc.OK,
                                                 f"camera_optical, parent {FRAMES['camera']}")
    # the camera off (the default stack): the image topics gone, no per-id 2-D topic on the
    # master; the robot tracks p1 all the same. Warnings, exit 0
    off = {name: topic for name, topic in good().topics.items()
           if not any(name == t or (n.pattern and n.pattern.match(name))
                      for t in CAMERA_TOPICS for n in [needs[t]])}
    rows, by_name = rows_of(dataclasses.replace(good(), topics=off))
    assert {r.name: r.verdict for r in rows if r.verdict != rc.OK} == {
        "/head_front_camera/color/image_raw": rc.MISSING,
        "/head_front_camera/color/camera_info": rc.MISSING,
        "/humans/bodies/{id}/roi": rc.NOT_SEEN, "/humans/bodies/{id}/skeleton2d": rc.NOT_SEEN,
        "/humans/faces/{id}/roi": rc.NOT_SEEN}
    assert {r.mark for r in rows if r.verdict != rc.OK} == {"warn"}
    assert rc.exit_status(rows) == 0
    assert "camera:=true" in by_name["/head_front_camera/color/image_raw"].advice
    # no optical frame in TF: a warning too
    parents = {c: p for c, p in good().tf_parents.items() if c != FRAMES["camera_optical"]}
    rows, by_name = rows_of(dataclasses.replace(good(), tf_parents=parents))
    assert by_name[FRAMES["camera_optical"]].mark == "warn" and rc.exit_status(rows) == 0


def test_frame_verdicts():
    parents = dict(good().tf_parents)
    del parents[FRAMES["camera"]]                       # missing (its optical frame with it)
    del parents[FRAMES["camera_optical"]]
    parents[FRAMES["eyes"]] = "somewhere"               # a tree of its own
    parents[FRAMES["base"]] = FRAMES["map"]             # skips odom
    del parents[FRAMES["gaze_target"]]                  # optional
    rows, by_name = rows_of(dataclasses.replace(good(), tf_parents=parents))
    assert by_name[FRAMES["camera"]].verdict == rc.MISSING
    assert "frames.yaml" in by_name[FRAMES["camera"]].advice
    assert by_name[FRAMES["eyes"]].verdict == rc.NOT_CONNECTED
    assert "root is somewhere" in by_name[FRAMES["eyes"]].detail
    link = by_name[f"{FRAMES['odom']} -> {FRAMES['base']}"]
    assert (link.verdict, link.detail) == (rc.WRONG_PARENT, "base_footprint's parent is map")
    assert by_name[FRAMES["gaze_target"]].mark == "warn"
    assert rc.exit_status(rows) == 1


def urdf_with(old: str, new: str) -> str:
    assert old in URDF
    return URDF.replace(old, new, 1)


def joint_xml(name: str) -> str:
    start = URDF.index(f'<joint name="{name}"')
    return URDF[start:URDF.index("</joint>", start) + len("</joint>")]


@pytest.mark.parametrize("urdf, joint, verdict, mark", [
    (urdf_with(joint_xml("arm_left_3_joint"), ""), "arm_left_3_joint", rc.MISSING, "FAIL"),
    (urdf_with('name="head_2_joint" type="revolute"', 'name="head_2_joint" type="fixed"'),
     "head_2_joint", rc.WRONG_TYPE, "FAIL"),
    (urdf_with(joint_xml("head_1_joint"), joint_xml("head_1_joint").replace(
        'type="revolute"', 'type="prismatic"').replace("lower=", "x=")), "head_1_joint",
     rc.WRONG_TYPE, "FAIL"),
])
def test_joint_verdicts(urdf, joint, verdict, mark):
    rows, by_name = rows_of(dataclasses.replace(good(), robot_description=urdf))
    assert (by_name[joint].verdict, by_name[joint].mark) == (verdict, mark)
    assert rc.exit_status(rows) == 1


def test_joint_limits():
    head = joint_xml("head_1_joint")
    lower = head[head.index('lower="'):].split('"')[1]
    upper = head[head.index('upper="'):].split('"')[1]
    narrower = urdf_with(head, head.replace(f'upper="{upper}"', 'upper="0.5"'))
    rows, by_name = rows_of(dataclasses.replace(good(), robot_description=narrower))
    assert (by_name["head_1_joint"].verdict, by_name["head_1_joint"].mark) == (
        rc.LIMITS_DIFFER, "warn")
    assert "reference [" in by_name["head_1_joint"].detail
    assert rc.exit_status(rows) == 0, "the stack clamps to the robot's limits"
    empty = urdf_with(head, head.replace(f'upper="{upper}"', f'upper="{lower}"'))
    rows, by_name = rows_of(dataclasses.replace(good(), robot_description=empty))
    assert by_name["head_1_joint"].verdict == rc.NO_LIMITS and rc.exit_status(rows) == 1


@pytest.mark.parametrize("urdf, verdict, detail", [
    (None, rc.MISSING, "not set"),
    ("<robot name='ari'><joint", rc.INVALID, "unparsable: robot description is not valid XML"),
    ("<model/>", rc.INVALID, "root is <model>"),
    (42, rc.INVALID, "a int, not URDF text"),
])
def test_bad_description_is_one_clear_line(urdf, verdict, detail):
    rows, by_name = rows_of(dataclasses.replace(good(), robot_description=urdf))
    row = by_name["/robot_description"]
    assert row.verdict == verdict and detail in row.detail
    assert "ari_description" in row.advice
    assert not [r for r in rows if r.kind == "joint"], "no joint lines without a description"
    assert rc.exit_status(rows) == 1


def test_geometry_the_stack_derives():
    no_wheel = urdf_with(joint_xml("wheel_left_joint"), "")
    rows, by_name = rows_of(dataclasses.replace(good(), robot_description=no_wheel))
    row = by_name["/robot_description: wheel_radius_m"]
    assert row.verdict == rc.INVALID and "unknown joint 'wheel_left_joint'" in row.detail


@pytest.mark.parametrize("params, verdict, detail", [
    (None, rc.MISSING, "not set"),
    ({"linear": {"x": {}}}, rc.INVALID, "lack"),
    ({**BASE, "cmd_vel_timeout": -1}, rc.INVALID, "cmd_timeout_s=-1.0 must be > 0"),
])
def test_base_limits(params, verdict, detail):
    rows, by_name = rows_of(dataclasses.replace(good(), base_limits=params))
    row = by_name["/mobile_base_controller"]
    assert row.verdict == verdict and detail in row.detail and "base.yaml" in row.advice


def broken(path: tuple, value) -> dict:
    data = yaml.safe_load((CONFIG / "interfaces.yaml").read_text())
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return data


@pytest.mark.parametrize("data, message", [
    ([], "interfaces.yaml: expected a mapping"),
    (broken(("topics", 0, "robot"), "both"), r"topics\[0\].robot: 'both' is not one of"),
    (broken(("topics", 1, "type"), "OccupancyGrid"), r"topics\[1\].type: 'OccupancyGrid'"),
    (broken(("topics", 2, "required"), "yes"), r"topics\[2\].required: expected true or false"),
    (broken(("frames", 0, "key"), "mapp"), r"frames\[0\].key: 'mapp' is not a key of frames"),
    (broken(("chain",), ["map", "base_link"]), r"chain\[1\]: 'base_link'"),
    (broken(("wait", "tf_s"), -1), r"wait.tf_s: expected a number > 0, got -1"),
    (broken(("description", "geometry"), ["wheel_count"]), "'wheel_count' is not a RobotModel"),
    (broken(("base_limits",), None), "base_limits: expected a mapping"),
])
def test_bad_config_names_the_field(data, message):
    with pytest.raises(RobotCheckError, match=message):
        requirements(data)


@pytest.mark.parametrize("frames, message", [
    ({**FRAMES, "nose": "nose_link"}, r"frames \(/robot/frames or frames.yaml\): unknown frame"),
    ({**FRAMES, "base": ""}, "frame 'base' must be a non-empty string"),
])
def test_bad_frames_name_the_source(frames, message):
    with pytest.raises(RobotCheckError, match=message):
        Requirements.from_config(INTERFACES, frames, read(URDF))


def test_bad_reference_description():
    with pytest.raises(RobotCheckError, match="description.reference: urdf/ari.urdf: .*valid XML"):
        requirements(urdf="<robot")

    def absent(path: str) -> str:
        raise FileNotFoundError(f"No such file: '{path}'")

    with pytest.raises(RobotCheckError, match="description.reference: urdf/ari.urdf: No such"):
        Requirements.from_config(INTERFACES, FRAMES, absent)
