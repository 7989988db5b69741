defaults: [x.yaml]
stage: regression
train: {steps: 1, batch: 1}
