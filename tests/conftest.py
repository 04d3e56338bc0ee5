"""Fixtures for the full-stack tests: a real roscore on a free port and real launch files.

One roscore serves the whole pytest session (rospy can init one node per process); each test
module launches the stack it needs with the ``launch`` fixture and it is brought down after.
"""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import time
from collections.abc import Callable, Iterator

import pytest
from spring_common.testing import wait_for

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


@pytest.fixture(scope="session")
def roscore() -> Iterator[str]:
    """Starts ``roscore -p PORT`` and points this process's ROS environment at it."""
    import rosgraph

    port = _free_port()
    uri = f"http://127.0.0.1:{port}"
    os.environ.update(ROS_MASTER_URI=uri, ROS_IP="127.0.0.1")
    os.environ.setdefault("ROS_HOME", os.path.join(ROOT, ".ros"))
    proc = subprocess.Popen(["roscore", "-p", str(port)], stdout=subprocess.DEVNULL,
                            stderr=subprocess.STDOUT, start_new_session=True)
    try:
        wait_for(lambda: rosgraph.is_master_online(uri), 30.0, f"roscore on port {port}")
        yield uri
    finally:
        _stop(proc)


@pytest.fixture(scope="session")
def subscription_repair(roscore: str):  # noqa: ANN201 - spring_common.ros_node.SubscriptionRepair
    """This test process as a ROS node, started as the workspace's nodes are (init_node)."""
    from spring_common.ros_node import init_node

    return init_node("stack_test", anonymous=True, disable_signals=True)


@pytest.fixture(scope="session")
def ros_node(subscription_repair) -> str:  # noqa: ANN001
    """This test process as a ROS node: its name."""
    import rospy

    return rospy.get_name()


@pytest.fixture(scope="module")
def launch(roscore: str, request: pytest.FixtureRequest
           ) -> Iterator[Callable[..., subprocess.Popen]]:
    """``launch(pkg, file, **args)`` starts a roslaunch; all are stopped when the module ends."""
    started: list[subprocess.Popen] = []
    log_dir = os.path.join(os.environ["ROS_HOME"], "stack_tests")
    os.makedirs(log_dir, exist_ok=True)

    def start(package: str, launch_file: str, **args: str) -> subprocess.Popen:
        cmd = ["roslaunch", "--wait", package, launch_file, *(f"{k}:={v}" for k, v in args.items())]
        name = f"{request.module.__name__}.{launch_file}.{len(started)}.log"
        log = open(os.path.join(log_dir, name), "w")  # noqa: SIM115
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        started.append(proc)
        return proc

    yield start
    for proc in reversed(started):
        _stop(proc)


def _stop(proc: subprocess.Popen, timeout_s: float = 15.0) -> None:
    """SIGINT to the process group (as Ctrl-C), then SIGKILL if it lingers."""
    if proc.poll() is not None:
        return
    os.killpg(proc.pid, signal.SIGINT)
    deadline = time.monotonic() + timeout_s
    while proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
