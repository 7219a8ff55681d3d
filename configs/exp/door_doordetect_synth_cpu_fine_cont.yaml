# @package _global_
# Continue the bundled detector (stage 5, with its stride-4 level) on DoorDetect plus the
# synthetic door boxes: stage 4's recipe (peak lr 5e-4, 30 warmup steps, cosine to 5 %) over
# 70 minutes of schedule on one CPU thread. Nothing is grafted: every module is in the file.
#   OMP_NUM_THREADS=1 python train/door.py +exp=door_doordetect_synth_cpu_fine_cont
defaults:
  - door_doordetect_synth_cpu_fine

task_name: door_doordetect_synth_cpu_fine_cont
model:
  init_missing_ok: []
  warmup_steps: 30
  time_budget_s: 4200       # 70 min of schedule
  optimizer:
    lr: 0.0005
trainer:
  max_time: "00:01:12:00"
