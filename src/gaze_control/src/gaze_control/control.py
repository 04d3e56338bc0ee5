"""PID control of the head's pan and tilt, within the joint and velocity limits of the description.

The head controller takes velocity-like commands: each control tick sends one trajectory point
``q + u * horizon`` reached after ``horizon`` seconds, which moves the joint at velocity ``u`` until
the next tick replaces it (the usual streaming use of a JointTrajectory controller). ``u`` is::

    u = ff * d(setpoint)/dt + kp * e + ki * integral(e) + kd * de/dt,   e = setpoint - q

clamped to ``velocity_scale * max_velocity`` of the joint (URDF), and the commanded position is
clamped to the joint's limits, so no command ever leaves them. The feed-forward term on the
setpoint's rate lets a moving target be tracked with little lag; the integral is frozen while the
output saturates (anti-windup).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from gaze_control.geometry import HeadAngles, HeadKinematics, wrap_angle


@dataclass(frozen=True)
class PidGains:
    """Gains of one joint: kp (1/s), ki (1/s^2), kd (-), i_limit_radps (cap on the I term),
    i_zone_rad (the error is integrated only while this small: no wind-up on large moves)."""

    kp: float = 4.0
    ki: float = 0.3
    kd: float = 0.05
    i_limit_radps: float = 0.3
    i_zone_rad: float = 0.05

    def __post_init__(self) -> None:
        for name in ("kp", "ki", "kd", "i_limit_radps", "i_zone_rad"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"pid.{name}: {value!r} must be a finite number >= 0")
        if self.kp <= 0.0:
            raise ValueError(f"pid.kp: {self.kp!r} must be > 0 (the head would never move)")


class Pid:
    """One PID loop with output saturation, conditional integration and a filtered derivative."""

    def __init__(self, gains: PidGains, out_limit: float, derivative_filter: float = 0.5) -> None:
        if not out_limit > 0.0:
            raise ValueError(f"out_limit: {out_limit!r} must be > 0")
        self.gains = gains
        self.out_limit = out_limit
        self.derivative_filter = derivative_filter
        self.reset()

    def reset(self) -> None:
        self._integral = 0.0
        self._last_error: float | None = None
        self._derivative = 0.0

    def update(self, error: float, dt: float, feedforward: float = 0.0) -> float:
        """The saturated output for this error (rad) after ``dt`` seconds."""
        g = self.gains
        if self._last_error is not None and dt > 0.0:
            raw = (error - self._last_error) / dt
            a = self.derivative_filter
            self._derivative = a * self._derivative + (1.0 - a) * raw
        self._last_error = error
        i_term = g.ki * self._integral
        out = feedforward + g.kp * error + i_term + g.kd * self._derivative
        saturated = abs(out) >= self.out_limit
        # integrate only while that does not push further into saturation
        if (dt > 0.0 and g.ki > 0.0 and abs(error) <= g.i_zone_rad
                and not (saturated and out * error > 0.0)):
            self._integral += error * dt
            cap = g.i_limit_radps / g.ki
            self._integral = min(max(self._integral, -cap), cap)
        return min(max(out, -self.out_limit), self.out_limit)


@dataclass(frozen=True)
class HeadCommand:
    """One trajectory point for the head: positions (rad) reached after ``time_from_start_s``."""

    pan: float
    tilt: float
    pan_velocity: float
    tilt_velocity: float
    time_from_start_s: float


@dataclass(frozen=True)
class ControllerConfig:
    """Settings of :class:`HeadController`.

    velocity_scale: fraction (0, 1] of the URDF velocity limit the head may use.
    horizon_s: how far ahead each trajectory point lies (s), >= one control period.
    feedforward: weight [0, 1] of the setpoint's rate in the command.
    behind_margin_rad: a target within this angle of straight behind keeps the head on the side
        it is on, instead of flipping between the two pan limits.
    """

    pan: PidGains = PidGains()
    tilt: PidGains = PidGains()
    velocity_scale: float = 0.6
    horizon_s: float = 0.2
    feedforward: float = 1.0
    behind_margin_rad: float = 0.35

    def __post_init__(self) -> None:
        if not (0.0 < self.velocity_scale <= 1.0):
            raise ValueError(f"velocity_scale: {self.velocity_scale!r} must be in (0, 1]")
        if not (math.isfinite(self.horizon_s) and self.horizon_s > 0.0):
            raise ValueError(f"horizon_s: {self.horizon_s!r} must be a finite number > 0")
        if not (0.0 <= self.feedforward <= 1.0):
            raise ValueError(f"feedforward: {self.feedforward!r} must be in [0, 1]")
        if not (0.0 <= self.behind_margin_rad < math.pi / 2):
            raise ValueError(f"behind_margin_rad: {self.behind_margin_rad!r} must be in [0, pi/2)")


class HeadController:
    """Two PIDs (pan, tilt) turning an ideal head pose into commands within the head's limits."""

    def __init__(self, kinematics: HeadKinematics, config: ControllerConfig) -> None:
        self.kin = kinematics
        self.config = config
        self.max_pan_velocity = config.velocity_scale * kinematics.pan.max_velocity
        self.max_tilt_velocity = config.velocity_scale * kinematics.tilt.max_velocity
        for joint, vmax in ((kinematics.pan, self.max_pan_velocity),
                            (kinematics.tilt, self.max_tilt_velocity)):
            if not (math.isfinite(vmax) and vmax > 0.0):
                raise ValueError(f"joint '{joint.name}' needs a finite velocity limit in the URDF")
        self._pan_pid = Pid(config.pan, self.max_pan_velocity)
        self._tilt_pid = Pid(config.tilt, self.max_tilt_velocity)
        self.reset()

    def reset(self) -> None:
        """Forget integral, derivative and the setpoint history (a new target)."""
        self._pan_pid.reset()
        self._tilt_pid.reset()
        self._last_setpoint: HeadAngles | None = None
        self._rate = (0.0, 0.0)

    def setpoint(self, ideal: HeadAngles, current: HeadAngles) -> HeadAngles:
        """The reachable pose to aim at for an ideal one (pan wrapped, limits applied)."""
        pan = wrap_angle(ideal.pan)
        if math.pi - abs(pan) < self.config.behind_margin_rad and current.pan * pan < 0.0:
            pan = math.copysign(abs(pan), current.pan)  # nearly behind: stay on this side
        return self.kin.clamp(pan, ideal.tilt)

    def hold(self, current: HeadAngles) -> HeadCommand:
        """A command that stops the head where it is (sent when a goal ends)."""
        return HeadCommand(current.pan, current.tilt, 0.0, 0.0, self.config.horizon_s)

    def step(self, ideal: HeadAngles, current: HeadAngles, dt: float) -> HeadCommand:
        """The command for this tick, toward ``ideal`` from the measured ``current`` pose."""
        target = self.setpoint(ideal, current)
        ff_pan = ff_tilt = 0.0
        if self._last_setpoint is not None and dt > 0.0:
            rate_pan = (target.pan - self._last_setpoint.pan) / dt
            rate_tilt = (target.tilt - self._last_setpoint.tilt) / dt
            # low-pass: setpoints come from noisy TF; jumps (new targets) are not rates to follow
            self._rate = (0.7 * self._rate[0] + 0.3 * rate_pan,
                          0.7 * self._rate[1] + 0.3 * rate_tilt)
            ff_pan, ff_tilt = (self.config.feedforward * r for r in self._rate)
        self._last_setpoint = target
        u_pan = self._pan_pid.update(target.pan - current.pan, dt, ff_pan)
        u_tilt = self._tilt_pid.update(target.tilt - current.tilt, dt, ff_tilt)
        h = self.config.horizon_s
        pan = self.kin.pan.clamp(current.pan + u_pan * h)
        tilt = self.kin.tilt.clamp(current.tilt + u_tilt * h)
        return HeadCommand(pan, tilt, (pan - current.pan) / h, (tilt - current.tilt) / h, h)


class SimulatedHead:
    """A head following streamed trajectory points, like the fake ARI's controller (for tests).

    Each command is followed at constant velocity toward its point, capped by the joint's velocity
    limit and its position limits; ``delay_steps`` ticks of transport delay model the loop
    through ROS (command -> controller -> /joint_states).
    """

    def __init__(self, kinematics: HeadKinematics, pan: float = 0.0, tilt: float = 0.0,
                 delay_steps: int = 1) -> None:
        self.kin = kinematics
        self.pan, self.tilt = pan, tilt
        self._queue: list[HeadCommand | None] = [None] * delay_steps
        self._active: HeadCommand | None = None
        self._active_left_s = 0.0

    @property
    def angles(self) -> HeadAngles:
        return HeadAngles(self.pan, self.tilt)

    def command(self, cmd: HeadCommand | None) -> None:
        self._queue.append(cmd)

    def advance(self, dt: float) -> None:
        cmd = self._queue.pop(0) if self._queue else None
        if cmd is not None:
            self._active, self._active_left_s = cmd, cmd.time_from_start_s
        if self._active is None or self._active_left_s <= 0.0:
            return
        frac = min(dt / self._active_left_s, 1.0)
        for name, joint in (("pan", self.kin.pan), ("tilt", self.kin.tilt)):
            now, goal = getattr(self, name), getattr(self._active, name)
            step = max(min((goal - now) * frac, joint.max_velocity * dt), -joint.max_velocity * dt)
            setattr(self, name, joint.clamp(now + step))
        self._active_left_s -= dt
