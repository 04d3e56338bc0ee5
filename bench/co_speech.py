#!/usr/bin/env python3
"""Benchmark of the co-speech generator on one CPU core (issue 12: goal >= 100x real time).

Printed: the time to generate one 34-frame window (2.27 s of motion) and a 10-second utterance
(``inference.generate_long``: 5 windows of 34 every 30 frames), each as a ratio to real time
(seconds of motion per second of computation), with the shipped checkpoint
(``models/co_speech/trimodal_gru.pt``, hidden 128) and with Yoon's width (hidden 300, untrained:
the same cost); then the other steps of a ``/behaviour/co_speech`` goal for the 10-second
utterance: the sentence embedding (all-MiniLM-L6-v2) and the retargeting to ARI's joints.

Run:  .venv/bin/python3 bench/co_speech.py [--repeats 5]
(a sourced workspace is not needed). No asserts: it prints numbers.
"""

from __future__ import annotations

from _workspace import ROOT  # noqa: E402 - first: one core, the sources on sys.path

# isort: split

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
import torch  # noqa: E402
from gesture_generation.co_speech.inference import generate_long  # noqa: E402
from gesture_generation.co_speech.model import Generator, ModelConfig  # noqa: E402
from gesture_generation.co_speech.retarget import Retargeter  # noqa: E402
from gesture_generation.co_speech.service import DEFAULT_CHECKPOINT, rest_pose  # noqa: E402
from gesture_generation.co_speech.skeleton import FPS, N_FRAMES, N_SEED, SAMPLE_RATE  # noqa: E402
from gesture_generation.co_speech.training import load_checkpoint  # noqa: E402
from spring_common.robot_model import RobotModel  # noqa: E402


def best_of(fn, repeats: int) -> float:
    """The shortest of ``repeats`` runs (s), after one warm-up run."""
    fn()
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def row(what: str, seconds: float, motion_s: float) -> None:
    print(f"| {what} | {1000 * seconds:.1f} ms | {motion_s / seconds:.0f}x |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    torch.set_num_threads(1)
    rng = np.random.default_rng(0)
    text = rng.normal(size=384).astype(np.float32)
    seed = np.tile(rest_pose(), (N_SEED, 1))
    n10 = int(10 * FPS)
    audio = rng.normal(0, 0.1, 10 * SAMPLE_RATE).astype(np.float32)
    shipped, ck = load_checkpoint(DEFAULT_CHECKPOINT)
    models = {
        f"shipped (hidden {ck['model']['hidden']})": shipped.float(),
        "Yoon's width (hidden 300)": Generator(ModelConfig(n_speakers=4, hidden=300)).eval(),
    }
    print("| generation | time | real time |\n|---|---|---|")
    for name, gen in models.items():
        one = best_of(lambda g=gen: generate_long(g, audio, text, 0, seed, N_FRAMES), args.repeats)
        row(f"{name}: one 34-frame window", one, N_FRAMES / FPS)
        ten = best_of(lambda g=gen: generate_long(g, audio, text, 0, seed, n10), args.repeats)
        row(f"{name}: 10-second utterance", ten, 10.0)
    poses = generate_long(shipped, audio, text, 0, seed, n10)
    model = RobotModel.from_urdf((ROOT / "src/spring_bringup/urdf/ari.urdf").read_text())
    t = time.perf_counter()
    retargeter = Retargeter(model)
    built = time.perf_counter() - t
    row("retargeting the 10-second utterance", best_of(lambda: retargeter.retarget(poses), 2), 10.0)
    print(f"\n(the retargeter's grids are built once per node: {1000 * built:.0f} ms)")
    from gesture_generation.co_speech.embeddings import load_encoder

    encode = load_encoder()
    sentence = "Welcome! The lift is over there, and the desk is right here, on your left."
    row("sentence embedding (all-MiniLM-L6-v2)", best_of(lambda: encode([sentence]), 3), 10.0)


if __name__ == "__main__":
    main()
