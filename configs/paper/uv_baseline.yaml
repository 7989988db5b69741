# The UV-space StyleGAN2 baseline with the paper's settings (paper §4, Table 1 "Baseline"; spec §8): C and a UV
# position map at 256^2 (6 channels) from one unconditional StyleGAN2, one discriminator on all six channels, and
# configs/paper/texture.yaml's networks, losses and schedule (1,500 epochs, batch 8, lr 0.002, Adam betas (0, 0.99),
# lazy R1 gamma 1.6 every 16 steps, path length every 4, style mixing 0.9, G_ema half-life 10 kimg).
#   headforge train configs/paper/uv_baseline.yaml data=FILE.h5
# train.epochs > 0 sets train.steps (epochs x ceil(training subjects / batch)); train.epochs=0 train.steps=N runs N.
defaults: [../small/base.yaml]
stage: uv_baseline
res: 256
model:
  type: uv_baseline
  conditioning: none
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
