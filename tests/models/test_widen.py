"""Widening a LayoutNet keeps what it computes (griha.models.widen)."""

import pytest
import torch

from griha.models.nets.layoutnet import LayoutNet
from griha.models.widen import widen_layoutnet


def _trained_like(norm):
    torch.manual_seed(0)
    net = LayoutNet(width_mult=0.0625, head_hidden=16, norm=norm)
    for m in net.modules():  # running statistics and affine terms away from their defaults
        if isinstance(m, torch.nn.BatchNorm2d):
            m.running_mean.uniform_(-0.5, 0.5)
            m.running_var.uniform_(0.5, 2.0)
            m.weight.data.uniform_(0.5, 1.5)
            m.bias.data.uniform_(-0.2, 0.2)
    return net


@pytest.mark.parametrize("norm", ["batch", None])
@pytest.mark.parametrize("factor", [2, 3])
def test_the_wider_network_computes_the_same_maps_and_type(norm, factor):
    net = _trained_like(norm)
    wide = widen_layoutnet(net, factor)
    assert wide.widths == [w * factor for w in net.widths]
    assert sum(p.numel() for p in wide.parameters()) > 3 * sum(p.numel() for p in net.parameters())
    x = torch.rand(2, 3, 40, 56)
    for mode in ("eval", "train"):  # train: BatchNorm's batch statistics, copies alike
        getattr(net, mode)()
        getattr(wide, mode)()
        wide.room_head[3].p = net.room_head[3].p = 0.0  # dropout off to compare the head
        a, b = net(x), wide(x)
        for key in ("boundary", "corner", "room_type"):
            torch.testing.assert_close(b[key], a[key], atol=2e-5, rtol=1e-4)


def test_noise_separates_the_copies_and_changes_little():
    net = _trained_like("batch").eval()
    wide = widen_layoutnet(net, 2, noise=0.01, seed=1).eval()
    w = wide.encoder[2][0].weight
    assert not torch.equal(w[: w.shape[0] // 2], w[w.shape[0] // 2:])
    x = torch.rand(1, 3, 40, 56)
    with torch.no_grad():
        diff = (torch.sigmoid(wide(x)["boundary"]) - torch.sigmoid(net(x)["boundary"])).abs().max()
    assert 0 < float(diff) < 0.05


def test_factors_that_cannot_copy_every_layer_are_refused():
    with pytest.raises(ValueError, match="integer"):
        widen_layoutnet(_trained_like("batch"), 1.5)
    # widths rounded at one channel: 1, 1, 1, 3, 5, 10, 20 do not double to those of 0.02
    with pytest.raises(ValueError, match="widths"):
        widen_layoutnet(LayoutNet(width_mult=0.01, head_hidden=8), 2)
