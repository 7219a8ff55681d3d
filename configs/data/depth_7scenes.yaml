# 7-Scenes redkitchen RGB-D frames. Fixed split by frame number (griha.data.depth.SEVEN_SCENES_SPLIT):
# train 0-399, val 400-479, test 480-598 (every second frame is stored).
_target_: griha.data.depth.DepthDataModule
root: ${paths.root_dir}/../shared/datasets/7scenes-redkitchen
image_size: [160, 120]
depth_resize: centre    # depth to image_size by centre-aligned nearest; "opencv": INTER_NEAREST
                        # (1.5 px below and right at 4x; how the bundled weights trained)
max_frames: null
cache: true
batch_size: 8
num_workers: 0
train:
  _target_: griha.data.depth.RGBDFolderDataset
  root: ${data.root}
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
  _target_: griha.data.depth.RGBDFolderDataset
  root: ${data.root}
  split: val
  image_size: ${data.image_size}
  depth_resize: ${data.depth_resize}
  cache: ${data.cache}
  max_frames: ${data.max_frames}
test:
  _target_: griha.data.depth.RGBDFolderDataset
  root: ${data.root}
  split: test
  image_size: ${data.image_size}
  depth_resize: ${data.depth_resize}
  cache: ${data.cache}
  max_frames: ${data.max_frames}
