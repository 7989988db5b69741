# Stage 1 of the upscaling for the one-channel data maps (paper §3.5; spec §7.3): S and the displacement to 1024²,
# x4 from 256 (the displacement in cm over the training split's largest |displacement|). Normals are never
# upscaled: `headforge maps normals` recomputes them from the upscaled displacement.
#   headforge train configs/paper/superres_1k_data.yaml data=FILE.h5
defaults: [superres_base.yaml]
stage: superres
res: 1024
scale: 4
maps: [S, displacement]
