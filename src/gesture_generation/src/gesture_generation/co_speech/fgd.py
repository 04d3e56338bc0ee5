"""Fréchet Gesture Distance (Yoon et al. 2020): the Fréchet distance between Gaussians fitted to
the features of real and generated 34-frame clips in the latent space of a pose autoencoder
trained on the real data.

    FGD = ||mu_r - mu_g||^2 + Tr(S_r + S_g - 2 (S_r S_g)^(1/2))

the standard form (Heusel et al.'s FID, Yoon's code): the first term is the *squared* distance
of the means.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg
import torch
from torch import nn

from .skeleton import N_FRAMES, POSE_DIM


def frechet_distance(
    mu1: np.ndarray, s1: np.ndarray, mu2: np.ndarray, s2: np.ndarray, eps: float = 1e-6
) -> float:
    """||mu1 - mu2||^2 + Tr(S1 + S2 - 2 sqrtm(S1 S2)), with an eps ridge if sqrtm is singular.

    >>> round(frechet_distance(np.zeros(2), np.eye(2), np.ones(2), 4 * np.eye(2)), 6)
    4.0
    """
    s1, s2 = np.atleast_2d(s1), np.atleast_2d(s2)
    diff = np.atleast_1d(mu1 - mu2)
    covmean = np.atleast_2d(scipy.linalg.sqrtm(s1 @ s2))
    if not np.isfinite(covmean).all():
        off = np.eye(len(s1)) * eps
        covmean = np.atleast_2d(scipy.linalg.sqrtm((s1 + off) @ (s2 + off)))
    covmean = np.real(covmean)
    return float(diff @ diff + np.trace(s1) + np.trace(s2) - 2.0 * np.trace(covmean))


def gaussian(features: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean and covariance of (N, D) features."""
    return features.mean(axis=0), np.cov(features, rowvar=False)


class PoseAutoencoder(nn.Module):
    """34 x 27 clips -> 32 features (three 1-D convolutions and two linear layers) -> clips."""

    def __init__(self, feature_dim: int = 32) -> None:
        super().__init__()
        self.encoder = nn.Sequential(
            nn.Conv1d(POSE_DIM, 64, 3, padding=1),
            nn.LeakyReLU(0.2),
            nn.Conv1d(64, 64, 4, stride=2, padding=1),
            nn.LeakyReLU(0.2),  # 34 -> 17
            nn.Conv1d(64, 64, 3, stride=2, padding=1),
            nn.LeakyReLU(0.2),  # 17 -> 9
            nn.Flatten(),
            nn.Linear(64 * 9, 128),
            nn.LeakyReLU(0.2),
            nn.Linear(128, feature_dim),
        )
        self.decoder = nn.Sequential(
            nn.Linear(feature_dim, 256),
            nn.LeakyReLU(0.2),
            nn.Linear(256, N_FRAMES * POSE_DIM),
        )

    def encode(self, poses: torch.Tensor) -> torch.Tensor:
        return self.encoder(poses.transpose(1, 2))

    def forward(self, poses: torch.Tensor) -> torch.Tensor:
        return self.decoder(self.encode(poses)).view(-1, N_FRAMES, POSE_DIM)


def train_autoencoder(
    poses: np.ndarray,
    steps: int = 2000,
    batch: int = 64,
    lr: float = 1e-3,
    seed: int = 0,
    progress=None,
) -> PoseAutoencoder:
    """A PoseAutoencoder fitted to (N, 34, 27) clips by L1 reconstruction (seeded)."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    ae = PoseAutoencoder()
    opt = torch.optim.Adam(ae.parameters(), lr=lr)
    data = torch.as_tensor(poses, dtype=torch.float32)
    for _ in progress(range(steps)) if progress else range(steps):
        x = data[rng.integers(0, len(data), batch)]
        loss = (ae(x) - x).abs().mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    return ae.eval()


class FGD:
    """FGD against a fixed real set: ``FGD(ae, real)(generated)``."""

    def __init__(self, ae: PoseAutoencoder, real: np.ndarray) -> None:
        self.ae = ae.eval()
        self.real = gaussian(self.features(real))

    @torch.no_grad()
    def features(self, poses: np.ndarray) -> np.ndarray:
        return (
            self.ae.encode(torch.as_tensor(poses, dtype=torch.float32)).numpy().astype(np.float64)
        )

    def __call__(self, generated: np.ndarray) -> float:
        return frechet_distance(*self.real, *gaussian(self.features(generated)))
