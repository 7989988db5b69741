# The part-based mesh VAE F (spec §2.2, "Small CPU configuration") on a synthetic set on the built-in template:
#   headforge train configs/small/geometry.yaml data=FILE.h5
# A few minutes on 2 cores. The paper's per-epoch factors (C x 1.1, lr x 0.99 over 73 epochs) are scaled to this
# run's 15 epochs: control_growth = 1.1^(73/15) = 1.5902, lr_decay = 0.99^(73/15) = 0.9523 (lr x 0.48 over the run).
# C starts 10x higher than the paper's (1e-3; 0.66 in the last epoch): with the paper's 1e-4 the 15-epoch run ends before
# L_ctrl acts, and other parts move by 39 % of a resampled part's movement; 1e-3 brings that to 17 % for 1.6 mm
# instead of 1.0 mm held-out error, and 1e-2 ruins reconstruction (docs/results.md, "Geometry generator F").
defaults: [base.yaml]
stage: geometry
model:
  type: part_vae
  cheb_k: 4
  encoder_channels: [8, 16]
  part_latent: 4
  decoder_channels: [16, 8]
  full_factors: [2, 2]
  part_factors: [2, 2]
  mirror_hierarchy: auto  # a symmetric template is decimated symmetrically (issue 18: the midline ridge)
optim:
  type: adam
  lr: 0.0008
schedule:
  lr_decay: 0.9523
loss:
  kl_weight: 0.001
  control_weight: 0.001
  control_growth: 1.5902
  control_range: 10
train:
  epochs: 15
  batch: 16
  checkpoint_every: 50
  keep_last: 2
