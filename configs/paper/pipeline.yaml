# The whole paper-size pipeline (paper §3, Fig. 2): F, G, G_A, G_C, G_Es, G_En, then the two-stage super-resolution
# (§3.5, spec §7.3: 1024², then 4096²), in order, each in PIPE/<config stem>/, on a dataset prepared with --res 256
# --res 512 --res 1024 --res 4096 (G_A at 256, G_C and G_Es at 512, G_En on 1024, SR targets at 1024 and 4096). C
# leaves G_C at 512², so its first SR network is the x2 one (superres_1k_colour_x2: 512 -> 1024; superres_1k_colour
# takes 256² colour maps and A stays at G's resolution); S and the displacement go x4 from 256 (superres_1k_data; G_Es's
# 512² S is resampled to 256² for it, G_En's 1024² displacement is there already), then all three x4 to 4096.
#   headforge train configs/paper/pipeline.yaml data=FILE.h5 --out PIPE
#   headforge train configs/paper/pipeline.yaml data=FILE.h5 train.epochs=0 train.steps=5 --out PIPE   # a quick one
#   headforge train configs/paper/pipeline.yaml data=FILE.h5 --out PIPE --resume auto   # after a kill
#   headforge train configs/paper/pipeline.yaml --random-init --out PIPE   # untrained weights, no data (timing)
# key=value applies to every stage that has the key, <stem>.key=value (texture.train.steps=50) to one. Each stage's
# train.epochs > 0 sets its train.steps (docs of each stage).
stage: pipeline
stages: [geometry.yaml, texture.yaml, skin_tone.yaml, reflectance.yaml, specular.yaml, displacement.yaml,
         superres_1k_colour_x2.yaml, superres_1k_data.yaml, superres_4k_colour.yaml, superres_4k_data.yaml]
