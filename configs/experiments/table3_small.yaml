# Table 3 (lip-hue error, ours against HSV) at CPU size, on a prepared dataset:
#   headforge experiment table3 --config configs/experiments/table3_small.yaml data=FILE.h5 --out results
# A missing pipeline is trained first with configs/small/pipeline.yaml (train.epochs > 0 sets train.steps).
experiment: table3
heads: 100
seed: 1
checkpoints: {pipeline: ""}
lip_hue: {alphas: [1.0, 2.0]}
bootstrap: {samples: 1000}
