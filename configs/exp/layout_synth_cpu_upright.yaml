# @package _global_
# Stage 16 candidate of the layout network: stage 8 (data/weights/layout.pt) annealed on its
# landscape fresh scenes together with photos taken with the phone held upright (3:4, the
# taller vertical field of view: python data/make_layout_data.py --captures 120 --first 600
# --val 3 --test 0 --size 120 160 --out data/generated/layout_upright), stretched to the
# 160 x 120 input as the predictor stretches every photo. Upright photos of 15 floors per
# preset planned 9.11 / 3.46 / 11.32 % area against 6.67 / 4.45 / 6.72 % for the same floors
# photographed landscape (results/model_plans_upright15_*_stage8*.md).
defaults:
  - layout_synth_cpu_fresh

task: layout_synth_cpu_upright
data:
  roots: ["${paths.data_dir}/generated/layout_new/*", "${paths.data_dir}/generated/layout_upright/*"]
model:
  optimizer:
    lr: 5.0e-5
trainer:
  max_steps: 6000
  max_time: "00:00:40:00"
