# @package _global_
# Stage 13 candidate of the layout network: the bundled stage 8 fine-tuned on the fresh
# captures with furniture only (data.train_clutter: light and heavy, 240 of the 360 training
# captures per preset of data/generated/layout_new). The wall-floor boundary error of stage 8
# is furniture's: on the layout data's val captures at 320x240 its corner photos are off by
# 0.8-1.6 px without furniture, 2.3-4.3 px with light and 6.6-8.0 px with heavy clutter
# (results/layout_centred_val320.csv), while a third of its training scenes are empty.
# Shorter than stage 10 (6000 steps, about 20 min on both cores); val split unchanged.
defaults:
  - layout_synth_cpu_more

task: layout_synth_cpu_cluttered
data:
  train_clutter: [light, heavy]
trainer:
  max_steps: 6000
  max_epochs: 2
  max_time: "00:00:30:00"
