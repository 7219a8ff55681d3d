"""Train the layout network: ``python train/layout.py [+exp=layout_synth_cpu] [overrides]``.

Seeds, instantiates data, model, callbacks, logger and trainer from
``configs/train_layout.yaml``, writes the run record (resolved config, seed, commit), fits,
tests the best checkpoint, exports it as fp16 weights (``weights/layout.pt``, the format of
``data/weights/layout.pt``) and returns the metrics.
"""

from __future__ import annotations

from pathlib import Path

import hydra
import torch
from omegaconf import DictConfig


def run(cfg: DictConfig) -> dict[str, float]:
    """Train (and test) one configuration; returns the final metrics."""
    import lightning.pytorch as pl
    from hydra.utils import instantiate

    from griha.models.layout_module import export_run_weights
    from griha.runrecord import write_run_record
    from griha.training import best_checkpoint, fit, instantiate_group, scalar_metrics

    if cfg.get("torch_threads"):
        torch.set_num_threads(int(cfg.torch_threads))
    pl.seed_everything(int(cfg.seed), workers=True)
    out_dir = Path(cfg.paths.output_dir)
    out_dir.mkdir(parents=True, exist_ok=True)

    datamodule = instantiate(cfg.data)
    model = instantiate(cfg.model)
    callbacks = instantiate_group(cfg.get("callbacks"))
    loggers = instantiate_group(cfg.get("logger"))
    trainer = instantiate(cfg.trainer, callbacks=callbacks, logger=loggers or False)
    write_run_record(out_dir, cfg, seed=int(cfg.seed), task=cfg.get("task"))

    fit(trainer, model, datamodule, cfg.get("ckpt_path"))
    metrics = scalar_metrics(trainer.callback_metrics)

    best = best_checkpoint(callbacks)
    if best and not cfg.trainer.get("fast_dev_run"):
        state = torch.load(best, map_location="cpu", weights_only=False)["state_dict"]
        model.load_state_dict(state)
    if cfg.get("test"):
        trainer.test(model, datamodule=datamodule)
        metrics.update(scalar_metrics(trainer.callback_metrics))
    metrics["global_step"] = float(trainer.global_step)

    if cfg.get("export_weights"):
        export_run_weights(model.net, cfg, out_dir / "weights" / "layout.pt",
                           best_checkpoint=best, metrics=metrics)
    write_run_record(out_dir, cfg, seed=int(cfg.seed), task=cfg.get("task"), metrics=metrics,
                     best_checkpoint=best)  # fmt: skip
    return metrics


@hydra.main(version_base="1.3", config_path="../configs", config_name="train_layout")
def main(cfg: DictConfig) -> float | None:
    metrics = run(cfg)
    print({k: round(v, 4) for k, v in sorted(metrics.items())})
    return metrics.get(cfg.get("monitor"))


if __name__ == "__main__":
    main()
