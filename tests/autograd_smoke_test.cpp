#include <gtest/gtest.h>

#include "framework/autograd/gradcheck.h"
#include "framework/ops/ops.h"

namespace hf {

TEST(AutogradSmoke, MulAddSum) {
  Tensor a = Tensor::from_values({1, 2, 3, 4, 5, 6}, {2, 3}, DType::f64).set_requires_grad();
  Tensor b = Tensor::from_values({0.5, -1, 2}, {3}, DType::f64).set_requires_grad();
  Tensor y = sum(a * b + a);
  y.backward();
  EXPECT_EQ(a.grad().to_vector<double>(), (std::vector<double>{1.5, 0, 3, 1.5, 0, 3}));
  EXPECT_EQ(b.grad().to_vector<double>(), (std::vector<double>{5, 7, 9}));
  auto r = gradcheck([](const Tensors& x) { return Tensors{x[0] * x[1] / (x[0] + 3.0)}; }, {a, b});
  EXPECT_TRUE(r.ok) << r.message;
  auto r2 = gradgradcheck([](const Tensors& x) { return Tensors{x[0] * x[1] / (x[0] + 3.0)}; }, {a, b});
  EXPECT_TRUE(r2.ok) << r2.message;
}

}  // namespace hf
