// L_ctrl (spec §2.2): zero for a decoder that is part-separable by construction, positive (with gradients into the
// decoder only) for one that mixes parts.
#include "models/mesh_vae/part_control_loss.h"

#include <gtest/gtest.h>

#include "framework/ops/ops.h"
#include "tests/support/op_check.h"

namespace hf::mesh_vae {
namespace {

// 3 parts of 2 vertices each (V = 6), part latent 2: vertex v of part p = v / 2 reads z[:, 2p] + z[:, 2p + 1]; a
// mixing decoder also reads z[:, 0] into the other parts. The output is scaled by a learnable `scale`.
struct ToyDecoder {
  Tensor scale;  // [1]
  bool separable;
  Tensor operator()(const Tensor& z) const {
    std::vector<double> a(36, 0.0);  // [6 vertices, 6 latents]
    for (int64_t v = 0; v < 6; ++v) {
      const int64_t p = v / 2;
      a[v * 6 + 2 * p] = a[v * 6 + 2 * p + 1] = 1.0;
      if (!separable && p != 0) a[v * 6 + 0] = 1.0;
    }
    const Tensor x = matmul(z, transpose(test::t64(a, {6, 6}), 0, 1));  // [B, 6]
    return stack({x, x * 2.0, x * -1.0}, 2) * scale;                    // [B, 6, 3]
  }
};

TEST(PartControlLoss, ZeroForAPartSeparableDecoder) {
  const std::vector<std::vector<int64_t>> parts{{0, 1}, {2, 3}, {4, 5}};
  Tensor scale = Tensor::full({1}, 1.5, DType::f64).set_requires_grad(true);
  ToyDecoder dec{scale, true};
  Generator g(1, 1);
  const Tensor z = Tensor::randn({4, 6}, g, DType::f64);
  const Tensor out = dec(z);
  const Tensor loss = part_control_loss([&](const Tensor& zz) { return dec(zz); }, z, out, parts, 2, g);
  EXPECT_EQ(loss.item(), 0.0);
}

TEST(PartControlLoss, PositiveForAMixingDecoderAndOnlyTheDecoderLearns) {
  const std::vector<std::vector<int64_t>> parts{{0, 1}, {2, 3}, {4, 5}};
  Tensor scale = Tensor::full({1}, 1.5, DType::f64).set_requires_grad(true);
  ToyDecoder dec{scale, false};
  Generator g(2, 1);
  Tensor z = Tensor::randn({4, 6}, g, DType::f64).set_requires_grad(true);
  const Tensor out = dec(z);
  const Tensor loss = part_control_loss([&](const Tensor& zz) { return dec(zz); }, z, out, parts, 2, g);
  EXPECT_GT(loss.item(), 0.1);
  loss.backward();
  EXPECT_FALSE(z.grad().defined()) << "z must be detached in L_ctrl";
  ASSERT_TRUE(scale.grad().defined());
  EXPECT_NE(scale.grad().item(), 0.0);
}

TEST(PartControlLoss, RejectsBadShapes) {
  Generator g(3, 1);
  const std::vector<std::vector<int64_t>> parts{{0}, {1}};
  auto dec = [](const Tensor& z) { return Tensor::zeros({z.size(0), 2, 3}); };
  test::expect_error([&] { part_control_loss(dec, Tensor::zeros({1, 3}), Tensor::zeros({1, 2, 3}), parts, 2, g); },
                     {"part_control_loss", "[B, 4]", "2 parts x 2"});
  test::expect_error([&] { part_control_loss(dec, Tensor::zeros({1, 4}), Tensor::zeros({1, 2, 3}), {{0}, {7}}, 2, g); },
                     {"part 1", "vertex 7"});
}

}  // namespace
}  // namespace hf::mesh_vae
