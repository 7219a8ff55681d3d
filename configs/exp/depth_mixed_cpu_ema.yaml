# @package _global_
# Stage 3 of the bundled depth model: continue data/weights/depth.pt (depth_mixed_cpu) on the
# same synthetic + 7-Scenes mixture at a lower learning rate (1e-4 -> 1e-6, cosine over 4
# epochs) with an exponential moving average of the weights (callbacks/ema.yaml), because
# depth_mixed_cpu's validation AbsRel jumped between 0.127 and 0.164 from one half-epoch to
# the next while its training loss kept falling.
defaults:
  - override /data: depth_mixed
  - override /model: depth_densedepth
  - override /callbacks: ema

task: depth_mixed_cpu_ema
torch_threads: 1
data:
  image_size: [160, 120]
  batch_size: 8
model:
  init_weights: ${paths.data_dir}/weights/depth.pt
  net:
    encoder: mobilenet_v3_large
    decoder_width: 0.25
  optimizer:
    lr: 1.0e-4
  scheduler:
    _target_: torch.optim.lr_scheduler.CosineAnnealingLR
    _partial_: true
    T_max: 4
    eta_min: 1.0e-6
trainer:
  max_epochs: 4
  max_time: "00:01:05:00"
  log_every_n_steps: 20
  val_check_interval: 0.5
