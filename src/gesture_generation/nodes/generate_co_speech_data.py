#!/usr/bin/env python3
"""Generate the co-speech training data (espeak-ng speech, synthesised gestures), seeded.

    rosrun gesture_generation generate_co_speech_data.py --seed 0 --sentences 300 --out DIR
Writes DIR/train.npz, test.npz, meta.json, sentence_embeddings.npz (see co_speech.dataset).
"""

import argparse

from gesture_generation.co_speech.dataset import SPEAKERS, generate, load_split
from tqdm import tqdm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sentences", type=int, default=300, help="distinct sentences (default 300)")
    ap.add_argument(
        "--speakers",
        type=int,
        default=4,
        choices=range(1, len(SPEAKERS) + 1),
        help="voices with their styles (default 4)",
    )
    ap.add_argument("--test-fraction", type=float, default=0.2, help="sentences held out (0.2)")
    ap.add_argument("--out", required=True, help="output folder")
    a = ap.parse_args()
    generate(
        a.out,
        a.sentences,
        a.seed,
        SPEAKERS[: a.speakers],
        a.test_fraction,
        progress=lambda it: tqdm(it, desc="utterances"),
    )
    for split in ("train", "test"):
        s, meta = load_split(a.out, split)
        n = sum(meta["test"]) if split == "test" else len(meta["test"]) - sum(meta["test"])
        print(f"{split}: {len(s)} samples from {n} sentences x {a.speakers} speakers")


if __name__ == "__main__":
    main()
