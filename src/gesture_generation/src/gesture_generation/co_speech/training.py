"""Losses and optimisation steps of the co-speech GAN (Yoon et al.'s recipe), and checkpoints.

Generator loss: ``w_rec`` x Huber (on every raw frame, scaled by 0.1 as Yoon's), ``w_kld`` x KL of
the style posterior to N(0, I), ``w_div`` x the diversity term (-(pose distance) / (style
distance) between the actual speaker's output and a shuffled speaker's, clamped at -1000), and
after ``warmup_steps`` ``w_gan`` x the non-saturating GAN loss -log D(G). The discriminator
trains only after the warm-up, on -log D(real) - log(1 - D(G)).
"""

from __future__ import annotations

import csv
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

from .model import Discriminator, Generator, ModelConfig
from .skeleton import N_SEED

EPS = 1e-8


@dataclass(frozen=True)
class TrainConfig:
    """Yoon's weights and optimiser (Adam, lr 5e-4, betas 0.5, 0.999); warm-up in steps."""

    lr: float = 5e-4
    w_rec: float = 500.0
    w_gan: float = 5.0
    w_kld: float = 0.1
    w_div: float = 0.05
    warmup_steps: int = 200
    batch_size: int = 32


def batch_tensors(split, idx: np.ndarray) -> dict[str, torch.Tensor]:
    """The samples ``idx`` of a ``dataset.Split`` as tensors."""
    return {
        "poses": torch.from_numpy(split.poses[idx]),
        "audio": torch.from_numpy(split.audio[idx].astype(np.float32)),
        "text": torch.from_numpy(split.text[idx]),
        "words": torch.from_numpy(split.words[idx]),
        "speaker": torch.from_numpy(split.speaker[idx]),
    }


def run_generator(gen: Generator, batch: dict[str, torch.Tensor], speaker=None, audio_feat=None):
    """The generator on a batch, seeded with the batch's own first 4 poses."""
    return gen(
        batch["poses"][:, :N_SEED],
        batch["audio"],
        batch["text"],
        batch["words"],
        batch["speaker"] if speaker is None else speaker,
        audio_feat,
    )


def huber(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    return F.smooth_l1_loss(pred / 0.1, target / 0.1) * 0.1


def kld(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    return -0.5 * torch.mean(1 + logvar - mu.pow(2) - logvar.exp())


def diversity(poses_a, poses_b, z_a, z_b) -> torch.Tensor:
    """Yoon's diversity regulariser: more pose difference per unit of style difference."""
    beta = 0.05
    pose_l1 = F.smooth_l1_loss(poses_a / beta, poses_b / beta, reduction="none") * beta
    pose_l1 = pose_l1.sum(dim=(1, 2))
    z_l1 = (z_a.detach() - z_b.detach()).abs().mean(dim=1)
    return torch.clamp(-(pose_l1 / (z_l1 + 1e-5)), min=-1000).mean()


class Trainer:
    """Both networks, their optimisers and one training step; ``step`` returns the losses."""

    def __init__(self, gen: Generator, disc: Discriminator, cfg: TrainConfig) -> None:
        self.gen, self.disc, self.cfg = gen, disc, cfg
        self.opt_g = torch.optim.Adam(gen.parameters(), lr=cfg.lr, betas=(0.5, 0.999))
        self.opt_d = torch.optim.Adam(disc.parameters(), lr=cfg.lr, betas=(0.5, 0.999))
        self.steps = 0

    def step(self, batch: dict[str, torch.Tensor]) -> dict[str, float]:
        cfg, target = self.cfg, batch["poses"]
        self.gen.train()
        self.disc.train()
        gan_on = self.steps >= cfg.warmup_steps
        losses: dict[str, float] = {}
        if gan_on:
            with torch.no_grad():
                fake = run_generator(self.gen, batch).poses
            d_loss = -(
                torch.log(self.disc(target) + EPS) + torch.log(1 - self.disc(fake) + EPS)
            ).mean()
            self.opt_d.zero_grad()
            d_loss.backward()
            self.opt_d.step()
            losses["d"] = d_loss.item()
        out = run_generator(self.gen, batch)
        rec = huber(out.raw, target)
        loss = cfg.w_rec * rec + cfg.w_kld * kld(out.mu, out.logvar)
        losses["rec"] = rec.item()
        if cfg.w_div > 0 and self.gen.cfg.n_speakers > 1:
            other = batch["speaker"][torch.randperm(len(target))]
            out_b = run_generator(self.gen, batch, speaker=other, audio_feat=out.audio_feat)
            div = diversity(out.poses, out_b.poses, out.z, out_b.z)
            loss = loss + cfg.w_div * div
            losses["div"] = div.item()
        if gan_on:
            g_gan = -torch.log(self.disc(out.poses) + EPS).mean()
            loss = loss + cfg.w_gan * g_gan
            losses["g_gan"] = g_gan.item()
        self.opt_g.zero_grad()
        loss.backward()
        self.opt_g.step()
        self.steps += 1
        losses["loss"] = loss.item()
        return losses


def save_checkpoint(
    path: str | Path, gen: Generator, train_cfg: TrainConfig, step: int, **extra
) -> None:
    """The generator (config, weights, mean pose) and how it was trained."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    torch.save(
        {
            "model": gen.cfg.to_dict(),
            "state": gen.state_dict(),
            "train": asdict(train_cfg),
            "step": step,
            **extra,
        },
        path,
    )


def load_checkpoint(path: str | Path) -> tuple[Generator, dict]:
    """The generator of a checkpoint (in eval mode) and the whole checkpoint dict."""
    ck = torch.load(path, map_location="cpu", weights_only=True)
    gen = Generator(ModelConfig(**ck["model"]))
    gen.load_state_dict(ck["state"])
    return gen.eval(), ck


class CsvLog:
    """Rows of losses appended to a CSV file (header from the first row's keys)."""

    def __init__(self, path: str | Path, fields: list[str]) -> None:
        self.path = Path(path)
        self.fields = fields
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open("w", newline="") as f:
            csv.writer(f).writerow(fields)

    def write(self, row: dict[str, float]) -> None:
        with self.path.open("a", newline="") as f:
            csv.writer(f).writerow([row.get(k, "") for k in self.fields])


def fit(
    gen: Generator,
    disc: Discriminator,
    data,
    cfg: TrainConfig,
    steps: int,
    out_dir: str | Path,
    seed: int = 0,
    checkpoint_every: int = 500,
    progress=None,
    extra: dict | None = None,
) -> Path:
    """Train for ``steps`` on a ``dataset.Split``; ``log.csv`` and checkpoints in ``out_dir``.

    Writes ``checkpoint_<step>.pt`` every ``checkpoint_every`` steps and ``checkpoint.pt`` at the
    end (returned). ``progress`` wraps the step range (tqdm) and gets ``set_postfix`` if it has it.
    """
    out = Path(out_dir)
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    trainer = Trainer(gen, disc, cfg)
    log = CsvLog(out / "log.csv", ["step", "loss", "rec", "div", "g_gan", "d"])
    bar = progress(range(steps)) if progress else range(steps)
    for step in bar:
        losses = trainer.step(batch_tensors(data, rng.integers(0, len(data), cfg.batch_size)))
        log.write({"step": step, **losses})
        if hasattr(bar, "set_postfix"):
            bar.set_postfix(loss=f"{losses['loss']:.3f}", rec=f"{losses['rec']:.4f}")
        if checkpoint_every and (step + 1) % checkpoint_every == 0 and step + 1 < steps:
            save_checkpoint(out / f"checkpoint_{step + 1}.pt", gen, cfg, step + 1, **(extra or {}))
    save_checkpoint(out / "checkpoint.pt", gen, cfg, steps, **(extra or {}))
    return out / "checkpoint.pt"
