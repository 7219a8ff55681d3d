# @package _global_
# Stage 15 candidate of the layout network: stage 8 (data/weights/layout.pt) taught photos of
# other aspect ratios at their own shape. Each training batch is at one of five input sizes,
# its photos cropped to that aspect ratio at the training photos' scale
# (griha.data.layout.AspectBatchSampler): 4:3, upright 3:4, 1:1, 16:9 and upright 9:16.
# The exported weights say aspect "fit", so the predictor feeds each photo at its own aspect
# ratio inside 160 x 120 instead of stretching it: stretched, upright 3:4 photos planned
# 11.4 % area against 4.3 % at 4:3 (results/capture_variants_today.md). No stretched crops.
defaults:
  - layout_synth_cpu_fresh

task: layout_synth_cpu_multiaspect
data:
  aspect_sizes: [[120, 160], [120, 90], [120, 120], [90, 160], [120, 68]]
  aspect_weights: [0.4, 0.25, 0.1, 0.15, 0.1]
  augment:
    crop: 0.0
model:
  optimizer:
    lr: 1.0e-4
trainer:
  max_epochs: 2     # 5030 steps an epoch: max_steps ends the run
  max_steps: 9000
  max_time: "00:00:58:00"
