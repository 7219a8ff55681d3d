# @package _global_
# layout_synth_cpu_aspect with an exponential moving average of the weights
# (callbacks/ema.yaml): validation, checkpoints and the export use the averaged weights (for
# the depth network the average removed most of the validation noise between checks).
defaults:
  - layout_synth_cpu_aspect
  - override /callbacks: ema

task: layout_synth_cpu_aspect_ema
