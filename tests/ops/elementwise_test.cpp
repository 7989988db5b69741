#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "framework/autograd/engine.h"
#include "framework/ops/arith.h"
#include "framework/ops/broadcast.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::expect_values;
using test::t64;

std::vector<double> apply(const std::vector<double>& v, const std::function<double(double)>& f) {
  std::vector<double> out;
  for (double x : v) out.push_back(f(x));
  return out;
}

const std::vector<double> kPositive{0.25, 0.5, 1.0, 1.5, 2.0, 4.0};
const std::vector<double> kMixed{-1.5, -0.5, 0.25, 2.0, -3.0, 0.75};

Tensor t32(const std::vector<double>& v, const Shape& s) {
  std::vector<float> f(v.begin(), v.end());
  return Tensor::from_vector<float>(f, s);
}

// Checks op against ref on both float types (float32 within single precision).
void check_unary(const char* what, Tensor (*op)(const Tensor&), const std::vector<double>& in,
                 const std::function<double(double)>& ref) {
  SCOPED_TRACE(what);
  std::vector<double> want = apply(in, ref);
  Tensor y64 = op(t64(in, {2, 3}));
  EXPECT_EQ(y64.dtype(), DType::f64);
  EXPECT_EQ(y64.shape(), (Shape{2, 3}));
  expect_values(y64, want);
  Tensor y32 = op(t32(in, {2, 3}));
  EXPECT_EQ(y32.dtype(), DType::f32);
  std::vector<double> got = y32.to_double_vector();
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-6 * (1 + std::abs(want[i])));
}

}  // namespace

// --- unary math --------------------------------------------------------------------------------

TEST(Elementwise, UnaryValues) {
  check_unary("exp", exp, kMixed, [](double v) { return std::exp(v); });
  check_unary("log", log, kPositive, [](double v) { return std::log(v); });
  check_unary("sqrt", sqrt, kPositive, [](double v) { return std::sqrt(v); });
  check_unary("rsqrt", rsqrt, kPositive, [](double v) { return 1.0 / std::sqrt(v); });
  check_unary("abs", abs, kMixed, [](double v) { return std::abs(v); });
  check_unary("square", square, kMixed, [](double v) { return v * v; });
  check_unary("sign", sign, kMixed, [](double v) { return v > 0 ? 1.0 : -1.0; });
  // Literal spot checks.
  expect_values(sqrt(t64({4, 9, 0.25}, {3})), {2, 3, 0.5});
  expect_values(rsqrt(t64({4, 16, 0.25}, {3})), {0.5, 0.25, 2});
  expect_values(log(t64({1, std::exp(2.0)}, {2})), {0, 2});
  expect_values(sign(t64({-2, 0, 3}, {3})), {-1, 0, 1});
  expect_values(square(t64({-3, 0.5}, {2})), {9, 0.25});
}

TEST(Elementwise, UnaryGradients) {
  Tensor pos = test::uniform64({2, 3}, 1, 0.3, 2.0);
  Tensor mixed = test::away_from_zero64({2, 3}, 2, 0.2, 1.5);
  auto one = [](Tensor (*op)(const Tensor&)) { return [op](const Tensors& v) { return Tensors{op(v[0])}; }; };
  test::expect_gradients("exp", one(exp), {mixed});
  test::expect_gradients("log", one(log), {pos});
  test::expect_gradients("sqrt", one(sqrt), {pos});
  test::expect_gradients("rsqrt", one(rsqrt), {pos});
  test::expect_gradients("abs", one(abs), {mixed});
  test::expect_gradients("square", one(square), {mixed});
  test::expect_gradients("log(abs) * sqrt(square)",
                         [](const Tensors& v) { return Tensors{log(abs(v[0])) * sqrt(square(v[0]) + 1.0)}; }, {mixed});
}

TEST(Elementwise, SignIsConstant) {
  Tensor x = test::away_from_zero64({3}, 3);
  Tensor s = sign(x);
  EXPECT_FALSE(s.requires_grad());
  // abs's gradient is sign(x).
  sum(abs(x)).backward();
  expect_values(x.grad(), sign(x).to_double_vector());
}

// --- pow ---------------------------------------------------------------------------------------

TEST(Elementwise, PowScalarValues) {
  Tensor x = t64({0.5, 1, 2, 3}, {4});
  expect_values(pow(x, 2.0), {0.25, 1, 4, 9});
  expect_values(pow(x, 0.5), apply({0.5, 1, 2, 3}, [](double v) { return std::sqrt(v); }));
  expect_values(pow(x, -1.0), {2, 1, 0.5, 1.0 / 3});
  expect_values(pow(x, 0.0), {1, 1, 1, 1});
  expect_values(pow(t32({0.5, 1, 2, 3}, {4}), 3.0), {0.125, 1, 8, 27}, 1e-6);
  EXPECT_EQ(pow(t32({2}, {1}), 2.0).dtype(), DType::f32);
}

TEST(Elementwise, PowTensorValuesAndBroadcast) {
  // [2,3] ^ [3]
  Tensor x = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor e = t64({2, 0.5, -1}, {3});
  expect_values(pow(x, e), {1, std::sqrt(2.0), 1.0 / 3, 16, std::sqrt(5.0), 1.0 / 6});
  // [2,1] ^ [1,3] -> [2,3]
  Tensor a = t64({2, 3}, {2, 1});
  Tensor b = t64({0, 1, 2}, {1, 3});
  Tensor y = pow(a, b);
  EXPECT_EQ(y.shape(), (Shape{2, 3}));
  expect_values(y, {1, 2, 4, 1, 3, 9});
  // 0-d exponent
  expect_values(pow(x, Tensor::scalar(2.0, DType::f64)), {1, 4, 9, 16, 25, 36});
  expect_values(pow(t32({1, 2, 3, 4, 5, 6}, {2, 3}), t32({2, 0.5, -1}, {3})),
                {1, std::sqrt(2.0), 1.0 / 3, 16, std::sqrt(5.0), 1.0 / 6}, 1e-6);
}

TEST(Elementwise, PowGradients) {
  Tensor x = test::uniform64({2, 3}, 4, 0.5, 2.0);
  for (double e : {2.0, 3.0, 0.5, -1.5, 1.0, 0.0}) {
    test::expect_gradients("pow scalar " + std::to_string(e),
                           [e](const Tensors& v) { return Tensors{pow(v[0], e)}; }, {x});
  }
  auto f = [](const Tensors& v) { return Tensors{pow(v[0], v[1])}; };
  test::expect_gradients("pow same shape", f, {x, test::uniform64({2, 3}, 5, -1.5, 2.0)});
  test::expect_gradients("pow [2,3]^[3]", f, {x, test::uniform64({3}, 6, -1.5, 2.0)});
  test::expect_gradients("pow [3]^[2,3]", f, {test::uniform64({3}, 7, 0.5, 2.0), test::uniform64({2, 3}, 8, -1, 2)});
  test::expect_gradients("pow [2,1]^[1,3]", f, {test::uniform64({2, 1}, 9, 0.5, 2.0), test::uniform64({1, 3}, 10, -1, 2)});
  test::expect_gradients("pow [2,3]^0-d", f, {x, test::uniform64({}, 11, -1, 2)});
  // Gradient only for the exponent / only for the base.
  test::expect_gradients("pow exponent only", f, {test::uniform64({2, 3}, 12, 0.5, 2, false), test::uniform64({3}, 13)});
  test::expect_gradients("pow base only", f, {x, test::uniform64({3}, 14, -1, 2, false)});
}

TEST(Elementwise, PowBaseGradientAtZeroExponent) {
  Tensor x = t64({0.0, 2.0}, {2}).set_requires_grad();
  Tensor e = t64({0.0, 3.0}, {2});
  expect_values(grad({sum(pow(x, e))}, {x})[0], {0.0, 12.0});
  expect_values(grad({sum(pow(x, 0.0))}, {x})[0], {0.0, 0.0});
}

TEST(Elementwise, PowExponentGradientAtZeroBase) {
  Tensor x = t64({0.0, 2.0}, {2});
  Tensor e = t64({2.0, 3.0}, {2}).set_requires_grad();
  Tensor g = grad({sum(pow(x, e))}, {e}, {}, true)[0];
  expect_values(g, {0.0, 8.0 * std::log(2.0)});
  // The double backward stays finite too.
  Tensor gg = grad({sum(g)}, {e})[0];
  std::vector<double> v = gg.to_double_vector();
  EXPECT_EQ(v[0], 0.0);
  EXPECT_NEAR(v[1], 8.0 * std::log(2.0) * std::log(2.0), 1e-12);
}

// --- clamp -------------------------------------------------------------------------------------

TEST(Elementwise, ClampValues) {
  Tensor x = t64({-2, -0.5, 0.3, 1.7}, {4});
  expect_values(clamp(x, -1.0, 1.0), {-1, -0.5, 0.3, 1});
  expect_values(clamp(x, 0.0, std::nullopt), {0, 0, 0.3, 1.7});
  expect_values(clamp(x, std::nullopt, 0.0), {-2, -0.5, 0, 0});
  expect_values(clamp(x, std::nullopt, std::nullopt), {-2, -0.5, 0.3, 1.7});
  expect_values(clamp(t32({-2, -0.5, 0.3, 1.7}, {4}), -1.0, 1.0), {-1, -0.5, 0.3, 1}, 1e-7);
  Tensor n = clamp(t64({NAN}, {1}), -1.0, 1.0);
  EXPECT_TRUE(std::isnan(n.item()));
}

TEST(Elementwise, ClampGradients) {
  Tensor x = t64({-1.7, -0.6, 0.3, 0.8, 1.5, -1.2}, {2, 3}).set_requires_grad();
  test::expect_gradients("clamp both", [](const Tensors& v) { return Tensors{clamp(v[0], -1.0, 1.0)}; }, {x});
  test::expect_gradients("clamp lo", [](const Tensors& v) { return Tensors{clamp(v[0], 0.0, std::nullopt)}; }, {x});
  test::expect_gradients("clamp hi * x",
                         [](const Tensors& v) { return Tensors{clamp(v[0], std::nullopt, 0.5) * v[0]}; }, {x});
  sum(clamp(x, -1.0, 1.0)).backward();
  expect_values(x.grad(), {0, 1, 1, 1, 0, 0});
}

TEST(Elementwise, ClampBadBounds) {
  expect_error([] { clamp(t64({1}, {1}), 2.0, 1.0); }, "clamp");
  expect_error([] { clamp(Tensor::zeros({2}, DType::i64), 0.0, 1.0); }, "clamp");
}

// --- where -------------------------------------------------------------------------------------

TEST(Elementwise, WhereValues) {
  Tensor a = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = t64({-1, -2, -3, -4, -5, -6}, {2, 3});
  Tensor m = Tensor::from_values({1, 0, 1, 0, 0, 1}, {2, 3}, DType::u8);
  expect_values(where(m, a, b), {1, -2, 3, -4, -5, 6});
  // Mask of other dtypes: nonzero is true.
  expect_values(where(Tensor::from_values({0.5, 0, -2}, {3}, DType::f32), a, b), {1, -2, 3, 4, -5, 6});
  expect_values(where(Tensor::from_values({0, 7}, {2, 1}, DType::i64), a, b), {-1, -2, -3, 4, 5, 6});
  expect_values(where(Tensor::from_values({1, 0, 1}, {3}, DType::f64), a, b), {1, -2, 3, 4, -5, 6});
  // All three broadcast: mask [2,1], a [3], b 0-d -> [2,3].
  Tensor y = where(Tensor::from_values({1, 0}, {2, 1}, DType::u8), t64({7, 8, 9}, {3}), Tensor::scalar(0, DType::f64));
  EXPECT_EQ(y.shape(), (Shape{2, 3}));
  expect_values(y, {7, 8, 9, 0, 0, 0});
  // The mask alone can set the broadcast shape.
  Tensor z = where(Tensor::from_values({1, 0, 1, 0}, {2, 2}, DType::u8), Tensor::scalar(1, DType::f64),
                   Tensor::scalar(2, DType::f64));
  EXPECT_EQ(z.shape(), (Shape{2, 2}));
  expect_values(z, {1, 2, 1, 2});
  // Scalar forms.
  expect_values(where(m, a, 0.5), {1, 0.5, 3, 0.5, 0.5, 6});
  expect_values(where(m, -0.5, b), {-0.5, -2, -0.5, -4, -5, -0.5});
  expect_values(where(m, t32({1, 2, 3, 4, 5, 6}, {2, 3}), 0.0), {1, 0, 3, 0, 0, 6}, 1e-7);
  EXPECT_EQ(where(m, t32({1}, {1}), 0.0).dtype(), DType::f32);
}

TEST(Elementwise, WhereGradients) {
  Tensor m23 = Tensor::from_values({1, 0, 1, 0, 0, 1}, {2, 3}, DType::u8);
  Tensor m21 = Tensor::from_values({0, 1}, {2, 1}, DType::u8);
  auto f = [](Tensor m) { return [m](const Tensors& v) { return Tensors{where(m, v[0], v[1]) * v[0]}; }; };
  test::expect_gradients("where same", f(m23), {test::uniform64({2, 3}, 20), test::uniform64({2, 3}, 21)});
  test::expect_gradients("where a [3]", f(m23), {test::uniform64({3}, 22), test::uniform64({2, 3}, 23)});
  test::expect_gradients("where b 0-d", f(m21), {test::uniform64({2, 3}, 24), test::uniform64({}, 25)});
  test::expect_gradients("where mask broadcasts", f(m21), {test::uniform64({1, 3}, 26), test::uniform64({2, 1}, 27)});
  test::expect_gradients("where scalar b", [m23](const Tensors& v) { return Tensors{where(m23, v[0], 2.0)}; },
                         {test::uniform64({3}, 28)});
  test::expect_gradients("where scalar a", [m21](const Tensors& v) { return Tensors{where(m21, 2.0, square(v[0]))}; },
                         {test::uniform64({3}, 29)});
  // The gradient splits by the mask and sums over broadcast dims.
  Tensor a = t64({1, 2, 3}, {3}).set_requires_grad();
  Tensor b = t64({4, 5, 6, 7, 8, 9}, {2, 3}).set_requires_grad();
  sum(where(m23, a, b)).backward();
  expect_values(a.grad(), {1, 0, 2});
  expect_values(b.grad(), {0, 1, 0, 1, 1, 0});
}

TEST(Elementwise, WhereErrors) {
  Tensor m = Tensor::from_values({1, 0}, {2}, DType::u8);
  expect_error([&] { where(m, t64({1, 2}, {2}), t32({1, 2}, {2})); }, "where: dtype mismatch between float64[2] and float32[2]");
  expect_error([&] { where(m, t64({1, 2, 3}, {3}), t64({1, 2}, {2})); }, "where: shapes [3] and [2]");
  expect_error([&] { where(Tensor::zeros({4}, DType::u8), t64({1, 2}, {2}), t64({1, 2}, {2})); }, "where: shapes [4] and [2]");
  expect_error([&] { where(m, Tensor::zeros({2}, DType::i64), Tensor::zeros({2}, DType::i64)); }, "where");
  expect_error([&] { where(Tensor(), t64({1}, {1}), t64({1}, {1})); }, "where");
}

// --- comparisons -------------------------------------------------------------------------------

TEST(Elementwise, Comparisons) {
  Tensor a = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = t64({2, 2, 2}, {3});
  auto u8 = [](const Tensor& t) {
    EXPECT_EQ(t.dtype(), DType::u8);
    EXPECT_FALSE(t.requires_grad());
    return t.to_double_vector();
  };
  EXPECT_EQ(u8(gt(a, b)), (std::vector<double>{0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(u8(lt(a, b)), (std::vector<double>{1, 0, 0, 0, 0, 0}));
  EXPECT_EQ(u8(ge(a, b)), (std::vector<double>{0, 1, 1, 1, 1, 1}));
  EXPECT_EQ(u8(le(a, b)), (std::vector<double>{1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(u8(eq(a, b)), (std::vector<double>{0, 1, 0, 0, 0, 0}));
  // Broadcasting the other way round and [2,1] with [1,3].
  EXPECT_EQ(u8(lt(b, a)), (std::vector<double>{0, 0, 1, 1, 1, 1}));
  Tensor c = gt(t64({1, 3}, {2, 1}), t64({0, 2, 4}, {1, 3}));
  EXPECT_EQ(c.shape(), (Shape{2, 3}));
  EXPECT_EQ(u8(c), (std::vector<double>{1, 0, 0, 1, 1, 0}));
  // Scalar forms.
  EXPECT_EQ(u8(gt(a, 3.0)), (std::vector<double>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(u8(lt(a, 3.0)), (std::vector<double>{1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(u8(ge(a, 3.0)), (std::vector<double>{0, 0, 1, 1, 1, 1}));
  EXPECT_EQ(u8(le(a, 3.0)), (std::vector<double>{1, 1, 1, 0, 0, 0}));
  EXPECT_EQ(u8(eq(a, 3.0)), (std::vector<double>{0, 0, 1, 0, 0, 0}));
  // float32 compares against the scalar rounded to float32 (0.1f == 0.1), integers against the exact value.
  EXPECT_EQ(u8(gt(t32({0.1, 0.5}, {2}), 0.1)), (std::vector<double>{0, 1}));
  EXPECT_EQ(u8(eq(Tensor::full({2}, 0.1, DType::f32), 0.1)), (std::vector<double>{1, 1}));
  EXPECT_EQ(u8(eq(Tensor::from_values({2, 3}, {2}, DType::i64), 2.5)), (std::vector<double>{0, 0}));
  EXPECT_EQ(u8(lt(Tensor::from_values({2, 3}, {2}, DType::i64), 2.5)), (std::vector<double>{1, 0}));
  EXPECT_EQ(u8(le(t32({1, 2, 3}, {3}), t32({2}, {1}))), (std::vector<double>{1, 1, 0}));
  EXPECT_EQ(u8(eq(Tensor::from_values({1, 2, 3}, {3}, DType::i64), 2.0)), (std::vector<double>{0, 1, 0}));
  EXPECT_EQ(u8(ge(Tensor::from_values({1, 2}, {2}, DType::u8), Tensor::from_values({2, 2}, {2}, DType::u8))),
            (std::vector<double>{0, 1}));
  // A comparison's mask feeds where.
  expect_values(where(gt(a, 3.0), a, 0.0), {0, 0, 0, 4, 5, 6});
}

TEST(Elementwise, ComparisonsOfGradTensorsAreConstants) {
  Tensor x = test::uniform64({3}, 30);
  Tensor m = gt(x, 0.0);
  EXPECT_FALSE(m.requires_grad());
  EXPECT_TRUE(m.is_leaf());
}

TEST(Elementwise, ComparisonErrors) {
  expect_error([] { gt(t64({1, 2, 3, 4, 5, 6}, {2, 3}), t64({1, 2, 3, 4}, {4})); }, "gt: shapes [2,3] and [4]");
  expect_error([] { eq(t64({1}, {1}), t32({1}, {1})); }, "eq: dtype mismatch between float64[1] and float32[1]");
  expect_error([] { lt(Tensor(), 1.0); }, "lt");
}

// --- maximum / minimum -------------------------------------------------------------------------

TEST(Elementwise, MaximumMinimumValues) {
  Tensor a = t64({1, 5, 3, -4, 0, 6}, {2, 3});
  Tensor b = t64({2, 2, 3}, {3});
  expect_values(maximum(a, b), {2, 5, 3, 2, 2, 6});
  expect_values(minimum(a, b), {1, 2, 3, -4, 0, 3});
  expect_values(maximum(b, a), {2, 5, 3, 2, 2, 6});
  Tensor c = maximum(t64({1, 3}, {2, 1}), t64({0, 2, 4}, {1, 3}));
  EXPECT_EQ(c.shape(), (Shape{2, 3}));
  expect_values(c, {1, 2, 4, 3, 3, 4});
  expect_values(minimum(t32({1, 5}, {2}), t32({2, 2}, {2})), {1, 2}, 1e-7);
  EXPECT_TRUE(std::isnan(maximum(t64({NAN}, {1}), t64({1}, {1})).item()));
  EXPECT_TRUE(std::isnan(maximum(t64({1}, {1}), t64({NAN}, {1})).item()));
  EXPECT_TRUE(std::isnan(minimum(t64({NAN}, {1}), t64({1}, {1})).item()));
  EXPECT_TRUE(std::isnan(minimum(t64({1}, {1}), t64({NAN}, {1})).item()));
}

TEST(Elementwise, MaximumMinimumGradients) {
  auto mx = [](const Tensors& v) { return Tensors{maximum(v[0], v[1]) * v[0]}; };
  auto mn = [](const Tensors& v) { return Tensors{minimum(v[0], v[1]) * v[1]}; };
  test::expect_gradients("maximum", mx, {test::uniform64({2, 3}, 40), test::uniform64({2, 3}, 41)});
  test::expect_gradients("maximum [2,3],[3]", mx, {test::uniform64({2, 3}, 42), test::uniform64({3}, 43)});
  test::expect_gradients("maximum [2,1],[1,3]", mx, {test::uniform64({2, 1}, 44), test::uniform64({1, 3}, 45)});
  test::expect_gradients("minimum", mn, {test::uniform64({2, 3}, 46), test::uniform64({2, 3}, 47)});
  test::expect_gradients("minimum 0-d,[2,3]", mn, {test::uniform64({}, 48), test::uniform64({2, 3}, 49)});
  // Ties: the gradient goes to a.
  Tensor a = t64({1, 2, 3}, {3}).set_requires_grad();
  Tensor b = t64({1, 0, 3}, {3}).set_requires_grad();
  sum(maximum(a, b)).backward();
  expect_values(a.grad(), {1, 1, 1});
  expect_values(b.grad(), {0, 0, 0});
  Tensor c = t64({1, 2, 3}, {3}).set_requires_grad();
  Tensor d = t64({1, 0, 3}, {3}).set_requires_grad();
  sum(minimum(c, d)).backward();
  expect_values(c.grad(), {1, 0, 1});
  expect_values(d.grad(), {0, 1, 0});
}

// --- strided and large inputs ------------------------------------------------------------------

TEST(Elementwise, StridedInputs) {
  // Transposed (non-contiguous) and expanded (stride-0) operands give the same results as contiguous copies.
  Tensor x = test::uniform64({3, 4}, 50, 0.2, 2.0, false);
  Tensor xt = transpose(x, 0, 1);
  Tensor xc = contiguous(xt);
  ASSERT_FALSE(xt.is_contiguous());
  EXPECT_EQ(exp(xt).to_double_vector(), exp(xc).to_double_vector());
  EXPECT_EQ(pow(xt, 1.5).to_double_vector(), pow(xc, 1.5).to_double_vector());
  EXPECT_EQ(clamp(xt, 0.5, 1.5).to_double_vector(), clamp(xc, 0.5, 1.5).to_double_vector());
  Tensor y = test::uniform64({4, 3}, 51, 0.2, 2.0, false);
  EXPECT_EQ(gt(xt, y).to_double_vector(), gt(xc, y).to_double_vector());
  EXPECT_EQ(le(y, xt).to_double_vector(), le(y, xc).to_double_vector());
  EXPECT_EQ(gt(xt, 1.0).to_double_vector(), gt(xc, 1.0).to_double_vector());
  EXPECT_EQ(maximum(xt, y).to_double_vector(), maximum(xc, y).to_double_vector());
  EXPECT_EQ(pow(xt, y).to_double_vector(), pow(xc, y).to_double_vector());
  Tensor m = gt(x, 1.0);
  EXPECT_EQ(where(transpose(m, 0, 1), xt, y).to_double_vector(), where(contiguous(transpose(m, 0, 1)), xc, y).to_double_vector());
  Tensor row = expand(t64({1, 2, 3}, {1, 3}), {4, 3});
  EXPECT_EQ(minimum(row, y).to_double_vector(), minimum(contiguous(row), y).to_double_vector());
}

TEST(Elementwise, LargeInputs) {
  // Big enough for the parallel paths of the kernels.
  const int64_t n = 40000;
  Tensor x = test::uniform64({n}, 52, -1.0, 1.0, false);
  std::vector<double> v = x.to_double_vector();
  std::vector<double> m = gt(x, 0.0).to_double_vector();
  std::vector<double> w = where(gt(x, 0.0), x, neg(x)).to_double_vector();
  std::vector<double> c = clamp(x, -0.5, 0.5).to_double_vector();
  std::vector<double> mx = maximum(x, Tensor::scalar(0.25, DType::f64)).to_double_vector();
  for (int64_t i = 0; i < n; ++i) {
    ASSERT_EQ(m[i], v[i] > 0 ? 1.0 : 0.0) << i;
    ASSERT_EQ(w[i], std::abs(v[i])) << i;
    ASSERT_EQ(c[i], std::min(std::max(v[i], -0.5), 0.5)) << i;
    ASSERT_EQ(mx[i], std::max(v[i], 0.25)) << i;
  }
}

// --- bad inputs --------------------------------------------------------------------------------

TEST(Elementwise, BinaryErrors) {
  Tensor a = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  expect_error([&] { pow(a, t64({1, 2, 3, 4}, {4})); }, "pow: shapes [2,3] and [4] are not broadcastable");
  expect_error([&] { pow(a, t32({1, 2, 3}, {3})); }, "pow: dtype mismatch between float64[2,3] and float32[3]");
  expect_error([&] { maximum(a, t64({1, 2, 3, 4}, {4})); }, "maximum: shapes [2,3] and [4]");
  expect_error([&] { minimum(t32({1}, {1}), a); }, "minimum: dtype mismatch between float32[1] and float64[2,3]");
}

TEST(Elementwise, NonFloatInputs) {
  Tensor ints = Tensor::zeros({2}, DType::i64);
  expect_error([&] { exp(ints); }, "exp");
  expect_error([&] { log(ints); }, "log");
  expect_error([&] { sqrt(ints); }, "sqrt");
  expect_error([&] { rsqrt(ints); }, "rsqrt");
  expect_error([&] { abs(ints); }, "abs");
  expect_error([&] { square(ints); }, "square");
  expect_error([&] { sign(ints); }, "sign");
  expect_error([&] { pow(ints, 2.0); }, "pow");
  expect_error([&] { pow(ints, ints); }, "pow");
  expect_error([&] { maximum(ints, ints); }, "maximum");
  expect_error([&] { exp(Tensor()); }, "exp");
}

}  // namespace hf
