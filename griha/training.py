"""Small helpers shared by the training entry points (``train/*.py``).

They take already-composed objects (a config group's mapping, Lightning's metric dict, the
callbacks), never read Hydra's global state.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

__all__ = ["instantiate_group", "scalar_metrics", "best_checkpoint", "load_net_weights", "fit"]


def instantiate_group(group: Mapping[str, Any] | None) -> list[Any]:
    """Instantiate every entry with a ``_target_`` of a config group (callbacks, loggers)."""
    from hydra.utils import instantiate

    if not group:
        return []
    return [instantiate(c) for c in group.values() if c is not None and "_target_" in c]


def scalar_metrics(metrics: Mapping[str, Any]) -> dict[str, float]:
    """The one-element tensors and plain numbers of Lightning's ``callback_metrics`` as floats."""
    import torch

    out = {}
    for key, value in metrics.items():
        if isinstance(value, torch.Tensor) and value.numel() == 1:
            out[key] = float(value)
        elif isinstance(value, int | float):
            out[key] = float(value)
    return out


def fit(trainer: Any, model: Any, datamodule: Any, ckpt_path: str | None = None) -> None:
    """``trainer.fit``, resuming from ``ckpt_path`` when given (None: a fresh run).

    The runs' own checkpoints hold their Hydra config (older ones pickled Hydra partials), not
    plain tensors: trusted files, read with the full unpickler (torch's default
    ``weights_only`` loading refuses them).
    """
    trainer.fit(model, datamodule=datamodule, ckpt_path=ckpt_path,
                weights_only=False if ckpt_path else None)


def best_checkpoint(callbacks: Iterable[Any]) -> str:
    """The best checkpoint of the first monitoring ``ModelCheckpoint`` that saved one, or ``""``.

    Checkpoint callbacks without a monitor (``latest_checkpoint`` of
    ``configs/callbacks/default.yaml``) keep the latest weights, not the best, and are skipped.
    """
    from lightning.pytorch.callbacks import ModelCheckpoint

    return next((c.best_model_path for c in callbacks
                 if isinstance(c, ModelCheckpoint) and c.monitor is not None
                 and c.best_model_path), "")  # fmt: skip


def load_net_weights(
    net: Any, path: str | Path, adapt: Any = None, missing_ok: Sequence[str] = ()
) -> Any:
    """Load a Lightning checkpoint (``net.*`` keys) or an exported weights file into ``net``.

    ``adapt``: optional ``(state_dict, net) -> state_dict`` applied before loading (e.g.
    :func:`griha.models.nets.layoutnet.pad_input_channels`).
    ``missing_ok``: key prefixes of ``net`` that the file may lack; they keep their
    initialisation (a module grafted onto trained weights, e.g. ``YoloAF``'s ``"fine."``).
    Every other key must match, in name and shape.

    Returns the loaded file's contents (a checkpoint's ``epoch``, ``global_step``, ...).
    """
    import torch

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"init_weights: {path} is not a file")
    blob = torch.load(path, map_location="cpu", weights_only=False)
    state = blob.get("state_dict", blob) if isinstance(blob, dict) else blob
    if any(k.startswith("net.") for k in state):
        state = {k[4:]: v for k, v in state.items() if k.startswith("net.")}
    state = {k: v.float() if v.is_floating_point() else v for k, v in state.items()}
    if adapt is not None:
        state = adapt(state, net)
    if missing_ok:
        prefixes = tuple(missing_ok)
        own = net.state_dict()
        grafted = [k for k in own if k.startswith(prefixes) and k not in state]
        if grafted and len(grafted) == sum(k.startswith(prefixes) for k in own):
            state = {**state, **{k: own[k] for k in grafted}}
        elif grafted:
            raise ValueError(f"init_weights: {path} has only some of the keys under "
                             f"{list(prefixes)}; missing {grafted[:3]}")  # fmt: skip
    try:
        net.load_state_dict(state)
    except RuntimeError as exc:
        raise ValueError(f"init_weights: {path} does not fit this network ({exc})") from exc
    return blob
