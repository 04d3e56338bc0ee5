"""The online buffering (frames joined by stamp, ids, windows) and the runners' inputs, which must
be the data set's own for the same scene."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ari_fake_robot.simulation import Simulation
from social_perception.dataset import SceneRenderer
from social_perception.inference import (
    AddresseeRunner,
    CheckpointError,
    EngagementRunner,
    WillingnessRunner,
    load_network,
)
from social_perception.node_config import NodeConfig
from social_perception.online import (
    Frame,
    FrameAssembler,
    IdMap,
    OnlineConfig,
    Windows,
    person_views,
)
from social_perception.scenes import script_scene
from social_perception.training import save_checkpoint
from spring_common.robot_model import Frames
from spring_common.world import World

from social_perception.config import load_config
from social_perception.models import build_model

IMAGE = np.zeros((240, 320, 3), np.uint8)
BOX = (0.4, 0.2, 0.6, 0.9)


def test_a_frame_waits_for_its_rois_whichever_comes_first():
    frames = FrameAssembler(OnlineConfig(settle_s=0.05))
    frames.add_body("b1", 1.0, BOX)                   # a ROI before its image
    frames.add_image(1.0, IMAGE, now=10.0)
    frames.add_face("f1", 1.0, (0.45, 0.2, 0.55, 0.3))
    assert frames.ready(10.01) == [], "not settled yet"
    [f] = frames.ready(10.06)
    assert (f.stamp, list(f.bodies), list(f.faces)) == (1.0, ["b1"], ["f1"])
    frames.add_body("b1", 1.0, BOX)                   # late: its frame is gone
    assert frames.ready(20.0) == []


def test_a_newer_image_hands_the_older_frame_on_and_pending_frames_are_bounded():
    frames = FrameAssembler(OnlineConfig(settle_s=1.0, max_pending=2))
    frames.add_image(1.0, IMAGE, now=0.0)
    frames.add_image(1.2, IMAGE, now=0.0)
    assert [f.stamp for f in frames.ready(0.0)] == [1.0]
    for s in (1.4, 1.6, 1.8):
        frames.add_image(s, IMAGE, now=0.0)
    assert frames.dropped >= 1 and len(frames._pending) <= 2


def test_ids_map_bodies_to_people_and_lost_people_go():
    ids = IdMap()
    ids.set("p1", "body", "b7")
    ids.set("p1", "face", "f7")
    assert (ids.person_of("body", "b7"), ids.id_of("p1", "face")) == ("p1", "f7")
    assert ids.keep(["p2"]) == ["p1"] and ids.person_of("body", "b7") is None
    with pytest.raises(ValueError, match="id kind 'hand'"):
        ids.set("p1", "hand", "h1")


def test_bad_input_is_reported_not_used():
    ids = IdMap()
    ids.set("p1", "body", "b1")
    ids.set("p2", "body", "b2")
    ids.set("p3", "body", "b3")
    f = Frame(1.0, IMAGE, bodies={"b1": (math.nan, 0.2, 0.6, 0.9), "b2": (0.4, 0.5, 0.5, 0.55),
                                  "b3": BOX, "b9": BOX},
              skeletons={"b3": np.full((17, 3), 0.5)})
    views, problems = person_views(f, ids, min_body_px=24)
    assert not views["p1"].seen and "body b1" in problems.bad[0]
    assert not views["p2"].seen, "a 12 px body is not seen (the data's min_body_px)"
    assert views["p3"].seen and views["p3"].skeleton is None, "17 keypoints: no skeleton"
    assert problems.unknown_bodies == ["b9"]
    _, problems = person_views(Frame(1.0, np.zeros((0, 0, 3), np.uint8), {"b3": BOX}), ids, 24)
    assert problems.bad and "image" in problems.bad[0]


def test_windows_pad_like_the_data_set_forget_who_left_and_stay_bounded():
    w = Windows(3, lambda: 0, OnlineConfig(forget_after_s=1.0, max_people=2))
    w.push(0.0, {"a": 1})
    assert w.window("a") == [0, 0, 1], "frames before the first sighting are empty"
    w.push(0.2, {})
    assert w.window("a") == [0, 1, 0], "a frame not showing them is empty"
    w.push(0.4, {"b": 2})
    w.push(0.6, {"c": 3})
    assert sorted(w.people()) == ["b", "c"], "at most 2 people: the longest unseen goes"
    w.push(2.0, {"c": 4})
    assert w.people() == ["c"], "b unseen for 1.6 s is forgotten"


def test_configs_refuse_bad_values_by_name():
    with pytest.raises(ValueError, match="online.max_people"):
        OnlineConfig(max_people=0)
    with pytest.raises(ValueError, match="perception.tick: unknown key"):
        NodeConfig.from_params({"tick": 3})
    with pytest.raises(ValueError, match="perception.image_topic"):
        NodeConfig(image_topic="camera")
    assert NodeConfig(model="engagement").checkpoint_path.name == "engagement.pt"


def test_a_missing_or_wrong_checkpoint_says_what_to_do(tmp_path):
    with pytest.raises(CheckpointError, match="does not exist: train it"):
        load_network(tmp_path / "none.pt", "willingness")
    path = save_checkpoint(tmp_path / "e.pt", build_model("engagement"), {})
    with pytest.raises(CheckpointError, match="holds the 'engagement' network, not willingness"):
        load_network(path, "willingness")
    (tmp_path / "bad.pt").write_text("not torch")
    with pytest.raises(CheckpointError, match="cannot be read"):
        load_network(tmp_path / "bad.pt", "addressee")


def _f32(*values: float) -> tuple[float, ...]:
    return tuple(float(v) for v in np.float32(values))


def _views(frame, ids):
    return person_views(frame, ids, SceneRenderer().cfg.sampling.min_body_px)[0]


def test_the_runners_prepare_exactly_what_the_data_set_holds():
    """Scene 1007 (a conversation: addressee samples too) rendered by the data set, and the
    same scene's frames through the online path, their ROIs and skeletons in float32 as the
    messages carry them: the same squares, crops and windows."""
    seed = 1007
    r = SceneRenderer()
    nets = load_config()
    spec, _ = script_scene(seed, r.cfg.scene, r.model.base_radius_m, actor_params=r.cfg.actors)
    data = r.render_world(seed, World.from_dict(spec, "a"))
    sim = Simulation(r.sim_config, r.model, r.limits, Frames(), World.from_dict(spec, "b"),
                     seed=seed)
    sim.sync_people()
    online = OnlineConfig(forget_after_s=100.0)
    will = WillingnessRunner(build_model("willingness").eval())
    eng = EngagementRunner(build_model("engagement").eval(), online)
    addr = AddresseeRunner(build_model("addressee").eval(), online)
    track = {str(p): i for i, p in enumerate(data["track_person"])}
    ids = IdMap()
    checked = {"willingness": 0, "engagement": 0, "addressee": 0}
    s = r.cfg.scene
    for k in range(s.n_frames):
        for _ in range(s.frame_every):
            sim.step(0.0, 0.0, s.step_s, grid=False)
        speaking = {q.state.id for q in sim.ground_truth().people if q.state.speaking}
        cam = sim.camera_frame()
        frame = Frame(cam.t_s, cam.image)
        for v in cam.views:  # as the messages carry them: float32 (hri_msgs)
            ids.set(v.person_id, "body", v.person_id)
            ids.set(v.person_id, "face", v.person_id)
            if v.visible and v.body_roi is not None:
                b = v.body_roi
                frame.bodies[v.person_id] = _f32(b.xmin, b.ymin, b.xmax, b.ymax)
                frame.skeletons[v.person_id] = v.keypoints.astype(np.float32)
                if v.face_roi is not None and v.face_visible:
                    f = v.face_roi
                    frame.faces[v.person_id] = _f32(f.xmin, f.ymin, f.xmax, f.ymax)
        views = {p: v for p, v in _views(frame, ids).items() if p in track}
        people, squares = will.prepare(frame, views)
        for pid, sq in zip(people, squares if squares is not None else [], strict=True):
            rows = np.flatnonzero((data["will_track"] == track[pid]) & (data["will_frame"] == k))
            for row in rows:
                assert np.array_equal(sq, data["will_frames"][row]), (pid, k)
                checked["willingness"] += 1
        seen = [v for v in views.values() if v.seen]
        if seen:
            for v, crop in zip(seen, eng.crops(frame, seen), strict=True):
                assert np.array_equal(crop, data["body"][track[v.person], k]), (v.person, k)
                checked["engagement"] += 1
        speakers, faces, skeletons = addr.prepare(frame.stamp, frame, views, speaking)
        for i, pid in enumerate(speakers):
            rows = np.flatnonzero((data["addr_track"] == track[pid]) & (data["addr_frame"] == k))
            n = nets.addressee.seq_len
            for _ in rows:
                t = track[pid]
                assert np.array_equal(faces[i], data["face"][t, k - n + 1:k + 1]), (pid, k)
                assert np.array_equal(skeletons[i], data["skeleton"][t, k - n + 1:k + 1])
                checked["addressee"] += 1
    assert checked["willingness"] == len(data["will_label"]), checked
    assert checked["addressee"] == len(data["addr_label"]) > 0, checked
    assert checked["engagement"] > 0


def test_the_runners_give_one_output_per_person_seen_and_forget():
    online = OnlineConfig()
    ids = IdMap()
    for p in ("p1", "p2"):
        ids.set(p, "body", "b" + p)
    rng = np.random.default_rng(0)
    image = rng.integers(0, 255, (240, 320, 3), dtype=np.uint8)
    frame = Frame(0.0, image, bodies={"bp1": BOX, "bp2": (0.1, 0.3, 0.2, 0.8)})
    views = person_views(frame, ids, 24)[0]
    w = WillingnessRunner(build_model("willingness").eval()).step(frame, views)
    assert set(w) == {"p1", "p2"} and abs(sum(w["p1"].probabilities) - 1) < 1e-5
    eng = EngagementRunner(build_model("engagement").eval(), online)
    e = eng.step(0.0, frame, views)
    assert set(e) == {"p1", "p2"} and 0 <= e["p1"].value <= 1 and e["p1"].level in (1, 2)
    eng.forget("p1")
    assert eng.windows.people() == ["p2"]
    a = AddresseeRunner(build_model("addressee").eval(), online).step(0.0, frame, views, {"p2"})
    assert set(a) == {"p2"} and a["p2"].addressee in ("robot", "left", "right")
