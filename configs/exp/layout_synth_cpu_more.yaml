# @package _global_
# Stage 10 candidate of the layout network: the bundled stage 8 (data/weights/layout.pt)
# trained on three times the scenes of its fresh-data anneal (layout_synth_cpu_fresh): 360
# training captures per preset that no bundled stage saw (data/make_layout_data.py --first
# 240 --captures 360 --out data/generated/layout_new: seeds 240-599; stages 7 and 8 trained
# on 0-239), for about 2.5 epochs with both cores, the learning rate raised again to 1e-4
# and annealed per step to 1e-6 (stage 9's 3e-5 anneal over 120 captures only moved it).
# Same augmentation as stages 7-9; the val split is the earlier stages' own.
defaults:
  - layout_synth_cpu_fresh

task: layout_synth_cpu_more
torch_threads: 2
model:
  optimizer:
    lr: 1.0e-4
trainer:
  max_steps: 12000
  max_epochs: 3
  max_time: "00:01:05:00"
  val_check_interval: 0.25
