"""The shipped checkpoints (models/*.pt) give their cards' figures again on scenes rendered here.

Each card's ``check`` names the test scenes it was scored on and the data settings; rendering
them again (about 7 s for the ten scenes the three cards share) and scoring network and
geometric baseline must reproduce the card within `CHECK_TOLERANCE`.
"""

from __future__ import annotations

import json

import pytest
from social_perception.dataset import TASKS
from social_perception.shipping import (
    check_metrics,
    compare,
    render_check_scenes,
    shipped_path,
)
from social_perception.training import load_checkpoint

_rendered: dict[str, dict] = {}


def rendered(check: dict) -> dict:
    """The check's scenes, rendered once per distinct scene list and settings."""
    key = json.dumps([check["scenes"], check["data_config"]], sort_keys=True)
    if key not in _rendered:
        _rendered[key] = render_check_scenes(check["scenes"], check["data_config"])
    return _rendered[key]


@pytest.mark.parametrize("task", TASKS)
def test_the_shipped_checkpoint_gives_its_cards_figures_again(task: str) -> None:
    net, ck = load_checkpoint(shipped_path(task))
    card = ck["card"]
    assert card["metrics"]["n"] > 100, "the card's full test split is too small to say much"
    assert "geometric" in card["metrics"], "the card lacks the geometric baseline's figures"
    check = card["check"]
    assert len(check["scenes"]) >= 5
    metrics = check_metrics(task, net, rendered(check), check["data_config"])
    assert metrics["n"] == check["metrics"]["n"], "the scenes rendered other samples"
    assert compare(check["metrics"], metrics) == []


def test_a_changed_figure_is_reported() -> None:
    card = {"accuracy": 0.80, "macro_f1": 0.70, "geometric": {"accuracy": 0.5}}
    now = {"accuracy": 0.80, "macro_f1": 0.60, "geometric": {"accuracy": 0.5}}
    assert compare(card, now) == ["network macro_f1: card 0.7000, now 0.6000"]


def test_rescore_scores_the_check_again_and_keeps_what_it_replaces(tmp_path) -> None:
    """After a change to the simulation that renders the scenes (`ship.py --rescore WHY`)."""
    from social_perception.shipping import rescore
    from social_perception.training import save_checkpoint

    net, ck = load_checkpoint(shipped_path("engagement"))
    card = dict(ck["card"])
    stale = {**card["check"]["metrics"], "n": 1}
    card["check"] = {**card["check"], "scenes": card["check"]["scenes"][:2], "metrics": stale}
    path = save_checkpoint(tmp_path / "engagement.pt", net, card)
    rescore("engagement", "the people walk differently", path)
    check = load_checkpoint(path)[1]["card"]["check"]
    assert check["rescored"][-1] == {"why": "the people walk differently", "was": stale}
    data = render_check_scenes(check["scenes"], check["data_config"])
    assert check["metrics"] == check_metrics("engagement", net, data, check["data_config"])
    assert check["metrics"]["n"] > 1 and json.loads(path.with_suffix(".card.json").read_text())
