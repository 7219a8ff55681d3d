# @package _global_
# Stage 9 candidate of the layout network: the per-column boundary term
# (griha.models.losses.layout.column_boundary_loss, weight 1) added to stage 8's losses, which
# penalises how far each column's wall-floor and wall-ceiling peak is from the true row; the
# plan is made from those peaks, and the pixel BCE does not see the distance. Otherwise stage
# 8's recipe (anneal within one epoch, cosine per step), on the same 240 captures per preset.
# Start it from data/weights/layout.pt (stage 8). Ablation: model.loss.column_weight=0.
defaults:
  - layout_synth_cpu_anneal

task: layout_synth_cpu_column
model:
  init_weights: ${paths.root_dir}/data/weights/layout.pt
  loss:
    column_weight: 1.0
trainer:
  max_steps: 2000
  max_time: "00:00:40:00"
  val_check_interval: 500
