"""The networks' shapes as the seed gives them (issue 13), and what their outputs mean."""

from __future__ import annotations

import pytest
import torch

from social_perception.config import AddresseeConfig, EngagementConfig, WillingnessConfig
from social_perception.models import (
    SKELETON_DIM,
    AddresseeNet,
    EngagementNet,
    WillingnessNet,
    build_model,
)


@pytest.fixture(autouse=True)
def seeded():
    torch.manual_seed(0)


def test_willingness_goes_198_64_32_28_14_10_5_then_256_and_3():
    net = WillingnessNet().eval()
    x = torch.rand(2, 1, 198, 198)
    sides = []
    for block in net.features[:3]:
        conv, relu, pool = block
        x = conv(x)
        sides.append(x.shape[-1])
        x = pool(relu(x))
        sides.append(x.shape[-1])
    assert sides == [64, 32, 28, 14, 10, 5]
    assert [b[0].out_channels for b in net.features[:3]] == [16, 32, 64]
    assert [b[0].kernel_size for b in net.features[:3]] == [(9, 9), (5, 5), (5, 5)]
    assert [b[0].stride for b in net.features[:3]] == [(3, 3), (1, 1), (1, 1)]
    dense, out = net.head[0], net.head[-1]
    assert (dense.in_features, dense.out_features) == (64 * 5 * 5, 256)
    assert any(isinstance(m, torch.nn.Dropout) for m in net.head)
    assert (out.in_features, out.out_features) == (256, 3)
    frames = torch.rand(4, 1, 198, 198)
    assert net(frames).shape == (4, 3)
    probs = net.probabilities(frames)
    assert torch.allclose(probs.sum(-1), torch.ones(4), atol=1e-6)
    assert torch.equal(net.act(frames), probs.argmax(-1))


def test_willingness_takes_stacked_frames_and_refuses_too_small_images():
    assert WillingnessNet(WillingnessConfig(frames=4))(torch.rand(1, 4, 198, 198)).shape == (1, 3)
    assert WillingnessNet(WillingnessConfig(image_px=102))(torch.rand(1, 1, 102, 102)).shape == (
        1, 3)
    with pytest.raises(ValueError, match="willingness.image_px = 101"):
        WillingnessConfig(image_px=101)


def test_engagement_reads_a_window_of_frames_into_one_value_in_0_1():
    net = EngagementNet().eval()
    assert net.cfg.window == 10
    frames = torch.rand(3, net.cfg.window, 3, 64, 64)
    feats = net.frame_features(frames)
    assert feats.shape == (3, 10, 64) and net.lstm.input_size == 64
    value = net(frames)
    assert value.shape == (3,) and ((value > 0) & (value < 1)).all()
    assert torch.equal(net.from_features(feats), value)  # what a node caching features gets
    frames.requires_grad_(True)  # every frame of the window reaches the value, the first too
    net(frames).sum().backward()
    assert (frames.grad.flatten(2).abs().sum(-1) > 0).all()


def test_engagement_window_is_configurable():
    net = EngagementNet(EngagementConfig(window=4, frame_px=32)).eval()
    assert net(torch.rand(2, 4, 3, 32, 32)).shape == (2,)


def test_addressee_fuses_face_and_skeleton_per_frame_over_10_frames():
    net = AddresseeNet().eval()
    cfg = net.cfg
    assert cfg.seq_len == 10 and SKELETON_DIM == 54
    faces, skeletons = torch.rand(2, 10, 3, 32, 32), torch.rand(2, 10, 18, 3)
    assert net.face(faces.flatten(0, 1)).shape == (20, cfg.face_dim)
    assert sum(isinstance(m, torch.nn.Conv2d) for m in net.face.modules()) == 2
    assert net.skeleton[0].in_features == 54
    fused = net.fuse(faces, skeletons)
    assert fused.shape == (2, 10, cfg.face_dim + cfg.skeleton_dim) == (2, 10, 128)
    assert net.lstm.input_size == cfg.fused_dim == 128
    linears = [m for m in net.head if isinstance(m, torch.nn.Linear)]
    assert [(m.in_features, m.out_features) for m in linears] == [(64, 32), (32, 3)]
    logp = net(faces, skeletons)
    assert logp.shape == (2, 3) and (logp <= 0).all()
    assert torch.allclose(logp.exp().sum(-1), torch.ones(2), atol=1e-6)


def test_addressee_ignores_where_an_unseen_keypoint_is():
    net = AddresseeNet(AddresseeConfig()).eval()
    faces, skeletons = torch.rand(1, 10, 3, 32, 32), torch.rand(1, 10, 18, 3)
    skeletons[..., 5, 2] = 0.0  # keypoint 5 (left shoulder) not seen
    moved = skeletons.clone()
    moved[..., 5, :2] += 0.3
    assert torch.equal(net(faces, moved), net(faces, skeletons))


def test_build_model_by_name_with_a_checkpoints_config():
    net = build_model("engagement", {"window": 6, "conv_channels": [8, 16], "frame_px": 32})
    assert isinstance(net, EngagementNet) and net.cfg.conv_channels == (8, 16)
    with pytest.raises(ValueError, match="model 'gaze'"):
        build_model("gaze")
    with pytest.raises(ValueError, match="addressee config .*unexpected keyword.*'layers'"):
        build_model("addressee", {"layers": 2})
