# Stage 2 of the upscaling for the data maps (paper §3.5; spec §7.3): S and the displacement from 1024² to 4096², x4;
# normals from the upscaled displacement (`headforge maps normals`).
#   headforge train configs/paper/superres_4k_data.yaml data=FILE.h5
defaults: [superres_base.yaml]
stage: superres
res: 4096
scale: 4
maps: [S, displacement]
