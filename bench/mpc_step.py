#!/usr/bin/env python3
"""Benchmark of the social MPC's control step: SLSQP + jax solvers vs the fast (jitted) solver.

The same closed-loop scenario for every solver, in one process, on one CPU core: the waiting-room
world, the robot crossing the room from its west side to the doorway, with 5, 10 and 20 people
(the world's people, then extra walkers looping across the room), simulated by the fake ARI's
people model (social force, F-formation for the group), and the fake ARI's /slam/grid_map sensor
(`ari_fake_robot.local_grid`, not timed: it is the robot's) giving the dynamic obstacles.

Two times per step:
- ``solve``: the social cost update (people and groups packed, the reference's numpy grid and
  people disks) + the solve, as before;
- ``control step``: everything the node does for one command, with the same core functions: the
  map update (`maps.map_window`, `maps.dynamic_obstacles`, `maps.mpc_obstacles`; the node runs
  it at ``map_rate_hz``, here at every step: an upper bound) and `Navigator.step` (the window
  cut, the global path replanned every ``replan_period_s``, waypoints, packing, the solve, the
  safety checks).

Printed per solver and people count: medians and p95 of both, closed-loop cost (the true stage
cost of the executed steps, people where they really were), path length, time to the goal,
closest distance to a person; then per people count the like-for-like ratios against
``slsqp-pred`` (SLSQP on exactly the fast solver's objective, predicted people):
``speed-up: X`` (solve) and ``control-step speed-up: Y``; and, for information, the ratio against
``reference`` (SPRING's method, which optimises another objective: people where they are now).

Run:  .venv/bin/python3 bench/mpc_step.py [--people 5 10 20]   (a sourced workspace is not needed)
No asserts: it prints numbers.
"""

from __future__ import annotations

import os

# One CPU core, single-threaded XLA: set before jax is imported.
os.environ.setdefault("XLA_FLAGS",
                      "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1")
from _workspace import ROOT  # noqa: E402 - first: one core, the sources on sys.path

# isort: split

import argparse  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402

import numpy as np  # noqa: E402
import yaml  # noqa: E402
from ari_fake_robot.local_grid import LocalGridConfig, LocalGridSensor  # noqa: E402
from ari_fake_robot.people_sim import PeopleSimulation  # noqa: E402
from social_mpc_nav.grid import Grid  # noqa: E402
from social_mpc_nav.model import step as unicycle_step  # noqa: E402
from social_mpc_nav.mpc import StageCost  # noqa: E402
from social_mpc_nav.navigator import Goal, Mode, Navigator, Observation, Target  # noqa: E402
from social_mpc_nav.social import GroupState, PersonState, pack_groups, pack_people  # noqa: E402
from spring_common.people import Posture  # noqa: E402
from spring_common.robot_model import BaseLimits, RobotModel  # noqa: E402
from spring_common.world import World  # noqa: E402

from social_mpc_nav import maps  # noqa: E402
from social_mpc_nav.config import NavConfig, RobotBounds  # noqa: E402

BRINGUP = ROOT / "src" / "spring_bringup"
START = (-5.0, 1.0, 0.0)
GOAL = (3.2, 0.0, 0.0)  # the doorway ("entrance")
DT = 0.1  # control period (s), the node's default 10 Hz
MAX_STEPS = 450
PERSON_RADIUS_M = 0.25  # people's discs for the simulated /slam/grid_map


def robot_bounds() -> RobotBounds:
    model = RobotModel.from_urdf((BRINGUP / "urdf" / "ari.urdf").read_text())
    base_yaml = (BRINGUP / "config/robot/base.yaml").read_text()
    limits = BaseLimits.from_params(yaml.safe_load(base_yaml))
    return RobotBounds.from_robot(limits, model.base_radius_m)


def world_with(n_people: int, seed: int = 0) -> World:
    """The waiting room with exactly ``n_people`` present: its own first, then loop walkers."""
    data = yaml.safe_load((BRINGUP / "worlds" / "waiting_room.yaml").read_text())
    present = [p for p in data["people"] if p.get("present", True)]
    keep = present[:n_people]
    ids = {p["id"] for p in keep}
    data["groups"] = [g for g in data.get("groups", []) if set(g["members"]) <= ids]
    data["events"] = []
    rng = np.random.default_rng(seed)
    extra = []
    for k in range(n_people - len(keep)):
        y = rng.uniform(-1.8, 3.2)
        x0, x1 = rng.uniform(-5.0, -3.0), rng.uniform(0.5, 2.5)
        a, b = ([x0, y], [x1, y + rng.uniform(-1.0, 1.0)])
        if k % 2:
            a, b = b, a
        extra.append({"id": f"w{k}", "pose": [a[0], a[1], 0.0],
                      "motion": {"type": "waypoints", "waypoints": [b, a],
                                 "speed_mps": float(rng.uniform(0.5, 1.1)), "loop": True}})
    data["people"] = keep + extra
    return World.from_dict(data, source=f"waiting_room+{len(extra)} walkers")


def observe(sim: PeopleSimulation) -> tuple[dict[str, PersonState], dict[str, tuple[str, ...]]]:
    people = {p.id: PersonState(p.x, p.y, p.yaw, p.vx, p.vy, 0.0, p.posture == Posture.SITTING,
                                p.id) for p in sim.ground_truth()}
    return people, {g: tuple(m) for g, m in sim.groups().items()}


SOLVERS = {  # name -> MpcParams overrides
    "reference": {"solver": "reference", "reference_social": "grid"},
    "slsqp-pred": {"solver": "reference", "reference_social": "predicted"},
    "fast": {"solver": "fast"},
}


def groups_of(people: dict[str, PersonState],
              groups: dict[str, tuple[str, ...]]) -> list[GroupState]:
    return [GroupState.from_members(g, [people[m] for m in ms if m in people])
            for g, ms in groups.items() if any(m in people for m in ms)]


def run(solver: str, n_people: int, bounds: RobotBounds) -> dict:
    """One closed-loop run; times the solve (with the social cost update) and the control step
    (map update + `Navigator.step`)."""
    base = NavConfig()
    cfg = replace(base, mpc=replace(base.mpc, **SOLVERS[solver]))
    world = world_with(n_people)
    occ = world.occupancy()
    mask = Grid(occ.data >= 50, occ.origin_x, occ.origin_y, occ.resolution_m)
    margin = bounds.radius_m + cfg.mpc.inflation_m
    obstacles = maps.static_obstacles(mask, margin)  # the node's, on every /map
    sensor = LocalGridSensor(LocalGridConfig(), occ)
    lcfg = sensor.config

    def map_update(pose, people) -> Grid:
        """The node's map update (``SocialMpcNode._update_maps`` without ROS): F_obs of the
        static and the /slam/grid_map's dynamic obstacles, for the MPC."""
        win = maps.map_window(mask, pose[0], pose[1], cfg.mpc.window_m)
        dyn = maps.dynamic_obstacles(local[0], pose, win, people.values())
        return maps.mpc_obstacles(obstacles, win, dyn, margin)

    def sense(pose, people) -> None:
        """The fake ARI's /slam/grid_map at ``pose`` (robot-centric, base frame)."""
        xy = np.array([(p.x, p.y) for p in people.values()]).reshape(-1, 2)
        data = sensor.compute(tuple(pose), xy, np.full(len(xy), PERSON_RADIUS_M))
        local[0] = Grid(data, lcfg.origin, lcfg.origin, lcfg.resolution_m)

    local: list[Grid | None] = [None]
    nav = Navigator(cfg, bounds)
    stage = StageCost(cfg.mpc, cfg.social, bounds, cfg.modes.intimate_radius_m)
    sim = PeopleSimulation(world, rng=np.random.default_rng(0))
    clock = [0.0]

    def timed(f):
        def wrapper(*a, **k):
            t0 = time.perf_counter()
            out = f(*a, **k)
            clock[0] += time.perf_counter() - t0
            return out
        return wrapper

    nav.controller.control = timed(nav.controller.control)  # packing people/groups + solve
    state = np.array(START)
    goal = Goal(Target.POSE, Mode.GO_TO, pose=GOAL)
    people, groups = observe(sim)
    sense(state, people)
    obs = Observation(0.0, tuple(state), people, groups, mask, map_update(tuple(state), people))
    rejected = nav.start(goal, obs)
    if rejected is not None:
        raise RuntimeError(f"scenario goal rejected: {rejected.message}")
    nav.step(obs)  # compiles the jitted functions outside the measurement
    nav.start(goal, obs)
    step_times, control_times, cost, length, min_person = [], [], 0.0, 0.0, math.inf
    outcome, t_end = None, math.nan
    goal_vec = np.array([*GOAL, 1.0])
    for k in range(MAX_STEPS):
        t = k * DT
        people, groups = observe(sim)
        sense(state, people)
        u_prev = nav.u_prev.copy()
        clock[0] = 0.0
        t0 = time.perf_counter()
        obs = Observation(t, tuple(state), people, groups, mask,
                          map_update(tuple(state), people))
        cmd = nav.step(obs)
        whole = time.perf_counter() - t0
        if cmd.phase == "moving":
            step_times.append(clock[0])
            control_times.append(whole)
        u = np.array([cmd.v, cmd.omega])
        cost += stage(state, u, u_prev, goal_vec, pack_people(list(people.values()), 64),
                      pack_groups(groups_of(people, groups), 16), obstacles)
        nxt = unicycle_step(state, u, DT)
        length += float(np.hypot(*(nxt[:2] - state[:2])))
        state = nxt
        sim.step(t + DT, DT, robot_xy=state[:2], robot_radius_m=bounds.radius_m)
        for p in people.values():
            min_person = min(min_person, math.hypot(p.x - state[0], p.y - state[1]))
        if cmd.outcome is not None:
            outcome, t_end = cmd.outcome, t + DT
            break
    times = np.array(step_times) * 1e3
    whole = np.array(control_times) * 1e3
    return {"median_ms": float(np.median(times)), "p95_ms": float(np.percentile(times, 95)),
            "control_median_ms": float(np.median(whole)),
            "control_p95_ms": float(np.percentile(whole, 95)),
            "cost": cost, "length_m": length, "time_s": t_end,
            "status": outcome.status.name if outcome else "NOT_DONE", "min_person_m": min_person,
            "steps": len(times)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--people", type=int, nargs="+", default=[5, 10, 20])
    parser.add_argument("--solvers", nargs="+", default=list(SOLVERS), choices=list(SOLVERS))
    args = parser.parse_args()
    bounds = robot_bounds()
    print(f"cores: {sorted(os.sched_getaffinity(0))}; XLA_FLAGS={os.environ['XLA_FLAGS']}; "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"scenario: waiting_room, robot {START} -> {GOAL}, control period {DT} s; "
          "reference = SLSQP + jax on the numpy social grid, slsqp-pred = SLSQP + jax on the fast "
          "solver's objective, fast = jitted projected gradient")
    for n in args.people:
        res = {s: run(s, n, bounds) for s in args.solvers}
        for s, r in res.items():
            print(f"{n:2d} people  {s:10s}  solve median {r['median_ms']:7.2f} ms  p95 "
                  f"{r['p95_ms']:7.2f} ms  control step median {r['control_median_ms']:7.2f} ms "
                  f" p95 {r['control_p95_ms']:7.2f} ms  closed-loop cost {r['cost']:8.1f}  path "
                  f"{r['length_m']:5.2f} m  time {r['time_s']:5.1f} s  closest person "
                  f"{r['min_person_m']:.2f} m  {r['status']} ({r['steps']} steps)")
        fast = res.get("fast")
        if fast and "slsqp-pred" in res:  # like for like: the same objective
            ref = res["slsqp-pred"]
            print(f"{n:2d} people  closed-loop cost fast/slsqp-pred: "
                  f"{fast['cost'] / ref['cost']:.3f}")
            print(f"speed-up: {ref['median_ms'] / fast['median_ms']:.1f} (solve, slsqp-pred / "
                  f"fast, {n} people)")
            whole = ref["control_median_ms"] / fast["control_median_ms"]
            print(f"control-step speed-up: {whole:.1f} (map update + window + plan + solve, "
                  f"slsqp-pred / fast, {n} people)")
        if fast and "reference" in res:  # another objective (people now): for information
            ref = res["reference"]
            print(f"{n:2d} people  vs reference (people now, another objective): solve "
                  f"{ref['median_ms'] / fast['median_ms']:.1f}x, control step "
                  f"{ref['control_median_ms'] / fast['control_median_ms']:.1f}x, closed-loop "
                  f"cost fast/reference {fast['cost'] / ref['cost']:.3f}")


if __name__ == "__main__":
    main()
