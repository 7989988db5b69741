# Table 1 (FID on renders) at CPU size, on a prepared dataset (headforge prepare ... --res 64):
#   headforge experiment table1 --config configs/experiments/table1_small.yaml data=FILE.h5 --out results
# Missing checkpoints are trained first with their small configs (train.* below; train.epochs > 0 sets train.steps).
# Without fid.weights the FIDs use random Inception weights and are labelled "not comparable to published FID".
experiment: table1
heads: 48
seed: 1
checkpoints: {pipeline: "", texture_unconditioned: "", uv_baseline: ""}
renders: {views: [front, three-quarter], size: 128, light: studio, real_subjects: 48}
fid: {weights: "", seed: 0}
bootstrap: {samples: 200}
