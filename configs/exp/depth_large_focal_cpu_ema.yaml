# @package _global_
# A candidate after stage 4 of the bundled depth model: continue data/weights/depth.pt (stage
# 4, depth_focal_cpu_ema, depth for fx / width = 0.75) on the larger synthetic set of
# depth_large_cpu_ema (the layout network's 120 training captures per preset rendered with
# depth maps, data/generated/layout_train_depth) with the 7-Scenes training frames listed 6
# times, so that they stay about 15 % of the samples as in stages 3 and 4 (4 times on the
# larger set was 11 %). depth_large_cpu_ema, without the focal normalisation, improved the
# synthetic splits but cost the real kitchen frames 0.10 raw delta1 on val.
defaults:
  - depth_focal_cpu_ema

task: depth_large_focal_cpu_ema
data:
  train_root: ${paths.data_dir}/generated/layout_train_depth
  train_repeat: [1, 6]
model:
  optimizer:
    lr: 1.5e-4
trainer:
  max_time: "00:01:10:00"
