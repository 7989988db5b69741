# Table 3 with the paper's protocol (spec §9.3): 1,000 heads, C_src and C_tgt at two alphas, 5 ITA neighbours each.
experiment: table3
heads: 1000
seed: 1
checkpoints: {pipeline: ""}
train: {pipeline_config: ../paper/pipeline.yaml}
lip_hue: {alphas: [1.0, 2.0]}
bootstrap: {samples: 1000}
