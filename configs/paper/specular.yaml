# G_Es (paper §3.4: "the same architecture and training scheme as MOSAR", whose code is not public; spec §6.2): the
# G_C recipe on C -> S at 512².
#   headforge train configs/paper/specular.yaml data=FILE.h5
defaults: [translator_base.yaml]
stage: specular
res: 512
