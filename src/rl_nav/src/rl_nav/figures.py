"""Figures of recorded episodes (matplotlib, Agg backend: no display needed).

`comparison_figure(world, records, rows, path)` writes one PNG: on the left, one episode of
every controller over the map (walls as lines, furniture filled, the people's true tracks dotted
with a grey dot where each started, the robot's path solid, start triangle, goal star, the MPC's
global path dashed grey), as the seed's figure 3.6 shows MPC and RL on one scene; on the right,
the distributions of six metrics over all episodes, one box per controller (the dots are the
episodes).

Example::

    comparison_figure(scenario.world, {"mpc": rec_mpc, "policy": rec_rl},
                      {"mpc": rows_mpc, "policy": rows_rl}, "compare.png")
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402 - after the backend
import numpy as np  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402
from spring_common.world import World  # noqa: E402

COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:purple")
DISTRIBUTIONS = (
    ("time_to_goal_s", "time to goal (s)"),
    ("path_length_m", "path length (m)"),
    ("path_irregularity_rad_per_m", "path irregularity (rad/m)"),
    ("min_distance_people_m", "min distance to people, edge (m)"),
    ("personal_time_s", "time in personal space (s)"),
    ("jerk_linear_mps3", "mean linear jerk (m/s^3)"),
)


def draw_world(ax: Any, world: World) -> None:
    """Walls (thick lines) and furniture (filled polygons), equal axes in metres."""
    for obstacle in world.obstacles:
        ax.add_patch(Polygon(obstacle.polygon, closed=True, facecolor="burlywood",
                             edgecolor="saddlebrown", lw=0.8))
    for wall in world.walls:
        pts = np.asarray(wall.points)
        ax.plot(pts[:, 0], pts[:, 1], color="black", lw=2.5, solid_capstyle="butt")
    x0, y0, x1, y1 = world.bounds
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


def draw_episode(ax: Any, record: Any, colour: str, label: str) -> None:
    """One record: the people's tracks (dotted), the robot's path, start and end."""
    people = np.asarray(record.people_xy, float)
    for k in range(people.shape[1]):
        track = people[:, k]
        ax.plot(track[:, 0], track[:, 1], ":", color=colour, lw=1.0, alpha=0.6)
        first = track[np.isfinite(track[:, 0])][:1]
        if len(first):
            ax.plot(first[0, 0], first[0, 1], "o", color="dimgrey", ms=5)  # the same for all
    xy = np.asarray(record.poses, float)[:, :2]
    ax.plot(xy[:, 0], xy[:, 1], "-", color=colour, lw=2.0,
            label=f"{label}: {record.outcome}, {record.t_s[-1] - record.t_s[0]:.1f} s")
    ax.plot(xy[-1, 0], xy[-1, 1], "s", color=colour, ms=6)


def comparison_figure(world: World, records: Mapping[str, Any],
                      rows: Mapping[str, Sequence[Mapping[str, float]]], path: str | Path,
                      title: str = "") -> Path:
    """Write the PNG described in the module docstring; returns its path."""
    fig = plt.figure(figsize=(16, 8), layout="constrained")
    grid = fig.add_gridspec(3, 4)
    ax = fig.add_subplot(grid[:, :2])
    draw_world(ax, world)
    first = next(iter(records.values()))
    if len(first.global_path) > 1:
        gp = np.asarray(first.global_path)
        ax.plot(gp[:, 0], gp[:, 1], "--", color="grey", lw=1.0, label="global path")
    for k, (name, record) in enumerate(records.items()):
        colour = COLOURS[k % len(COLOURS)]
        draw_episode(ax, record, colour, name)
    sx, sy, syaw = first.poses[0]
    ax.plot(sx, sy, "^", color="black", ms=10, label="start")
    ax.arrow(sx, sy, 0.4 * math.cos(syaw), 0.4 * math.sin(syaw), width=0.02, color="black")
    ax.plot(first.goal[0], first.goal[1], "*", color="gold", mec="black", ms=16, label="goal")
    ax.legend(loc="best", fontsize=8)
    ax.set_title(title or f"scenario {first.scenario_seed}: robot paths (solid), "
                 "people (dotted, dot = start)")
    names = list(rows)
    for i, (key, label) in enumerate(DISTRIBUTIONS):
        sub = fig.add_subplot(grid[i // 2, 2 + i % 2])
        data = [[r[key] for r in rows[n] if math.isfinite(r[key])] for n in names]
        positions = [k for k, d in enumerate(data) if d]
        if positions:
            sub.boxplot([data[k] for k in positions], positions=positions, widths=0.5)
        else:
            sub.text(0.5, 0.5, "no episode defines it", ha="center", va="center",
                     transform=sub.transAxes, color="grey")
            sub.set_yticks([])
        for k, d in enumerate(data):
            jitter = np.linspace(-0.12, 0.12, len(d)) if len(d) > 1 else np.zeros(len(d))
            sub.plot(k + jitter, d, ".", color=COLOURS[k % len(COLOURS)], alpha=0.6)
        sub.set_xticks(range(len(names)), names)
        sub.set_xlim(-0.6, len(names) - 0.4)
        sub.set_title(label, fontsize=9)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
