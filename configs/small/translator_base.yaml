# Shared by the small translator configs (spec §4.5, §5, §6.2 "Small configuration"; §10.13-10.15, §10.23): 64² maps,
# unet_64 (depth 6) with ngf 16, SPADE D with num_D 2, n_layers 3, ndf 16, hinge + 10 feature matching + 100 L2,
# Adam 2e-4 (0.5, 0.999), batch 2, 10 epochs with StepLR x0.1 every 2 (every 20 % of the run, as the paper's 60 of 300).
# Short runs of any of them: train.epochs=0 train.steps=N.
defaults: [base.yaml]
res: 64
model:
  type: unet
  depth: 6
  ngf: 16
  norm: batch
  dropout: true
discriminator:
  type: multiscale_patch
  num_D: 2
  n_layers: 3
  ndf: 16
  norm: spectralinstance
optim:
  type: adam
  lr: 0.0002
  beta1: 0.5
  beta2: 0.999
loss:
  gan_mode: hinge
  l2_weight: 100
  feat_weight: 10
schedule:
  step_epochs: 2
  gamma: 0.1
train:
  epochs: 10
  batch: 2
  checkpoint_every: 200
  keep_last: 2
