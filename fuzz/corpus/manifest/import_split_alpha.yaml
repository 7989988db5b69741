format: headforge-scan-set
version: 1
name: LeePerrySmith
units: mm
synthetic: false
attribution: "CC BY 3.0"
template:
  name: LeePerrySmith
  mesh: template/mesh.obj
  parts: template/parts.txt
  landmarks: {}
  masks: {skin: template/mask_skin.png, lips: template/mask_lips.png, eyes: template/mask_eyes.png, brows: template/mask_brows.png, beard: template/mask_beard.png}
classes:
  age: [young, adult, old]
alphas: [0.5, 2]
subjects:
  - id: a
    labels: {age: old}
    split: test
    mesh: subjects/a/mesh.obj
    maps: {C: subjects/a/C.png, S: subjects/a/S.png, N: subjects/a/N.png}
    C_alpha: {0.5: subjects/a/C_alpha_0.5.png, 2: subjects/a/C_alpha_2.png}
  - id: b
    labels: {age: young}
    split: train
    mesh: subjects/b/mesh.ply
    maps: {C: subjects/b/C.png, S: subjects/b/S.exr, N: subjects/b/N.png, displacement: subjects/b/d.exr}
