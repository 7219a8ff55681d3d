# @package _global_
# Stage 14 candidate of the layout network: a depth channel in the input. The bundled stage 8
# (RGB) starts a 4-channel network whose depth weights begin at zero (LayoutModule's
# init_weights, pad_input_channels), so training starts from stage 8's output; the fourth
# channel is the bundled depth network's prediction for the photo as log depth about its
# median (griha.data.layout.depth_channel: scale-free, so the depth network's scale errors
# and focal length do not matter), which is what LayoutPredictor feeds it at run time. Stage
# 8's boundary error is furniture's (the wall's foot hidden behind it); depth separates the
# furniture's front from the wall plane behind it, which colour alone does not. Fresh
# captures: data/make_layout_data.py --captures 150 --first 240 --val 5 --test 0 --depth
# --out data/generated/layout_depth (seeds 240-389, none seen by stage 8). Recipe of stage 10
# (lr 1e-4 annealed per step to 1e-6, both cores), shorter.
defaults:
  - layout_synth_cpu_more

task: layout_depth_cpu
data:
  roots: ["${paths.data_dir}/generated/layout_depth/*"]
  depth_input: model
model:
  net:
    in_channels: 4
trainer:
  max_steps: 6000
  max_epochs: 4
  max_time: "00:00:32:00"
