# G_C at the paper's settings (paper §3.3; spec §5): trained at 512² (2x G's 256; A and H upsampled bilinearly at
# inference), 300 epochs, batch 2, lr 1e-4 x0.1 every 60 epochs; depth 8 gives a 2x2 bottleneck at 512.
#   headforge train configs/paper/reflectance.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: reflectance
res: 512
