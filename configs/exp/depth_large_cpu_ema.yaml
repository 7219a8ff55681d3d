# @package _global_
# A candidate after stage 3 of the bundled depth model: continue data/weights/depth.pt (stage
# 3, depth_mixed_cpu_ema) on eleven times the synthetic photos: the 120 training captures per
# preset that train the layout network, rendered with depth maps at the depth network's
# 160x120 (python data/make_layout_data.py --captures 120 --depth
# --out data/generated/layout_train_depth; seeds 7_000_000+, disjoint from the synthetic
# world's splits and the benchmark), with the same 7-Scenes frames; validation and test stay
# on the synthetic world's val/test splits. Stage 3's validation AbsRel stopped improving
# on the 33 training captures while its training loss kept falling.
defaults:
  - depth_mixed_cpu_ema

task: depth_large_cpu_ema
data:
  train_root: ${paths.data_dir}/generated/layout_train_depth
model:
  optimizer:
    lr: 1.5e-4
  scheduler:
    T_max: 4
trainer:
  max_epochs: 4
  max_time: "00:01:10:00"
