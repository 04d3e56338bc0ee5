#!/usr/bin/env python3
"""Benchmark of the fake ARI's simulation step (`ari_fake_robot.simulation.Simulation.step`).

The environment step an RL agent would take, on one CPU core: the waiting-room world with 10
people present (its own, then loop walkers across the room), the robot driving a slow curve
(collisions included when it meets something), at the fake ARI's control rate (``rate_hz`` of
``config/fake_ari.yaml``, one base substep per step), with the local-grid observation computed
at every step. Printed: steps per second and the ratio to real time (simulated seconds per
wall-clock second; the goal of issue 11 is >= 1000x), then the same without the local grid,
then rl_nav's environment step with its default observation (the static map's crop instead of
the range sensor) and with the range sensor (``observation.obstacles: range_sensor``, the
ray-cast local grid), both as ratios to real time at the env's control period (0.2 s), then the
local grid alone: its numba kernels against the numpy reference (`compute_reference`), timed in
this process on the same poses, and where the time of one step goes (each part timed
separately, the same calls as `step`).

Run:  .venv/bin/python3 bench/sim_step.py [--steps 500] [--people 10]
(a sourced workspace is not needed). No asserts: it prints numbers.
"""

from __future__ import annotations

import os

from _workspace import ROOT  # noqa: E402 - first: one core, the sources on sys.path

# isort: split

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from ari_fake_robot.local_grid import LocalGridSensor  # noqa: E402
from ari_fake_robot.simulation import Simulation, SimulationConfig  # noqa: E402
from spring_common.robot_model import BaseLimits, Frames, RobotModel  # noqa: E402
from spring_common.world import World  # noqa: E402

from ari_fake_robot.config import FakeAriConfig  # noqa: E402

BRINGUP = ROOT / "src" / "spring_bringup"
FAKE_ARI = ROOT / "src" / "ari_fake_robot" / "config" / "fake_ari.yaml"


def world_with(n_people: int, seed: int = 0) -> World:
    """The waiting room with exactly ``n_people`` present: its own first, then loop walkers."""
    data = yaml.safe_load((BRINGUP / "worlds" / "waiting_room.yaml").read_text())
    keep = [p for p in data["people"] if p.get("present", True)][:n_people]
    ids = {p["id"] for p in keep}
    data["groups"] = [g for g in data.get("groups", []) if set(g["members"]) <= ids]
    data["events"] = []
    rng = np.random.default_rng(seed)
    extra = []
    for k in range(n_people - len(keep)):
        y = rng.uniform(-1.8, 3.2)
        a = [rng.uniform(-5.0, -3.0), y]
        b = [rng.uniform(0.5, 2.5), y + rng.uniform(-1.0, 1.0)]
        extra.append({"id": f"w{k}", "pose": [a[0], a[1], 0.0],
                      "motion": {"type": "waypoints", "waypoints": [b, a],
                                 "speed_mps": float(rng.uniform(0.5, 1.1)), "loop": True}})
    data["people"] = keep + extra
    return World.from_dict(data, source=f"waiting_room+{len(extra)} walkers")


def build(n_people: int) -> tuple[Simulation, float]:
    """The simulation as the fake ARI configures it, and its control rate (Hz)."""
    params = yaml.safe_load(FAKE_ARI.read_text())
    params["world_file"] = "bench"  # the world is built here
    config = FakeAriConfig.from_params(params)
    model = RobotModel.from_urdf((BRINGUP / "urdf" / "ari.urdf").read_text())
    limits = BaseLimits.from_params(yaml.safe_load((BRINGUP / "config/robot/base.yaml")
                                                   .read_text()))
    sim = Simulation(SimulationConfig.from_fake_ari(config), model, limits, Frames(),
                     world_with(n_people), seed=config.seed)
    return sim, config.rate_hz


def command(k: int) -> tuple[float, float]:
    return 0.4, 0.5 * math.sin(0.01 * k)


def run(sim: Simulation, dt: float, steps: int, grid: bool) -> float:
    """Steps per wall-clock second over ``steps`` steps (after a warm-up)."""
    sim.reset(0)
    for k in range(20):  # warm-up
        sim.step(*command(k), dt, grid=grid)
    t0 = time.perf_counter()
    for k in range(steps):
        sim.step(*command(k), dt, grid=grid)
    return steps / (time.perf_counter() - t0)


def breakdown(sim: Simulation, dt: float, steps: int) -> dict[str, float]:
    """Mean ms per step of each part of `Simulation.step`, called one by one."""
    sim.reset(0)
    parts = dict.fromkeys(("base + joints", "eyes", "camera pose (URDF chain)",
                           "people (social force)", "perception", "people -> base",
                           "observation w/o grid", "local grid"), 0.0)

    def timed(name, f, *args, **kw):
        t = time.perf_counter()
        out = f(*args, **kw)
        parts[name] += time.perf_counter() - t
        return out

    for k in range(steps):
        sim.base.command(sim.t_s, *command(k))
        collisions, dt_s = timed("base + joints", sim.advance_robot, sim.t_s + dt)
        timed("eyes", sim.step_eyes, dt_s, None)
        camera = timed("camera pose (URDF chain)", sim.camera_pose)
        t = time.perf_counter()
        sim.people.step(sim.t_s, dt_s, sim.base.pose[:2], sim.base_config.radius_m)
        parts["people (social force)"] += time.perf_counter() - t
        truth = timed("perception", sim.people.ground_truth)
        sim.perceived = timed("perception", sim.perception.observe, sim.t_s, camera, truth)
        timed("people -> base", sim._sync_people, truth)
        timed("observation w/o grid", sim._observation, collisions, False, camera, list(truth))
        timed("local grid", sim.local_grid)
    return {name: 1e3 * s / steps for name, s in parts.items()}


def env_rate(n_people: int, steps: int, obstacles: str = "static_map") -> tuple[float, float]:
    """rl_nav's `SocialNavEnv` with the given obstacle channel (``static_map``: its default,
    the static map's crop, no ray casting; ``range_sensor``: the local grid), random actions,
    resets included: (env steps/s, simulated s per wall-clock s)."""
    from rl_nav.env import SocialNavEnv
    from rl_nav.env_config import load_env_config
    from rl_nav.scenarios import ScenarioConfig

    cfg = load_env_config(None)
    cfg = dataclasses.replace(cfg, observation=dataclasses.replace(cfg.observation,
                                                                   obstacles=obstacles))
    env = SocialNavEnv("discrete", config=cfg, scenario_config=ScenarioConfig(
        n_people=(n_people, n_people), goal_weights={"pose": 1.0}))
    env.reset(seed=0)
    env.action_space.seed(0)
    t0 = time.perf_counter()
    for _ in range(steps):
        *_, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
    rate = steps / (time.perf_counter() - t0)
    return rate, rate * env.cfg.control.period_s


def grid_speedup(sim: Simulation, steps: int) -> tuple[float, float]:
    """The local grid alone on the poses and discs of a run: (ms per grid, numba kernels;
    ms per grid, numpy reference)."""
    sim.reset(0)
    states = []
    for k in range(steps):
        sim.step(*command(k), 0.02, grid=False)
        states.append((sim.base.pose, *sim.base.people_discs))
    sensor = LocalGridSensor(sim.config.local_grid, sim.world.occupancy())
    out = []
    for f in (sensor.compute, sensor.compute_reference):
        t = time.perf_counter()
        for state in states:
            f(*state)
        out.append(1e3 * (time.perf_counter() - t) / steps)
    return out[0], out[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=500)
    parser.add_argument("--people", type=int, default=10)
    args = parser.parse_args()
    t = time.perf_counter()
    sim, rate_hz = build(args.people)
    sim.local_grid()  # the kernels' first call: numba compiles them, or loads its cache
    first_s = time.perf_counter() - t
    dt = 1.0 / rate_hz
    n_people = len(sim.observe(grid=False).people)
    cells = sim.config.local_grid.cells
    print(f"cores: {sorted(os.sched_getaffinity(0))}; world {sim.world.source}, {n_people} "
          f"people present; control rate {rate_hz:g} Hz (dt {dt:g} s); local grid "
          f"{cells}x{cells}, {sim.local_grid_sensor.n_rays} rays; {args.steps} steps")
    with_grid = run(sim, dt, args.steps, grid=True)
    without = run(sim, dt, args.steps, grid=False)
    print(f"step with local grid:    {with_grid:8.1f} steps/s  = {with_grid / rate_hz:7.2f}x "
          f"real time (goal 1000x: {with_grid / rate_hz / 1000:.3f} of it)")
    print(f"step without local grid: {without:8.1f} steps/s  = {without / rate_hz:7.2f}x "
          f"real time; the grid costs {without / with_grid:.1f}x")
    env_steps, env_speed = env_rate(args.people, args.steps)
    print(f"rl_nav env step (static-map observation, 0.2 s): {env_steps:8.1f} steps/s = "
          f"{env_speed:7.2f}x real time (goal 1000x: {env_speed / 1000:.3f} of it)")
    env_steps, env_speed = env_rate(args.people, args.steps, "range_sensor")
    print(f"rl_nav env step (range-sensor local grid, 0.2 s): {env_steps:8.1f} steps/s = "
          f"{env_speed:7.2f}x real time (goal 1000x: {env_speed / 1000:.3f} of it)")
    fast, reference = grid_speedup(sim, max(args.steps // 5, 20))
    print(f"local grid alone: numba {fast:.3f} ms, numpy reference {reference:.3f} ms: "
          f"{reference / fast:.1f}x faster (same process, same poses; the simulation's build "
          f"with the kernels' first call: {first_s:.2f} s)")
    parts = breakdown(sim, dt, max(args.steps // 2, 50))
    total = sum(parts.values())
    print(f"where one step's {total:.2f} ms go:")
    for name, ms in sorted(parts.items(), key=lambda kv: -kv[1]):
        print(f"  {name:26s} {ms:7.3f} ms  {100 * ms / total:5.1f} %")


if __name__ == "__main__":
    main()
