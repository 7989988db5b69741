#include <gtest/gtest.h>

#include <string>

#include "framework/autograd/engine.h"
#include "framework/core/rng.h"
#include "framework/ops/arith.h"
#include "framework/ops/index.h"
#include "framework/ops/reduce.h"
#include "framework/ops/shape.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

using test::expect_error;
using test::t64;

Tensor ix(const std::vector<int64_t>& v, const Shape& s) { return Tensor::from_vector(v, s); }
std::vector<double> vals(const Tensor& t) { return t.to_double_vector(); }
using V = std::vector<double>;

TEST(IndexSelect, Values) {
  Tensor x = t64({1, 2, 3, 4, 5, 6}, {3, 2});
  Tensor r = index_select(x, 0, ix({2, 0, 2}, {3}));
  EXPECT_EQ(r.shape(), (Shape{3, 2}));
  EXPECT_EQ(vals(r), (V{5, 6, 1, 2, 5, 6}));
  Tensor c = index_select(x, -1, ix({1}, {1}));
  EXPECT_EQ(c.shape(), (Shape{3, 1}));
  EXPECT_EQ(vals(c), (V{2, 4, 6}));
  EXPECT_EQ(vals(index_select(transpose(x, 0, 1), 1, ix({1, 1}, {2}))), (V{3, 3, 4, 4}));
  EXPECT_EQ(index_select(x, 0, ix({}, {0})).shape(), (Shape{0, 2}));
  Tensor i = index_select(ix({10, 20, 30}, {3}), 0, ix({2, 1}, {2}));
  EXPECT_EQ(i.to_vector<int64_t>(), (std::vector<int64_t>{30, 20}));
}

TEST(IndexSelect, GradientsSumDuplicates) {
  Tensor x = t64({1, 2, 3, 4, 5, 6}, {3, 2}).set_requires_grad();
  sum(index_select(x, 0, ix({2, 0, 2}, {3}))).backward();
  EXPECT_EQ(vals(x.grad()), (V{1, 1, 0, 0, 2, 2}));
  Tensor idx = ix({2, 0, 2, 1}, {4});
  test::expect_gradients("index_select", [idx](const Tensors& in) {
    Tensor s = index_select(in[0], 1, idx);
    return Tensors{s * s};
  }, {test::uniform64({2, 3}, 1)});
}

TEST(IndexSelect, Errors) {
  Tensor x = Tensor::zeros({3, 2}, DType::f64);
  expect_error([&] { index_select(x, 0, ix({0, 3}, {2})); }, {"index_select", "index 3", "[0, 3)", "float64[3,2]"});
  expect_error([&] { index_select(x, 1, ix({-1}, {1})); }, {"index_select", "index -1", "[0, 2)"});
  expect_error([&] { index_select(x, 0, Tensor::zeros({2}, DType::f32)); }, {"index_select", "int64", "float32[2]"});
  expect_error([&] { index_select(x, 0, ix({0, 1}, {1, 2})); }, {"index_select", "1-D", "int64[1,2]"});
  expect_error([&] { index_select(x, 2, ix({0}, {1})); }, {"index_select", "axis 2"});
  expect_error([] { index_select(Tensor::scalar(1.0), 0, ix({0}, {1})); }, {"index_select", "0-d"});
}

TEST(IndexAdd, ValuesWithDuplicates) {
  Tensor x = Tensor::ones({3, 2}, DType::f64);
  Tensor y = index_add(x, 0, ix({0, 2, 0}, {3}), t64({1, 2, 3, 4, 5, 6}, {3, 2}));
  EXPECT_EQ(vals(y), (V{7, 9, 1, 1, 4, 5}));
  EXPECT_EQ(vals(x), (V{1, 1, 1, 1, 1, 1}));  // out of place
  Tensor z = index_add(Tensor::zeros({2, 3}, DType::f64), -1, ix({2, 2}, {2}), t64({1, 2, 3, 4}, {2, 2}));
  EXPECT_EQ(vals(z), (V{0, 0, 3, 0, 0, 7}));
}

TEST(IndexAdd, GradientsAndErrors) {
  Tensor idx = ix({1, 0, 1}, {3});
  test::expect_gradients("index_add", [idx](const Tensors& in) {
    return Tensors{index_add(in[0] * in[0], 0, idx, in[1] * in[1])};
  }, {test::uniform64({2, 2}, 2), test::uniform64({3, 2}, 3)});
  test::expect_gradients("index_add axis 1", [idx](const Tensors& in) {
    Tensor y = index_add(in[0], 1, idx, in[1]);
    return Tensors{y * y};
  }, {test::uniform64({2, 2}, 4), test::uniform64({2, 3}, 5)});
  Tensor x = Tensor::zeros({3, 2}, DType::f64);
  expect_error([&] { index_add(x, 0, ix({0, 5}, {2}), Tensor::zeros({2, 2}, DType::f64)); },
               {"index_add", "index 5", "[0, 3)"});
  expect_error([&] { index_add(x, 0, ix({0}, {1}), Tensor::zeros({2, 2}, DType::f64)); },
               {"index_add", "source", "float64[2,2]", "[1,2]"});
  expect_error([&] { index_add(x, 0, ix({0}, {1}), Tensor::zeros({1, 2}, DType::f32)); }, {"index_add", "dtype"});
  expect_error([&] { index_add(x, 0, Tensor::zeros({1}, DType::f64), Tensor::zeros({1, 2}, DType::f64)); },
               {"index_add", "int64"});
}

TEST(Gather, Values) {
  Tensor x = t64({1, 2, 3, 4}, {2, 2});
  Tensor g = gather(x, 1, ix({0, 0, 1, 0}, {2, 2}));
  EXPECT_EQ(vals(g), (V{1, 1, 4, 3}));
  Tensor y = t64({1, 2, 3, 4, 5, 6}, {3, 2});
  Tensor g0 = gather(y, 0, ix({2, 0}, {1, 2}));
  EXPECT_EQ(g0.shape(), (Shape{1, 2}));
  EXPECT_EQ(vals(g0), (V{5, 2}));
  // Index smaller than x off the axis, larger along it.
  Tensor z = t64({1, 2, 3, 4, 5, 6}, {2, 3});
  EXPECT_EQ(vals(gather(z, 1, ix({0, 2, 2, 1, 1, 1, 0, 0}, {2, 4}))), (V{1, 3, 3, 2, 5, 5, 4, 4}));
  EXPECT_EQ(vals(gather(z, -1, ix({2, 0}, {2, 1}))), (V{3, 4}));
  EXPECT_EQ(vals(gather(transpose(z, 0, 1), 0, ix({1, 0}, {1, 2}))), (V{2, 4}));
  EXPECT_EQ(gather(Tensor::scalar(7.0, DType::f64), 0, Tensor::from_vector<int64_t>({0}, {})).item(), 7.0);
}

TEST(Gather, GradientsAndErrors) {
  Tensor x = t64({1, 2, 3, 4}, {2, 2}).set_requires_grad();
  sum(gather(x, 1, ix({0, 0, 1, 0}, {2, 2}))).backward();
  EXPECT_EQ(vals(x.grad()), (V{2, 0, 1, 1}));
  Tensor idx = ix({0, 2, 2, 1, 1, 1}, {2, 3});
  test::expect_gradients("gather", [idx](const Tensors& in) {
    Tensor g = gather(in[0] * in[0], 1, idx);
    return Tensors{g * in[1]};
  }, {test::uniform64({3, 3}, 6), test::uniform64({2, 3}, 7)});
  Tensor z = Tensor::zeros({2, 3}, DType::f64);
  expect_error([&] { gather(z, 1, ix({0, 3}, {2, 1})); }, {"gather", "index 3", "[0, 3)", "float64[2,3]"});
  expect_error([&] { gather(z, 0, ix({-2}, {1, 1})); }, {"gather", "index -2", "[0, 2)"});
  expect_error([&] { gather(z, 1, ix({0, 1}, {2})); }, {"gather", "rank", "int64[2]"});
  expect_error([&] { gather(z, 1, ix({0, 0, 0}, {3, 1})); }, {"gather", "larger", "dimension 0"});
  expect_error([&] { gather(z, 1, Tensor::zeros({2, 1}, DType::u8)); }, {"gather", "int64", "uint8[2,1]"});
}

TEST(ScatterAdd, Values) {
  // torch.zeros(3, 5).scatter_add(0, index, torch.ones(2, 5)), index smaller than src.
  Tensor src = Tensor::ones({2, 5}, DType::f64);
  Tensor a = scatter_add(Tensor::zeros({3, 5}, DType::f64), 0, ix({0, 1, 2, 0, 0}, {1, 5}), src);
  EXPECT_EQ(vals(a), (V{1, 0, 0, 1, 1, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0}));
  Tensor b = scatter_add(Tensor::zeros({3, 5}, DType::f64), 0, ix({0, 1, 2, 0, 0, 1, 2, 0, 0, 0}, {2, 5}), src);
  EXPECT_EQ(vals(b), (V{1, 0, 1, 2, 2, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0}));
  // Duplicates along the axis accumulate; x is added to, not replaced, and not modified.
  Tensor x = t64({10, 20, 30}, {1, 3});
  Tensor c = scatter_add(x, 1, ix({1, 1, 0}, {1, 3}), t64({1, 2, 3}, {1, 3}));
  EXPECT_EQ(vals(c), (V{13, 23, 30}));
  EXPECT_EQ(vals(x), (V{10, 20, 30}));
}

TEST(ScatterAdd, GradientsAndErrors) {
  Tensor idx = ix({0, 2, 2, 1}, {2, 2});
  test::expect_gradients("scatter_add src larger than index", [idx](const Tensors& in) {
    Tensor y = scatter_add(in[0] * in[0], 0, idx, in[1] * in[1]);
    return Tensors{y * in[0]};
  }, {test::uniform64({3, 3}, 8), test::uniform64({3, 2}, 9)});
  test::expect_gradients("scatter_add axis 1", [idx](const Tensors& in) {
    return Tensors{scatter_add(in[0], -1, idx, in[1] * in[1])};
  }, {test::uniform64({2, 3}, 10), test::uniform64({2, 2}, 11)});
  Tensor x = Tensor::zeros({2, 3}, DType::f64);
  Tensor s = Tensor::zeros({2, 3}, DType::f64);
  expect_error([&] { scatter_add(x, 0, ix({2}, {1, 1}), s); }, {"scatter_add", "index 2", "[0, 2)"});
  expect_error([&] { scatter_add(x, 0, ix({-1}, {1, 1}), s); }, {"scatter_add", "index -1"});
  expect_error([&] { scatter_add(x, 1, ix({0, 0, 0}, {1, 3}), Tensor::zeros({2, 2}, DType::f64)); },
               {"scatter_add", "src", "float64[2,2]", "dimension 1"});
  expect_error([&] { scatter_add(x, 1, ix({0}, {1, 1}), Tensor::zeros({2, 3}, DType::f32)); }, {"scatter_add", "dtype"});
  expect_error([&] { scatter_add(x, 1, ix({0}, {1}), s); }, {"scatter_add", "rank"});
  expect_error([&] { scatter_add(x, 1, Tensor::zeros({1, 1}, DType::f64), s); }, {"scatter_add", "int64"});
}

// Sizes past the parallel threshold: every op against a plain serial loop.
TEST(IndexOps, LargeMatchesSerialLoops) {
  const int64_t R = 64, C = 600;
  Generator gen(5, 1);
  Tensor x = Tensor::randn({R, C}, gen, DType::f64);
  std::vector<int64_t> rows(R), cols(static_cast<size_t>(R * C));
  for (int64_t i = 0; i < R; ++i) rows[i] = (i * 7) % R;
  for (int64_t i = 0; i < R * C; ++i) cols[i] = (i * 13 + i / C) % C;
  Tensor ri = ix(rows, {R}), ci = ix(cols, {R, C});
  const double* xp = x.data<double>();

  std::vector<double> sel = vals(index_select(x, 0, ri));
  std::vector<double> gat = vals(gather(x, 1, ci));
  std::vector<double> add = vals(index_add(x, 0, ri, x));
  std::vector<double> sca = vals(scatter_add(x, 1, ci, x));
  std::vector<double> add_ref(xp, xp + R * C), sca_ref(xp, xp + R * C);
  bool ok_sel = true, ok_gat = true;
  for (int64_t i = 0; i < R; ++i)
    for (int64_t j = 0; j < C; ++j) {
      ok_sel = ok_sel && sel[i * C + j] == xp[rows[i] * C + j];
      ok_gat = ok_gat && gat[i * C + j] == xp[i * C + cols[i * C + j]];
      add_ref[rows[i] * C + j] += xp[i * C + j];
      sca_ref[i * C + cols[i * C + j]] += xp[i * C + j];
    }
  EXPECT_TRUE(ok_sel);
  EXPECT_TRUE(ok_gat);
  EXPECT_EQ(add, add_ref);
  EXPECT_EQ(sca, sca_ref);
}

}  // namespace
}  // namespace hf
