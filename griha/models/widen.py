"""Widen a trained LayoutNet without changing what it computes (Net2Net, Chen et al. 2016).

A network ``factor`` times wider starts where the trained one stopped instead of from scratch:
every channel of the wider network is a copy of one channel of the trained one (channel
``j`` copies channel ``j mod w`` of a layer of width ``w``), and each layer's weights on its
copied input channels are divided among the copies, so the wider network's outputs equal the
trained one's (BatchNorm included, in training and in evaluation mode: copies have the same
batch statistics). ``noise`` adds a little Gaussian noise to the copied weights so that the
copies can learn different things; with ``noise=0`` the outputs agree to rounding.

    >>> import torch
    >>> from griha.models.nets.layoutnet import LayoutNet
    >>> net = LayoutNet(width_mult=0.0625, head_hidden=16, norm="batch").eval()
    >>> wide = widen_layoutnet(net, 2).eval()
    >>> wide.widths[0], net.widths[0]
    (4, 2)
    >>> x = torch.rand(1, 3, 32, 48)
    >>> bool(torch.allclose(wide(x)["boundary"], net(x)["boundary"], atol=1e-5))
    True
"""

from __future__ import annotations

import torch
from torch import nn

__all__ = ["widen_layoutnet"]


class _Map:
    """Which trained channel each channel of a wider tensor copies, and by how many copies.

    ``idx[i]``: the trained channel that channel ``i`` copies; ``div[i]``: the number of
    channels of the wider tensor that copy the same one (a layer reading the tensor divides
    its weights on them by that).
    """

    def __init__(self, idx: torch.Tensor, div: torch.Tensor) -> None:
        self.idx, self.div, self.old = idx, div, int(idx.max()) + 1 if idx.numel() else 0

    @classmethod
    def same(cls, n: int) -> _Map:
        return cls(torch.arange(n), torch.ones(n))

    @classmethod
    def widened(cls, old: int, factor: int) -> _Map:
        return cls(torch.arange(old * factor) % old, torch.full((old * factor,), float(factor)))

    def cat(self, other: _Map) -> _Map:
        return _Map(torch.cat([self.idx, other.idx + self.old]), torch.cat([self.div, other.div]))


def _copy_conv(old: nn.Conv2d, new: nn.Conv2d, inp: _Map, out: _Map, noise: float,
               gen: torch.Generator) -> None:
    w = old.weight.detach()[out.idx][:, inp.idx] / inp.div.view(1, -1, 1, 1)
    if noise > 0:
        w = w + noise * float(old.weight.detach().std()) * torch.randn(w.shape, generator=gen)
    new.weight.data.copy_(w)
    if old.bias is not None:
        new.bias.data.copy_(old.bias.detach()[out.idx])


def _copy_block(old: nn.Sequential, new: nn.Sequential, inp: _Map, out: _Map, noise: float,
                gen: torch.Generator) -> None:
    """A ``_conv`` block: conv (+ BatchNorm) + ReLU."""
    _copy_conv(old[0], new[0], inp, out, noise, gen)
    if isinstance(old[1], nn.BatchNorm2d):
        for name in ("weight", "bias", "running_mean", "running_var"):
            getattr(new[1], name).data.copy_(getattr(old[1], name).detach()[out.idx])
        new[1].num_batches_tracked.data.copy_(old[1].num_batches_tracked)


def widen_layoutnet(net: nn.Module, factor: int = 2, noise: float = 0.0,
                    seed: int = 0) -> nn.Module:
    """A LayoutNet ``factor`` times as wide that computes what ``net`` computes.

    Args:
        net: a trained :class:`griha.models.nets.layoutnet.LayoutNet`.
        factor: integer widening of every encoder and decoder layer (the room-type head's
            hidden layer keeps its size).
        noise: standard deviation of the noise added to the copied conv weights, relative to
            each trained layer's weight spread (0: exact copy).
        seed: seed of that noise.

    Returns:
        The wider network (``width_mult`` times ``factor``), in training mode.

    Raises:
        ValueError: when ``factor`` is not an integer >= 1, or a layer's width would not be
            ``factor`` times the trained one (widths rounded at 1 channel).
    """
    from griha.models.nets.layoutnet import LayoutNet

    if int(factor) != factor or factor < 1:
        raise ValueError(f"widen_layoutnet: factor must be an integer >= 1, got {factor!r}")
    factor = int(factor)
    cfg = dict(net.config)
    cfg["width_mult"] = cfg["width_mult"] * factor
    wide = LayoutNet(**cfg)
    if list(wide.widths) != [w * factor for w in net.widths]:
        raise ValueError(f"widen_layoutnet: widths {net.widths} times {factor} are not the "
                         f"widths {wide.widths} of width_mult {cfg['width_mult']}")
    gen = torch.Generator().manual_seed(seed)
    cp = lambda o, n, i, m: _copy_block(o, n, i, m, noise, gen)  # noqa: E731

    h = _Map.same(net.in_channels)
    skips = []
    for old_b, new_b, w in zip(net.encoder, wide.encoder, net.widths, strict=True):
        out = _Map.widened(w, factor)
        cp(old_b, new_b, h, out)
        h = out
        skips.append(out)
    bottleneck = h
    b = c = bottleneck
    out_widths = [net.widths[0]] + list(net.widths[:-1])
    for i, k in enumerate(range(6, -1, -1)):
        out = _Map.widened(out_widths[k], factor)
        cp(net.boundary_dec[i], wide.boundary_dec[i], b, out)
        cp(net.corner_dec[i], wide.corner_dec[i], c.cat(b), out)
        b = c = out.cat(skips[k - 1]) if k > 0 else out
    _copy_conv(net.boundary_out, wide.boundary_out, b, _Map.same(3), 0.0, gen)
    _copy_conv(net.corner_out, wide.corner_out, c.cat(b), _Map.same(net.corner_out.out_channels),
               0.0, gen)
    # Room-type head: the pooled bottleneck is flattened channel-major (C, p, p).
    pp = net.head_pool * net.head_pool
    flat_idx = (bottleneck.idx.view(-1, 1) * pp + torch.arange(pp)).reshape(-1)
    flat_div = bottleneck.div.repeat_interleave(pp)
    old_fc, new_fc = net.room_head[1], wide.room_head[1]
    new_fc.weight.data.copy_(old_fc.weight.detach()[:, flat_idx] / flat_div.view(1, -1))
    new_fc.bias.data.copy_(old_fc.bias.detach())
    wide.room_head[4].load_state_dict(net.room_head[4].state_dict())
    return wide
