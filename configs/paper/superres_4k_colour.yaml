# Stage 2 of the upscaling (paper §3.5; spec §7.3): the colour maps C and A from 1024² to 4096², x4.
#   headforge train configs/paper/superres_4k_colour.yaml data=FILE.h5 [--init x4plus.h5]
defaults: [superres_base.yaml]
stage: superres
res: 4096
scale: 4
maps: [C, A]
