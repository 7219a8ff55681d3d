# @package _global_
# Stage 9 candidate of the layout network: the bundled stage 8 (data/weights/layout.pt)
# annealed once more, within one epoch (cosine per step, 3e-5 -> 1e-6), on 120 fresh training
# captures per preset that no earlier stage saw (data/make_layout_data.py --captures 120
# --first 240 --out data/generated/layout_new: seeds 240-359 of each preset, stages 7 and 8
# trained on 0-239), same augmentation as stage 8. The val split is the earlier stages' own
# (the same seeds, drawn by the same renderer).
defaults:
  - layout_synth_cpu_anneal

task: layout_synth_cpu_fresh
data:
  roots: ["${paths.data_dir}/generated/layout_new/*"]
model:
  init_weights: ${paths.data_dir}/weights/layout.pt
  optimizer:
    lr: 3.0e-5
trainer:
  max_steps: 1700
  max_time: "00:00:40:00"
