# CPU-sized anchor-free YOLO-style detector (strides 8/16/32), QFL + GIoU loss, EMA weights.
_target_: griha.models.door_module.DoorDetectionModule
net:
  _target_: griha.models.nets.yolo.YoloAF
  num_classes: 4
  width: 1.0
  neck_channels: 64
  depth: [1, 2, 2, 1]
  img_size: ${data.img_size}
  fine_level: false      # true: a stride-4 level too (give the loss strides [4, 8, 16, 32])
  fine_channels: 32
loss:
  _target_: griha.models.losses.yolo.AnchorFreeLoss
  num_classes: 4
  strides: [8, 16, 32]
  size_ranges: [[0, 64], [64, 128], [128, 1.0e8]]
  radius: 2.5
  box_weight: 2.0
optimizer:
  _target_: torch.optim.AdamW
  _partial_: true
  lr: 0.002
  weight_decay: 0.0005
warmup_steps: 150
min_lr_ratio: 0.05
ema_decay: 0.999
eval_score_threshold: 0.001
nms_iou: 0.6
log_images: 4
curve_csv: ${paths.output_dir}/curve.csv
time_budget_s: null   # see DoorDetectionModule: wall-time-aware cosine for shared machines
init_weights: null    # a checkpoint or exported weights file to start from
init_missing_ok: []   # key prefixes init_weights may lack (grafted modules, e.g. ["fine."])
