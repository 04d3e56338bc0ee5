"""The loader of Yoon's TED gesture data set, on a tiny LMDB file in that layout."""

from __future__ import annotations

import numpy as np
import pytest
from gesture_generation.co_speech import ted
from gesture_generation.co_speech.skeleton import AUDIO_SAMPLES, N_FRAMES, POSE_DIM, to_positions


def tiny_videos() -> list[dict]:
    rng = np.random.default_rng(0)
    pose = to_positions(np.tile(np.array([0, -1, 0] * 9, np.float32), (70, 1)))
    pose = pose + rng.normal(0, 0.01, pose.shape).astype(np.float32)
    return [
        {
            "vid": "ted_a",
            "clips": [
                {
                    "skeletons_3d": pose,  # (70, 10, 3): two samples at stride 30
                    "audio_raw": rng.normal(0, 0.1, 70 * 16000 // 15).astype(np.float32),
                    "words": [["Hello", 10.0, 10.4], ["world", 10.5, 11.0], ["again", 12.1, 12.5]],
                    "start_time": 10.0,
                    "end_time": 10.0 + 70 / 15,
                    "start_frame_no": 150,
                    "end_frame_no": 220,
                }
            ],
        },
        {
            "vid": "ted_b",
            "clips": [
                {
                    "skeletons_3d": pose[:40].reshape(40, 30),  # the flat form: one sample
                    "audio_raw": np.zeros(40 * 16000 // 15, np.float32),
                    "words": [["hello", 0.2, 0.5]],
                    "start_time": 0.0,
                    "end_time": 40 / 15,
                },
                {  # too short for a sample
                    "skeletons_3d": pose[:20],
                    "audio_raw": np.zeros(100, np.float32),
                    "words": [],
                    "start_time": 5.0,
                    "end_time": 6.0,
                },
            ],
        },
    ]


def test_reads_the_layout(tmp_path):
    ted.write_lmdb(tmp_path, tiny_videos())
    assert [v["vid"] for v in ted.read_videos(tmp_path)] == ["ted_a", "ted_b"]
    data = ted.load_ted(tmp_path)
    assert data["poses"].shape == (3, N_FRAMES, POSE_DIM)
    assert data["audio"].shape == (3, AUDIO_SAMPLES)
    assert data["speaker"].tolist() == [0, 0, 1] and data["vid"].tolist() == ["ted_a"] * 2 + [
        "ted_b"
    ]
    norms = np.linalg.norm(data["poses"].reshape(3, N_FRAMES, 9, 3), axis=-1)
    np.testing.assert_allclose(norms, 1.0, atol=1e-5)
    # words at the frame where they start: "hello" at 0, "world" at 7, "again" at 31 (and 1 in
    # the sample from frame 30)
    vocab = {"again": 2, "hello": 3, "world": 4}
    assert data["words"][0][[0, 7, 31]].tolist() == [3, 4, 2]
    assert np.count_nonzero(data["words"][0]) == 3
    assert data["words"][1, 1] == vocab["again"] and data["words"][2, 3] == vocab["hello"]


def test_unknown_layout_and_pyarrow_values_are_named(tmp_path):
    with pytest.raises(ted.TedError, match="no data.mdb"):
        list(ted.read_videos(tmp_path))
    import lmdb

    env = lmdb.open(str(tmp_path), map_size=1 << 20)
    with env.begin(write=True) as txn:
        txn.put(b"0000000000", b"ARROW1 not a pickle")
    env.close()
    with pytest.raises(ted.TedError, match="pyarrow is not installed"):
        list(ted.read_videos(tmp_path))
