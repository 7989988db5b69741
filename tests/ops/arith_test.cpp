#include <gtest/gtest.h>

#include <functional>

#include "framework/autograd/engine.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::expect_values;
using test::t64;

Tensor t32(const std::vector<double>& v, const Shape& s) {
  std::vector<float> f(v.begin(), v.end());
  return Tensor::from_vector<float>(f, s);
}

using Binary = std::function<Tensor(const Tensor&, const Tensor&)>;

struct BinaryOp {
  const char* name;
  Binary f;
  double (*ref)(double, double);
};

const std::vector<BinaryOp>& binary_ops() {
  static const std::vector<BinaryOp> ops{
      {"add", [](const Tensor& a, const Tensor& b) { return add(a, b); }, [](double a, double b) { return a + b; }},
      {"sub", [](const Tensor& a, const Tensor& b) { return sub(a, b); }, [](double a, double b) { return a - b; }},
      {"mul", [](const Tensor& a, const Tensor& b) { return mul(a, b); }, [](double a, double b) { return a * b; }},
      {"div", [](const Tensor& a, const Tensor& b) { return div(a, b); }, [](double a, double b) { return a / b; }},
  };
  return ops;
}

// Reference result of ref over the broadcast of a [2,3]-compatible pair, computed by index arithmetic.
std::vector<double> broadcast_ref(const std::vector<double>& a, const Shape& sa, const std::vector<double>& b,
                                  const Shape& sb, double (*ref)(double, double)) {
  auto at = [](const std::vector<double>& v, const Shape& s, int64_t i, int64_t j) {
    Shape full(2 - s.size(), 1);
    full.insert(full.end(), s.begin(), s.end());
    return v[(full[0] == 1 ? 0 : i) * full[1] + (full[1] == 1 ? 0 : j)];
  };
  std::vector<double> out;
  for (int64_t i = 0; i < 2; ++i)
    for (int64_t j = 0; j < 3; ++j) out.push_back(ref(at(a, sa, i, j), at(b, sb, i, j)));
  return out;
}

}  // namespace

TEST(Arith, BinaryValuesSameShape) {
  Tensor a = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = t64({0.5, -1, 2, 4, -2, 0.25}, {2, 3});
  expect_values(add(a, b), {1.5, 1, 5, 8, 3, 6.25});
  expect_values(sub(a, b), {0.5, 3, 1, 0, 7, 5.75});
  expect_values(mul(a, b), {0.5, -2, 6, 16, -10, 1.5});
  expect_values(div(a, b), {2, -2, 1.5, 1, -2.5, 24});
  expect_values(neg(a), {-1, -2, -3, -4, -5, -6});
  // Operators route to the same ops.
  expect_values(a + b, {1.5, 1, 5, 8, 3, 6.25});
  expect_values(a - b, {0.5, 3, 1, 0, 7, 5.75});
  expect_values(a * b, {0.5, -2, 6, 16, -10, 1.5});
  expect_values(a / b, {2, -2, 1.5, 1, -2.5, 24});
  expect_values(-a, {-1, -2, -3, -4, -5, -6});
}

TEST(Arith, BinaryValuesBroadcast) {
  const std::vector<double> va{1, 2, 3, 4, 5, 6}, vb{0.5, -1, 2}, vc{2, -4}, vs{3};
  struct Case {
    std::vector<double> a;
    Shape sa;
    std::vector<double> b;
    Shape sb;
  };
  const std::vector<Case> cases{
      {va, {2, 3}, vb, {3}},     // [2,3] with [3]
      {vb, {3}, va, {2, 3}},     // [3] with [2,3]
      {vc, {2, 1}, vb, {1, 3}},  // [2,1] with [1,3]
      {vb, {1, 3}, vc, {2, 1}},  // [1,3] with [2,1]
      {vs, {}, va, {2, 3}},      // 0-d with [2,3]
      {va, {2, 3}, vs, {}},      // [2,3] with 0-d
  };
  for (const BinaryOp& op : binary_ops()) {
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(op.name) + " " + shape_str(c.sa) + " with " + shape_str(c.sb));
      std::vector<double> want = broadcast_ref(c.a, c.sa, c.b, c.sb, op.ref);
      Tensor y = op.f(t64(c.a, c.sa), t64(c.b, c.sb));
      EXPECT_EQ(y.shape(), (Shape{2, 3}));
      EXPECT_EQ(y.dtype(), DType::f64);
      expect_values(y, want);
      Tensor y32 = op.f(t32(c.a, c.sa), t32(c.b, c.sb));
      EXPECT_EQ(y32.dtype(), DType::f32);
      expect_values(y32, want, 1e-6);
    }
  }
}

TEST(Arith, ScalarForms) {
  Tensor x = t64({1, 2, -4, 0.5}, {2, 2});
  expect_values(x + 2.0, {3, 4, -2, 2.5});
  expect_values(2.0 + x, {3, 4, -2, 2.5});
  expect_values(x - 2.0, {-1, 0, -6, -1.5});
  expect_values(2.0 - x, {1, 0, 6, 1.5});
  expect_values(x * 2.0, {2, 4, -8, 1});
  expect_values(2.0 * x, {2, 4, -8, 1});
  expect_values(x / 2.0, {0.5, 1, -2, 0.25});
  expect_values(2.0 / x, {2, 1, -0.5, 4});
  expect_values(add(x, 2.0), {3, 4, -2, 2.5});
  expect_values(mul(x, -3.0), {-3, -6, 12, -1.5});
  expect_values(rsub(1.0, x), {0, -1, 5, 0.5});
  expect_values(rdiv(1.0, x), {1, 0.5, -0.25, 2});
  // float32 keeps its dtype.
  Tensor f = t32({1, 2, -4, 0.5}, {2, 2});
  for (const Tensor& y : {f + 2.0, 2.0 - f, f * 2.0, f / 2.0, 2.0 / f, -f}) EXPECT_EQ(y.dtype(), DType::f32);
  expect_values(f + 2.0, {3, 4, -2, 2.5}, 1e-6);
  expect_values(2.0 - f, {1, 0, 6, 1.5}, 1e-6);
  expect_values(f * 2.0, {2, 4, -8, 1}, 1e-6);
  expect_values(f / 2.0, {0.5, 1, -2, 0.25}, 1e-6);
  expect_values(2.0 / f, {2, 1, -0.5, 4}, 1e-6);
  expect_values(-f, {-1, -2, 4, -0.5}, 1e-6);
  // 0-d operands.
  Tensor s = Tensor::scalar(3.0, DType::f64);
  EXPECT_EQ((s * 2.0).shape(), Shape{});
  EXPECT_EQ((s * 2.0).item(), 6.0);
}

TEST(Arith, GradientValues) {
  Tensor a = t64({1, 2, 3, 4, 5, 6}, {2, 3}).set_requires_grad();
  Tensor b = t64({0.5, -1, 2}, {3}).set_requires_grad();
  sum(div(a, b)).backward();
  expect_values(a.grad(), {2, -1, 0.5, 2, -1, 0.5});
  // d/db sum(a / b) = -sum_i a_i / b^2
  expect_values(b.grad(), {-5 / 0.25, -7 / 1.0, -9 / 4.0});
  Tensor c = t64({2, 3}, {2, 1}).set_requires_grad();
  Tensor d = t64({1, 10, 100}, {1, 3}).set_requires_grad();
  sum(sub(c, d)).backward();
  expect_values(c.grad(), {3, 3});
  expect_values(d.grad(), {-2, -2, -2});
}

TEST(Arith, Gradients) {
  struct Pair {
    Shape sa, sb;
  };
  const std::vector<Pair> pairs{{{2, 3}, {2, 3}}, {{2, 3}, {3}}, {{3}, {2, 3}}, {{2, 1}, {1, 3}}, {{}, {2, 3}},
                                {{2, 3}, {}}};
  uint64_t seed = 100;
  for (const BinaryOp& op : binary_ops()) {
    for (const Pair& p : pairs) {
      const std::string what = std::string(op.name) + " " + shape_str(p.sa) + " with " + shape_str(p.sb);
      Tensor a = test::uniform64(p.sa, seed++);
      // Divisors away from zero.
      Tensor b = std::string(op.name) == "div" ? test::away_from_zero64(p.sb, seed++, 0.5, 1.5)
                                               : test::uniform64(p.sb, seed++);
      Binary f = op.f;
      // Multiplying by a makes every second derivative non-trivial (add/sub alone have none).
      test::expect_gradients(what, [f](const Tensors& v) { return Tensors{f(v[0], v[1]) * v[0]}; }, {a, b});
    }
  }
}

TEST(Arith, GradientsOneSided) {
  Tensor a = test::uniform64({2, 3}, 200);
  Tensor b = test::away_from_zero64({3}, 201, 0.5, 1.5);
  Tensor b_const = b.detach();
  test::expect_gradients("div numerator only", [b_const](const Tensors& v) { return Tensors{div(v[0], b_const)}; },
                         {a});
  Tensor a_const = a.detach();
  test::expect_gradients("mul second only", [a_const](const Tensors& v) { return Tensors{mul(a_const, v[0] * v[0])}; },
                         {b});
}

TEST(Arith, ScalarGradients) {
  Tensor x = test::away_from_zero64({2, 3}, 300, 0.5, 1.5);
  using U = std::function<Tensor(const Tensor&)>;
  const std::vector<std::pair<const char*, U>> ops{
      {"x + 2", [](const Tensor& t) { return t + 2.0; }},   {"2 + x", [](const Tensor& t) { return 2.0 + t; }},
      {"x - 2", [](const Tensor& t) { return t - 2.0; }},   {"2 - x", [](const Tensor& t) { return 2.0 - t; }},
      {"x * 2", [](const Tensor& t) { return t * 2.0; }},   {"2 * x", [](const Tensor& t) { return 2.0 * t; }},
      {"x / 2", [](const Tensor& t) { return t / 2.0; }},   {"2 / x", [](const Tensor& t) { return 2.0 / t; }},
      {"-x", [](const Tensor& t) { return -t; }},           {"neg", [](const Tensor& t) { return neg(t); }},
  };
  for (const auto& [name, f] : ops) {
    test::expect_gradients(name, [f](const Tensors& v) { return Tensors{f(v[0]) * v[0]}; }, {x});
    test::expect_gradients(std::string(name) + " alone", [f](const Tensors& v) { return Tensors{f(v[0])}; }, {x});
  }
}

TEST(Arith, SecondGradientValues) {
  // y = x^2 / x... use y = (2 / x): dy/dx = -2 / x^2, d2y/dx2 = 4 / x^3.
  Tensor x = t64({1, 2, -0.5}, {3}).set_requires_grad();
  Tensor g = grad({sum(2.0 / x)}, {x}, {}, true)[0];
  expect_values(g, {-2, -0.5, -8});
  Tensor gg = grad({sum(g)}, {x})[0];
  expect_values(gg, {4, 0.5, -32});
}

TEST(Arith, DtypeMismatch) {
  Tensor a = t32({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  for (const BinaryOp& op : binary_ops()) {
    SCOPED_TRACE(op.name);
    expect_error([&] { op.f(a, b); }, std::string(op.name) + ": dtype mismatch between float32[2,3] and float64[2,3]");
  }
}

TEST(Arith, NonBroadcastable) {
  Tensor a = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  Tensor b = t64({1, 2, 3, 4}, {4});
  for (const BinaryOp& op : binary_ops()) {
    SCOPED_TRACE(op.name);
    expect_error([&] { op.f(a, b); }, std::string(op.name) + ": shapes [2,3] and [4] are not broadcastable");
    expect_error([&] { op.f(b, a); }, std::string(op.name) + ": shapes [4] and [2,3] are not broadcastable");
  }
  expect_error([&] { add(t64({1, 2}, {2, 1}), t64({1, 2, 3, 4, 5, 6}, {3, 2})); }, "add: shapes [2,1] and [3,2]");
}

TEST(Arith, NonFloatAndUndefined) {
  Tensor ints = Tensor::zeros({2}, DType::i64);
  for (const BinaryOp& op : binary_ops()) {
    SCOPED_TRACE(op.name);
    expect_error([&] { op.f(ints, ints); }, op.name);
    expect_error([&] { op.f(Tensor(), ints); }, op.name);
  }
  expect_error([&] { neg(ints); }, "neg");
  expect_error([&] { add(ints, 1.0); }, "add");
  expect_error([&] { mul(ints, 2.0); }, "mul");
  expect_error([&] { rdiv(1.0, ints); }, "rdiv");
}

}  // namespace hf
