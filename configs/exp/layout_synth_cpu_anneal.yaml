# @package _global_
# Stage 8 candidate of the layout network: anneal a stage 7 network to a low learning rate
# within one epoch (cosine per optimisation step, 5e-5 -> 1e-6), on the same 240 training
# captures per preset and augmentation as layout_synth_cpu_robust. Stage 7's runs stopped at
# 5.5e-5 (the epoch-stepped cosine never reached its end inside max_time). Start it from an
# exported file: model.init_weights=PATH (data/weights/layout.md names the one used).
defaults:
  - layout_synth_cpu_robust

task: layout_synth_cpu_anneal
model:
  scheduler_interval: step
  optimizer:
    lr: 5.0e-5
  scheduler:
    _target_: torch.optim.lr_scheduler.CosineAnnealingLR
    _partial_: true
    T_max: ${trainer.max_steps}
    eta_min: 1.0e-6
trainer:
  max_epochs: 1
  max_steps: 3370
  max_time: "00:01:08:00"
