"""The rendered data: label rules, determinism, the split, shapes, and a tiny training run."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
import torch
from ari_fake_robot.ground_truth import SocialLabels
from social_perception.dataset import (
    SceneRenderer,
    inputs,
    load_split,
    make_dataset,
    split_seeds,
)
from social_perception.dataset_config import (
    DatasetConfig,
    LabelRules,
    SceneParams,
    dataset_config_from_mapping,
    load_dataset_config,
)
from social_perception.labels import (
    GREET,
    LEFT,
    LOOK,
    RIGHT,
    ROBOT,
    WAIT,
    engagement_value,
    side_of,
    willingness_label,
)
from social_perception.runs import RunConfig, train_run
from social_perception.scenes import Actor, script_scene
from social_perception.training import TrainConfig, load_checkpoint
from spring_common.world import World

from social_perception import baseline
from social_perception.config import load_config
from social_perception.models import build_model

RULES = LabelRules()
SHORT = dataclasses.replace(DatasetConfig(), scene=SceneParams(duration_s=3.0))


def labels(**kw) -> SocialLabels:
    base = dict(person_id="p", faces_robot=False, approaching=False, waving=False,
                pointing=False, speaking=False, addressee=None)
    return SocialLabels(**(base | kw))


@pytest.mark.parametrize(("kw", "distance", "speed", "action"), [
    ({"waving": True}, 5.0, 0.0, GREET),                          # a wave, even far
    ({"approaching": True, "faces_robot": True}, 3.0, 0.8, GREET),
    ({"approaching": True}, 3.0, 0.8, WAIT),                      # closing in sideways
    ({"faces_robot": True}, 4.5, 0.0, LOOK),
    ({}, 1.5, 0.0, LOOK),                                         # lingering close by
    ({}, 1.5, 1.0, WAIT),                                         # walking past, facing away
    ({}, 4.0, 0.0, WAIT),
])
def test_willingness_rule(kw, distance, speed, action):
    assert willingness_label(labels(**kw), distance, speed, RULES) == action


def test_engagement_formula_and_side():
    assert engagement_value(labels(), 0.0, 0.0, RULES) == 1.0
    assert engagement_value(labels(), math.pi, 1.0, RULES) == 0.0
    assert engagement_value(labels(), 0.5, 2.5, RULES) == pytest.approx(0.5 * 0.5)
    assert engagement_value(labels(waving=True), math.pi, 1.0, RULES) == pytest.approx(0.3)
    robot = (0.0, 0.0, 0.0)  # looking along +x: +y is its left
    assert side_of(robot, (3.0, 0.0), (3.0, 1.0)) == LEFT
    assert side_of(robot, (3.0, 0.0), (3.0, -1.0)) == RIGHT


def hand_made(actor: Actor, seed: int, duration_s: float):
    renderer = SceneRenderer(dataclasses.replace(
        DatasetConfig(), scene=SceneParams(duration_s=duration_s)))
    spec, _ = script_scene(seed, renderer.cfg.scene, renderer.model.base_radius_m, [actor],
                           background=False, actor_params=renderer.cfg.actors)
    assert [p["id"] for p in spec["people"]] == ["a0"], "the actor found no place in view"
    return renderer.render_world(seed, World.from_dict(spec))


def test_a_waving_person_approaching_is_to_be_greeted():
    data = hand_made(Actor("approach", wave=True), 12, 4.0)  # walks from 0.3 s, waves from 0.5 s
    assert list(data["will_frame"]) == [9, 14, 19]
    assert set(data["will_label"].tolist()) == {GREET}, data["will_label"]
    assert np.all(data["eng_target"] > 0.5), data["eng_target"]


def test_a_person_passing_by_facing_away_is_left_alone():
    data = hand_made(Actor("pass_by"), 12, 4.0)
    assert len(data["will_label"]) >= 2
    assert set(data["will_label"].tolist()) == {WAIT}, data["will_label"]
    assert np.all(data["eng_target"] < 0.2), data["eng_target"]


def test_same_seed_same_arrays():
    a, b = SceneRenderer(SHORT).render(1001), SceneRenderer(SHORT).render(1001)
    assert a.keys() == b.keys()
    for key in a:
        assert np.array_equal(a[key], b[key], equal_nan=a[key].dtype.kind == "f"), key
    assert len(a["track_seed"]) > 0


def test_the_config_refuses_bad_values_by_name():
    assert load_dataset_config() == DatasetConfig(), "dataset.yaml and the defaults differ"
    with pytest.raises(ValueError, match="scene.actor_weights"):
        dataset_config_from_mapping({"scene": {"actor_weights": {"dancing": 1.0}}})
    with pytest.raises(ValueError, match="unknown parameter"):
        dataset_config_from_mapping({"labels": {"near": 2.0}})


# -- a tiny dataset: two scenes of conversations (every task has samples), then training -------
TINY = dataset_config_from_mapping({
    "scene": {"duration_s": 4.0, "background_people": [0, 1], "actors": [2, 2],
              "actor_weights": {"conversation": 1.0, "approach": 1.0}},
    "split": {"test_fraction": 0.5}})


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("data")
    return out, make_dataset(out, scenes=2, seed=2000, config=TINY)


def test_the_split_is_by_scene_seed(tiny):
    out, manifest = tiny
    assert manifest["seeds"] == {"train": [2000], "test": [2001]}
    assert split_seeds(10, 5, 0.2) == ([5, 6, 7, 8, 9, 10, 11, 12], [13, 14])
    train, test = load_split(out, "train"), load_split(out, "test")
    assert set(train["track_seed"]) == {2000} and set(test["track_seed"]) == {2001}
    on_disk = json.loads((out / "manifest.json").read_text())
    assert on_disk["rule_version"] == 1
    assert sum(on_disk["histogram"]["train"]["willingness"].values()) == len(
        train["will_label"])


def test_samples_fit_the_networks(tiny):
    data, nets = load_split(tiny[0], "train"), load_config()
    for task in ("willingness", "engagement", "addressee"):
        assert tiny[1]["counts"]["train"][task] > 0, task
        x, y = inputs(data, task, np.arange(2), nets)
        with torch.no_grad():
            out = build_model(task).eval()(*(torch.from_numpy(a) for a in x))
        assert out.shape[0] == 2 and len(y) == 2, task
    x, _ = inputs(data, "addressee", np.arange(1), nets)
    assert x[0].shape == (1, 10, 3, 32, 32) and x[1].shape == (1, 10, 18, 3)


def test_the_baseline_predicts_every_test_sample(tiny):
    test = load_split(tiny[0], "test")
    params = TINY.baseline
    will = baseline.predict("willingness", test, params)
    assert len(will) == len(test["will_label"]) and set(will) <= {WAIT, LOOK, GREET}
    eng = baseline.predict("engagement", test, params)
    assert eng.shape == test["eng_target"].shape and np.all((eng >= 0) & (eng <= 1))
    assert len(baseline.predict("addressee", test, params)) == len(test["addr_label"])


@pytest.mark.parametrize("task", ["willingness", "engagement", "addressee"])
def test_a_tiny_run_writes_checkpoint_card_and_confusion(tiny, tmp_path, task):
    cfg = RunConfig(batch_size=4, train=TrainConfig(steps=2, checkpoint_every=0))
    path = train_run(task, tiny[0], tmp_path, config=cfg)
    _, ck = load_checkpoint(path)
    card = json.loads(path.with_suffix(".card.json").read_text())
    assert card["steps"] == 2 and "2001..2001" in card["data"]
    assert "geometric" in ck["card"]["metrics"]
    if task == "engagement":
        assert {"mae", "pearson"} <= set(card["metrics"]["geometric"])
    else:
        assert (tmp_path / "confusion.png").exists()
        assert (tmp_path / "confusion_geometric.png").exists()
        assert {"accuracy", "macro_f1"} <= set(card["metrics"]["geometric"])


def geometry_track(x: float, y: float, yaw: float, seconds: float = 3.0) -> np.ndarray:
    """(1, T, len(GEOMETRY)) ground truth: the robot at the origin facing +x, a person still."""
    rows = [(0.2 * k, 0.0, 0.0, 0.0, x, y, yaw, 0.0, 0.0, 0.0)
            for k in range(int(seconds / 0.2))]
    return np.array([rows], np.float32)


@pytest.mark.parametrize(("yaw", "action", "score"), [
    (math.pi, GREET, 0.625),   # facing the robot from 1.5 m for 3 s: gaze 1 x proximity 1 - 1.5/4
    (0.0, WAIT, 0.0),          # its back to the robot
])
def test_the_baseline_runs_the_managers_estimators(yaw, action, score):
    geo = geometry_track(1.5, 0.0, yaw)
    last = np.array([geo.shape[1] - 1])
    data = {"geometry": geo, "will_track": np.array([0]), "will_frame": last,
            "eng_track": np.array([0]), "eng_frame": last}
    params = baseline.social_params(DatasetConfig().baseline)  # the manager's shipped YAML
    assert baseline.willingness(data, params).tolist() == [action]
    assert baseline.engagement(data, params)[0] == pytest.approx(score, abs=1e-3)


def test_the_baseline_addressee_is_left_or_right_as_the_robot_sees_it():
    geo = geometry_track(3.0, 0.0, math.pi / 2)  # the speaker faces +y: the robot's left
    others = np.full((1, 32, 3), np.nan, np.float32)
    others[0, :2] = [(3.0, 1.0, -math.pi / 2), (3.0, -1.0, math.pi / 2)]
    data = {"geometry": geo, "addr_track": np.array([0]), "addr_frame": np.array([5]),
            "addr_text": np.array(["Shall we sit over there by the window?"]),
            "addr_others": others}
    assert baseline.addressee(data).tolist() == [LEFT]
    data["addr_text"] = np.array(["ARI, where is the pharmacy?"])  # names the robot
    assert baseline.addressee(data).tolist() == [ROBOT]
