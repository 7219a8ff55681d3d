# Synthetic-world captures: <root>/<preset>/<split>/<floor>/capture.json (frames with depth).
_target_: griha.data.depth.DepthDataModule
root: ${paths.data_dir}/generated/synth
presets: [classrooms, labs, offices]
image_size: [160, 120]  # (W, H) network input; the output is half of it
depth_resize: centre    # depth to image_size by centre-aligned nearest; "opencv": INTER_NEAREST
                        # (0.5 px below and right at 2x; how the bundled weights trained)
max_frames: null        # cap per split, for quick runs
cache: true             # keep resized samples in memory
batch_size: 8
num_workers: 0
train:
  _target_: griha.data.depth.CaptureDepthDataset
  root: ${data.root}
  presets: ${data.presets}
  split: train
  image_size: ${data.image_size}
  depth_resize: ${data.depth_resize}
  cache: ${data.cache}
  max_frames: ${data.max_frames}
  augment:
    _target_: griha.data.depth.DepthAugment
    flip: 0.5
    channel_swap: 0.25
    color_jitter: 0.0
val:
  _target_: griha.data.depth.CaptureDepthDataset
  root: ${data.root}
  presets: ${data.presets}
  split: val
  image_size: ${data.image_size}
  depth_resize: ${data.depth_resize}
  cache: ${data.cache}
  max_frames: ${data.max_frames}
test:
  _target_: griha.data.depth.CaptureDepthDataset
  root: ${data.root}
  presets: ${data.presets}
  split: test
  image_size: ${data.image_size}
  depth_resize: ${data.depth_resize}
  cache: ${data.cache}
  max_frames: ${data.max_frames}
