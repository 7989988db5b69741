# The UV-space StyleGAN2 baseline (paper Table 1 "Baseline"; spec §8): one unconditional G making reflectance C and
# a UV position map jointly (6 channels), one discriminator, on a synthetic set prepared at 64^2:
#   headforge train configs/small/uv_baseline.yaml data=FILE.h5
# The networks, losses and schedule are configs/small/texture.yaml's (widths 2048/r capped at 64, w 64, 2-layer
# mappings, gamma 0.15, path length every 4 steps, style mixing 0.9, G_ema half-life 0.1 kimg), so the comparison
# with ours is fair. train.epochs > 0 sets train.steps (epochs x ceil(training subjects / batch)); a short run:
# train.epochs=0 train.steps=N.
defaults: [base.yaml]
stage: uv_baseline
res: 64
model:
  type: uv_baseline
  conditioning: none
  z_dim: 32
  w_dim: 64
  mapping_layers: 2
  d_mapping_layers: 2
  channel_base: 2048
  channel_max: 64
  mbstd_group: 4
optim:
  type: adam
  lr: 0.002
  beta1: 0
  beta2: 0.99
  eps: 1.0e-8
loss:
  r1_gamma: 0.15
  r1_interval: 16
  pl_weight: 2
  pl_interval: 4
  style_mixing: 0.9
ema:
  kimg: 0.1
train:
  epochs: 20
  batch: 8
  checkpoint_every: 100
  keep_last: 2
