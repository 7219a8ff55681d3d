# @package _global_
# A short continuation of the bundled detector (stage 3) in which every object smaller than
# the stride-8 grid trains four points instead of one (model.loss.min_positives; DoorDetect's
# handles are ~8 px at 320 px and otherwise get a single positive). 27 minutes of schedule,
# peak lr 5e-4; the control is the same with model.loss.min_positives=1.
#   OMP_NUM_THREADS=1 python train/door.py +exp=door_doordetect_synth_cpu_smallpos
defaults:
  - door_doordetect_synth_cpu_long

task_name: door_doordetect_synth_cpu_smallpos
model:
  loss:
    min_positives: 4
  warmup_steps: 30
  time_budget_s: 1620       # 27 min of schedule
  optimizer:
    lr: 0.0005
trainer:
  max_time: "00:00:29:00"
