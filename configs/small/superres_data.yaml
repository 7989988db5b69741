# The small pipeline's super-resolution of the one-channel data maps (paper §3.5): S and the displacement (in cm over
# the training split's largest |displacement|), x4, trained on 16² -> 64² pairs of the 64² dataset and run by the
# pipeline 64² -> 256²; N is recomputed from the upscaled displacement.
#   headforge train configs/small/superres_data.yaml data=FILE.h5
defaults: [superres.yaml]
maps: [S, displacement]
