# The default callbacks plus an exponential moving average of the weights (Lightning's
# EMAWeightAveraging): validation, checkpoints and exported weights use the averaged model.
defaults:
  - default
ema:
  _target_: lightning.pytorch.callbacks.EMAWeightAveraging
  decay: 0.998
  update_starting_at_step: 0
