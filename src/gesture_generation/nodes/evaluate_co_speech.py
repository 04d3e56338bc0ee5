#!/usr/bin/env python3
"""Print the seed's Table 3.1 on our data: FGD of each trained variant and the baselines on the
test split, with joint MAE and acceleration difference, as markdown.

    rosrun gesture_generation evaluate_co_speech.py --data DIR --runs runs
(every runs/<variant>/checkpoint.pt), or --checkpoint NAME=PATH ... for chosen ones. The FGD's
pose autoencoder is trained on the training split and kept in DATA/fgd_autoencoder.pt.
"""

import argparse
from pathlib import Path

import torch
from gesture_generation.co_speech.dataset import load_split
from gesture_generation.co_speech.evaluation import SEED_TABLE, evaluate, markdown_table
from gesture_generation.co_speech.fgd import FGD, PoseAutoencoder, train_autoencoder
from gesture_generation.co_speech.model import VARIANTS
from gesture_generation.co_speech.training import load_checkpoint
from tqdm import tqdm


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--data", required=True)
    ap.add_argument("--runs", help="folder of <variant>/checkpoint.pt")
    ap.add_argument("--checkpoint", action="append", default=[], metavar="NAME=PATH")
    ap.add_argument("--ae-steps", type=int, default=3000, help="autoencoder steps if not cached")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--threads", type=int, default=1, help="torch threads (0: torch's default)")
    a = ap.parse_args()
    if a.threads:
        torch.set_num_threads(a.threads)
    paths = dict(c.split("=", 1) for c in a.checkpoint)
    if a.runs:
        for v in VARIANTS:
            if (p := Path(a.runs) / v / "checkpoint.pt").exists():
                paths.setdefault(v, str(p))
    if not paths:
        ap.error("no checkpoint: give --runs with <variant>/checkpoint.pt or --checkpoint")
    train, _ = load_split(a.data, "train")
    test, _ = load_split(a.data, "test")
    ae_path = Path(a.data) / "fgd_autoencoder.pt"
    ae = PoseAutoencoder()
    if ae_path.exists():
        ae.load_state_dict(torch.load(ae_path, weights_only=True))
    else:
        ae = train_autoencoder(
            train.poses, a.ae_steps, seed=a.seed, progress=lambda r: tqdm(r, desc="FGD autoencoder")
        )
        torch.save(ae.state_dict(), ae_path)
    order = list(SEED_TABLE)
    names = sorted(paths, key=lambda n: (order.index(n) if n in order else len(order), n))
    gens = {n: load_checkpoint(paths[n])[0] for n in names}
    rows = evaluate(gens, test, train.poses, FGD(ae, test.poses))
    print(f"test split: {len(test)} samples; FGD autoencoder {ae_path}\n")
    print(markdown_table(rows))


if __name__ == "__main__":
    main()
