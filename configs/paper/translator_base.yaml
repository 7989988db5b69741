# Shared by the paper-size translator configs (paper §3.3-3.4; spec §4.1-4.3, §10.13-10.15): unet_256 (depth 8,
# ngf 64, batch norm, dropout), SPADE D (num_D 2, n_layers 4, ndf 64, spectral instance norm), hinge + 10 feature
# matching + 100 L2, Adam 1e-4 (0.5, 0.999), batch 2, 300 epochs with StepLR x0.1 every 60 (pix2pix's lr_policy step).
defaults: [../small/base.yaml]
res: 256
model:
  type: unet
  depth: 8
  ngf: 64
  norm: batch
  dropout: true
discriminator:
  type: multiscale_patch
  num_D: 2
  n_layers: 4
  ndf: 64
  norm: spectralinstance
optim:
  type: adam
  lr: 0.0001
  beta1: 0.5
  beta2: 0.999
loss:
  gan_mode: hinge
  l2_weight: 100
  feat_weight: 10
schedule:
  step_epochs: 60
  gamma: 0.1
train:
  epochs: 300
  batch: 2
  checkpoint_every: 5000
  keep_last: 3
