# Fault injection's run: 600 steps of a 2-16-16-1 MLP, a checkpoint every 5 steps (a few seconds on 2 cores), so
# random kills land in steps, in checkpoint writes and in start-up alike.
defaults: [../../configs/small/regression.yaml]
model:
  sizes: [2, 16, 16, 1]
train:
  steps: 600
  batch: 32
  checkpoint_every: 5
  keep_last: 2
