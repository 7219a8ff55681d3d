# @package _global_
# Stage 5 candidate of the bundled depth model: continue data/weights/depth.pt (stage 4,
# depth_focal_cpu_ema, trained on photos of an earlier renderer) on the synthetic world as
# this checkout's renderer draws it (30 train floors per preset) with the 7-Scenes training
# frames listed 6 times instead of 4, so that the real kitchen keeps its share of the samples
# next to the larger synthetic split: stage 4 continued for 26 min on 20 floors per preset
# (depth_focal_cpu_ema, task depth_focal_cpu_ema_rerender) gained 0.04-0.09 raw delta1 on
# today's synthetic test split but lost 0.08 on the kitchen's val frames. 6 epochs cosine
# 1e-4 -> 1e-6 with the moving average.
defaults:
  - depth_focal_cpu_ema

task: depth_today_cpu_ema
data:
  train_repeat: [1, 6]
model:
  scheduler:
    T_max: 6
trainer:
  max_epochs: 6
  max_time: "00:01:10:00"
