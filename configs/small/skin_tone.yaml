# G_A (paper §3.3; spec §4.5): A from M and a constant alpha plane, on every training subject x every /alphas value.
#   headforge train configs/small/skin_tone.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: skin_tone
alpha:
  range: [0.25, 3.0]
  held_out: []
