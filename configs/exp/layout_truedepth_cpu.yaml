# @package _global_
# Stage 14b candidate of the layout network: layout_depth_cpu with the frames' measured depth
# (the synthetic world's depth files: a depth sensor's, ARCore's Depth API or a LiDAR phone)
# in the input instead of the depth network's prediction. For captures whose frames carry
# depth files; the pipeline feeds it those with --depth oracle. (Its first run was started
# while this value was named "true".)
defaults:
  - layout_depth_cpu

task: layout_truedepth_cpu
data:
  depth_input: capture
