"""LayoutNet-style perspective layout network (Zou et al. 2018, as GRIHA adapts it).

- Encoder: 7 blocks of 3x3 conv + ReLU + 2x2 max-pool, widths ``32 .. 2048`` times
  ``width_mult``.
- Boundary decoder: 7 blocks of nearest x2 upsampling + 3x3 conv + ReLU, each followed by
  the encoder features of the same resolution (skip), then a 3x3 conv to 3 sigmoid channels
  (wall-wall, wall-floor, wall-ceiling).
- Corner decoder: the same shape; each block also takes the boundary decoder's features of
  its level; ends in ``n_corners`` sigmoid heat maps.
- Room-type head: fully connected layers from the bottleneck over the 11 LSUN room types.

Input: RGB (3 channels), or RGB plus 3 Manhattan line-segment maps (6 channels), either
optionally followed by a depth channel (4 or 7, :func:`griha.data.layout.depth_channel`). Any input
size works (pooling rounds up, upsampling goes to the skip's size); multiples of 128 give
the paper's exact shapes.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F  # noqa: N812
from torch import nn

__all__ = ["LayoutNet", "LayoutOutput", "pad_input_channels"]

BASE_WIDTHS = (32, 64, 128, 256, 512, 1024, 2048)


class LayoutOutput(dict):
    """Network outputs (logits): ``boundary``, ``corner`` and ``room_type``.

    ``boundary`` (B, 3, H, W) and ``corner`` (B, K, H, W) take a sigmoid, ``room_type``
    (B, 11) a softmax.
    """


def _conv(c_in: int, c_out: int, norm: str | None = None) -> nn.Sequential:
    if norm is None:
        return nn.Sequential(nn.Conv2d(c_in, c_out, 3, padding=1), nn.ReLU(inplace=True))
    if norm != "batch":
        raise ValueError(f"LayoutNet norm must be None or 'batch', got {norm!r}")
    return nn.Sequential(nn.Conv2d(c_in, c_out, 3, padding=1, bias=False), nn.BatchNorm2d(c_out),
                         nn.ReLU(inplace=True))  # fmt: skip


class LayoutNet(nn.Module):
    """Encoder, boundary and corner decoders, room-type head.

    Args:
        in_channels: 3 (RGB) or 6 (RGB + 3 line maps), plus 1 with a depth channel.
        width_mult: multiplier of the widths ``32 .. 2048`` (at least 1 channel per layer).
        n_corners: corner heat-map channels.
        n_room_types: room types of the classification head (LSUN: 11).
        head_pool: the bottleneck is average-pooled to ``head_pool x head_pool`` before the
            fully connected room-type head (keeps the head independent of the input size).
        head_hidden: hidden units of the room-type head.
        dropout: dropout before the last layer of the room-type head.
        norm: None (the paper: conv + ReLU) or ``"batch"`` (conv + BatchNorm + ReLU, which
            trains much faster from scratch on a small CPU budget).
    """

    def __init__(
        self,
        in_channels: int = 3,
        width_mult: float = 1.0,
        n_corners: int = 6,
        n_room_types: int = 11,
        head_pool: int = 2,
        head_hidden: int = 1024,
        dropout: float = 0.3,
        norm: str | None = None,
    ) -> None:
        super().__init__()
        widths = [max(1, round(w * width_mult)) for w in BASE_WIDTHS]
        #: the constructor's arguments (a copy of the network is ``LayoutNet(**config)``)
        self.config = {"in_channels": in_channels, "width_mult": width_mult,
                       "n_corners": n_corners, "n_room_types": n_room_types,
                       "head_pool": head_pool, "head_hidden": head_hidden, "dropout": dropout,
                       "norm": norm}
        self.in_channels = in_channels
        self.widths = widths
        self.encoder = nn.ModuleList()
        c = in_channels
        for w in widths:
            self.encoder.append(_conv(c, w, norm))
            c = w
        # Decoder level k (k = 6 .. 0) works at the resolution of encoder output k - 1
        # (level 0: the input resolution) and produces widths[k - 1] (level 0: widths[0]).
        out_widths = [widths[0]] + widths[:-1]  # out_widths[k] for level k
        skip_widths = [0] + widths[:-1]  # encoder features at level k (none at level 0)
        self.boundary_dec = nn.ModuleList()
        self.corner_dec = nn.ModuleList()
        c_b = c_c = widths[-1]
        for k in range(6, -1, -1):
            self.boundary_dec.append(_conv(c_b, out_widths[k], norm))
            # The corner block sees its own features and the boundary decoder's input.
            self.corner_dec.append(_conv(c_c + c_b, out_widths[k], norm))
            c_b = c_c = out_widths[k] + skip_widths[k]
        self.boundary_out = nn.Conv2d(c_b, 3, 3, padding=1)
        self.corner_out = nn.Conv2d(c_c + c_b, n_corners, 3, padding=1)
        self.head_pool = head_pool
        self.room_head = nn.Sequential(
            nn.Flatten(),
            nn.Linear(widths[-1] * head_pool * head_pool, head_hidden),
            nn.ReLU(inplace=True),
            nn.Dropout(dropout),
            nn.Linear(head_hidden, n_room_types),
        )

    def forward(self, x: torch.Tensor) -> LayoutOutput:
        """Predict layout maps.

        Args:
            x: (B, C, H, W) normalised image (and line maps).

        Returns:
            :class:`LayoutOutput` of logits.
        """
        if x.ndim != 4 or x.shape[1] != self.in_channels:
            raise ValueError(
                f"LayoutNet expects (B, {self.in_channels}, H, W) input, got {tuple(x.shape)}"
            )
        skips = []  # encoder output before pooling at each resolution: x at level 0
        sizes = [x.shape[-2:]]
        h = x
        for block in self.encoder:
            h = F.max_pool2d(block(h), 2, ceil_mode=True)
            skips.append(h)
            sizes.append(h.shape[-2:])
        bottleneck = h
        b = c = bottleneck
        for i, k in enumerate(range(6, -1, -1)):
            size = sizes[k]
            b_up = F.interpolate(b, size=size, mode="nearest")
            c_up = F.interpolate(c, size=size, mode="nearest")
            b_new = self.boundary_dec[i](b_up)
            c_new = self.corner_dec[i](torch.cat([c_up, b_up], 1))
            if k > 0:
                skip = skips[k - 1]
                b_new = torch.cat([b_new, skip], 1)
                c_new = torch.cat([c_new, skip], 1)
            b, c = b_new, c_new
        pooled = F.adaptive_avg_pool2d(bottleneck, self.head_pool)
        return LayoutOutput(
            boundary=self.boundary_out(b),
            corner=self.corner_out(torch.cat([c, b], 1)),
            room_type=self.room_head(pooled),
        )


def pad_input_channels(state: dict[str, torch.Tensor], net: LayoutNet) -> dict[str, torch.Tensor]:
    """A trained LayoutNet's state for ``net``, which takes more input channels.

    The first convolution's weights on the new (last) input channels start at zero, so
    ``net`` computes what the trained network did until training moves them (how an RGB
    network starts a depth-input one). A state that already fits is returned as it is.

    Raises:
        ValueError: when the state has more input channels than ``net``.
    """
    key = "encoder.0.0.weight"
    w = state.get(key)
    n_in = net.encoder[0][0].in_channels
    if w is None or w.shape[1] == n_in:
        return state
    if w.shape[1] > n_in:
        raise ValueError(f"{key}: the weights take {w.shape[1]} input channels, the network "
                         f"{n_in}")
    pad = torch.zeros(w.shape[0], n_in - w.shape[1], *w.shape[2:], dtype=w.dtype)
    return {**state, key: torch.cat([w, pad], 1)}
