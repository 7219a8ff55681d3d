# @package _global_
# Continue the bundled detector (data/weights/door.pt, door_doordetect_cpu's network) on
# DoorDetect plus the synthetic world's door boxes, 45 minutes on one CPU thread, a lower
# peak learning rate and a short warmup. Needs data/make_synthetic.py run first.
#   OMP_NUM_THREADS=1 python train/door.py +exp=door_doordetect_synth_cpu_cont
defaults:
  - door_doordetect_synth_cpu

task_name: door_doordetect_synth_cpu_cont
model:
  init_weights: data/weights/door.pt   # relative to the repository root (run from there)
  warmup_steps: 30
  time_budget_s: 2640       # 44 min of schedule
  optimizer:
    lr: 0.001
trainer:
  max_time: "00:00:46:00"
