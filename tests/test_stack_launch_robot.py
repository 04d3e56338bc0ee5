"""stack.launch's `robot` arg: robot:=real starts the behaviour stack and nothing of the robot (no
fake ARI, no description, no robot_state_publisher); an unknown value stops roslaunch naming the
allowed ones. roslaunch only reads the launch files here (--nodes, --dump-params): no master."""

import subprocess
from pathlib import Path

import yaml

CONFIG = Path(__file__).resolve().parents[1] / "src" / "spring_bringup" / "config" / "robot"
ROBOT_NODES = {"/fake_ari", "/robot_state_publisher"}


def stack(option: str, robot: str) -> subprocess.CompletedProcess:
    return subprocess.run(["roslaunch", option, "spring_bringup", "stack.launch",
                           f"robot:={robot}"], text=True, timeout=60,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT)


def nodes(robot: str) -> set[str]:
    done = stack("--nodes", robot)
    assert done.returncode == 0, done.stdout
    return set(done.stdout.split())


def test_real_robot_starts_the_stack_without_the_fake_ari():
    fake, real = nodes("fake"), nodes("real")
    assert ROBOT_NODES <= fake
    assert real == fake - ROBOT_NODES, "robot:=real starts every behaviour node, nothing else"


def test_real_robot_keeps_the_stack_configuration_only():
    done = stack("--dump-params", "real")
    assert done.returncode == 0, done.stdout
    params = yaml.safe_load(done.stdout)
    assert "/robot_description" not in params, "the robot's bringup loads its description"
    assert not [p for p in params if p.startswith("/mobile_base_controller/")]
    frames = yaml.safe_load((CONFIG / "frames.yaml").read_text())
    assert params["/robot/frames/base"] == frames["base"]
    assert "/robot/ownership/parts/head" in params
    assert params["/robot/controllers/head_controller/joints"] == "head_"
    assert params["/world_file"].endswith("/worlds/waiting_room.yaml"), "the site's named places"


def test_unknown_robot_names_the_allowed_values():
    done = stack("--nodes", "gazebo")
    assert done.returncode != 0
    assert "robot_must_be_fake_or_real" in done.stdout
