#!/usr/bin/env python3
"""The co-speech action server (/behaviour/co_speech): speech with generated gestures."""

import rospy
import torch
from gesture_generation.co_speech.retarget import RetargetConfig
from gesture_generation.co_speech.service import CoSpeech, CoSpeechConfig
from gesture_generation.ros_co_speech import CoSpeechServer, ServerConfig
from spring_common.ros_node import init_node
from spring_common.ros_ownership import ClaimsListener
from spring_common.ros_robot import load_robot_model


def main() -> None:
    init_node("co_speech_server")
    params = rospy.get_param("~", {})
    torch.set_num_threads(int(params.pop("torch_threads", 1)))
    core_keys = [k for k in list(params) if k in CoSpeechConfig.__dataclass_fields__]
    core_cfg = CoSpeechConfig(**{k: params.pop(k) for k in core_keys})
    if not core_cfg.checkpoint:
        core_cfg = CoSpeechConfig(**{**core_cfg.__dict__, "checkpoint": CoSpeechConfig.checkpoint})
    retarget = RetargetConfig(**params.pop("retarget", {}))
    server_cfg = ServerConfig(
        **{k: tuple(v) if isinstance(v, list) else v for k, v in params.items()}
    )
    core = CoSpeech(core_cfg, load_robot_model(), retarget=retarget)
    server = CoSpeechServer(server_cfg, core, ClaimsListener())
    server.start()
    rospy.loginfo(
        "co_speech: %s ready (%s, %d styles, audio: %s)",
        server_cfg.action,
        core_cfg.checkpoint,
        core.n_styles,
        " ".join(server.player) or "none, timed only",
    )
    rospy.spin()


if __name__ == "__main__":
    main()
