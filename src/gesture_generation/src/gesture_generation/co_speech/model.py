"""The trimodal gesture generator and its discriminator (torch), after Yoon et al. 2020.

Per frame, the generator reads the seed pose and its bit (1 on the 4 seed frames), the audio
feature (``AudioEncoder``: 1-D convolutions from 36,266 samples to 34 x 32), the text (the 384-d
sentence embedding broadcast to every frame, or Yoon's word-level TCN) and a style vector sampled
from a variational embedding of the speaker id; a 4-layer bidirectional GRU (directions summed)
or a Transformer encoder, then Linear -> LeakyReLU -> Linear, gives 27 values per frame. The
first 4 outputs are the seed poses themselves (``poses``); ``raw`` keeps what the network said
there, for the loss and for blending windows. Poses go in and out as direction vectors; the
network works on their difference to the training mean (``mean_pose``), as Yoon's does.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace
from typing import NamedTuple

import torch
from torch import nn
from torch.nn.utils.parametrizations import weight_norm

from .embeddings import TEXT_DIM
from .skeleton import N_FRAMES, POSE_DIM

MODALITIES = ("trimodal", "audio", "text")
ENCODERS = ("gru", "transformer")
TEXT_ENCODERS = ("sentence", "tcn")


@dataclass(frozen=True)
class ModelConfig:
    """Sizes and the variant. Defaults are Yoon's (hidden 300, 4 layers, style 16)."""

    n_speakers: int
    modality: str = "trimodal"  # trimodal | audio (no text) | text (no audio)
    encoder: str = "gru"  # gru | transformer
    text_encoder: str = "sentence"  # sentence (all-MiniLM-L6-v2) | tcn (Yoon's baseline)
    vocab_size: int = 2  # words of the TCN's embedding (with padding 0 and unknown 1)
    word_dim: int = 300  # the TCN's word embedding and channels
    hidden: int = 300
    layers: int = 4
    heads: int = 4  # Transformer only
    style_dim: int = 16
    audio_dim: int = 32
    dropout: float = 0.1
    disc_hidden: int = 64
    disc_layers: int = 4

    def __post_init__(self) -> None:
        for name, value, allowed in (
            ("modality", self.modality, MODALITIES),
            ("encoder", self.encoder, ENCODERS),
            ("text_encoder", self.text_encoder, TEXT_ENCODERS),
        ):
            if value not in allowed:
                raise ValueError(f"{name} {value!r}: must be one of {allowed}")
        if self.n_speakers < 1 or self.hidden < 2 or self.layers < 1:
            raise ValueError(f"n_speakers, hidden, layers must be positive, got {self}")
        if self.encoder == "transformer" and self.hidden % self.heads:
            raise ValueError(f"hidden {self.hidden} must be a multiple of heads {self.heads}")

    def to_dict(self) -> dict:
        return asdict(self)


# the ablation's variants; "yoon" is the baseline (trimodal with the word-level TCN)
VARIANTS: dict[str, dict] = {
    f"{m}_{e}": {"modality": m, "encoder": e} for e in ENCODERS for m in MODALITIES
} | {"yoon": {"modality": "trimodal", "encoder": "gru", "text_encoder": "tcn"}}


def variant_config(name: str, n_speakers: int, **sizes) -> ModelConfig:
    """The ModelConfig of a named variant (``VARIANTS``), with size overrides."""
    if name not in VARIANTS:
        raise ValueError(f"variant {name!r}: must be one of {sorted(VARIANTS)}")
    return replace(ModelConfig(n_speakers=n_speakers), **{**VARIANTS[name], **sizes})


class AudioEncoder(nn.Module):
    """Yoon's WavEncoder: (B, 36266) raw 16 kHz audio -> (B, 34, 32)."""

    def __init__(self, out_dim: int = 32) -> None:
        super().__init__()

        def block(i: int, o: int, stride: int, pad: int = 0) -> list[nn.Module]:
            return [
                nn.Conv1d(i, o, 15, stride=stride, padding=pad),
                nn.BatchNorm1d(o),
                nn.LeakyReLU(0.3),
            ]

        self.net = nn.Sequential(
            *block(1, 16, 5, 1600),
            *block(16, 32, 6),
            *block(32, 64, 6),
            nn.Conv1d(64, out_dim, 15, stride=6),
        )

    def forward(self, wav: torch.Tensor) -> torch.Tensor:
        return self.net(wav.unsqueeze(1)).transpose(1, 2)


class _Chomp(nn.Module):
    def __init__(self, n: int) -> None:
        super().__init__()
        self.n = n

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x[:, :, : -self.n]


class TemporalBlock(nn.Module):
    """Two dilated causal convolutions with a residual (Bai et al.'s TCN block)."""

    def __init__(self, i: int, o: int, k: int, dilation: int, dropout: float) -> None:
        super().__init__()
        pad = (k - 1) * dilation
        layers: list[nn.Module] = []
        for c_in in (i, o):
            layers += [
                weight_norm(nn.Conv1d(c_in, o, k, padding=pad, dilation=dilation)),
                _Chomp(pad),
                nn.ReLU(),
                nn.Dropout(dropout),
            ]
        self.net = nn.Sequential(*layers)
        self.down = nn.Conv1d(i, o, 1) if i != o else nn.Identity()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.relu(self.net(x) + self.down(x))


class WordTCN(nn.Module):
    """Yoon's text encoder: learned word embeddings per frame, a 4-level TCN, Linear to 32."""

    def __init__(
        self,
        vocab_size: int,
        dim: int = 300,
        levels: int = 4,
        out_dim: int = 32,
        dropout: float = 0.1,
    ) -> None:
        super().__init__()
        self.embed = nn.Embedding(vocab_size, dim, padding_idx=0)
        self.tcn = nn.Sequential(
            *[TemporalBlock(dim, dim, 2, 2**i, dropout) for i in range(levels)]
        )
        self.out = nn.Linear(dim, out_dim)

    def forward(self, words: torch.Tensor) -> torch.Tensor:
        """(B, 34) word ids -> (B, 34, 32)."""
        return self.out(self.tcn(self.embed(words).transpose(1, 2)).transpose(1, 2))


class StyleEncoder(nn.Module):
    """Variational style from the speaker id: z = mu + eps * sigma (mu at eval)."""

    def __init__(self, n_speakers: int, dim: int = 16) -> None:
        super().__init__()
        self.embed = nn.Sequential(nn.Embedding(n_speakers, dim), nn.Linear(dim, dim))
        self.mu = nn.Linear(dim, dim)
        self.logvar = nn.Linear(dim, dim)

    def forward(self, speaker: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        h = self.embed(speaker)
        mu, logvar = self.mu(h), self.logvar(h)
        z = mu + torch.randn_like(mu) * torch.exp(0.5 * logvar) if self.training else mu
        return z, mu, logvar


class GeneratorOutput(NamedTuple):
    poses: torch.Tensor  # (B, 34, 27) with the seed frames equal to the seed
    raw: torch.Tensor  # (B, 34, 27) the network's output on every frame
    z: torch.Tensor  # (B, style_dim)
    mu: torch.Tensor
    logvar: torch.Tensor
    audio_feat: torch.Tensor | None  # (B, 34, 32); None for the text-only variant


def seed_input(seed: torch.Tensor, n_frames: int = N_FRAMES) -> torch.Tensor:
    """(B, 4, 27) seed poses -> (B, 34, 28): the seed then zeros, and the bit (1 on the seed)."""
    b, k, d = seed.shape
    x = seed.new_zeros(b, n_frames, d + 1)
    x[:, :k, :d] = seed
    x[:, :k, d] = 1.0
    return x


class Generator(nn.Module):
    """The co-speech pose generator (module docstring); ``ModelConfig`` picks the variant."""

    def __init__(self, cfg: ModelConfig) -> None:
        super().__init__()
        self.cfg = cfg
        self.register_buffer("mean_pose", torch.zeros(POSE_DIM))
        in_dim = POSE_DIM + 1 + cfg.style_dim
        if cfg.modality != "text":
            self.audio = AudioEncoder(cfg.audio_dim)
            in_dim += cfg.audio_dim
        if cfg.modality != "audio":
            if cfg.text_encoder == "tcn":
                self.words = WordTCN(cfg.vocab_size, cfg.word_dim, 4, 32, cfg.dropout)
                in_dim += 32
            else:
                in_dim += TEXT_DIM
        self.style = StyleEncoder(cfg.n_speakers, cfg.style_dim)
        if cfg.encoder == "gru":
            self.rnn = nn.GRU(
                in_dim,
                cfg.hidden,
                cfg.layers,
                batch_first=True,
                bidirectional=True,
                dropout=cfg.dropout if cfg.layers > 1 else 0.0,
            )
        else:
            self.proj = nn.Linear(in_dim, cfg.hidden)
            self.pos = nn.Parameter(torch.randn(1, N_FRAMES, cfg.hidden) * 0.02)
            layer = nn.TransformerEncoderLayer(
                cfg.hidden, cfg.heads, 2 * cfg.hidden, cfg.dropout, batch_first=True
            )
            self.transformer = nn.TransformerEncoder(layer, cfg.layers, enable_nested_tensor=False)
        self.out = nn.Sequential(
            nn.Linear(cfg.hidden, cfg.hidden // 2),
            nn.LeakyReLU(inplace=True),
            nn.Linear(cfg.hidden // 2, POSE_DIM),
        )

    def forward(
        self,
        seed: torch.Tensor,
        audio: torch.Tensor | None = None,
        text: torch.Tensor | None = None,
        words: torch.Tensor | None = None,
        speaker: torch.Tensor | None = None,
        audio_feat: torch.Tensor | None = None,
    ) -> GeneratorOutput:
        """seed (B, 4, 27); audio (B, 36266); text (B, 384); words (B, 34); speaker (B,).

        ``audio_feat`` (B, 34, 32): the audio features of an earlier call on the same audio
        (its ``audio_feat``), which then is not encoded again (the diversity pass).
        """
        b = seed.shape[0]
        parts = [seed_input(seed - self.mean_pose)]
        if self.cfg.modality != "text":
            audio_feat = self.audio(audio) if audio_feat is None else audio_feat
            parts.append(audio_feat)
        if self.cfg.modality != "audio":
            if self.cfg.text_encoder == "tcn":
                parts.append(self.words(words))
            else:
                parts.append(text[:, None, :].expand(b, N_FRAMES, TEXT_DIM))
        z, mu, logvar = self.style(speaker)
        parts.append(z[:, None, :].expand(b, N_FRAMES, z.shape[-1]))
        x = torch.cat(parts, dim=-1)
        if self.cfg.encoder == "gru":
            h, _ = self.rnn(x)
            h = h[..., : self.cfg.hidden] + h[..., self.cfg.hidden :]
        else:
            h = self.transformer(self.proj(x) + self.pos[:, : x.shape[1]])
        raw = self.out(h) + self.mean_pose
        poses = torch.cat([seed, raw[:, seed.shape[1] :]], dim=1)
        return GeneratorOutput(poses, raw, z, mu, logvar, audio_feat)


class Discriminator(nn.Module):
    """Yoon's ConvDiscriminator: 3 convolutions, a bidirectional GRU, P(real) per sample."""

    def __init__(self, hidden: int = 64, layers: int = 4, n_frames: int = N_FRAMES) -> None:
        super().__init__()
        self.hidden = hidden
        self.conv = nn.Sequential(
            nn.Conv1d(POSE_DIM, 16, 3),
            nn.BatchNorm1d(16),
            nn.LeakyReLU(0.2, inplace=True),
            nn.Conv1d(16, 8, 3),
            nn.BatchNorm1d(8),
            nn.LeakyReLU(0.2, inplace=True),
            nn.Conv1d(8, 8, 3),
        )
        self.gru = nn.GRU(
            8,
            hidden,
            layers,
            batch_first=True,
            bidirectional=True,
            dropout=0.3 if layers > 1 else 0.0,
        )
        self.out = nn.Linear(hidden, 1)
        self.out2 = nn.Linear(n_frames - 6, 1)

    def forward(self, poses: torch.Tensor) -> torch.Tensor:
        """(B, 34, 27) -> (B,) probability that the motion is real."""
        h, _ = self.gru(self.conv(poses.transpose(1, 2)).transpose(1, 2))
        h = h[..., : self.hidden] + h[..., self.hidden :]
        return torch.sigmoid(self.out2(self.out(h).squeeze(-1))).squeeze(-1)
