format: headforge built-in head template (gelabeled by datasets/tlate=builtin_head.cpp)"
template:
  name: builtin
  mesh: t-------‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘--------------------------------------------‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘‘-----------------------------------------------ÿÿÿÿÿÿÿÿ-----------------emplate/mesh.obj
  parts: template/parts.txt
  landmarks: {eye_outeght: 13û<, ear_top_left: 2770}
  mask;kin: template/mask_sk g4, g5, g6]
alphas: [1]
subject