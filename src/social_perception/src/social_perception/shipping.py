"""Shipped checkpoints (``models/<task>.pt``) whose cards a test can check again here.

A run's card has the full test split's metrics, which take minutes to render again. So the
shipped card adds a ``check``: the network's and the geometric baseline's metrics on the first
``CHECK_SCENES`` scenes of the test split, with the data settings that rendered them. Rendering
is deterministic per seed, so `check_metrics` on those scenes gives the same figures again,
within float noise (`CHECK_TOLERANCE`); ``test_shipped.py`` does that for the three networks.

    rosrun social_perception ship.py --model willingness --run runs/willingness/checkpoint.pt \\
        --data data/perception
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from .config import NetsConfig, load_config
from .dataset import SceneRenderer, concatenate, load_manifest
from .dataset_config import dataset_config_from_mapping
from .runs import evaluate_on
from .training import load_checkpoint, save_checkpoint

MODELS_DIR = Path(__file__).resolve().parents[2] / "models"
CHECK_SCENES = 10  # test scenes rendered again by the check (about 0.7 s each)
# how far a check's figure may move between machines (float noise in torch's kernels)
CHECK_TOLERANCE = {"accuracy": 0.01, "macro_f1": 0.01, "mae": 0.005, "pearson": 0.01}


def shipped_path(task: str) -> Path:
    return MODELS_DIR / f"{task}.pt"


def render_check_scenes(
    seeds: Sequence[int], data_config: Mapping[str, Any], nets: NetsConfig | None = None
) -> dict:
    """The samples of scenes ``seeds``, rendered with the data settings that made the data."""
    renderer = SceneRenderer(dataset_config_from_mapping(data_config), nets)
    return concatenate([renderer.render(seed) for seed in seeds])


def check_metrics(
    task: str, net, data: dict, data_config: Mapping[str, Any], nets: NetsConfig | None = None
) -> dict:
    """The network's and the baseline's metrics on ``data`` (no figures drawn)."""
    nets = nets or load_config()
    params = dataset_config_from_mapping(data_config).baseline
    return evaluate_on(task, net, data, nets, params, out=None)


def ship(
    task: str, run_checkpoint: str | Path, data_dir: str | Path, out: str | Path | None = None
) -> Path:
    """Copies a run's checkpoint to ``out`` (default `shipped_path`) with the card's ``check``."""
    net, ck = load_checkpoint(run_checkpoint)
    if ck["model"] != task:
        raise ValueError(f"{run_checkpoint} holds a {ck['model']} network, not {task}")
    manifest = load_manifest(data_dir)
    seeds = list(manifest["seeds"]["test"][:CHECK_SCENES])
    data = render_check_scenes(seeds, manifest["config"])
    card = dict(ck["card"])
    card["check"] = {
        "scenes": seeds,
        "data_config": manifest["config"],
        "metrics": check_metrics(task, net, data, manifest["config"]),
    }
    return save_checkpoint(out or shipped_path(task), net, card)


def rescore(task: str, why: str, path: str | Path | None = None) -> Path:
    """The shipped card's ``check`` scored again on its scenes as rendered now, the network
    unchanged, with ``why`` and the figures it replaces kept in ``check["rescored"]``. For a
    change to the simulation that renders the scenes (the fake ARI's people): the full test
    split's metrics stay those of the data the network was trained and tested on."""
    path = Path(path or shipped_path(task))
    net, ck = load_checkpoint(path)
    card = dict(ck["card"])
    check = dict(card["check"])
    data = render_check_scenes(check["scenes"], check["data_config"])
    previous = {k: v for k, v in check.items() if k not in ("scenes", "data_config")}
    check["metrics"] = check_metrics(task, net, data, check["data_config"])
    check["rescored"] = [*previous.pop("rescored", []), {"why": why, "was": previous["metrics"]}]
    card["check"] = check
    return save_checkpoint(path, net, card)


def compare(card_metrics: Mapping[str, Any], metrics: Mapping[str, Any]) -> list[str]:
    """What differs beyond `CHECK_TOLERANCE` between a card's check and a new one ([] if none)."""
    differences = []
    for who, card, new in (
        ("network", card_metrics, metrics),
        ("geometric", card_metrics.get("geometric", {}), metrics.get("geometric", {})),
    ):
        for name, tolerance in CHECK_TOLERANCE.items():
            if name in card and abs(float(card[name]) - float(new[name])) > tolerance:
                differences.append(f"{who} {name}: card {card[name]:.4f}, now {new[name]:.4f}")
    return differences
