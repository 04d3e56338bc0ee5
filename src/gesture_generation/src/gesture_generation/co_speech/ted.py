"""A loader for Yoon et al.'s TED gesture data set, in its published layout.

The layout (Yoon's ``Gesture-Generation-from-Trimodal-Context``): an LMDB folder (``data.mdb``)
whose values are pyarrow-serialised videos ``{"vid": str, "clips": [clip, ...]}``, each clip with
``skeletons_3d`` (n, 10, 3) or (n, 30) at 15 fps, ``audio_raw`` (16 kHz), ``words``
(``[word, start_s, end_s]`` in the video's time), ``start_time`` and ``end_time`` (s). Samples
are 34 frames every ``stride`` (Yoon cut his training set every 10; 30 here, as for our data).

``lmdb`` is installed here (``scripts/requirements.txt``); ``pyarrow`` is not (its
``deserialize``, which Yoon's files need, is gone since pyarrow 12). So a value is read as a
pickle when it is one and through pyarrow otherwise; ``write_lmdb`` writes a folder in the same
layout with pickled values (the tests use it).
"""

from __future__ import annotations

import importlib.util
import math
import pickle
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from .skeleton import AUDIO_SAMPLES, FPS, N_FRAMES, STRIDE, from_positions


class TedError(RuntimeError):
    """The folder is not in the TED layout, or its format cannot be read here."""


def _decode(value: bytes) -> dict:
    if value[:1] == b"\x80":  # a pickle (write_lmdb)
        return pickle.loads(value)
    if importlib.util.find_spec("pyarrow") is None:
        raise TedError("a pyarrow-serialised value, and pyarrow is not installed")
    import pyarrow

    return pyarrow.deserialize(value)


def read_videos(path: str | Path) -> Iterator[dict]:
    """Every video of a TED-layout folder (``data.mdb``), in key order."""
    p = Path(path)
    if not (p / "data.mdb").exists():
        raise TedError(f"{p}: no data.mdb (Yoon's LMDB layout) there")
    import lmdb

    env = lmdb.open(str(p), readonly=True, lock=False)
    try:
        with env.begin(write=False) as txn:
            for _, value in txn.cursor():
                yield _decode(bytes(value))
    finally:
        env.close()


def write_lmdb(path: str | Path, videos: Sequence[dict]) -> None:
    """Write videos in the TED layout (LMDB, keys ``'%010d'`` as Yoon's), values pickled."""
    import lmdb

    size = sum(len(pickle.dumps(v, protocol=4)) for v in videos)
    env = lmdb.open(str(path), map_size=max(1 << 20, 2 * size + (1 << 16)))
    try:
        with env.begin(write=True) as txn:
            for i, v in enumerate(videos):
                txn.put(f"{i:010d}".encode(), pickle.dumps(v, protocol=4))
    finally:
        env.close()


def clip_samples(clip: dict, vocab: dict[str, int], stride: int = STRIDE) -> Iterator[dict]:
    """34-frame samples of a clip: poses (34, 27), audio (36266,), words (34,) as Yoon cuts them."""
    skel = np.asarray(clip["skeletons_3d"], dtype=np.float32)
    skel = skel.reshape(len(skel), -1, 3)
    audio = np.asarray(clip["audio_raw"], dtype=np.float32)
    t0 = float(clip["start_time"])
    for s in range(0, len(skel) - N_FRAMES + 1, stride):
        words = np.zeros(N_FRAMES, np.int64)
        for w, ws, _we in clip["words"]:
            i = int(math.floor((float(ws) - t0) * FPS)) - s
            if 0 <= i < N_FRAMES:
                words[i] = vocab.get(str(w).lower(), 1)
        a = math.floor(s / len(skel) * len(audio))  # Yoon's placement of the audio window
        wav = np.zeros(AUDIO_SAMPLES, np.float32)
        wav[: len(audio[a : a + AUDIO_SAMPLES])] = audio[a : a + AUDIO_SAMPLES]
        yield {
            "poses": from_positions(skel[s : s + N_FRAMES]).astype(np.float32),
            "audio": wav,
            "words": words,
            "start": s,
        }


def load_ted(
    path: str | Path, vocab: dict[str, int] | None = None, stride: int = STRIDE
) -> dict[str, np.ndarray]:
    """All samples of a TED-layout folder as arrays (as ``dataset.Split`` has them, no text).

    ``speaker`` numbers the videos in order (Yoon's style id is the video); ``vocab`` maps words
    to ids (unknown 1); by default it is built from the folder's own words.
    """
    videos = list(read_videos(path))
    if vocab is None:
        words = sorted({str(w[0]).lower() for v in videos for c in v["clips"] for w in c["words"]})
        vocab = {w: i + 2 for i, w in enumerate(words)}
    cols: dict[str, list] = {"poses": [], "audio": [], "words": [], "speaker": [], "vid": []}
    for k, v in enumerate(videos):
        for clip in v["clips"]:
            for s in clip_samples(clip, vocab, stride):
                for name in ("poses", "audio", "words"):
                    cols[name].append(s[name])
                cols["speaker"].append(k)
                cols["vid"].append(v["vid"])
    if not cols["poses"]:
        raise TedError(f"{path}: no clip of at least {N_FRAMES} frames")
    return {k: np.asarray(v) for k, v in cols.items()}
