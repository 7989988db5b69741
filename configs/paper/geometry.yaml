# The part-based mesh VAE F with the settings of Aliari et al. 2023's public code (src/train.py; spec §2.2):
# K = 6, part encoders 3 -> 16 -> 32 with factors [2, 2], part latent 8 (z_g 64-D for 8 parts), decoder 32 -> 32 -> 16
# -> 3 with factors [2, 2], beta = 1e-3, C = 1e-4 x 1.1 per epoch, Adam 8e-4 x 0.99 per epoch, batch 16, 73 epochs.
#   headforge train configs/paper/geometry.yaml data=FILE.h5
defaults: [../small/base.yaml]
stage: geometry
model:
  type: part_vae
  cheb_k: 6
  encoder_channels: [16, 32]
  part_latent: 8
  decoder_channels: [32, 16]
  full_factors: [2, 2]
  part_factors: [2, 2]
  mirror_hierarchy: auto  # a symmetric template is decimated symmetrically (issue 18: the midline ridge)
optim:
  type: adam
  lr: 0.0008
schedule:
  lr_decay: 0.99
loss:
  kl_weight: 0.001
  control_weight: 0.0001
  control_growth: 1.1
  control_range: 10
train:
  epochs: 73
  batch: 16
  checkpoint_every: 500
  keep_last: 3
