# The texture generator G with the paper's settings (paper §3.2 and §4: 256^2, 1,500 epochs, batch 8, lr 0.002; spec
# §3.1-3.5): stylegan2-ada's `stylegan2` networks (channel_base 32768, channel_max 512, z_t and w 512, 8-layer
# mappings for G and each D, mbstd group 4), Adam betas (0, 0.99), lazy R1 every 16 and path length every 4 steps,
# style mixing 0.9, G_ema half-life 10 kimg; R1 gamma 1.6, stylegan2-ada's `auto` rule 0.0002 R^2 / batch at 256^2
# (the paper gives none; spec §10.5).
#   headforge train configs/paper/texture.yaml data=FILE.h5 geometry=GEOMETRY.h5
# train.epochs > 0 sets train.steps (epochs x ceil(training subjects / batch)); train.epochs=0 train.steps=N runs N.
defaults: [../small/base.yaml]
stage: texture
res: 256
model:
  type: stylegan2
  conditioning: zg
  z_dim: 512
  w_dim: 512
  mapping_layers: 8
  d_mapping_layers: 8
  channel_base: 32768
  channel_max: 512
  mbstd_group: 4
optim:
  type: adam
  lr: 0.002
  beta1: 0
  beta2: 0.99
  eps: 1.0e-8
loss:
  r1_gamma: 1.6
  r1_interval: 16
  pl_weight: 2
  pl_interval: 4
  style_mixing: 0.9
ema:
  kimg: 10
train:
  epochs: 1500
  batch: 8
  checkpoint_every: 5000
  keep_last: 3
