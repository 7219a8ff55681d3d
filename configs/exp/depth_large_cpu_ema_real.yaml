# @package _global_
# Continue depth_large_cpu_ema (outputs/depth/large_cpu_ema/weights/depth.pt) for one epoch
# at 3e-5 with the 7-Scenes training frames listed 14 times instead of 4 (about 29 % of the
# samples instead of 10 %). depth_large_cpu_ema's larger synthetic
# set improved the synthetic val and test splits in every preset (raw delta1 +0.02 to +0.04)
# but cost the real kitchen frames 0.10 raw delta1 on val and 0.05 on test.
defaults:
  - depth_large_cpu_ema

task: depth_large_cpu_ema_real
data:
  train_repeat: [1, 14]
model:
  init_weights: ${paths.root_dir}/outputs/depth/large_cpu_ema/weights/depth.pt
  optimizer:
    lr: 3.0e-5
  scheduler:
    T_max: 1
    eta_min: 3.0e-5
trainer:
  max_epochs: 1
  max_time: "00:00:30:00"
