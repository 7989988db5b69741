stage: regression
data: ""
run:
  seed: 1
  name: fuzz
train:
  steps: 300
  batch: 256
  checkpoint_every: 100
  keep_last: 3
model:
  type: mlp
  sizes: [2, 32, 32, 1]
  activation: tanh
optim:
  type: adam
  lr: 0.01
  beta1: 0.9
  beta2: 0.999
  eps: 1e-8
  weight_decay: 0
