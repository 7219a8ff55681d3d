# @package _global_
# Stage 12 candidate of the layout network: stage 10 (layout_synth_cpu_more: the bundled stage 8
# on 360 fresh training captures per preset, data/generated/layout_new, lr 1e-4 annealed per
# step to 1e-6) with the label maps resized to the input by centre-aligned nearest sampling
# (data.label_resize=centre, the default since this stage). Stages 1-11 resized them with
# OpenCV's INTER_NEAREST, but their 160x120 captures have the input's size: only the 30 % of
# photos cropped and stretched back (Augment.crop) had targets 0.3-0.45 input pixels below or
# right of the photo's content. This run is stage 10's recipe without that, so it also
# measures how much two runs of one recipe differ.
defaults:
  - layout_synth_cpu_more

task: layout_synth_cpu_centred
data:
  label_resize: centre
