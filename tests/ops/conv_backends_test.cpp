// The fast route (oneDNN, and its own im2col path for stems) against the im2col reference on every shape of the
// conv benchmark (bench/conv_bench.cpp), forward, input gradient and weight gradient, in float32.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "framework/ops/conv_kernels.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

struct BenchShape {
  int64_t n, cin, h, w, cout, k, stride, pad;
};

// Largest |a - b| relative to the largest |b|: the float32 sums differ in order only.
double relative_error(const Tensor& a, const Tensor& b) {
  std::vector<double> va = a.to_double_vector(), vb = b.to_double_vector();
  double err = 0, scale = 0;
  for (size_t i = 0; i < va.size(); ++i) {
    err = std::max(err, std::abs(va[i] - vb[i]));
    scale = std::max(scale, std::abs(vb[i]));
  }
  return err / std::max(scale, 1e-30);
}

Tensor channels_last_randn(const Shape& nchw, Generator& gen) {
  Tensor nhwc = Tensor::randn({nchw[0], nchw[2], nchw[3], nchw[1]}, gen);
  return permute(nhwc, {0, 3, 1, 2});
}

TEST(ConvBackends, FastRouteMatchesReferenceOnBenchmarkShapes) {
  const std::vector<BenchShape> shapes = {
      {8, 64, 64, 64, 64, 3, 1, 1},  {8, 128, 32, 32, 128, 3, 1, 1}, {8, 256, 16, 16, 256, 3, 1, 1},
      // The last also covers ConvTranspose2dFwdBwd/4/128/64/64/64/4/2/1: that transposed conv is this conv's
      // input gradient (its forward), this conv's forward (its input gradient) and weight gradient.
      {8, 512, 8, 8, 512, 3, 1, 1},  {4, 3, 256, 256, 64, 3, 1, 1},  {4, 64, 128, 128, 128, 4, 2, 1},
  };
  const ConvKernels& fast = conv_onednn_kernels();
  const ConvKernels& ref = conv_reference_kernels();
  Generator gen(2024);
  for (const BenchShape& s : shapes) {
    Conv2dGeometry g;
    g.stride_h = g.stride_w = s.stride;
    g.pad_h = g.pad_w = s.pad;
    const Shape xs{s.n, s.cin, s.h, s.w}, ws{s.cout, s.cin, s.k, s.k};
    Tensor x = channels_last_randn(xs, gen);
    Tensor w = Tensor::randn(ws, gen);
    Tensor y_ref = ref.forward(x, w, g), y_fast = fast.forward(x, w, g);
    ASSERT_EQ(y_fast.shape(), y_ref.shape());
    Tensor gy = channels_last_randn(y_ref.shape(), gen);
    const std::string what = "shape " + std::to_string(s.n) + "/" + std::to_string(s.cin) + "/" + std::to_string(s.h) +
                             "/" + std::to_string(s.w) + "/" + std::to_string(s.cout) + "/" + std::to_string(s.k) + "/" +
                             std::to_string(s.stride) + "/" + std::to_string(s.pad);
    EXPECT_LT(relative_error(y_fast, y_ref), 1e-5) << what << " forward";
    EXPECT_LT(relative_error(fast.backward_input(gy, w, xs, g), ref.backward_input(gy, w, xs, g)), 1e-5)
        << what << " input gradient";
    EXPECT_LT(relative_error(fast.backward_weight(x, gy, ws, g), ref.backward_weight(x, gy, ws, g)), 1e-5)
        << what << " weight gradient";
  }
}

}  // namespace
}  // namespace hf
