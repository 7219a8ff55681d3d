# @package _global_
# Stage 11 candidate of the layout network: twice the widths (8 .. 512 channels, 7.7 M
# parameters), started from a trained width-0.125 network widened by copying channels
# (python train/widen_layout.py W outputs/layout/wide_init/layout.pt: it computes what W
# computes, up to 1 % weight noise that lets the copies part), then trained like
# layout_synth_cpu_more on the same 360 fresh captures per preset. The narrow network's
# training loss stays above its validation loss (0.09-0.12 against 0.083): it underfits.
defaults:
  - layout_synth_cpu_more

task: layout_synth_cpu_wide
model:
  init_weights: ${paths.root_dir}/outputs/layout/wide_init/layout.pt
  net:
    width_mult: 0.25
trainer:
  max_steps: 5500
  max_time: "00:01:05:00"
