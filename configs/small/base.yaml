# Shared by the CPU-size configs: run and training defaults.
data: ""
run:
  seed: 1
train:
  steps: 300
  batch: 256
  checkpoint_every: 100
  keep_last: 3
