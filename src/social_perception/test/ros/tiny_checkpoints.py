#!/usr/bin/env python3
"""perception.test's helper: untrained checkpoints of the three networks in ``~out_dir`` (the
nodes, started before, find them at their next try), so that the test needs no trained model;
the folder is removed at shutdown."""

import shutil
from pathlib import Path

import rosgraph
import rospy
from social_perception.training import save_checkpoint
from spring_common.ros_node import init_node
from spring_common.testing import wait_for

from social_perception.models import build_model

NODES = ("/willingness_net", "/engagement_net", "/addressee_net")

if __name__ == "__main__":
    init_node("tiny_checkpoints")
    out = Path(rospy.get_param("~out_dir"))
    master = rosgraph.Master(rospy.get_name())

    def up() -> bool:  # the nodes start without a checkpoint first: they must wait, not die
        try:
            return all(master.lookupNode(n) for n in NODES)
        except rosgraph.MasterError:
            return False
    wait_for(up, 60.0, f"the nodes {NODES}")
    for name in ("willingness", "engagement", "addressee"):
        save_checkpoint(out / f"{name}.pt", build_model(name), {"data": "untrained (test)"})
    rospy.on_shutdown(lambda: shutil.rmtree(out, ignore_errors=True))
    rospy.loginfo(f"tiny_checkpoints: wrote {out}")
    rospy.spin()
