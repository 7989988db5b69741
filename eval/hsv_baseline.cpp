// The HSV baseline's offset and its Ceres fit (spec §9.3).
#include "eval/hsv_baseline.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "framework/core/error.h"
#include "framework/ops/ops.h"

namespace hf::eval {

namespace {

// The skin texels of C as HSV, kept so the cost does not convert them again at every evaluation.
struct SkinTexels {
  std::vector<data::Hsv> hsv;
};

data::Hsv shifted(const data::Hsv& in, const double* o) {
  double h = std::fmod(in[0] + o[0], 1.0);
  if (h < 0) h += 1.0;
  return {h, std::clamp(in[1] + o[1], 0.0, 1.0), std::clamp(in[2] + o[2], 0.0, 1.0)};
}

data::Lab mean_lab(const SkinTexels& t, const double* o) {
  data::Lab sum{0, 0, 0};
  for (const data::Hsv& x : t.hsv) {
    const data::Lab lab = data::srgb_to_lab(data::hsv_to_rgb(shifted(x, o)));
    for (int k = 0; k < 3; ++k) sum[k] += lab[k];
  }
  for (double& s : sum) s /= static_cast<double>(t.hsv.size());
  return sum;
}

// Residual: mean skin Lab of the shifted map minus the target's.
struct MeanSkinColourCost {
  const SkinTexels* texels;
  data::Lab target;
  bool operator()(const double* o, double* residual) const {
    const data::Lab lab = mean_lab(*texels, o);
    for (int k = 0; k < 3; ++k) residual[k] = lab[k] - target[k];
    return true;
  }
};

void check_map(const Tensor& C, const char* what) {
  HF_CHECK(C.dim() == 3 && C.size(0) == 3, what, ": expected an sRGB map [3, H, W], got ", C.describe());
}

}  // namespace

Tensor apply_hsv_offset(const Tensor& C, const HsvOffset& offset) {
  check_map(C, "apply_hsv_offset");
  const double o[3] = {offset.hue, offset.saturation, offset.value};
  const int64_t P = C.size(1) * C.size(2);
  const std::vector<float> in = to_dtype(C, DType::f32).contiguous_copy().to_vector<float>();
  std::vector<float> out(in.size());
  for (int64_t i = 0; i < P; ++i) {
    const data::Rgb rgb = data::hsv_to_rgb(shifted(data::rgb_to_hsv({in[i], in[P + i], in[2 * P + i]}), o));
    for (int64_t k = 0; k < 3; ++k) out[static_cast<size_t>(k * P + i)] = static_cast<float>(rgb[k]);
  }
  return Tensor::from_vector<float>(out, {3, C.size(1), C.size(2)});
}

HsvFit fit_hsv_offset(const Tensor& C, const Tensor& skin, const data::Lab& target) {
  check_map(C, "fit_hsv_offset");
  HF_CHECK(skin.dim() == 2 && skin.size(0) == C.size(1) && skin.size(1) == C.size(2), "fit_hsv_offset: the skin mask ",
           skin.describe(), " does not match the map ", C.describe());
  const int64_t P = C.size(1) * C.size(2);
  const std::vector<float> in = to_dtype(C, DType::f32).contiguous_copy().to_vector<float>();
  const std::vector<uint8_t> m = to_dtype(skin, DType::u8).contiguous_copy().to_vector<uint8_t>();
  SkinTexels texels;
  for (int64_t i = 0; i < P; ++i)
    if (m[static_cast<size_t>(i)] != 0) texels.hsv.push_back(data::rgb_to_hsv({in[i], in[P + i], in[2 * P + i]}));
  HF_CHECK(!texels.hsv.empty(), "fit_hsv_offset: the skin mask selects no texel");
  auto residual_of = [&](const double* o) {
    const data::Lab lab = mean_lab(texels, o);
    return std::sqrt((lab[0] - target[0]) * (lab[0] - target[0]) + (lab[1] - target[1]) * (lab[1] - target[1]) +
                     (lab[2] - target[2]) * (lab[2] - target[2]));
  };
  // Hue wraps and S, V clamp, so the cost has kinks: a few hue starts (the spec's coarse search), and never an
  // answer worse than no offset at all.
  HsvFit fit;
  fit.residual_lab = fit.start_residual_lab = residual_of(std::array<double, 3>{0, 0, 0}.data());
  for (double h0 : {0.0, -0.1, 0.1}) {
    double o[3] = {h0, 0, 0};
    ceres::Problem problem;
    problem.AddResidualBlock(new ceres::NumericDiffCostFunction<MeanSkinColourCost, ceres::CENTRAL, 3, 3>(
                                 new MeanSkinColourCost{&texels, target}),
                             nullptr, o);
    // Hue wraps, so its offset needs no more than half a turn either way; S and V cannot move past a full range.
    problem.SetParameterLowerBound(o, 0, -0.5);
    problem.SetParameterUpperBound(o, 0, 0.5);
    for (int k = 1; k < 3; ++k) {
      problem.SetParameterLowerBound(o, k, -1.0);
      problem.SetParameterUpperBound(o, k, 1.0);
    }
    ceres::Solver::Options opt;
    opt.linear_solver_type = ceres::DENSE_QR;
    opt.max_num_iterations = 100;
    opt.function_tolerance = 1e-12;
    opt.parameter_tolerance = 1e-10;
    opt.gradient_tolerance = 1e-12;
    opt.num_threads = 1;
    opt.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(opt, &problem, &summary);
    const double r = residual_of(o);
    fit.iterations += static_cast<int>(summary.iterations.size());
    if (r < fit.residual_lab) {
      fit.residual_lab = r;
      fit.offset = {o[0], o[1], o[2]};
    }
  }
  return fit;
}

}  // namespace hf::eval
