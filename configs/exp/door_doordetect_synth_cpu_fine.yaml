# @package _global_
# Graft a stride-4 level onto the bundled detector (data/weights/door.pt, stage 4) and continue
# on DoorDetect plus the synthetic door boxes. DoorDetect's handles (~8 px at 320 px) are under
# the stride-8 grid and get one positive point there; on the stride-4 level they get about
# four. The stride-4 level takes objects whose largest point-to-side distance is under 16 px,
# which the stride-8 level keeps as well (its range is unchanged), so the trained levels start
# from where they were. 75 minutes of cosine schedule on one CPU thread.
#   OMP_NUM_THREADS=1 python train/door.py +exp=door_doordetect_synth_cpu_fine
defaults:
  - door_doordetect_synth_cpu_long

task_name: door_doordetect_synth_cpu_fine
model:
  net:
    fine_level: true
  loss:
    strides: [4, 8, 16, 32]
    size_ranges: [[0, 16], [0, 64], [64, 128], [128, 1.0e8]]
  init_missing_ok: ["fine."]
  warmup_steps: 100
  time_budget_s: 4500       # 75 min of schedule
  optimizer:
    lr: 0.0007
trainer:
  max_time: "00:01:17:00"
