# The small pipeline's super-resolution of the colour maps (paper §3.5; docs/artist-workflow.md): the small RRDBNet of
# superres.yaml on C and A, x4, trained on 16² -> 64² pairs of the 64² dataset (the stage shrinks the maps itself) and
# run by the pipeline 64² -> 256² (models/pipeline/superres_levels.h).
#   headforge train configs/small/superres_colour.yaml data=FILE.h5
defaults: [superres.yaml]
maps: [C, A]
