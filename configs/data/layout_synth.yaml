# Synthetic-world captures: <root>/<preset>/<split>/<floor>/capture.json (frames with layouts).
_target_: griha.data.layout.LayoutDataModule
roots:
  - ${paths.data_dir}/generated/synth/classrooms
  - ${paths.data_dir}/generated/synth/labs
  - ${paths.data_dir}/generated/synth/offices
splits: [train, val, test]
input_size: [128, 160]   # (H, W) network input; LayoutNet's perspective model uses 512x512
lines: false             # add the 3 Manhattan line-segment maps to the input
batch_size: 8
num_workers: 0
max_train: null
max_val: null
max_test: null
boundary_sigma: 1.0      # Gaussian widening of boundary targets, input pixels
corner_sigma: 2.0        # corner heat-map Gaussian, input pixels
cache: true              # keep resized photos and label maps in memory
seed: ${seed}
label_resize: centre     # label maps resized by centre-aligned nearest ("opencv": INTER_NEAREST,
                         # half a photo pixel down and right at 2x; how stages 1-11 resized
                         # their crops, their 160x120 captures were not resized)
train_clutter: null      # synthetic clutter levels kept for training (e.g. [light, heavy]); null: all
hidden_weight: 0.0       # > 0: extra loss weight of the wall-floor channel where furniture hides
                         # the boundary (needs depth maps: make_layout_data.py --depth)
depth_input: null        # a depth channel in the input: model (the depth network's prediction, as
                         # at run time), capture (the frames' depth files); null: RGB only. Set
                         # model.net.in_channels to 4 (7 with lines) with it
depth_weights: null      # the depth network for depth_input=model (null: data/weights/depth.pt)
aspect_sizes: null       # (H, W) sizes of the training batches, each batch at one, its photos
                         # cropped to that aspect ratio (griha.data.layout.AspectBatchSampler);
                         # weights trained so are fed photos at their own aspect ratio
                         # (LayoutPredictor aspect="fit"); null: every batch at input_size
aspect_weights: null     # each size's share of the batches; null: equal
augment:
  flip: 0.5
  rotate_deg: 5.0
  gamma: 1.5
  jitter: 0.2
