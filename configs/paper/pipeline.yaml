# The whole paper-size pipeline (paper §3, Fig. 2): F, G, G_A, G_C, G_Es, G_En in order, each in PIPE/<config stem>/,
# on a dataset prepared with --res 256 --res 512 --res 1024 (G_A at 256, G_C and G_Es at 512, G_En on 1024):
#   headforge train configs/paper/pipeline.yaml data=FILE.h5 --out PIPE
#   headforge train configs/paper/pipeline.yaml data=FILE.h5 train.epochs=0 train.steps=5 --out PIPE   # a quick one
#   headforge train configs/paper/pipeline.yaml data=FILE.h5 --out PIPE --resume auto   # after a kill
# key=value applies to every stage that has the key, <stem>.key=value (texture.train.steps=50) to one. Each stage's
# train.epochs > 0 sets its train.steps (docs of each stage).
stage: pipeline
stages: [geometry.yaml, texture.yaml, skin_tone.yaml, reflectance.yaml, specular.yaml, displacement.yaml]
