"""The perception nodes' parameters (``config/perception.yaml``), read once and validated.

Their ROS4HRI namespace and output topic names are not here: the nodes take them from the
learned estimators' parameters (``config/estimators.yaml``, ``ros_estimators.read_topics``), so
that publisher and subscribers share one name. ``OUTPUTS``: which of those topics each node
publishes."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .config import dataclass_from_mapping
from .online import OnlineConfig

PACKAGE_DIR = Path(__file__).resolve().parents[2]
MODELS = ("willingness", "engagement", "addressee")
# per node, the keys of ``estimators.TOPICS`` it publishes on (per person)
OUTPUTS = {"willingness": ("willingness_topic",),
           "engagement": ("engagement_value_topic", "engagement_level_topic"),
           "addressee": ("addressee_topic",)}
# keys this file had, now in config/estimators.yaml (one source for nodes and estimators)
MOVED = ("hri_ns", "engagement_level_topic")


def shipped_checkpoint(name: str) -> Path:
    """Where the trained ``name`` network ships: ``models/<name>.pt`` of this package."""
    return PACKAGE_DIR / "models" / f"{name}.pt"


@dataclass(frozen=True)
class NodeConfig:
    """One perception node's settings; defaults documented in ``config/perception.yaml``."""

    model: str = "willingness"
    checkpoint: str = ""  # "" = the shipped models/<model>.pt
    image_topic: str = "/head_front_camera/color/image_raw"
    tick_hz: float = 20.0
    torch_threads: int = 1
    warn_every_s: float = 10.0
    retry_checkpoint_s: float = 10.0
    online: OnlineConfig = field(default_factory=OnlineConfig)

    def __post_init__(self) -> None:
        if self.model not in MODELS:
            raise ValueError(f"perception.model: {self.model!r} must be one of {MODELS}")
        if not isinstance(self.image_topic, str) or not self.image_topic.startswith("/"):
            raise ValueError(f"perception.image_topic: {self.image_topic!r} must be an "
                             "absolute topic name")
        for name in ("tick_hz", "warn_every_s", "retry_checkpoint_s"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                    math.isfinite(v) and v > 0):
                raise ValueError(f"perception.{name}: {v!r} must be a finite number > 0")
        if isinstance(self.torch_threads, bool) or not isinstance(self.torch_threads, int) or (
                self.torch_threads < 1):
            raise ValueError(f"perception.torch_threads: {self.torch_threads!r} must be >= 1")

    @property
    def checkpoint_path(self) -> Path:
        return Path(self.checkpoint) if self.checkpoint else shipped_checkpoint(self.model)

    @classmethod
    def from_params(cls, params: Mapping[str, Any]) -> NodeConfig:
        """From the node's private parameters; an unknown one is an error naming it."""
        values = dict(params)
        for key in MOVED:
            if key in values:
                raise ValueError(f"perception.{key}: set it in config/estimators.yaml "
                                 f"(/social_perception/learned_estimators/{key}), where the "
                                 "nodes and the learned estimators read it")
        values["online"] = OnlineConfig.from_dict(values.get("online"))
        return dataclass_from_mapping(cls, "perception", values)
