# Table 2 with the paper's protocol (spec §9.2): 10k generated heads against every training subject.
experiment: table2
heads: 10000
seed: 1
checkpoints: {pipeline: ""}
train: {pipeline_config: ../paper/pipeline.yaml}
bootstrap: {samples: 1000}
