"""Parameters of the monitor node (config/monitor.yaml), read once and validated."""

from __future__ import annotations

import ipaddress
import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any


@dataclass(frozen=True)
class MonitorConfig:
    """What the monitor serves, where, and how often.

    Binding to anything but a loopback address exposes the page (and, with the token, the
    overrides) to the network: it takes setting ``host`` explicitly.
    """

    host: str = "127.0.0.1"  # interface to bind; 0.0.0.0 for all (explicit choice)
    port: int = 8090  # TCP port; 0 picks a free one (tests)
    port_fallback: bool = True  # the port is taken: bind a free one instead (its URL is shown)
    token: str = ""  # read and override token; empty: SPRING_MONITOR_TOKEN or a random one
    allowed_hosts: tuple[str, ...] = ()  # more Host header values accepted ("name[:port]")
    max_event_streams: int = 8  # event streams (open pages) served at once; more get 503
    scene_rate_hz: float = 10.0  # how often robot, gaze and people are sampled
    push_period_s: float = 0.1  # SSE: changes are batched at most this long
    keepalive_s: float = 10.0  # SSE: a comment line this often keeps proxies and clients awake
    max_explanations: int = 50  # interaction-state explanations kept (newest first)
    max_utterances: int = 50  # utterances kept per conversation and for the robot
    max_overrides: int = 20  # override outcomes kept (newest first)
    call_timeout_s: float = 5.0  # how long an override waits for the manager's service
    stale_after_s: float = 1.0  # a robot or gaze transform older than this is not drawn (s)
    manager_timeout_s: float = 3.0  # no plan status for this long: the manager is disconnected
    plans_dir: str = ""  # plan files, to show every place of a net; "": the package's plans/
    interaction_plan: str = "approach_and_greet"  # what "start interaction" starts
    conversation_plan: str = "approach_and_greet"  # what "start conversation" starts
    person_argument: str = "target"  # the plans' argument that takes the person id
    nav_goal_topic: str = "/social_mpc/goal"  # navigation goal (geometry_msgs/PoseStamped)
    nav_path_topic: str = "/social_mpc/path"  # planned path (nav_msgs/Path); empty: no goal
    perception_stale_after_s: float = 2.0  # a learned network's output older than this: stale (s)

    def __post_init__(self) -> None:
        def bad(name: str, allowed: str) -> ValueError:
            return ValueError(f"monitor: parameter {name}={getattr(self, name)!r}: {allowed}")

        try:
            ipaddress.ip_address(self.host)
        except ValueError:
            if self.host != "localhost":
                raise bad(
                    "host", "must be an IP address (127.0.0.1, 0.0.0.0, ...) or localhost"
                ) from None
        if not isinstance(self.port, int) or not 0 <= self.port <= 65535:
            raise bad("port", "must be an integer in [0, 65535]")
        if not isinstance(self.port_fallback, bool):
            raise bad("port_fallback", "must be true or false")
        if not isinstance(self.allowed_hosts, tuple) or not all(
            isinstance(h, str) and h and not any(c.isspace() or c in "/@" for c in h)
            for h in self.allowed_hosts
        ):
            raise bad("allowed_hosts", "must be a list of host names, each 'name' or 'name:port'")
        if (
            not isinstance(self.max_event_streams, int)
            or isinstance(self.max_event_streams, bool)
            or self.max_event_streams < 1
        ):
            raise bad("max_event_streams", "must be an integer >= 1")
        if not isinstance(self.token, str) or (self.token and len(self.token) < 8):
            raise bad("token", "must be empty (a random one) or a string of at least 8 characters")
        for name in (
            "scene_rate_hz",
            "push_period_s",
            "keepalive_s",
            "call_timeout_s",
            "stale_after_s",
            "manager_timeout_s",
            "perception_stale_after_s",
        ):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise bad(name, "must be a finite number > 0")
        for name in (
            "nav_goal_topic",
            "nav_path_topic",
            "interaction_plan",
            "conversation_plan",
            "person_argument",
        ):
            if not isinstance(getattr(self, name), str) or not getattr(self, name):
                raise bad(name, "must be a non-empty string")
        if not isinstance(self.plans_dir, str):
            raise bad("plans_dir", "must be a folder path or empty")
        for name in ("max_explanations", "max_utterances", "max_overrides"):
            v = getattr(self, name)
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise bad(name, "must be an integer >= 1")

    @property
    def loopback(self) -> bool:
        return self.host == "localhost" or ipaddress.ip_address(self.host).is_loopback

    @classmethod
    def from_params(cls, params: Mapping[str, Any] | None) -> MonitorConfig:
        """From the node's private parameters; unknown names are refused (typos)."""
        params = dict(params or {})
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(params) - known)
        if unknown:
            raise ValueError(f"monitor: unknown parameters {unknown}; known: {sorted(known)}")
        if "port" in params and isinstance(params["port"], float) and params["port"].is_integer():
            params["port"] = int(params["port"])
        if isinstance(params.get("allowed_hosts"), list):
            params["allowed_hosts"] = tuple(params["allowed_hosts"])
        return cls(**params)
