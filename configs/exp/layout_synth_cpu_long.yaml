# @package _global_
# Continue training the bundled layout network (data/weights/layout.pt, the layout_synth_cpu
# architecture) for 70 more minutes on one core, the learning rate annealed from 5e-4 to 1e-5
# over 15 epochs (cosine): layout_synth_cpu stopped while its validation loss still fell.
defaults:
  - layout_synth_cpu

task: layout_synth_cpu_long
model:
  init_weights: ${paths.data_dir}/weights/layout.pt
  optimizer:
    lr: 5.0e-4
  scheduler:
    _target_: torch.optim.lr_scheduler.CosineAnnealingLR
    _partial_: true
    T_max: 15
    eta_min: 1.0e-5
trainer:
  max_epochs: 15
  max_time: "00:01:10:00"
