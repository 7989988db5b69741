#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "framework/ops/ops.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

TEST(Tensor, StorageIsAlignedAndContiguous) {
  for (DType dt : {DType::f32, DType::f64, DType::i64, DType::u8}) {
    Tensor t = Tensor::zeros({3, 5, 7}, dt);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(t.raw_data()) % 64, 0u) << dtype_name(dt);
    EXPECT_EQ(t.strides(), (Shape{35, 7, 1}));
    EXPECT_TRUE(t.is_contiguous());
    EXPECT_EQ(t.numel(), 105);
  }
}

TEST(Tensor, CreationAndValues) {
  Tensor a = Tensor::arange(6, DType::f64);
  EXPECT_EQ(a.to_vector<double>(), (std::vector<double>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(Tensor::full({2}, 2.5, DType::f32).to_vector<float>(), (std::vector<float>{2.5f, 2.5f}));
  EXPECT_DOUBLE_EQ(Tensor::scalar(3.0, DType::f64).item(), 3.0);
  EXPECT_EQ(Tensor::scalar(1.0).dim(), 0);
  EXPECT_EQ(Tensor::from_vector<int64_t>({4, 5}, {2}).to_vector<int64_t>(), (std::vector<int64_t>{4, 5}));
  EXPECT_NE(test::error_message([] { Tensor::from_values({1, 2, 3}, {2, 2}); }).find("[2,2]"), std::string::npos);
  EXPECT_NE(test::error_message([] { Tensor::zeros({2}, DType::f32).data<double>(); }).find("float32[2]"), std::string::npos);
  EXPECT_NE(test::error_message([] { Tensor::zeros({2}).item(); }).find("one-element"), std::string::npos);
}

TEST(Tensor, ViewsShareStorageAndVersion) {
  Tensor x = Tensor::arange(12, DType::f64);
  Tensor r = reshape(x, {3, 4});
  Tensor p = permute(r, {1, 0});
  Tensor s = slice(r, 1, 1, 4, 2);
  Tensor e = expand(reshape(slice(x, 0, 0, 1), {1, 1}), {3, 4});
  for (const Tensor& v : {r, p, s, e}) EXPECT_EQ(v.storage().get(), x.storage().get());
  EXPECT_FALSE(p.is_contiguous());
  EXPECT_EQ(p.to_vector<double>(), (std::vector<double>{0, 4, 8, 1, 5, 9, 2, 6, 10, 3, 7, 11}));
  EXPECT_EQ(s.to_vector<double>(), (std::vector<double>{1, 3, 5, 7, 9, 11}));
  EXPECT_EQ(e.strides(), (Shape{0, 0}));
  uint64_t v0 = x.version();
  s.fill_(-1.0);  // written through a view, seen by the base and counted once in the shared version
  EXPECT_EQ(x.version(), v0 + 1);
  EXPECT_EQ(x.to_vector<double>()[3], -1.0);
  EXPECT_EQ(e.to_vector<double>()[0], 0.0);
}

TEST(Tensor, ReshapeOfNonContiguousCopies) {
  Tensor x = permute(reshape(Tensor::arange(6, DType::f32), {2, 3}), {1, 0});
  Tensor y = reshape(x, {6});
  EXPECT_NE(y.storage().get(), x.storage().get());
  EXPECT_EQ(y.to_vector<float>(), (std::vector<float>{0, 3, 1, 4, 2, 5}));
}

TEST(Tensor, InPlaceOnRequiresGradIsRefusedUnlessNoGrad) {
  Tensor w = Tensor::ones({2}, DType::f64).set_requires_grad();
  EXPECT_NE(test::error_message([&] { w.add_(Tensor::ones({2}, DType::f64)); }).find("add_"), std::string::npos);
  {
    NoGradGuard no_grad;
    w.add_(Tensor::ones({2}, DType::f64), 2.0);
  }
  EXPECT_EQ(w.to_vector<double>(), (std::vector<double>{3, 3}));
}

TEST(Tensor, CopyConvertsDtypesAndChecksShapes) {
  Tensor a = Tensor::from_values({1.5, -2.25}, {2}, DType::f64);
  Tensor b = Tensor::zeros({2}, DType::f32);
  b.copy_(a);
  EXPECT_EQ(b.to_vector<float>(), (std::vector<float>{1.5f, -2.25f}));
  EXPECT_NE(test::error_message([&] { b.copy_(Tensor::zeros({3})); }).find("float32[3]"), std::string::npos);
}

TEST(Tensor, OnlyFloatingLeavesRequireGrad) {
  EXPECT_NE(test::error_message([] { Tensor::zeros({2}, DType::i64).set_requires_grad(); }).find("int64[2]"),
            std::string::npos);
  Tensor x = Tensor::ones({2}, DType::f64).set_requires_grad();
  Tensor y = x * 2.0;
  EXPECT_FALSE(y.is_leaf());
  EXPECT_NE(test::error_message([&] { y.set_requires_grad(false); }).find("leaf"), std::string::npos);
}

TEST(Rng, SeededStreamsAreReproducibleAndIndependent) {
  Generator a(42, 0), b(42, 0), c(42, 1);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.next_u32(), b.next_u32());
  Generator a2(42, 0);
  EXPECT_NE(a2.next_u64(), c.next_u64());
  Generator g(7);
  g.normal();  // leaves a cached spare: the state must carry it
  Generator::State s = g.state();
  double x1 = g.normal(), x2 = g.uniform();
  g.set_state(s);
  EXPECT_EQ(g.normal(), x1);
  EXPECT_EQ(g.uniform(), x2);
  double mean = 0;
  Generator n(3);
  for (int i = 0; i < 20000; ++i) mean += n.normal() / 20000;
  EXPECT_NEAR(mean, 0.0, 0.03);
  for (int i = 0; i < 1000; ++i) EXPECT_LT(n.below(7), 7u);
}

TEST(SharedData, FoundBesideTheSourceTree) {
  HF_REQUIRE_SHARED(shared);
  EXPECT_TRUE(std::filesystem::exists(shared / "data" / "README.md")) << shared;
}

}  // namespace
}  // namespace hf

namespace hf {
namespace {

// Channels-last [N, C, H, W] with strides (HWC, 1, WC, C): elementwise results keep that memory order.
TEST(Tensor, ElementwiseOutputsFollowTheInputLayout) {
  Tensor base = Tensor::arange(2 * 3 * 4 * 5, DType::f64);
  Tensor nhwc = permute(reshape(base, {2, 4, 5, 3}), {0, 3, 1, 2});
  ASSERT_EQ(nhwc.strides(), (Shape{60, 1, 15, 3}));
  Tensor bias = Tensor::from_values({10, 20, 30}, {1, 3, 1, 1}, DType::f64);
  Tensor y = nhwc * 2.0 + bias;
  EXPECT_EQ(y.strides(), nhwc.strides());
  std::vector<double> expect = nhwc.to_vector<double>();
  for (size_t i = 0; i < expect.size(); ++i) expect[i] = expect[i] * 2 + 10 * (1 + (i / 20) % 3);
  EXPECT_EQ(y.to_vector<double>(), expect);
  // Mixed layouts: the output follows the first full-shape operand and stays correct.
  Tensor rowmajor = nhwc.contiguous_copy();
  Tensor z = rowmajor + nhwc;
  EXPECT_TRUE(z.is_contiguous());
  Tensor w = nhwc + rowmajor;
  EXPECT_EQ(w.strides(), nhwc.strides());
  EXPECT_EQ(z.to_vector<double>(), w.to_vector<double>());
}

}  // namespace
}  // namespace hf
