#include <gtest/gtest.h>

#include <string>

#include "framework/autograd/engine.h"
#include "framework/autograd/grad_mode.h"
#include "framework/ops/arith.h"
#include "framework/ops/broadcast.h"
#include "framework/ops/matmul.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;

Tensor iota64(const Shape& s) { return reshape(Tensor::arange(shape_numel(s), DType::f64), s); }
std::vector<double> vals(const Tensor& t) { return t.to_double_vector(); }
using V = std::vector<double>;

TEST(ShapeReshape, ValuesInferenceAndErrors) {
  Tensor x = iota64({2, 3});
  Tensor r = reshape(x, {3, -1});
  EXPECT_EQ(r.shape(), (Shape{3, 2}));
  EXPECT_EQ(vals(r), (V{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(reshape(x, {-1}).shape(), (Shape{6}));
  EXPECT_EQ(reshape(x, {1, -1, 1}).shape(), (Shape{1, 6, 1}));
  EXPECT_EQ(reshape(Tensor::scalar(3.0, DType::f64), {1, 1}).shape(), (Shape{1, 1}));
  // A non-contiguous input is copied in row-major order of its view.
  Tensor t = transpose(x, 0, 1);
  Tensor rt = reshape(t, {6});
  EXPECT_EQ(vals(rt), (V{0, 3, 1, 4, 2, 5}));
  EXPECT_NE(rt.storage().get(), x.storage().get());
  expect_error([&] { reshape(x, {4, -1}); }, {"reshape", "float64[2,3]", "[4,-1]"});
  expect_error([&] { reshape(x, {5}); }, {"reshape", "float64[2,3]", "[5]"});
  expect_error([&] { reshape(x, {-1, -1}); }, {"reshape", "more than one -1"});
  expect_error([&] { reshape(x, {-2, 3}); }, {"reshape", "negative"});
}

TEST(ShapeReshape, Gradients) {
  test::expect_gradients("reshape", [](const Tensors& in) {
    Tensor r = reshape(in[0], {-1, 2});
    return Tensors{r * r};
  }, {test::uniform64({2, 3}, 1)});
  test::expect_gradients("reshape of transpose", [](const Tensors& in) {
    return Tensors{reshape(transpose(in[0], 0, 1), {6}) * 3.0};
  }, {test::uniform64({2, 3}, 2)});
}

TEST(ShapeFlatten, Values) {
  Tensor x = iota64({2, 3, 4});
  EXPECT_EQ(flatten(x).shape(), (Shape{24}));
  EXPECT_EQ(flatten(x, 1).shape(), (Shape{2, 12}));
  EXPECT_EQ(flatten(x, 0, 1).shape(), (Shape{6, 4}));
  EXPECT_EQ(flatten(x, -2, -1).shape(), (Shape{2, 12}));
  EXPECT_EQ(vals(flatten(x, 1)), vals(x));
  EXPECT_EQ(flatten(Tensor::scalar(1.0)).shape(), (Shape{1}));
  expect_error([&] { flatten(x, 2, 1); }, {"flatten", "start axis"});
  expect_error([&] { flatten(x, 3); }, {"flatten", "axis 3"});
  test::expect_gradients("flatten", [](const Tensors& in) { return Tensors{flatten(in[0] * in[0], 1)}; },
                         {test::uniform64({2, 2, 2}, 3)});
}

TEST(ShapePermute, ValuesViewAndErrors) {
  Tensor x = iota64({2, 3, 4});
  Tensor p = permute(x, {2, 0, 1});
  EXPECT_EQ(p.shape(), (Shape{4, 2, 3}));
  EXPECT_EQ(p.strides(), (Shape{1, 12, 4}));
  EXPECT_EQ(p.storage().get(), x.storage().get());
  std::vector<double> pv = vals(p);
  // p[k][i][j] = x[i][j][k] = 12i + 4j + k
  EXPECT_EQ((V(pv.begin(), pv.begin() + 7)), (V{0, 4, 8, 12, 16, 20, 1}));
  EXPECT_EQ(pv[23], 23);
  EXPECT_EQ(permute(x, {-1, 0, 1}).shape(), (Shape{4, 2, 3}));
  expect_error([&] { permute(x, {0, 1}); }, {"permute", "float64[2,3,4]"});
  expect_error([&] { permute(x, {0, 1, 1}); }, {"permute", "repeated"});
  expect_error([&] { permute(x, {0, 1, 3}); }, {"permute", "axis 3"});
  test::expect_gradients("permute", [](const Tensors& in) {
    Tensor p = permute(in[0], {1, 2, 0});
    return Tensors{p * p};
  }, {test::uniform64({2, 3, 2}, 4)});
}

TEST(ShapeTranspose, Values) {
  Tensor x = iota64({2, 3});
  Tensor t = transpose(x, 0, -1);
  EXPECT_EQ(t.shape(), (Shape{3, 2}));
  EXPECT_EQ(vals(t), (V{0, 3, 1, 4, 2, 5}));
  EXPECT_FALSE(t.is_contiguous());
  EXPECT_EQ(t.storage().get(), x.storage().get());
  expect_error([&] { transpose(x, 0, 2); }, {"transpose", "axis 2"});
  test::expect_gradients("transpose", [](const Tensors& in) { return Tensors{transpose(in[0], 1, 0) * in[1]}; },
                         {test::uniform64({2, 3}, 5), test::uniform64({3, 2}, 6)});
}

TEST(ShapeSqueeze, UnsqueezeAndSqueeze) {
  Tensor x = iota64({2, 3});
  EXPECT_EQ(unsqueeze(x, 0).shape(), (Shape{1, 2, 3}));
  EXPECT_EQ(unsqueeze(x, 2).shape(), (Shape{2, 3, 1}));
  EXPECT_EQ(unsqueeze(x, -1).shape(), (Shape{2, 3, 1}));
  EXPECT_EQ(unsqueeze(x, -3).shape(), (Shape{1, 2, 3}));
  EXPECT_EQ(unsqueeze(Tensor::scalar(1.0), 0).shape(), (Shape{1}));
  Tensor u = unsqueeze(x, 1);
  EXPECT_EQ(u.shape(), (Shape{2, 1, 3}));
  EXPECT_EQ(squeeze(u, 1).shape(), (Shape{2, 3}));
  EXPECT_EQ(squeeze(u, -2).shape(), (Shape{2, 3}));
  EXPECT_EQ(vals(squeeze(u, 1)), vals(x));
  // Views even of a non-contiguous input.
  Tensor t = transpose(x, 0, 1);
  Tensor ut = unsqueeze(t, 1);
  EXPECT_EQ(ut.storage().get(), x.storage().get());
  EXPECT_EQ(vals(ut), vals(t));
  EXPECT_EQ(squeeze(ut, 1).storage().get(), x.storage().get());
  EXPECT_EQ(vals(squeeze(ut, 1)), vals(t));
  expect_error([&] { squeeze(x, 1); }, {"squeeze", "has size 3, not 1"});
  expect_error([] { squeeze(Tensor::scalar(1.0), 0); }, {"squeeze", "0-d"});
  expect_error([&] { unsqueeze(x, 3); }, {"unsqueeze", "axis 3"});
  expect_error([&] { unsqueeze(x, -4); }, {"unsqueeze", "axis -4"});
  test::expect_gradients("unsqueeze/squeeze", [](const Tensors& in) {
    Tensor u = unsqueeze(in[0], 0);
    return Tensors{squeeze(u * u, 0)};
  }, {test::uniform64({3}, 7)});
}

// squeeze/unsqueeze views of strided inputs keep working where strides of size-1 dims matter (matmul).
TEST(ShapeSqueeze, StridedViewsFeedMatmul) {
  Tensor m = iota64({3, 4});
  Tensor col = select(m, 1, 1);  // [1, 5, 9], stride 4
  Tensor row = select(m, 0, 2);  // [8, 9, 10, 11]
  Tensor w = iota64({3, 2});     // [[0, 1], [2, 3], [4, 5]]
  EXPECT_EQ(vals(matmul(col, w)), (V{46, 61}));
  EXPECT_EQ(vals(matmul(unsqueeze(col, 0), w)), (V{46, 61}));
  EXPECT_EQ(vals(matmul(transpose(w, 0, 1), unsqueeze(col, 1))), (V{46, 61}));
  EXPECT_EQ(vals(matmul(unsqueeze(row, 0), transpose(m, 0, 1))), (V{62, 214, 366}));
  test::expect_gradients("unsqueeze of strided into matmul", [](const Tensors& in) {
    return Tensors{matmul(unsqueeze(select(in[0], 1, 0), 0), in[1])};
  }, {test::uniform64({3, 2}, 20), test::uniform64({3, 2}, 21)});
}

TEST(ShapeSlice, StepsNegativeAndClamping) {
  Tensor x = Tensor::arange(10, DType::f64);
  EXPECT_EQ(vals(slice(x, 0, 1, 8, 3)), (V{1, 4, 7}));
  EXPECT_EQ(vals(slice(x, 0, 1, 9, 3)), (V{1, 4, 7}));
  EXPECT_EQ(vals(slice(x, 0, -3, -1)), (V{7, 8}));
  EXPECT_EQ(vals(slice(x, 0, -20, 100, 4)), (V{0, 4, 8}));
  EXPECT_EQ(slice(x, 0, 5, 2).numel(), 0);
  EXPECT_EQ(slice(x, 0, 12, 20).numel(), 0);
  Tensor m = iota64({3, 4});
  Tensor s = slice(m, 1, 1, 4, 2);
  EXPECT_EQ(s.shape(), (Shape{3, 2}));
  EXPECT_EQ(s.strides(), (Shape{4, 2}));
  EXPECT_EQ(vals(s), (V{1, 3, 5, 7, 9, 11}));
  EXPECT_EQ(vals(slice(m, -2, 2, 3)), (V{8, 9, 10, 11}));
  expect_error([&] { slice(x, 0, 0, 5, 0); }, {"slice", "step must be positive"});
  expect_error([&] { slice(x, 0, 0, 5, -1); }, {"slice", "step"});
  expect_error([&] { slice(m, 2, 0, 1); }, {"slice", "axis 2"});
  expect_error([] { slice(Tensor::scalar(1.0), 0, 0, 1); }, {"slice", "0-d"});
}

TEST(ShapeSlice, Gradients) {
  test::expect_gradients("slice step 2", [](const Tensors& in) {
    Tensor s = slice(in[0], 1, 1, -1, 2);
    return Tensors{s * s};
  }, {test::uniform64({2, 6}, 8)});
  test::expect_gradients("slice negative", [](const Tensors& in) {
    Tensor s = slice(in[0], 0, -2, 10);
    return Tensors{s * s};
  }, {test::uniform64({3}, 9)});
}

TEST(ShapeSliceBackward, ValuesGradientsErrors) {
  Tensor g = Tensor::from_values({1, 2, 3}, {3}, DType::f64);
  Tensor y = slice_backward(g, {10}, 0, 1, 8, 3);
  EXPECT_EQ(vals(y), (V{0, 1, 0, 0, 2, 0, 0, 3, 0, 0}));
  Tensor g2 = Tensor::from_values({1, 2, 3, 4}, {2, 2}, DType::f64);
  EXPECT_EQ(vals(slice_backward(g2, {2, 3}, -1, -2, 3, 1)), (V{0, 1, 2, 0, 3, 4}));
  expect_error([&] { slice_backward(g, {10}, 0, 0, 10, 2); }, {"slice_backward", "float64[3]", "[5]"});
  expect_error([&] { slice_backward(g, {10}, 0, 0, 8, 2); }, {"slice_backward", "[4]"});
  test::expect_gradients("slice_backward", [](const Tensors& in) {
    Tensor y = slice_backward(in[0], {2, 5}, 1, 0, 5, 2);
    return Tensors{y * y};
  }, {test::uniform64({2, 3}, 10)});
}

TEST(ShapeSelect, ValuesGradientsErrors) {
  Tensor x = iota64({2, 3});
  Tensor s = select(x, 1, -1);
  EXPECT_EQ(s.shape(), (Shape{2}));
  EXPECT_EQ(vals(s), (V{2, 5}));
  EXPECT_EQ(vals(select(x, 0, 1)), (V{3, 4, 5}));
  EXPECT_EQ(select(select(x, 0, 1), 0, 2).dim(), 0);
  EXPECT_EQ(s.storage().get(), x.storage().get());
  s.fill_(-1);  // a view: the write shows in x
  EXPECT_EQ(vals(x), (V{0, 1, -1, 3, 4, -1}));
  expect_error([&] { select(x, 0, 2); }, {"select", "index 2", "float64[2,3]"});
  expect_error([&] { select(x, 1, -4); }, {"select", "index -4"});
  test::expect_gradients("select", [](const Tensors& in) {
    Tensor s = select(in[0], 1, 1);
    return Tensors{s * s};
  }, {test::uniform64({3, 2}, 11)});
}

TEST(ShapeExpand, ValuesViewGradientsErrors) {
  Tensor x = Tensor::from_values({1, 2, 3}, {3, 1}, DType::f64);
  Tensor e = expand(x, {2, 3, 4});
  EXPECT_EQ(e.shape(), (Shape{2, 3, 4}));
  EXPECT_EQ(e.strides(), (Shape{0, 1, 0}));
  EXPECT_EQ(e.storage().get(), x.storage().get());
  std::vector<double> ev = vals(e);
  EXPECT_EQ((V(ev.begin(), ev.begin() + 12)), (V{1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3}));
  EXPECT_EQ((V(ev.begin() + 12, ev.end())), (V(ev.begin(), ev.begin() + 12)));
  expect_error([&] { expand(x, {2, 2}); }, {"expand", "[3,1]"});
  expect_error([&] { expand(x, {4}); }, {"expand", "float64[3,1]", "[4]"});
  test::expect_gradients("expand", [](const Tensors& in) {
    Tensor e = expand(in[0], {2, 3, 2});
    return Tensors{e * e};
  }, {test::uniform64({3, 1}, 12)});
}

TEST(ShapeSumTo, ValuesGradientsErrors) {
  Tensor x = iota64({2, 3, 4});
  Tensor s = sum_to(x, {3, 1});
  EXPECT_EQ(s.shape(), (Shape{3, 1}));
  // sum over i and k of 12i + 4j + k
  EXPECT_EQ(vals(s), (V{60, 92, 124}));
  EXPECT_EQ(vals(sum_to(x, {4})), (V{60, 66, 72, 78}));
  EXPECT_EQ(sum_to(x, {}).item(), 276);
  EXPECT_EQ(sum_to(x, {2, 3, 4}).storage().get(), x.storage().get());
  expect_error([&] { sum_to(x, {2, 3}); }, {"sum_to", "[2,3]"});
  expect_error([] { sum_to(Tensor::zeros({2, 1}, DType::f64), {2, 3}); }, {"sum_to", "float64[2,1]", "[2,3]"});
  test::expect_gradients("sum_to", [](const Tensors& in) { return Tensors{sum_to(in[0] * in[0], {1, 3})}; },
                         {test::uniform64({2, 2, 3}, 13)});
}

TEST(ShapeContiguous, ValuesAndGradients) {
  Tensor x = iota64({2, 3});
  EXPECT_EQ(contiguous(x).storage().get(), x.storage().get());
  Tensor t = transpose(x, 0, 1);
  Tensor c = contiguous(t);
  EXPECT_TRUE(c.is_contiguous());
  EXPECT_NE(c.storage().get(), x.storage().get());
  EXPECT_EQ(vals(c), (V{0, 3, 1, 4, 2, 5}));
  test::expect_gradients("contiguous", [](const Tensors& in) {
    Tensor c = contiguous(transpose(in[0], 0, 1));
    return Tensors{c * c};
  }, {test::uniform64({2, 3}, 14)});
}

TEST(ShapeToDtype, FloatCastGradients) {
  Tensor x = Tensor::from_values({0.5, -1.5, 2}, {3}, DType::f32).set_requires_grad();
  Tensor y = to_dtype(x, DType::f64);
  EXPECT_EQ(y.dtype(), DType::f64);
  EXPECT_EQ(vals(y), (V{0.5, -1.5, 2}));
  // d/dx sum(y^3) = 3 y^2, returned in x's dtype; the second derivative 6 y comes back through the cast too.
  Tensor g = grad({sum(y * y * y)}, {x}, {}, /*create_graph=*/true)[0];
  EXPECT_EQ(g.dtype(), DType::f32);
  EXPECT_EQ(vals(g), (V{0.75, 6.75, 12}));
  Tensor gg = grad({sum(g)}, {x})[0];
  EXPECT_EQ(gg.dtype(), DType::f32);
  EXPECT_EQ(vals(gg), (V{3, -9, 12}));

  Tensor d = Tensor::from_values({0.25, 3}, {2}, DType::f64).set_requires_grad();
  Tensor f = to_dtype(d, DType::f32);
  EXPECT_EQ(f.dtype(), DType::f32);
  Tensor gd = grad({sum(f * f)}, {d}, {}, true)[0];
  EXPECT_EQ(gd.dtype(), DType::f64);
  EXPECT_EQ(vals(gd), (V{0.5, 6}));
  EXPECT_EQ(vals(grad({sum(gd)}, {d})[0]), (V{2, 2}));

  EXPECT_EQ(to_dtype(x, DType::f32).storage().get(), x.storage().get());
  Tensor i = to_dtype(Tensor::from_values({1.7, -2.2}, {2}, DType::f64), DType::i64);
  EXPECT_EQ(i.to_vector<int64_t>(), (std::vector<int64_t>{1, -2}));
  EXPECT_FALSE(to_dtype(x, DType::i64).requires_grad());
}

TEST(ShapeViews, ShareStorageAndWrites) {
  Tensor x = Tensor::arange(6, DType::f64);
  Tensor r = reshape(x, {2, 3});
  Tensor p = permute(r, {1, 0});
  Tensor s = slice(x, 0, 1, 6, 2);
  Tensor e = expand(reshape(slice(x, 0, 0, 1), {1, 1}), {2, 2});
  for (const Tensor* v : {&r, &p, &s, &e}) EXPECT_EQ(v->storage().get(), x.storage().get());
  const uint64_t v0 = x.version();
  r.data<double>()[4] = 40;  // r[1][1] is x[4]
  s.fill_(-1);                // x[1], x[3], x[5]
  EXPECT_GT(x.version(), v0);
  EXPECT_EQ(r.version(), x.version());
  EXPECT_EQ(p.version(), x.version());
  EXPECT_EQ(vals(x), (V{0, -1, 2, -1, 40, -1}));
  EXPECT_EQ(vals(p), (V{0, -1, -1, 40, 2, -1}));
  Tensor(x).fill_(7);
  EXPECT_EQ(vals(e), (V{7, 7, 7, 7}));
  EXPECT_EQ(vals(s), (V{7, 7, 7}));
}

TEST(ShapeViews, InPlaceWriteThroughViewInvalidatesSaved) {
  Tensor x = Tensor::from_values({1, 2, 3, 4}, {2, 2}, DType::f64).set_requires_grad();
  Tensor y = sum(x * x);  // mul saves x
  {
    NoGradGuard ng;
    reshape(x.detach(), {4}).fill_(0);  // a view of x's storage: same version counter
  }
  expect_error([&] { y.backward(); }, {"modified in place", "mul"});
}

}  // namespace
}  // namespace hf
