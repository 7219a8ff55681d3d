# @package _global_
# Continue data/weights/depth.pt (stage 3) on the same synthetic + 7-Scenes mixture with
# every depth map expressed for one focal length, fx / width = 0.75 (data.focal_norm; the
# predictor scales each photo's depth back by its own fx / width, griha.models.depth_infer):
# the bundled network ignores the focal length, so Pixel-profile photos (fx / width 0.770)
# come out 4-6 % nearer than Samsung ones (0.728) (python eval/depth_scale.py), and the
# 7-Scenes Kinect (0.914) has to be told apart by its look. 4 epochs, cosine 1e-4 -> 1e-6,
# EMA, as stage 3.
defaults:
  - depth_mixed_cpu_ema

task: depth_focal_cpu_ema
data:
  focal_norm: 0.75
