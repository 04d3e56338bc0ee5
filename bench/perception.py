#!/usr/bin/env python3
"""Benchmark of social_perception's three nodes' per-frame work, five people in view, one core.

The head camera's scene of ``bench/camera.py`` (five people in view: two standing, one seated,
one walking across, one waving), rendered by the fake ARI at ``config/fake_ari.yaml``'s camera
settings. Per frame, each node's work as it runs online (`social_perception.online`,
`social_perception.inference`): the image's bytes to an array, the frame's ROIs to person views,
the inputs prepared as the data set does, and the network (untrained weights: the same cost as
trained ones), torch on one thread. The addressee node runs for one speaker (issue 13: per
speaking person; one speaks at a time). Printed: ms per frame, the share of one core at the
camera's ``rate_hz`` (5 Hz), and the rate each node, and all three together, could keep, against
the camera's own render in the same process (the baseline). Goal (issue 13): all three together
at 10 Hz or more on one core, with margin.

Run:  .venv/bin/python3 bench/perception.py [--frames 100]
(a sourced workspace is not needed). No asserts: it prints numbers.
"""

from __future__ import annotations

from _workspace import ROOT  # noqa: E402, F401 - first: one core, the sources on sys.path

# isort: split

import argparse  # noqa: E402
import os  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import torch  # noqa: E402
from camera import build  # noqa: E402 - the same five people in view
from social_perception.dataset_config import load_dataset_config  # noqa: E402
from social_perception.inference import (  # noqa: E402
    AddresseeRunner,
    EngagementRunner,
    WillingnessRunner,
)
from social_perception.online import Frame, IdMap, OnlineConfig, person_views  # noqa: E402

from social_perception.models import build_model  # noqa: E402


def online_frame(cam_frame) -> Frame:
    """The frame as a node assembles it from messages: bytes -> array, float32 ROIs."""
    data = cam_frame.image.tobytes()
    h, w = cam_frame.image.shape[:2]
    frame = Frame(cam_frame.t_s, np.frombuffer(data, np.uint8).reshape(h, w, 3).copy())
    for v in cam_frame.views:
        if v.visible and v.body_roi is not None:
            b = v.body_roi
            frame.bodies[v.person_id] = tuple(np.float32([b.xmin, b.ymin, b.xmax, b.ymax]))
            frame.skeletons[v.person_id] = v.keypoints.astype(np.float32)
            if v.face_roi is not None:
                f = v.face_roi
                frame.faces[v.person_id] = tuple(np.float32([f.xmin, f.ymin, f.xmax, f.ymax]))
    return frame


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=100)
    args = parser.parse_args()
    torch.set_num_threads(1)
    sim, config = build()
    cam = config.camera
    period_ms = 1e3 / cam.rate_hz
    online = OnlineConfig()
    min_px = load_dataset_config().sampling.min_body_px
    ids = IdMap()
    frames = []
    render_s = 0.0
    for _ in range(args.frames + 10):
        sim.t_s += 1.0 / cam.rate_hz
        sim.step_people(sim.t_s, 1.0 / cam.rate_hz, sim.t_s)
        sim.sync_people()
        t0 = time.perf_counter()
        cam_frame = sim.camera_frame()
        render_s += time.perf_counter() - t0
        frames.append(online_frame(cam_frame))
    render_ms = 1e3 * render_s / len(frames)
    for pid in {p for f in frames for p in f.bodies}:
        ids.set(pid, "body", pid)
        ids.set(pid, "face", pid)
    seen = sorted(p for p, v in person_views(frames[-1], ids, min_px)[0].items() if v.seen)
    speaker = {seen[0]} if seen else set()
    print(f"cores: {sorted(os.sched_getaffinity(0))}; torch threads {torch.get_num_threads()}; "
          f"camera {cam.width_px}x{cam.height_px} at {cam.rate_hz:g} Hz; {len(seen)} people seen "
          f"({', '.join(seen)}); addressee for {sorted(speaker)}; {args.frames} frames")
    will = WillingnessRunner(build_model("willingness").eval())
    eng = EngagementRunner(build_model("engagement").eval(), online)
    addr = AddresseeRunner(build_model("addressee").eval(), online)
    steps = {
        "willingness": lambda f, v: will.step(f, v),
        "engagement": lambda f, v: eng.step(f.stamp, f, v),
        "addressee": lambda f, v: addr.step(f.stamp, f, v, speaker),
    }
    def node(step, f: Frame) -> None:  # one node's work on one frame, from the message's bytes
        image = np.frombuffer(f.image.tobytes(), np.uint8).reshape(f.image.shape)
        frame = Frame(f.stamp, image, f.bodies, f.skeletons, f.faces)
        step(frame, person_views(frame, ids, min_px)[0])

    cost = {}
    for name, step in steps.items():
        for f in frames[:10]:  # warm-up; the windows fill
            node(step, f)
        t0 = time.perf_counter()
        for f in frames[10:]:
            node(step, f)
        cost[name] = 1e3 * (time.perf_counter() - t0) / args.frames
    print(f"camera render (baseline): {render_ms:7.2f} ms/frame = {render_ms / period_ms:.3f} "
          f"of one core at {cam.rate_hz:g} Hz")
    for name, ms in cost.items():
        print(f"{name + ' node:':26s}{ms:7.2f} ms/frame = {ms / period_ms:.3f} of one core at "
              f"{cam.rate_hz:g} Hz; up to {1e3 / ms:5.1f} Hz; {ms / render_ms:.2f}x the render")
    total = sum(cost.values())
    print(f"{'all three:':26s}{total:7.2f} ms/frame = {total / period_ms:.3f} of one core at "
          f"{cam.rate_hz:g} Hz; up to {1e3 / total:5.1f} Hz (goal 10 Hz: "
          f"{'met' if 1e3 / total >= 10 else 'NOT met'}, {1e3 / total / 10:.1f}x)")


if __name__ == "__main__":
    main()
