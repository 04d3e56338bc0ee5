"""The co-speech generator, its discriminator, losses, training and long utterances."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gesture_generation.co_speech.dataset import Split
from gesture_generation.co_speech.inference import generate_long
from gesture_generation.co_speech.model import (
    VARIANTS,
    AudioEncoder,
    Discriminator,
    Generator,
    StyleEncoder,
    WordTCN,
    seed_input,
    variant_config,
)
from gesture_generation.co_speech.skeleton import AUDIO_SAMPLES, N_FRAMES, N_SEED, POSE_DIM
from gesture_generation.co_speech.training import (
    TrainConfig,
    Trainer,
    batch_tensors,
    diversity,
    fit,
    load_checkpoint,
)

SMALL = dict(hidden=32, layers=2, word_dim=16, vocab_size=20, disc_hidden=16, disc_layers=1)


@pytest.fixture(autouse=True, scope="module")
def one_thread():
    """One torch thread: on this 2-core machine, two threads beside other work are slower."""
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


def batch(b: int = 4, seed: int = 0) -> dict[str, torch.Tensor]:
    """A fixed batch; the poses are smooth curves, something a few steps can start to learn."""
    g = torch.Generator().manual_seed(seed)
    t = torch.arange(N_FRAMES)[None, :, None] / 15
    return {
        "poses": 0.5 * torch.sin(2 * t + 6 * torch.rand(b, 1, POSE_DIM, generator=g)),
        "audio": torch.randn(b, AUDIO_SAMPLES, generator=g) * 0.1,
        "text": torch.randn(b, 384, generator=g),
        "words": torch.randint(0, 20, (b, N_FRAMES), generator=g),
        "speaker": torch.arange(b) % 3,
    }


def run(gen, x):
    return gen(x["poses"][:, :N_SEED], x["audio"], x["text"], x["words"], x["speaker"])


def test_audio_encoder_reaches_34_frames():
    assert AudioEncoder()(torch.zeros(2, AUDIO_SAMPLES)).shape == (2, 34, 32)


def test_text_style_and_seed_shapes():
    assert WordTCN(20, 16)(torch.randint(0, 20, (2, N_FRAMES))).shape == (2, N_FRAMES, 32)
    z, mu, logvar = StyleEncoder(3).eval()(torch.tensor([0, 2]))
    assert z.shape == mu.shape == logvar.shape == (2, 16) and torch.equal(z, mu)
    x = seed_input(torch.ones(2, N_SEED, POSE_DIM))
    assert x.shape == (2, N_FRAMES, POSE_DIM + 1)
    assert (x[:, :N_SEED] == 1).all() and (x[:, N_SEED:] == 0).all()


@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_every_variant_continues_its_seed(variant):
    torch.manual_seed(0)
    gen = Generator(variant_config(variant, n_speakers=3, **SMALL)).eval()
    x = batch()
    out = run(gen, x)
    assert out.poses.shape == out.raw.shape == (4, N_FRAMES, POSE_DIM)
    assert out.z.shape == (4, 16)
    torch.testing.assert_close(out.poses[:, :N_SEED], x["poses"][:, :N_SEED], rtol=0, atol=0)
    torch.testing.assert_close(out.poses[:, N_SEED:], out.raw[:, N_SEED:])


def test_modalities_are_what_the_variant_reads():
    torch.manual_seed(0)
    x, y = batch(seed=1), batch(seed=1)
    y["audio"] = torch.randn_like(y["audio"])
    for variant, moves in (("text_gru", False), ("audio_gru", True)):
        gen = Generator(variant_config(variant, n_speakers=3, **SMALL)).eval()
        changed = not torch.allclose(run(gen, x).raw, run(gen, y).raw)
        assert changed == moves, variant


def test_discriminator_gives_a_probability_per_clip():
    p = Discriminator(16, 1)(torch.randn(5, N_FRAMES, POSE_DIM))
    assert p.shape == (5,) and ((p > 0) & (p < 1)).all()


def test_variant_config_rejects_unknown_names():
    with pytest.raises(ValueError, match="variant 'gan'"):
        variant_config("gan", 3)
    with pytest.raises(ValueError, match="encoder 'lstm'"):
        variant_config("trimodal_gru", 3, encoder="lstm")


def test_diversity_rewards_different_poses_for_different_styles():
    a, z = torch.zeros(2, N_FRAMES, POSE_DIM), torch.zeros(2, 16)
    assert diversity(a, a + 1, z, z + 1) < diversity(a, a + 0.1, z, z + 1) < 0


@pytest.mark.parametrize("variant", ["trimodal_gru", "yoon"])
def test_a_few_steps_reduce_the_loss_on_a_fixed_batch(variant):
    torch.manual_seed(0)
    gen = Generator(variant_config(variant, n_speakers=3, **SMALL))
    trainer = Trainer(gen, Discriminator(16, 1), TrainConfig(lr=2e-3, warmup_steps=10))
    x = batch(4)
    losses = [trainer.step(x)["rec"] for _ in range(15)]
    assert losses[-1] < 0.8 * losses[0], losses
    assert "d" in trainer.step(x)  # the GAN runs after the warm-up


def split(n: int = 6) -> Split:
    x = batch(n)
    return Split(
        poses=x["poses"].numpy(),
        audio=x["audio"].numpy().astype(np.float16),
        words=x["words"].numpy(),
        speaker=x["speaker"].numpy(),
        sentence=np.arange(n),
        text=x["text"].numpy(),
    )


def test_fit_logs_and_checkpoints_and_reloads(tmp_path):
    data = split()
    assert batch_tensors(data, np.array([0, 2]))["audio"].dtype == torch.float32
    gen = Generator(variant_config("trimodal_gru", n_speakers=3, **SMALL))
    path = fit(
        gen,
        Discriminator(16, 1),
        data,
        TrainConfig(batch_size=4, warmup_steps=2),
        4,
        tmp_path,
        checkpoint_every=2,
        extra={"variant": "trimodal_gru"},
    )
    lines = (tmp_path / "log.csv").read_text().splitlines()
    assert lines[0] == "step,loss,rec,div,g_gan,d" and len(lines) == 5
    assert (tmp_path / "checkpoint_2.pt").exists()
    again, ck = load_checkpoint(path)
    assert ck["variant"] == "trimodal_gru" and ck["step"] == 4
    x = batch()
    torch.testing.assert_close(run(gen.eval(), x).poses, run(again, x).poses)


def test_long_utterances_are_windowed_and_blended():
    torch.manual_seed(0)
    gen = Generator(variant_config("trimodal_gru", n_speakers=3, **SMALL)).eval()
    seed = np.random.default_rng(0).normal(size=(N_SEED, POSE_DIM)).astype(np.float32)
    audio = np.random.default_rng(1).normal(0, 0.1, 16000 * 7).astype(np.float32)
    out = generate_long(gen, audio, np.zeros(384, np.float32), 1, seed, n_frames=100)
    assert out.shape == (100, POSE_DIM)
    np.testing.assert_array_equal(out[:N_SEED], seed)
    with pytest.raises(ValueError, match="n_frames must be >= 34"):
        generate_long(gen, audio, np.zeros(384, np.float32), 1, seed, n_frames=20)
