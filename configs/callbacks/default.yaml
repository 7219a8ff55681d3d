# `monitor` and `monitor_mode` are set by each top-level train_*.yaml.
model_checkpoint:
  _target_: lightning.pytorch.callbacks.ModelCheckpoint
  dirpath: ${paths.output_dir}/checkpoints
  filename: "best-{epoch:03d}"
  monitor: ${monitor}
  mode: ${monitor_mode}
  save_last: true
  save_top_k: 1
  auto_insert_metric_name: false
lr_monitor:
  _target_: lightning.pytorch.callbacks.LearningRateMonitor
  logging_interval: epoch
# The weights of the latest validation, whether or not they were the best: Lightning writes
# last.ckpt only when the best checkpoint is replaced, so a run whose last validations did not
# improve kept no copy of its final weights (stages 8 and 9 of data/weights/layout.md).
latest_checkpoint:
  _target_: lightning.pytorch.callbacks.ModelCheckpoint
  dirpath: ${paths.output_dir}/checkpoints
  filename: latest
  monitor: null
  save_top_k: 1
  enable_version_counter: false
