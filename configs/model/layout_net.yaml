# LayoutNet perspective model: 7-block encoder, boundary + corner decoders, room-type head.
_target_: griha.models.layout_module.LayoutModule
use_room_type_head: true   # fit the template of the head's room type (else judged from maps)
n_overlays: 4
init_weights: null        # a checkpoint or exported weights file to start from (continued training)
net:
  _target_: griha.models.nets.layoutnet.LayoutNet
  in_channels: 3           # 3: RGB; 6: RGB + Manhattan line maps (set data.lines=true); +1 with
                           # a depth channel (data.depth_input)
  width_mult: 1.0          # widths 32 .. 2048 times this
  n_corners: 6             # one channel per keypoint kind (griha.data.layout_targets)
  n_room_types: 11
  head_pool: 2
  head_hidden: 1024
  dropout: 0.3
  norm: null               # null: conv + ReLU (the paper); batch: conv + BatchNorm + ReLU
loss:
  _target_: griha.models.losses.layout.LayoutLoss
  boundary_pos_weight: 4.0
  corner_pos_weight: 4.0
  boundary_weight: 1.0
  corner_weight: 1.0
  type_weight: 0.1
optimizer:
  _target_: torch.optim.Adam
  _partial_: true
  lr: 1.0e-4
scheduler: null
