# @package _global_
# Continue the bundled synthetic model (data/weights/depth.pt, the depth_synth_cpu
# architecture) on synthetic and real frames together (configs/data/depth_mixed.yaml), the
# learning rate annealed from 3e-4 to 1e-5 over 5 epochs (cosine): training on the synthetic
# world alone for longer got better there but worse on real photos, and fine-tuning on
# 7-Scenes alone lost the synthetic accuracy.
defaults:
  - override /data: depth_mixed
  - override /model: depth_densedepth

task: depth_mixed_cpu
torch_threads: 1
data:
  image_size: [160, 120]
  batch_size: 8
model:
  init_weights: ${paths.data_dir}/weights/depth.pt
  net:
    encoder: mobilenet_v3_large
    decoder_width: 0.25
  optimizer:
    lr: 3.0e-4
  scheduler:
    _target_: torch.optim.lr_scheduler.CosineAnnealingLR
    _partial_: true
    T_max: 5
    eta_min: 1.0e-5
trainer:
  max_epochs: 5
  max_time: "00:00:55:00"
  log_every_n_steps: 20
  val_check_interval: 0.5   # twice per epoch (an epoch is 523 steps on the full data)
