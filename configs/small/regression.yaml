# The demo's fixed synthetic regression: a 2-32-32-1 tanh MLP with Adam, a few seconds on a CPU.
defaults: [base.yaml]
stage: regression
model:
  type: mlp
  sizes: [2, 32, 32, 1]
  activation: tanh
optim:
  type: adam
  lr: 0.01
