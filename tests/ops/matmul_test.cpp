#include <gtest/gtest.h>

#include "framework/ops/ops.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;

// Reference batched product by plain loops: a [..., n, k], b [..., k, m], batch dims broadcast.
std::vector<double> ref_matmul(const Tensor& a, const Tensor& b, Shape* out_shape) {
  Shape ba(a.shape().begin(), a.shape().end() - 2), bb(b.shape().begin(), b.shape().end() - 2);
  const size_t nd = std::max(ba.size(), bb.size());
  while (ba.size() < nd) ba.insert(ba.begin(), 1);
  while (bb.size() < nd) bb.insert(bb.begin(), 1);
  Shape batch(nd);
  for (size_t d = 0; d < nd; ++d) batch[d] = std::max(ba[d], bb[d]);
  const int64_t n = a.size(-2), k = a.size(-1), m = b.size(-1);
  std::vector<double> av = a.to_double_vector(), bv = b.to_double_vector();
  const int64_t nbatch = shape_numel(batch);
  std::vector<double> out(static_cast<size_t>(nbatch * n * m), 0.0);
  for (int64_t bi = 0; bi < nbatch; ++bi) {
    int64_t rem = bi, ia = 0, ib = 0, sa = 1, sb = 1;
    for (size_t d = nd; d-- > 0;) {
      int64_t i = rem % batch[d];
      rem /= batch[d];
      ia += (ba[d] == 1 ? 0 : i) * sa;
      ib += (bb[d] == 1 ? 0 : i) * sb;
      sa *= ba[d];
      sb *= bb[d];
    }
    for (int64_t r = 0; r < n; ++r)
      for (int64_t c = 0; c < m; ++c) {
        double s = 0;
        for (int64_t j = 0; j < k; ++j) s += av[(ia * n + r) * k + j] * bv[(ib * k + j) * m + c];
        out[(bi * n + r) * m + c] = s;
      }
  }
  *out_shape = batch;
  out_shape->push_back(n);
  out_shape->push_back(m);
  return out;
}

void expect_matches_reference(const Tensor& a, const Tensor& b, double tol = 1e-12) {
  Shape shape;
  std::vector<double> ref = ref_matmul(a, b, &shape);
  Tensor y = matmul(a, b);
  EXPECT_EQ(y.shape(), shape) << a.describe() << " @ " << b.describe();
  std::vector<double> got = y.to_double_vector();
  ASSERT_EQ(got.size(), ref.size());
  for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], ref[i], tol) << a.describe() << " @ " << b.describe();
}

Tensors mm(const Tensors& t) { return Tensors{matmul(t[0], t[1])}; }

TEST(Matmul, HandValues) {
  Tensor a = Tensor::from_values({1, 2, 3, 4, 5, 6}, {2, 3}, DType::f64);
  Tensor b = Tensor::from_values({1, 0, -1, 2, 0.5, 1}, {3, 2}, DType::f64);
  EXPECT_EQ(matmul(a, b).to_vector<double>(), (std::vector<double>{0.5, 7, 2, 16}));
  Tensor v = Tensor::from_values({1, -1, 2}, {3}, DType::f64);
  Tensor dot = matmul(v, v);
  EXPECT_EQ(dot.shape(), Shape{});
  EXPECT_EQ(dot.item(), 6.0);
  Tensor av = matmul(a, v);  // [2, 3] @ [3] -> [2]
  EXPECT_EQ(av.shape(), (Shape{2}));
  EXPECT_EQ(av.to_vector<double>(), (std::vector<double>{5, 11}));
  Tensor vb = matmul(v, b);  // [3] @ [3, 2] -> [2]
  EXPECT_EQ(vb.shape(), (Shape{2}));
  EXPECT_EQ(vb.to_vector<double>(), (std::vector<double>{3, 0}));
}

TEST(Matmul, AgainstLoops) {
  expect_matches_reference(test::uniform64({3, 4}, 1, -1, 1, false), test::uniform64({4, 5}, 2, -1, 1, false));
  expect_matches_reference(test::uniform64({2, 3, 4}, 3, -1, 1, false), test::uniform64({4, 5}, 4, -1, 1, false));
  expect_matches_reference(test::uniform64({2, 1, 3, 4}, 5, -1, 1, false),
                           test::uniform64({5, 4, 2}, 6, -1, 1, false));
  expect_matches_reference(test::uniform64({3, 4}, 7, -1, 1, false), test::uniform64({2, 4, 3}, 8, -1, 1, false));
  // float32 follows the same path.
  Tensor a32 = to_dtype(test::uniform64({2, 3, 4}, 9, -1, 1, false), DType::f32);
  Tensor b32 = to_dtype(test::uniform64({4, 2}, 10, -1, 1, false), DType::f32);
  EXPECT_EQ(matmul(a32, b32).dtype(), DType::f32);
  expect_matches_reference(a32, b32, 1e-5);
}

TEST(Matmul, NonContiguousOperands) {
  // Transposed (column-major) operands.
  Tensor at = transpose(test::uniform64({4, 3}, 11, -1, 1, false), 0, 1);
  Tensor bt = transpose(test::uniform64({5, 4}, 12, -1, 1, false), 0, 1);
  ASSERT_FALSE(at.is_contiguous());
  expect_matches_reference(at, bt);
  Tensor batched_t = transpose(test::uniform64({2, 4, 3}, 13, -1, 1, false), 1, 2);  // [2, 3, 4]
  expect_matches_reference(batched_t, bt);
  // Neither of the last two dimensions has stride 1 (a copy is made).
  Tensor odd = permute(test::uniform64({4, 3, 2}, 14, -1, 1, false), {2, 0, 1});  // [2, 4, 3], strides [1, 6, 2]
  expect_matches_reference(odd, test::uniform64({3, 2}, 15, -1, 1, false));
  Tensor stepped = slice(test::uniform64({3, 8}, 16, -1, 1, false), 1, 0, 8, 2);  // [3, 4], strides [8, 2]
  expect_matches_reference(stepped, test::uniform64({4, 2}, 17, -1, 1, false));
  // 1-D operand viewed with a stride.
  Tensor v = slice(test::uniform64({8}, 18, -1, 1, false), 0, 0, 8, 2);
  Tensor m = test::uniform64({3, 4}, 19, -1, 1, false);
  std::vector<double> got = matmul(m, v).to_vector<double>(), mv = m.to_vector<double>(), vv = v.to_vector<double>();
  for (int r = 0; r < 3; ++r) {
    double s = 0;
    for (int j = 0; j < 4; ++j) s += mv[r * 4 + j] * vv[j];
    EXPECT_NEAR(got[r], s, 1e-12);
  }
}

TEST(Matmul, Gradients) {
  test::expect_gradients("matmul 1-D . 1-D", mm, {test::uniform64({3}, 20), test::uniform64({3}, 21)});
  test::expect_gradients("matmul 1-D . 2-D", mm, {test::uniform64({3}, 22), test::uniform64({3, 2}, 23)});
  test::expect_gradients("matmul 2-D . 1-D", mm, {test::uniform64({2, 3}, 24), test::uniform64({3}, 25)});
  test::expect_gradients("matmul 2-D . 2-D", mm, {test::uniform64({2, 3}, 26), test::uniform64({3, 2}, 27)});
  test::expect_gradients("matmul [2,2,3] @ [3,2]", mm, {test::uniform64({2, 2, 3}, 28), test::uniform64({3, 2}, 29)});
  test::expect_gradients("matmul [2,1,2,3] @ [3,3,2]", mm,
                         {test::uniform64({2, 1, 2, 3}, 30), test::uniform64({3, 3, 2}, 31)});
  test::expect_gradients("matmul transposed", [](const Tensors& t) {
    return Tensors{matmul(transpose(t[0], 0, 1), transpose(t[1], 0, 1))};
  }, {test::uniform64({3, 2}, 32), test::uniform64({2, 3}, 33)});
  // Nonlinear use, so second derivatives are not trivially zero.
  test::expect_gradients("matmul(x, x)", [](const Tensors& t) { return Tensors{matmul(t[0], t[0] * t[1])}; },
                         {test::uniform64({3, 3}, 34), test::uniform64({3}, 35)});
}

TEST(Linear, ValuesWithAndWithoutBias) {
  Tensor x = Tensor::from_values({1, 2, 3, -1, 0, 2}, {2, 3}, DType::f64);
  Tensor w = Tensor::from_values({1, 0, 1, 0.5, -1, 2}, {2, 3}, DType::f64);  // [out=2, in=3]
  Tensor b = Tensor::from_values({10, -10}, {2}, DType::f64);
  EXPECT_EQ(linear(x, w).to_vector<double>(), (std::vector<double>{4, 4.5, 1, 3.5}));
  EXPECT_EQ(linear(x, w, b).to_vector<double>(), (std::vector<double>{14, -5.5, 11, -6.5}));
  Tensor x1 = Tensor::from_values({1, 2, 3}, {3}, DType::f64);
  Tensor y1 = linear(x1, w, b);
  EXPECT_EQ(y1.shape(), (Shape{2}));
  EXPECT_EQ(y1.to_vector<double>(), (std::vector<double>{14, -5.5}));
  Tensor x3 = test::uniform64({2, 2, 3}, 36, -1, 1, false);
  EXPECT_EQ(linear(x3, w, b).shape(), (Shape{2, 2, 2}));
}

TEST(Linear, Gradients) {
  test::expect_gradients("linear", [](const Tensors& t) { return Tensors{linear(t[0], t[1])}; },
                         {test::uniform64({2, 3}, 37), test::uniform64({2, 3}, 38)});
  test::expect_gradients("linear bias", [](const Tensors& t) { return Tensors{linear(t[0], t[1], t[2])}; },
                         {test::uniform64({2, 2, 3}, 39), test::uniform64({2, 3}, 40), test::uniform64({2}, 41)});
}

TEST(Matmul, Errors) {
  Tensor a = Tensor::zeros({2, 3}, DType::f64), b = Tensor::zeros({4, 5}, DType::f64);
  expect_error([&] { matmul(a, b); }, {"matmul", "inner", "float64[2,3]", "float64[4,5]"});
  expect_error([&] { matmul(Tensor::zeros({3}), Tensor::zeros({4})); }, {"matmul", "float32[1,3]", "float32[4,1]"});
  expect_error([&] { matmul(a, Tensor::zeros({3, 2})); }, {"matmul", "dtype", "float64[2,3]", "float32[3,2]"});
  expect_error([&] { matmul(Tensor::scalar(1.0), a); }, {"matmul", "float32[]"});
  expect_error([&] { matmul(Tensor::zeros({2, 2, 3}), Tensor::zeros({3, 3, 2})); }, {"matmul", "[2]", "[3]"});
  expect_error([&] { linear(a, Tensor::zeros({4, 2}, DType::f64)); }, {"linear", "float64[2,3]", "float64[4,2]"});
  expect_error([&] { linear(a, Tensor::zeros({3}, DType::f64)); }, {"linear", "float64[3]"});
  expect_error([&] { linear(a, Tensor::zeros({4, 3}, DType::f64), Tensor::zeros({3}, DType::f64)); },
               {"linear", "bias", "float64[3]"});
}

}  // namespace
}  // namespace hf
