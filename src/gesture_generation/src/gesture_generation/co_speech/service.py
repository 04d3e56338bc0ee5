"""The co-speech action's core (ROS-free): goal checks, the speech, generation and retargeting.

``CoSpeech.plan(text, wav_path, style)`` gives the speech (16 kHz) and the joint trajectory that
goes with it: the WAV is read (or the text synthesised by espeak-ng in the style's voice), the
text embedded by all-MiniLM-L6-v2, the generator run over the whole utterance from the rest pose
(``inference.generate_long``), and the poses retargeted to ARI (``retarget``). The trajectory
starts ``lead_s`` after the goal: the gesture server's approach to its first point happens
before the speech starts, so the adapter starts the audio ``lead_s`` after the gesture starts.
Each plan ends by handing the memory it freed back to the system (`release_freed_memory`).

Example::

    cs = CoSpeech(CoSpeechConfig("gesture_generation/models/co_speech/trimodal_gru.pt"), model)
    speech = cs.plan("Welcome! The lift is over there.", "", style=0)
    speech.audio, speech.duration_s, speech.trajectory.to_param()
"""

from __future__ import annotations

import ctypes
import ctypes.util
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from spring_common.robot_model import RobotModel

from . import motion as synth
from .dataset import SPEAKERS
from .inference import generate_long
from .retarget import RetargetConfig, Retargeter, Trajectory
from .skeleton import (
    FPS,
    HEAD,
    L_FORE,
    L_UPPER,
    N_FRAMES,
    N_SEED,
    NECK,
    POSE_DIM,
    R_FORE,
    R_UPPER,
    SAMPLE_RATE,
)
from .speech import SpeechError, synthesize
from .speech import read_wav as speech_wav
from .training import load_checkpoint

_LIBC = ctypes.CDLL(ctypes.util.find_library("c") or None)


def release_freed_memory() -> None:
    """glibc's ``malloc_trim(0)``: return the heap's free pages to the system. Without it the
    node's resident memory rose in steps with the utterances' lengths (glibc keeps what a long
    one freed): 307 -> 374 MiB over 21 plans here, and the 3-minute soak read +5.3 %; with it,
    322 MiB flat. A no-op where the C library has no ``malloc_trim``."""
    trim = getattr(_LIBC, "malloc_trim", None)
    if trim is not None:
        trim(0)


MODELS_DIR = Path(__file__).resolve().parents[3] / "models" / "co_speech"
DEFAULT_CHECKPOINT = MODELS_DIR / "trimodal_gru.pt"


class CoSpeechError(ValueError):
    """A goal that cannot be served (the message says why)."""


@dataclass(frozen=True)
class CoSpeechConfig:
    """checkpoint: the generator (``train_co_speech.py``'s format, float16 or 32); lead_s: time
    from the gesture's start to the speech's (s, covers the player's approach); tail_s: motion
    after the speech (s); max_duration_s: longest speech accepted (s)."""

    checkpoint: str = str(DEFAULT_CHECKPOINT)
    lead_s: float = 1.0
    tail_s: float = 0.5
    max_duration_s: float = 60.0

    def __post_init__(self) -> None:
        for name in ("lead_s", "tail_s", "max_duration_s"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"co_speech {name}={v!r}: must be finite and >= 0")


@dataclass(frozen=True)
class Speech:
    """A served utterance: 16 kHz audio, its duration (s) and the joint trajectory."""

    audio: np.ndarray
    duration_s: float
    trajectory: Trajectory


def check_goal(text: str, wav_path: str, style: int, timeout_s: float, n_styles: int) -> None:
    """Raise ``CoSpeechError`` naming what is wrong with a goal."""
    if not text.strip():
        raise CoSpeechError("empty text: there is nothing to say")
    if not 0 <= style < n_styles:
        raise CoSpeechError(f"unknown style {style}: the model has styles 0..{n_styles - 1}")
    if not math.isfinite(timeout_s) or timeout_s < 0:
        raise CoSpeechError(f"timeout {timeout_s}: must be finite and >= 0 (0 = none)")
    if wav_path and not Path(wav_path).is_file():
        raise CoSpeechError(f"wav_path '{wav_path}': no such file")


def read_wav(path: str | Path) -> np.ndarray:
    """``speech.read_wav`` (16-bit PCM as float32 mono at 16 kHz), ``CoSpeechError`` if
    unreadable: a goal's bad ``wav_path`` is an INVALID_GOAL."""
    try:
        return speech_wav(path)
    except SpeechError as err:
        raise CoSpeechError(str(err)) from None


def rest_pose() -> np.ndarray:
    """Yoon's pose (27,) with both arms at rest and the head straight: the seed of an utterance."""
    p = np.zeros(POSE_DIM, np.float32)
    for side, (ub, fb) in ((-1, (R_UPPER, R_FORE)), (1, (L_UPPER, L_FORE))):
        for b, v in zip((ub, fb), synth.REST(side), strict=True):
            p[3 * b : 3 * b + 3] = v
    p[3 * NECK : 3 * NECK + 3] = synth._NECK
    p[3 * HEAD : 3 * HEAD + 3] = synth._HEAD
    return p


class CoSpeech:
    """The generator, the sentence encoder and the retargeter, loaded once."""

    def __init__(
        self,
        config: CoSpeechConfig,
        model: RobotModel,
        encoder: Callable[[Sequence[str]], np.ndarray] | None = None,
        retarget: RetargetConfig | None = None,
    ) -> None:
        if not Path(config.checkpoint).is_file():
            raise ValueError(f"co_speech checkpoint '{config.checkpoint}': no such file")
        self.cfg = config
        gen, ck = load_checkpoint(config.checkpoint)
        self.gen = gen.float().eval()
        self.n_styles = int(ck["model"]["n_speakers"])
        if encoder is None:
            from .embeddings import load_encoder

            encoder = load_encoder()
        self.encode = encoder
        self.retargeter = Retargeter(model, retarget)

    def speech(self, text: str, wav_path: str, style: int) -> np.ndarray:
        if wav_path:
            return read_wav(wav_path)
        try:
            return synthesize(text, SPEAKERS[style % len(SPEAKERS)].voice)
        except SpeechError as err:
            raise CoSpeechError(str(err)) from None

    def plan(self, text: str, wav_path: str, style: int, timeout_s: float = 0.0) -> Speech:
        """The speech and its trajectory (``CoSpeechError`` for a bad goal)."""
        check_goal(text, wav_path, style, timeout_s, self.n_styles)
        audio = self.speech(text, wav_path, style)
        duration = len(audio) / SAMPLE_RATE
        if duration > self.cfg.max_duration_s:
            raise CoSpeechError(
                f"speech of {duration:.1f} s: longer than max_duration_s {self.cfg.max_duration_s}"
            )
        poses = self.poses(text, audio, style)
        traj = self.retargeter.retarget(poses)
        times = traj.times_s + self.cfg.lead_s
        release_freed_memory()
        return Speech(audio, duration, Trajectory(traj.joints, times, traj.positions))

    def poses(self, text: str, audio: np.ndarray, style: int) -> np.ndarray:
        """(T, 27) generated poses for the speech plus ``tail_s`` (T >= 34)."""
        n = max(N_FRAMES, math.ceil((len(audio) / SAMPLE_RATE + self.cfg.tail_s) * FPS))
        emb = np.asarray(self.encode([text]), np.float32)[0]
        seed = np.tile(rest_pose(), (N_SEED, 1))
        with torch.no_grad():
            return generate_long(self.gen, audio, emb, style, seed, n)


def rest_of(trajectory: Trajectory, elapsed_s: float, approach_s: float) -> Trajectory | None:
    """What is left of ``trajectory`` to play after ``elapsed_s`` of it, re-timed to start now.

    When another gesture took the arms, the co-speech motion resumes after it with the rest of
    its trajectory, still timed to the speech: a point due at ``t`` from the original start is
    due at ``t - elapsed_s`` from the new one. The points due within ``approach_s`` are dropped:
    the player needs that long to come from wherever the other gesture left the arms (a first
    point after 0 keeps its time). None when nothing is left after that.

    Example::

        rest_of(traj, elapsed_s=2.0, approach_s=0.5)   # the points after 2.5 s, minus 2 s
    """
    if not (math.isfinite(elapsed_s) and elapsed_s >= 0):
        raise ValueError(f"rest_of elapsed_s={elapsed_s!r}: must be finite and >= 0")
    if not (math.isfinite(approach_s) and approach_s > 0):
        raise ValueError(f"rest_of approach_s={approach_s!r}: must be finite and > 0")
    keep = trajectory.times_s >= elapsed_s + approach_s
    if not keep.any():
        return None
    return Trajectory(
        trajectory.joints, trajectory.times_s[keep] - elapsed_s, trajectory.positions[keep]
    )
