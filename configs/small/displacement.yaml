# G_En (paper §3.4; spec §6.2): displacement (cm) from C on random 32² patches of the 64² maps; at inference the whole
# map fully convolutionally or in cross-faded tiles, normals by spectral derivatives (headforge maps normals).
#   headforge train configs/small/displacement.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: displacement
patch: 32
model:
  depth: 5
