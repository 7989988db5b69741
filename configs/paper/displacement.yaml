# G_En (paper §3.4; spec §6.2, §10.17): C -> displacement on random 256² crops of 1024² maps (MOSAR's sizes are
# UNVERIFIED), the G_C recipe otherwise.
#   headforge train configs/paper/displacement.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: displacement
res: 1024
patch: 256
