# Super-resolution (paper §3.5; spec §7.4 "Small configuration"; issue 13): RRDBNet with 2 blocks, nf 16, gc 8,
# x4 from 16² to the 64² maps of a dataset prepared with --res 64 (inputs degraded by the stage: bicubic with
# antialias), on C. From scratch, so Real-ESRNet's stage: L1 only (loss.gan_weight=0.1 adds UNetDiscriminatorSN's
# vanilla GAN term), Adam 2e-4 (0.9, 0.99); EMA of G 0.99 (Real-ESRGAN's 0.999 averages over ~1000 steps, longer
# than this run), batch 4, 30 epochs (1350 steps on 180 training subjects). Minutes on 2 cores.
#   headforge train configs/small/superres.yaml data=FILE.h5
#   headforge train configs/small/superres.yaml data=FILE.h5 --init converted.h5   (fine-tune imported weights)
defaults: [base.yaml]
stage: superres
res: 64
scale: 4
maps: [C]
patch: 0
model:
  type: rrdbnet
  num_feat: 16
  num_block: 2
  num_grow_ch: 8
discriminator:
  type: unet_sn
  num_feat: 16
  skip_connection: true
optim:
  type: adam
  lr: 0.0002
  beta1: 0.9
  beta2: 0.99
loss:
  l1_weight: 1.0
  gan_weight: 0.0
ema:
  decay: 0.99
schedule:
  milestones: []
  gamma: 0.5
train:
  epochs: 30
  batch: 4
  checkpoint_every: 500
  keep_last: 2
