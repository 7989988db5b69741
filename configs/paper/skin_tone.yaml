# G_A at the paper's settings (paper §3.3; spec §4.1): 256², 300 epochs, batch 2, lr 1e-4 x0.1 every 60 epochs.
#   headforge train configs/paper/skin_tone.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: skin_tone
res: 256
alpha:
  range: [0.25, 3.0]
  held_out: []
