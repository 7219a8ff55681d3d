# @package _global_
# door_doordetect_synth_cpu_long at a 416-px input (the DoorDetect cache at 416 px too): the
# same network and starting weights, for handles and other small boxes. 95 minutes of schedule.
#   OMP_NUM_THREADS=1 python train/door.py +exp=door_doordetect_synth_cpu_long416
defaults:
  - door_doordetect_synth_cpu_long

task_name: door_doordetect_synth_cpu_long416
data:
  img_size: 416
  cache_size: 416
model:
  time_budget_s: 5700       # 95 min of schedule
trainer:
  max_time: "00:01:38:00"
