# @package _global_
# Stage 7 candidate: continue data/weights/layout.pt (stage 6) for 2 epochs (cosine 1e-4 ->
# 1e-5, the aspect crops of stage 6 kept) on the same 120 training captures per preset
# rendered again with depth maps (python data/make_layout_data.py --captures 120 --depth
# --out data/generated/layout_train_depth), with the wall-floor channel weighing 4x in the
# image columns where furniture hides the wall's foot (data.hidden_weight, see
# griha.data.layout.LayoutDataset): the network's wall-floor boundary follows benches and
# desks along the walls (more than 2 px too low in 22-33 % of the columns,
# data/weights/layout.md), which makes rooms too small.
defaults:
  - layout_synth_cpu_aspect

task: layout_synth_cpu_hidden
data:
  roots: ["${paths.data_dir}/generated/layout_train_depth/*"]
  hidden_weight: 3.0
