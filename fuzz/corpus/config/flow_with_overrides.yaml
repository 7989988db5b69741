stage: regression
train: {steps: 10, batch: 4}
model: {type: mlp, sizes: [2, 4, 1], activation: relu}
optim: {type: adam}
%%
train.steps=50
optim.lr=3e-3
model.sizes=[2,8,8,1]
run.name='a: b'
run.dir=
