# Table 2 (nearest-neighbour L2) at CPU size, on a prepared dataset:
#   headforge experiment table2 --config configs/experiments/table2_small.yaml data=FILE.h5 --out results
# A missing pipeline is trained first with configs/small/pipeline.yaml (train.epochs > 0 sets train.steps).
experiment: table2
heads: 128
seed: 1
checkpoints: {pipeline: ""}
bootstrap: {samples: 1000}
