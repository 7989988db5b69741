stage: regression
train:
  steps: 1
  steps: 2
  batch: 1
model: {type: mlp, sizes: [2, 1]}
optim: {type: adam, lr: .nan}
