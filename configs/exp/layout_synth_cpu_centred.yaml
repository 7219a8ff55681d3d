# @package _global_
# Stage 12 candidate of the layout network: stage 10 (layout_synth_cpu_more: the bundled stage 8
# on 360 fresh training captures per preset, data/generated/layout_new, lr 1e-4 annealed per
# step to 1e-6) with the label maps resized to the input by centre-aligned nearest sampling
# (data.label_resize=centre, the default since this stage). Stages 1-11 resized them with
# OpenCV's INTER_NEAREST, which put every target boundary a quarter of an input pixel below
# and right of the photo's content; this run is the same recipe without that shift.
defaults:
  - layout_synth_cpu_more

task: layout_synth_cpu_centred
data:
  label_resize: centre
