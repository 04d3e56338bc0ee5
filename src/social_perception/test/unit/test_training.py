"""The training loop: a few steps learn a fixed batch, for each network; checkpoints and cards."""

from __future__ import annotations

import json

import pytest
import torch
from social_perception.training import (
    LOSSES,
    TrainConfig,
    Trainer,
    evaluate_classifier,
    evaluate_regression,
    fit,
    load_checkpoint,
    loss_name,
    seed_everything,
)

from social_perception.config import ACTIONS, ADDRESSEES
from social_perception.models import build_model

# the engagement network smaller than its defaults (32 px, 4 frames): the loop is under test here,
# and its default 10 x 64 x 64 frames cost ~0.15 s a step
SMALL = {"willingness": None, "engagement": {"frame_px": 32, "window": 4}, "addressee": None}


def fixed_batch(name: str, b: int = 6, seed: int = 0):
    """A batch whose targets show in the inputs' brightness: a few steps can start to learn it."""
    g = torch.Generator().manual_seed(seed)
    label = torch.arange(b) % 3
    if name == "willingness":
        frames = 0.5 * torch.rand(b, 1, 198, 198, generator=g) + 0.25 * label.view(-1, 1, 1, 1)
        return (frames,), label
    if name == "engagement":
        value = torch.linspace(0.1, 0.9, b)
        frames = 0.2 * torch.rand(b, 4, 3, 32, 32, generator=g) + 0.8 * value.view(-1, 1, 1, 1, 1)
        return (frames,), value
    faces = 0.5 * torch.rand(b, 10, 3, 32, 32, generator=g) + 0.25 * label.view(-1, 1, 1, 1, 1)
    return (faces, torch.rand(b, 10, 18, 3, generator=g)), label


def eval_loss(model, cfg, batch) -> float:
    model.eval()
    with torch.no_grad():
        return LOSSES[loss_name(model, cfg)](model(*batch[0]), batch[1]).item()


@pytest.mark.parametrize(("name", "loss"), [("willingness", ""), ("engagement", ""),
                                            ("engagement", "bce"), ("addressee", "")])
def test_a_few_steps_reduce_the_loss_on_a_fixed_batch(name, loss):
    seed_everything(0)
    model = build_model(name, SMALL[name])
    cfg = TrainConfig(lr=3e-3, loss=loss)
    batch = fixed_batch(name)
    before = eval_loss(model, cfg, batch)
    trainer = Trainer(model, cfg)
    for _ in range(15):
        trainer.step(*batch)
    after = eval_loss(model, cfg, batch)
    # BCE against soft targets cannot go below the targets' own entropy: compare what is above it
    floor = LOSSES["bce"](batch[1], batch[1]).item() if loss == "bce" else 0.0
    assert after - floor < 0.8 * (before - floor), (name, loss, before, after, floor)


def test_each_network_gets_the_loss_that_fits_its_output():
    cfg = TrainConfig()
    assert [loss_name(build_model(n, SMALL[n]), cfg) for n in SMALL] == [
        "cross_entropy", "mse", "nll"]
    with pytest.raises(ValueError, match="loss 'mse' does not fit the addressee network"):
        Trainer(build_model("addressee"), TrainConfig(loss="mse"))
    with pytest.raises(ValueError, match="loss 'l1'"):
        TrainConfig(loss="l1")
    with pytest.raises(ValueError, match="steps = 0"):
        TrainConfig(steps=0)


@pytest.mark.parametrize("name", sorted(SMALL))
def test_a_checkpoint_round_trips_with_its_card(tmp_path, name):
    seed_everything(1)
    model = build_model(name, SMALL[name])
    batch = fixed_batch(name, b=3)
    if name == "engagement":
        evaluate = lambda m: evaluate_regression(m, [batch])  # noqa: E731
    else:
        classes = ACTIONS if name == "willingness" else ADDRESSEES
        evaluate = lambda m: evaluate_classifier(m, [batch], classes)  # noqa: E731
    cfg = TrainConfig(steps=3, checkpoint_every=2, seed=5)
    path = fit(model, lambda rng: batch, cfg, tmp_path, data="three fixed samples",
               evaluate=evaluate)
    assert path == tmp_path / "checkpoint.pt"
    assert (tmp_path / "checkpoint_2.pt").exists() and not (tmp_path / "checkpoint_4.pt").exists()
    assert len((tmp_path / "log.csv").read_text().splitlines()) == 1 + 3
    loaded, ck = load_checkpoint(path)
    model.eval()
    with torch.no_grad():
        assert torch.equal(loaded(*batch[0]), model(*batch[0]))
    card = ck["card"]
    assert (card["model"], card["data"], card["steps"], card["seed"]) == (
        name, "three fixed samples", 3, 5)
    assert card["wall_time_s"] > 0 and card["train"]["steps"] == 3
    assert set(card["metrics"]) >= ({"mae", "pearson"} if name == "engagement"
                                    else {"accuracy", "macro_f1", "confusion"})
    assert json.loads(path.with_suffix(".card.json").read_text())["steps"] == 3
    if name != "engagement":
        assert card["confusion_png"] == "confusion.png"
        assert (tmp_path / "confusion.png").read_bytes()[:4] == b"\x89PNG"
    assert load_checkpoint(tmp_path / "checkpoint_2.pt")[1]["card"]["steps"] == 2


def test_the_seed_makes_a_run_repeatable(tmp_path):
    outputs, batch = [], fixed_batch("addressee", b=2)
    for run in ("a", "b"):
        seed_everything(2)
        model = build_model("addressee")
        fit(model, lambda rng: batch, TrainConfig(steps=2, seed=3), tmp_path / run)
        outputs.append(load_checkpoint(tmp_path / run / "checkpoint.pt")[0](*batch[0]))
    assert torch.equal(outputs[0], outputs[1])


class Bar:
    """A stand-in for tqdm: iterates the steps and keeps what ``set_postfix`` shows."""

    def __init__(self, steps: range) -> None:
        self.steps, self.shown = steps, []

    def __iter__(self):
        return iter(self.steps)

    def set_postfix(self, **values) -> None:
        self.shown.append(values)


def test_the_progress_bar_shows_the_loss_and_the_log_says_how_it_goes(tmp_path, caplog):
    bars = []
    batch = fixed_batch("addressee", b=2)
    with caplog.at_level("INFO", logger="social_perception.training"):
        fit(build_model("addressee"), lambda rng: batch, TrainConfig(steps=4, log_every=2),
            tmp_path, progress=lambda r: bars.append(Bar(r)) or bars[-1])
    assert len(bars[0].shown) == 4 and "loss" in bars[0].shown[0]
    steps = [r.getMessage() for r in caplog.records if r.getMessage().startswith("step ")]
    assert [m.split()[1] for m in steps] == ["2/4", "4/4"]
