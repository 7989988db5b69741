# Stage 1 for C (paper §3.5; spec §7.3): G_C's 512² reflectance to 1024², x2 (RRDBNet with pixel-unshuffle by 2,
# RealESRGAN_x2plus's layout).
#   headforge train configs/paper/superres_1k_colour_x2.yaml data=FILE.h5 [--init x2plus.h5]
defaults: [superres_base.yaml]
stage: superres
res: 1024
scale: 2
maps: [C]
