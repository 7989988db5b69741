# G_C (paper §3.3; spec §5): C from concat(A, H). The paper trains it at 2x G's resolution (256 -> 512); the small
# configs all read 64² maps, so one dataset prepared with --res 64 trains every translator.
#   headforge train configs/small/reflectance.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: reflectance
