"""Networks (``nets/``), losses (``losses/``), LightningModules and inference wrappers.

Inference wrappers used by the pipeline (each in its own module, imported lazily):

- ``griha.models.depth_infer.DepthPredictor``: RGB photos -> Z depth in metres.
- ``griha.models.layout_infer.LayoutPredictor``: RGB photos -> contract layout label maps.
- ``griha.models.door_infer.DoorPredictor``: RGB photos -> door boxes with scores.

Each has ``from_weights(path=None)`` (default: the bundled file under ``data/weights/``) and
raises :class:`ModelUnavailableError` when no weights file is found.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path

__all__ = ["ModelUnavailableError", "WEIGHTS_DIR", "batches_by_size", "default_weights"]

#: Where the bundled weights live (a source checkout; ``pip install -e .`` keeps it reachable).
WEIGHTS_DIR = Path(__file__).resolve().parents[2] / "data" / "weights"


class ModelUnavailableError(RuntimeError):
    """No weights are available for a network the user asked for."""


def default_weights(name: str) -> Path:
    """Path of the bundled weights file ``data/weights/<name>``.

    Raises:
        ModelUnavailableError: when the file does not exist.
    """
    path = WEIGHTS_DIR / name
    if not path.is_file():
        raise ModelUnavailableError(
            f"no bundled weights {path} (train them with the command in data/weights/README.md, "
            f"or pass a weights file explicitly)"
        )
    return path


def batches_by_size(sizes: Sequence[tuple[int, int]],
                    batch_size: int) -> Iterator[tuple[tuple[int, int], list[int]]]:
    """Photo indices batched by network input size: ``(size, indices)`` per forward pass.

    Sizes come in the order they first appear, each one's photos in their own order, at most
    ``batch_size`` a batch (a predictor fed photos of several aspect ratios at their own).

    >>> list(batches_by_size([(2, 3), (3, 2), (2, 3), (2, 3)], 2))
    [((2, 3), [0, 2]), ((2, 3), [3]), ((3, 2), [1])]
    """
    groups: dict[tuple[int, int], list[int]] = {}
    for i, size in enumerate(sizes):
        groups.setdefault(tuple(size), []).append(i)
    for size, members in groups.items():
        for start in range(0, len(members), batch_size):
            yield size, members[start:start + batch_size]

