# @package _global_
# Stage 7 candidate of the layout network: continue data/weights/layout.pt (stage 6) on twice
# the training captures (data/make_layout_data.py --captures 240) with the camera's own
# degradations added to stage 6's augmentation (griha.data.layout.Augment: blur, sensor
# noise, JPEG re-encoding), so that photos from other phones and capture apps look like the
# training ones: re-encoding the synthetic photos alone moved plans by points.
defaults:
  - layout_synth_cpu_aspect

task: layout_synth_cpu_robust
data:
  augment:
    blur: 0.3
    noise: 3.0
    jpeg: 0.3
trainer:
  max_time: "00:01:15:00"
  # validate (and checkpoint) four times per epoch: a run stopped by max_time keeps its last
  # validated quarter; the first run of this file validated once per epoch and lost the 2417
  # steps of its second epoch (Lightning saves last.ckpt only at a validation or epoch end)
  val_check_interval: 0.25
