# Stage 1 of the upscaling (paper §3.5; spec §7.3): the colour maps to 1024², x4 from 256 (A, and C at 256).
# C leaves G_C at 512²: its x2 network is superres_1k_colour_x2.yaml (RealESRGAN_x2plus's layout).
#   headforge train configs/paper/superres_1k_colour.yaml data=FILE.h5 [--init x4plus.h5]
defaults: [superres_base.yaml]
stage: superres
res: 1024
scale: 4
maps: [C, A]
