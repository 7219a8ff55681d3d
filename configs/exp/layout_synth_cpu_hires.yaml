# @package _global_
# Fine-tune the bundled layout network (data/weights/layout.pt, the layout_synth_cpu
# architecture) at 180x240 input on the synthetic world's 320x240 photos (the train split of
# data/make_synthetic.py, which the earlier stages, trained on 120x160 renders, never saw),
# cosine 3e-4 -> 1e-5 over 3 epochs (1269 steps), about 30 minutes on one core. The network
# is fully convolutional with a pooled room-type head, so the same weights take any input
# size; run at 180x240 without this fine-tune they are much worse (LSUN pixel error 2.6 ->
# 8.3 % in classrooms on the test split, `python eval/layout.py --input-size 180 240`,
# results/layout_synth_180x240_nofinetune.md). Target widths scale with the input (boundary
# sigma 2.25 px, corners 3 px).
defaults:
  - layout_synth_cpu

task: layout_synth_cpu_hires
data:
  roots:
    - ${paths.data_dir}/generated/synth/classrooms
    - ${paths.data_dir}/generated/synth/labs
    - ${paths.data_dir}/generated/synth/offices
  input_size: [180, 240]
  boundary_sigma: 2.25
  corner_sigma: 3.0
model:
  init_weights: ${paths.data_dir}/weights/layout.pt
  optimizer:
    lr: 3.0e-4
  scheduler:
    _target_: torch.optim.lr_scheduler.CosineAnnealingLR
    _partial_: true
    T_max: 3
    eta_min: 1.0e-5
trainer:
  max_epochs: 3
  max_time: "00:00:33:00"
