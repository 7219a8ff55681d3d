"""Uniform weight averaging ("model soup") of exported weights files of one network.

Networks fine-tuned from the same starting weights (different learning rates, augmentations or
data) usually sit in one basin of the loss, and the average of their weights is often better
than each of them while costing nothing at inference (Wortsman et al., 2022, "Model soups").
Batch-norm running statistics are averaged like the weights.

>>> # blob = average_weights(["a/layout.pt", "b/layout.pt"]); torch.save(blob, "soup.pt")
"""

from __future__ import annotations

import hashlib
import io
from collections.abc import Sequence
from pathlib import Path
from typing import Any

__all__ = ["average_weights"]


def average_weights(paths: Sequence[str | Path]) -> dict[str, Any]:
    """The uniform average of exported weights files (``data/weights/*.pt`` format).

    Args:
        paths: two or more files of the same format and network (every top-level field but
            ``state_dict`` and ``meta`` equal, the same tensors and shapes).

    Returns:
        A weights blob like the first file's: its floating-point tensors the mean of all
        (computed in float32, stored in the first file's dtype), other tensors (counters) the
        first file's, and ``meta["average_of"]`` listing each source's path and SHA-256.

    Raises:
        ValueError: fewer than two files, or files that do not match (the message names the
            file and the field).
        FileNotFoundError: a file does not exist.
    """
    import torch

    paths = [Path(p) for p in paths]
    if len(paths) < 2:
        raise ValueError(f"average_weights: need two weights files or more, got {len(paths)}")
    blobs, digests = [], []
    for p in paths:
        if not p.is_file():
            raise FileNotFoundError(f"{p}: no such weights file")
        raw = p.read_bytes()  # read once: hashed and loaded
        digests.append(hashlib.sha256(raw).hexdigest())
        blob = torch.load(io.BytesIO(raw), map_location="cpu", weights_only=False)
        if not isinstance(blob, dict) or "state_dict" not in blob or "format" not in blob:
            raise ValueError(f"{p}: not an exported griha weights file (no format/state_dict)")
        blobs.append(blob)
    first = blobs[0]
    for p, blob in zip(paths[1:], blobs[1:], strict=True):
        for key in set(first) | set(blob):
            if key in ("state_dict", "meta"):
                continue
            if first.get(key) != blob.get(key):
                raise ValueError(f"{p}: field {key!r} is {blob.get(key)!r}, but "
                                 f"{first.get(key)!r} in {paths[0]}")
        a, b = first["state_dict"], blob["state_dict"]
        if set(a) != set(b):
            diff = sorted(set(a) ^ set(b))
            raise ValueError(f"{p}: state_dict tensors differ from {paths[0]}'s: {diff[:3]}")
        for k, v in a.items():
            if tuple(b[k].shape) != tuple(v.shape):
                raise ValueError(f"{p}: state_dict[{k!r}] has shape {tuple(b[k].shape)}, "
                                 f"{tuple(v.shape)} in {paths[0]}")
    state = {}
    for k, v in first["state_dict"].items():
        if v.is_floating_point():
            mean = torch.stack([blob["state_dict"][k].float() for blob in blobs]).mean(0)
            state[k] = mean.to(v.dtype)
        else:
            state[k] = v.clone()
    meta = dict(first.get("meta") or {})
    meta["average_of"] = [{"path": str(p), "sha256": d} for p, d in zip(paths, digests,
                                                                        strict=True)]
    return {**first, "state_dict": state, "meta": meta}
