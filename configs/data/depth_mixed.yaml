# Synthetic-world captures and real RGB-D frames together (7-Scenes redkitchen, its fixed split:
# train 0-399, val 400-479, test 480-598). The real training frames are listed 4 times
# (data.train_repeat), so they make about 15 % of the samples next to the synthetic train
# split's.
_target_: griha.data.depth.DepthDataModule
root: ${paths.data_dir}/generated/synth
train_root: ${data.root}  # synthetic captures to train on (val/test stay under root)
rgbd_root: ${paths.root_dir}/../shared/datasets/7scenes-redkitchen
presets: [classrooms, labs, offices]
image_size: [160, 120]  # (W, H) network input; the output is half of it
depth_resize: centre    # depth to image_size by centre-aligned nearest; "opencv": INTER_NEAREST
                        # (1.5 px below and right for 7-Scenes at 4x, 0.5 px for
                        # 320x240 synthetic captures at 2x; how the bundled weights trained)
max_frames: null        # cap per dataset and split, for quick runs
synth_val_frames: 150   # evenly spread over the presets' val floors
cache: true
focal_norm: null        # express depth for this fx / width (see griha.data.depth); null: as stored
batch_size: 8
num_workers: 0
train:
  - _target_: griha.data.depth.CaptureDepthDataset
    root: ${data.train_root}
    presets: ${data.presets}
    split: train
    image_size: ${data.image_size}
    depth_resize: ${data.depth_resize}
    cache: ${data.cache}
    max_frames: ${data.max_frames}
    focal_norm: ${data.focal_norm}
    augment: &augment
      _target_: griha.data.depth.DepthAugment
      flip: 0.5
      channel_swap: 0.25
      color_jitter: 0.15
  - _target_: griha.data.depth.RGBDFolderDataset
    root: ${data.rgbd_root}
    split: train
    image_size: ${data.image_size}
    depth_resize: ${data.depth_resize}
    cache: ${data.cache}
    max_frames: ${data.max_frames}
    focal_norm: ${data.focal_norm}
    augment: *augment
train_repeat: [1, 4]    # times each training dataset is listed (one object, one cache)
val:
  - _target_: griha.data.depth.CaptureDepthDataset
    root: ${data.root}
    presets: ${data.presets}
    split: val
    image_size: ${data.image_size}
    depth_resize: ${data.depth_resize}
    cache: ${data.cache}
    max_frames: ${data.synth_val_frames}
    focal_norm: ${data.focal_norm}
  - _target_: griha.data.depth.RGBDFolderDataset
    root: ${data.rgbd_root}
    split: val
    image_size: ${data.image_size}
    depth_resize: ${data.depth_resize}
    cache: ${data.cache}
    max_frames: ${data.max_frames}
    focal_norm: ${data.focal_norm}
test:
  - _target_: griha.data.depth.CaptureDepthDataset
    root: ${data.root}
    presets: ${data.presets}
    split: test
    image_size: ${data.image_size}
    depth_resize: ${data.depth_resize}
    cache: ${data.cache}
    max_frames: ${data.max_frames}
    focal_norm: ${data.focal_norm}
  - _target_: griha.data.depth.RGBDFolderDataset
    root: ${data.rgbd_root}
    split: test
    image_size: ${data.image_size}
    depth_resize: ${data.depth_resize}
    cache: ${data.cache}
    max_frames: ${data.max_frames}
    focal_norm: ${data.focal_norm}
