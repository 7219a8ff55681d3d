# @package _global_
# Stage 6a of the bundled layout network: continue data/weights/layout.pt (stage 5) for 2
# epochs (cosine 1e-4 -> 1e-5) with crops to other aspect ratios stretched back to the
# input size in 30 % of the training photos (griha.data.layout.Augment.crop): the predictor
# stretches every photo to 120x160, and upright portrait (3:4) photos planned 10.7 % area
# MAPE against 5.9 % for the same captures at 4:3 (results/capture_variants.md).
defaults:
  - layout_synth_cpu_long

task: layout_synth_cpu_aspect
data:
  augment:
    crop: 0.3
model:
  optimizer:
    lr: 1.0e-4
  scheduler:
    T_max: 2
trainer:
  max_epochs: 2
  max_time: "00:00:45:00"
