# @package _global_
# Continue the bundled detector (data/weights/door.pt) on DoorDetect plus the synthetic
# world's door boxes for a longer budget: 100 minutes of cosine schedule on one CPU thread of
# an otherwise quiet 2-core machine (the earlier stages ran 66 + 46 minutes on a machine shared
# with ~5 other jobs, 25 epochs in all; detectors trained from scratch need far more).
# Needs data/make_synthetic.py run first.
#   OMP_NUM_THREADS=1 python train/door.py +exp=door_doordetect_synth_cpu_long
defaults:
  - door_doordetect_synth_cpu

task_name: door_doordetect_synth_cpu_long
model:
  init_weights: data/weights/door.pt   # relative to the repository root (run from there)
  warmup_steps: 50
  time_budget_s: 6000       # 100 min of schedule
  optimizer:
    lr: 0.001
trainer:
  max_epochs: 400
  max_time: "00:01:43:00"
