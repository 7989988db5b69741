# The texture generator G (StyleGAN2 conditioned on z_g; spec §3.8, "Small CPU configuration") with D_M, D_H, D_MH on
# a synthetic set prepared at 64^2, conditioned by a geometry model of configs/small/geometry.yaml:
#   headforge train configs/small/texture.yaml data=FILE.h5 geometry=GEOMETRY.h5
#   headforge train configs/small/texture.yaml data=FILE.h5 model.conditioning=none   # the un-conditioned ablation
# train.epochs > 0 sets train.steps (epochs x ceil(training subjects / batch)); a short run of any config:
# train.epochs=0 train.steps=N. Widths 2048/r capped at 64, w 64, 2-layer mappings, gamma 0.15, G_ema half-life
# 0.1 kimg, as spec §3.8 gives them; the time of a run is in docs/results.md ("Texture generator G").
defaults: [base.yaml]
stage: texture
res: 64
model:
  type: stylegan2
  conditioning: zg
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
