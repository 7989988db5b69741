// Surface detail of a synthetic subject (issue 5 "Detail"): a displacement map with pores (more on the nose and
// cheeks), age-dependent wrinkles (forehead lines, crow's feet, nasolabial folds: none when young, strong when
// old) and stubble for males; the tangent-space normal map N that follows from it; and the specular intensity S,
// higher on the T-zone and lips and lower in pores.
// Units: displacement in cm (the meshes' unit), positive outwards. N here comes from the displacement by central
// differences in UV space at the atlas's mean texel length (UvFields::texel_cm); tangent frame: x along +u, y along
// +v (up in the image), z out of the surface.
#pragma once
#include <cstdint>

#include "datasets/synth/identity.h"
#include "datasets/synth/pigment.h"
#include "datasets/synth/uv_fields.h"
#include "framework/core/tensor.h"

namespace hf::data {

struct DetailMaps {
  Tensor displacement;  // float32 [1, res, res], cm
  Tensor normal;        // float32 [3, res, res], unit tangent-space normals, components in [-1, 1]
  Tensor specular;      // float32 [1, res, res], in [0, 1]
};

// Wrinkle strength by age class (young, adult, old) before the subject's own jitter.
double wrinkle_strength(int age);

DetailMaps make_detail(const UvFields& fields, const SubjectLabels& labels, const SkinTone& tone, uint64_t seed,
                       Generator& gen);

// Unit normals [3, H, W] of a height field [1, H, W] (cm) sampled every texel_cm cm: n ~ (-dh/dx, -dh/dy, 1) with
// central differences (one-sided at the borders); x = columns (+u), y = rows upwards (+v).
Tensor normals_from_displacement(const Tensor& displacement, double texel_cm);

}  // namespace hf::data
