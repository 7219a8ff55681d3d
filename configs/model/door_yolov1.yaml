# YOLOv1 (Redmon et al. 2016): 24 conv + 2 FC, S=7, B=2, C=4, sum-squared loss.
# batch_norm: the paper pretrains 20 conv layers on ImageNet; with no pretrained weights
# available here, BN after each conv stands in for it (set false for the paper's layers).
_target_: griha.models.door_module.DoorDetectionModule
net:
  _target_: griha.models.nets.yolo.YOLOv1
  num_classes: 4
  grid: 7
  boxes_per_cell: 2
  width: 1.0
  fc_hidden: 4096
  batch_norm: true
  dropout: 0.5
loss:
  _target_: griha.models.losses.yolo.YOLOv1Loss
  grid: ${model.net.grid}
  boxes_per_cell: ${model.net.boxes_per_cell}
  num_classes: 4
  img_size: ${data.img_size}
  lambda_coord: 5.0
  lambda_noobj: 0.5
optimizer:
  _target_: torch.optim.SGD
  _partial_: true
  lr: 0.001
  momentum: 0.9
  weight_decay: 0.0005
warmup_steps: 500
min_lr_ratio: 0.01
ema_decay: 0.0
eval_score_threshold: 0.001
nms_iou: 0.5
log_images: 4
curve_csv: ${paths.output_dir}/curve.csv
time_budget_s: null
init_weights: null    # a checkpoint or exported weights file to start from
