# Shared by the paper-size super-resolution configs (paper §3.5: Real-ESRGAN fine-tuned on the scans' textures;
# spec §7.2, Real-ESRGAN's finetune_realesrgan_x4plus_pairdata.yml): RRDBNet 23 blocks, nf 64, gc 32; L1 1 + vanilla
# GAN 0.1 with UNetDiscriminatorSN (nf 64, skips); Adam 1e-4 (0.9, 0.99) for G and D; EMA 0.999; MultiStepLR x0.5 at
# 400 k of 400 k steps; batch 12 of 256² crops. Real-ESRGAN's perceptual term (VGG19, weight 1) needs torchvision's
# VGG19 weights, which cannot be downloaded here, so it is off; with them: scripts/convert_weights.py --kind vgg19
# vgg19-dcbb9e9d.pth vgg19.h5, then loss.perceptual_weight=1 loss.perceptual_vgg19=vgg19.h5. Start from the official
# weights:
#   /usr/bin/python3 scripts/convert_weights.py --kind real-esrgan RealESRGAN_x4plus.pth x4plus.h5
#   headforge train configs/paper/superres_1k_colour.yaml data=FILE.h5 --init x4plus.h5
defaults: [../small/base.yaml]
patch: 256
model:
  type: rrdbnet
  num_feat: 64
  num_block: 23
  num_grow_ch: 32
discriminator:
  type: unet_sn
  num_feat: 64
  skip_connection: true
optim:
  type: adam
  lr: 0.0001
  beta1: 0.9
  beta2: 0.99
loss:
  l1_weight: 1.0
  gan_weight: 0.1
ema:
  decay: 0.999
schedule:
  milestones: [400000]
  gamma: 0.5
train:
  epochs: 0
  steps: 400000
  batch: 12
  checkpoint_every: 5000
  keep_last: 3
