// Sobel magnitude for H (spec §1.3): a vertical step edge responds only along the edge, a constant gives 0.
#include "datasets/prepare/sobel.h"

#include <gtest/gtest.h>

#include "tests/support/op_check.h"

namespace hf::data {
namespace {

TEST(Sobel, StepEdgeRespondsOnlyAlongTheEdge) {
  const int64_t H = 16, W = 16;
  Tensor img = Tensor::zeros({H, W});
  float* p = img.data<float>();
  for (int64_t y = 0; y < H; ++y)
    for (int64_t x = 8; x < W; ++x) p[y * W + x] = 1.f;
  const Tensor m = sobel_magnitude(img);
  auto v = m.to_vector<float>();
  for (int64_t y = 0; y < H; ++y)
    for (int64_t x = 0; x < W; ++x) {
      const float want = (x == 7 || x == 8) ? 4.f : 0.f;  // 1 + 2 + 1 across the step, rows included (replicate pad)
      EXPECT_FLOAT_EQ(v[y * W + x], want) << y << "," << x;
    }
}

TEST(Sobel, ConstantGivesZero) {
  const Tensor m = sobel_magnitude(Tensor::full({9, 13}, 0.37));
  for (float v : m.to_vector<float>()) EXPECT_EQ(v, 0.f);
}

TEST(Sobel, HorizontalEdgeAndDiagonalMagnitude) {
  Tensor img = Tensor::zeros({8, 8});
  float* p = img.data<float>();
  for (int64_t x = 0; x < 8; ++x) p[5 * 8 + x] = 2.f;  // one bright row
  auto v = sobel_magnitude(img).to_vector<float>();
  EXPECT_FLOAT_EQ(v[4 * 8 + 3], 8.f);  // above: (2 * (1 + 2 + 1))
  EXPECT_FLOAT_EQ(v[5 * 8 + 3], 0.f);  // on the row itself the two sides cancel
  EXPECT_FLOAT_EQ(v[6 * 8 + 3], 8.f);
  EXPECT_FLOAT_EQ(v[2 * 8 + 3], 0.f);
}

TEST(Sobel, LuminanceWeights) {
  Tensor rgb = Tensor::zeros({3, 1, 3});
  float* p = rgb.data<float>();
  p[0] = 1;      // pixel 0 red
  p[3 + 1] = 1;  // pixel 1 green
  p[6 + 2] = 1;  // pixel 2 blue
  auto y = luminance(rgb).to_vector<float>();
  EXPECT_FLOAT_EQ(y[0], 0.299f);
  EXPECT_FLOAT_EQ(y[1], 0.587f);
  EXPECT_FLOAT_EQ(y[2], 0.114f);
}

TEST(Sobel, PercentileAndNormalisation) {
  std::vector<float> v;
  for (int i = 0; i <= 100; ++i) v.push_back(static_cast<float>(100 - i));
  EXPECT_DOUBLE_EQ(percentile(v, 99.5), 99.5);
  EXPECT_DOUBLE_EQ(percentile(v, 0), 0.0);
  EXPECT_DOUBLE_EQ(percentile(v, 100), 100.0);
  auto n = normalise_high_frequency(Tensor::from_vector<float>({0.f, 1.f, 3.f}, {3}), 2.0).to_vector<float>();
  EXPECT_EQ(n, (std::vector<float>{0.f, 0.5f, 1.f}));
  test::expect_error([] { sobel_magnitude(Tensor::zeros({2, 2, 2})); }, {"sobel_magnitude", "[H, W]"});
}

}  // namespace
}  // namespace hf::data
