# G_Es (paper §3.4; spec §6.2): the specular map S (1 channel) from C.
#   headforge train configs/small/specular.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: specular
