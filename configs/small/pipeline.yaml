# The whole small pipeline (paper §3, Fig. 2): F, G, G_A, G_C, G_Es, G_En, then super-resolution x4 of the colour
# and the data maps (64² -> 256², trained on 16² -> 64² pairs), in order, each in PIPE/<config stem>/, on one dataset
# prepared with --res 64:
#   headforge train configs/small/pipeline.yaml data=FILE.h5 --out PIPE
#   headforge train configs/small/pipeline.yaml data=FILE.h5 train.epochs=0 train.steps=5 --out PIPE   # a quick one
#   headforge train configs/small/pipeline.yaml data=FILE.h5 --out PIPE --resume auto   # after a kill
#   headforge train configs/small/pipeline.yaml --random-init --out PIPE   # untrained weights, no data
# key=value applies to every stage that has the key, <stem>.key=value (texture.train.steps=50) to one. Each stage's
# train.epochs > 0 sets its train.steps (docs of each stage).
stage: pipeline
stages: [geometry.yaml, texture.yaml, skin_tone.yaml, reflectance.yaml, specular.yaml, displacement.yaml,
         superres_colour.yaml, superres_data.yaml]
