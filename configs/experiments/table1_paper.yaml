# Table 1 with the paper's protocol (spec §9.1): 10k renders a method (1,000 heads x 10 views would be the same
# count; here 5,000 heads x 2 views) against renders of every training scan, with the paper-size pipeline. Hours on a
# CPU. Give fid.weights (scripts/convert_weights.py --kind fid-inception) for FIDs comparable to published ones.
experiment: table1
heads: 5000
seed: 1
checkpoints: {pipeline: "", texture_unconditioned: "", uv_baseline: ""}
train:
  pipeline_config: ../paper/pipeline.yaml
  texture_config: ../paper/texture.yaml
  uv_baseline_config: ../paper/uv_baseline.yaml
renders: {views: [front, three-quarter], size: 299, light: studio, real_subjects: 0}
fid: {weights: "", seed: 0}
bootstrap: {samples: 200}
