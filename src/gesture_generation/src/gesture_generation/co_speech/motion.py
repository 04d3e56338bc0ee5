"""Gestures synthesised from the speech itself, on Yoon's skeleton at 15 fps.

What makes text, audio and motion correlated, as the model must learn it:
- rest before the speech, a preparation phase into the gesture space before the first word, and a
  retraction to rest after the last;
- beats (a down-flick of the forearm and a small nod) on the stressed syllables of content words
  and on peaks of the audio energy, their size following the energy;
- deictic and iconic strokes on keywords (``sentences.KEYWORDS``): prepared before the stressed
  syllable, peaking on it, held through the word, released;
- the speaker's style: amplitude, tempo, handedness, and how much the head moves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import gaussian_filter1d
from scipy.signal import find_peaks

from .sentences import keyword_categories
from .skeleton import (
    FPS,
    HEAD,
    L_FORE,
    L_UPPER,
    N_BONES,
    NECK,
    R_FORE,
    R_UPPER,
    SAMPLE_RATE,
    SPINE,
    normalize_pose,
    unit,
)
from .speech import Word


@dataclass(frozen=True)
class Style:
    """A speaker's gesture style.

    amplitude: scale of strokes and beats (1 = nominal); tempo: > 1 is quicker preparation,
    strokes and beats; hand: "right", "left" or "both" for one-handed gestures; head: gain of
    nods and turns.
    """

    amplitude: float = 1.0
    tempo: float = 1.0
    hand: str = "right"
    head: float = 1.0

    def __post_init__(self) -> None:
        if self.hand not in ("right", "left", "both"):
            raise ValueError(f"hand {self.hand!r}: must be 'right', 'left' or 'both'")
        if not (self.amplitude > 0 and self.tempo > 0 and self.head >= 0):
            raise ValueError(f"amplitude, tempo must be > 0 and head >= 0, got {self}")


# Arm key poses (upper arm, forearm) for the arm on side s (-1 right, +1 left); see skeleton axes.
def _arm(upper: tuple[float, float, float], fore: tuple[float, float, float]):
    return lambda s: (
        unit(np.array([s * upper[0], upper[1], upper[2]])),
        unit(np.array([s * fore[0], fore[1], fore[2]])),
    )


REST = _arm((0.15, 0.98, 0.05), (0.05, 0.95, 0.3))
READY = _arm((0.25, 0.9, 0.35), (-0.15, 0.25, 0.95))
# category -> (key pose, both hands?, head yaw toward the dominant side (rad), head pitch (rad))
STROKES = {
    "there": (_arm((0.55, 0.35, 0.75), (0.5, 0.1, 0.85)), False, 0.35, 0.0),
    "you": (_arm((0.2, 0.45, 0.87), (0.0, 0.05, 1.0)), False, 0.0, 0.1),
    "self": (_arm((0.3, 0.95, 0.0), (-0.7, -0.5, 0.5)), False, 0.0, 0.15),
    "big": (_arm((0.75, 0.55, 0.35), (0.85, -0.1, 0.5)), True, 0.0, -0.1),
    "small": (_arm((0.15, 0.85, 0.5), (-0.5, 0.0, 0.85)), True, 0.0, 0.1),
    "welcome": (_arm((0.55, 0.7, 0.45), (0.55, -0.15, 0.8)), True, 0.0, -0.15),
    "number": (_arm((0.35, 0.75, 0.55), (0.05, -0.85, 0.5)), False, 0.0, 0.0),
    "up": (_arm((0.4, -0.3, 0.85), (0.2, -0.9, 0.35)), False, 0.2, -0.3),
    "here": (_arm((0.2, 0.7, 0.7), (0.0, 0.9, 0.45)), True, 0.0, 0.2),
    "no": (_arm((0.3, 0.6, 0.75), (0.9, 0.1, 0.4)), False, 0.0, 0.0),
}
# the base of the other bones (Yoon's mean pose, with our axes)
_SPINE = unit(np.array([0.015, -0.969, -0.088]))
_NECK = unit(np.array([-0.002, -0.866, 0.434]))
_HEAD = unit(np.array([-0.004, -0.876, -0.412]))
_CLAV = {-1: unit(np.array([-0.924, 0.306, 0.0])), 1: unit(np.array([0.927, 0.296, 0.0]))}


def _ramp(t: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """0 before t0, 1 after t1, a cosine ease between."""
    x = np.clip((t - t0) / max(t1 - t0, 1e-6), 0.0, 1.0)
    return 0.5 - 0.5 * np.cos(np.pi * x)


def _rot(yaw: np.ndarray, pitch: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate v (3,) by per-frame yaw (about y) then pitch (about x): (T, 3)."""
    cy, sy, cp, sp = np.cos(yaw), np.sin(yaw), np.cos(pitch), np.sin(pitch)
    x1 = cy * v[0] + sy * v[2]
    z1 = -sy * v[0] + cy * v[2]
    return np.stack([x1, cp * v[1] - sp * z1, sp * v[1] + cp * z1], axis=-1)


def energy_envelope(audio: np.ndarray, n_frames: int) -> np.ndarray:
    """RMS of the audio per 15-fps frame, scaled to a maximum of 1 (zeros if silent)."""
    hop = SAMPLE_RATE / FPS
    e = np.zeros(n_frames)
    for i in range(n_frames):
        seg = audio[int(i * hop) : int((i + 1) * hop)]
        e[i] = np.sqrt(np.mean(seg**2)) if seg.size else 0.0
    return e / e.max() if e.max() > 0 else e


def beat_times(words: list[Word], energy: np.ndarray, tempo: float = 1.0) -> np.ndarray:
    """Times (s) of beats: stressed syllables of content words and energy peaks, merged."""
    t = [w.stress_s for w in words if w.stressed]
    peaks, _ = find_peaks(energy, height=0.6, distance=max(2, int(round(4 / tempo))))
    t += list(peaks / FPS)
    t.sort()
    merged: list[float] = []
    for x in t:
        if not merged or x - merged[-1] > 0.25 / tempo:
            merged.append(x)
    return np.array(merged)


def synthesize_motion(
    words: list[Word], audio: np.ndarray, n_frames: int, style: Style, rng: np.random.Generator
) -> np.ndarray:
    """(n_frames, 27) unit direction vectors for an utterance whose speech is ``audio`` (16 kHz)."""
    t = np.arange(n_frames) / FPS
    energy = energy_envelope(audio, n_frames)
    tempo, amp = style.tempo, style.amplitude
    sides = {"right": [-1], "left": [1], "both": [-1, 1]}[style.hand]
    # engagement: rest -> gesture space (preparation) -> rest (retraction)
    first, last = words[0].start_s, words[-1].end_s
    engage = _ramp(t, first - 0.55 / tempo, first - 0.1) * (
        1 - _ramp(t, last + 0.3, last + 0.9 / tempo)
    )
    arms = {}
    for s in (-1, 1):
        (ru, rf), (gu, gf) = REST(s), READY(s)
        e = engage[:, None]
        arms[s] = [unit((1 - e) * ru + e * gu), unit((1 - e) * rf + e * gf)]
    yaw, pitch = np.zeros(n_frames), np.zeros(n_frames)
    lean = np.zeros(n_frames)
    # strokes on keywords
    for w, cat in zip(words, keyword_categories([w.text for w in words]), strict=True):
        if cat is None:
            continue
        key, both, k_yaw, k_pitch = STROKES[cat]
        a = _ramp(t, w.stress_s - 0.35 / tempo, w.stress_s) * (
            1 - _ramp(t, w.end_s + 0.15 / tempo, w.end_s + 0.5 / tempo)
        )
        for s in (-1, 1) if both else sides:
            ku, kf = key(s)
            gu, gf = READY(s)
            ku, kf = unit(gu + amp * (ku - gu)), unit(gf + amp * (kf - gf))
            ak = a[:, None]
            arms[s] = [unit((1 - ak) * arms[s][0] + ak * ku), unit((1 - ak) * arms[s][1] + ak * kf)]
        yaw += a * k_yaw * (-sides[0] if len(sides) == 1 else 0.0) * style.head
        pitch += a * k_pitch * style.head
        lean += 0.08 * a
        if cat == "no":  # head shake through the word
            yaw += 0.25 * style.head * a * np.sin(2 * np.pi * 2.5 * tempo * (t - w.start_s))
    # beats: forearm down-flick and a nod, sized by the energy at the beat
    sigma = 0.07 / tempo
    for tb in beat_times(words, energy, tempo):
        g = energy[min(int(tb * FPS), n_frames - 1)]
        p = np.exp(-0.5 * ((t - tb - 0.03) / sigma) ** 2) * g * amp
        for s in sides:
            arms[s][1] = unit(arms[s][1] + 0.45 * p[:, None] * np.array([0.0, 1.0, -0.3]))
            arms[s][0] = unit(arms[s][0] + 0.12 * p[:, None] * np.array([0.0, 0.3, 1.0]))
        pitch += 0.12 * style.head * p
    # the arms open with the loudness; everything breathes a little
    smooth_e = gaussian_filter1d(energy, 3.0) * engage
    for s in (-1, 1):
        arms[s][0] = unit(arms[s][0] + 0.15 * amp * smooth_e[:, None] * np.array([s, -0.3, 0.4]))
    pose = np.zeros((n_frames, N_BONES, 3))
    pose[:, SPINE] = _rot(np.zeros(n_frames), lean, _SPINE)
    pose[:, NECK] = _rot(yaw, pitch, _NECK)
    pose[:, HEAD] = _rot(yaw, pitch, _HEAD)
    for s, (clav, up, fo) in {-1: (3, R_UPPER, R_FORE), 1: (6, L_UPPER, L_FORE)}.items():
        pose[:, clav] = _CLAV[s]
        pose[:, up], pose[:, fo] = arms[s]
    noise = gaussian_filter1d(rng.normal(0.0, 0.12, pose.shape), 4.0, axis=0)
    return normalize_pose((pose + noise).reshape(n_frames, -1)).astype(np.float32)
