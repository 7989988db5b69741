#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "framework/autograd/grad_mode.h"
#include "framework/nn/mlp.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "framework/optim/adam.h"

namespace hf {
namespace {

// y = sin(3 x0) cos(2 x1) on 64 fixed points of [-1, 1]^2.
void make_problem(Tensor& x, Tensor& y) {
  Generator gen(99, 3);
  x = Tensor::empty({64, 2});
  y = Tensor::empty({64, 1});
  for (int64_t i = 0; i < 64; ++i) {
    const double a = 2 * gen.uniform() - 1, b = 2 * gen.uniform() - 1;
    x.data<float>()[2 * i] = static_cast<float>(a);
    x.data<float>()[2 * i + 1] = static_cast<float>(b);
    y.data<float>()[i] = static_cast<float>(std::sin(3 * a) * std::cos(2 * b));
  }
}

struct TrainRun {
  double initial_loss, final_loss;
  std::vector<std::vector<uint8_t>> weights;  // raw bytes of every parameter
};

TrainRun train(uint64_t seed, int steps = 150) {
  Tensor x, y;
  make_problem(x, y);
  Generator gen(seed);
  MLP mlp({2, 16, 16, 1}, &hf::tanh, gen);
  Adam adam(mlp.parameters(), {.lr = 1e-2});
  auto loss_of = [&] {
    Tensor d = mlp(x) - y;
    return mean(d * d);
  };
  TrainRun r{};
  for (int s = 0; s < steps; ++s) {
    adam.zero_grad();
    Tensor loss = loss_of();
    if (s == 0) r.initial_loss = loss.item();
    loss.backward();
    adam.step();
  }
  NoGradGuard ng;
  r.final_loss = loss_of().item();
  for (const auto& p : mlp.parameters()) {
    std::vector<uint8_t> bytes(p.numel() * sizeof(float));
    std::memcpy(bytes.data(), p.data<float>(), bytes.size());
    r.weights.push_back(std::move(bytes));
  }
  return r;
}

TEST(MlpTrain, NamesFollowSequentialLayout) {
  Generator gen(1);
  MLP mlp({2, 4, 1}, &hf::tanh, gen);
  std::vector<std::string> names;
  for (const auto& [n, _] : mlp.named_parameters()) names.push_back(n);
  EXPECT_EQ(names, (std::vector<std::string>{"layers.0.weight", "layers.0.bias", "layers.1.weight", "layers.1.bias"}));
}

TEST(MlpTrain, AdamConvergesAndIsReproducible) {
  TrainRun a = train(1), b = train(1), c = train(2);
  // The loss starts near 0.17; 150 full-batch steps reach 0.0019 (seed 1) and 0.0025 (seed 2). The
  // threshold leaves an 8x margin.
  EXPECT_GT(a.initial_loss, 0.1);
  EXPECT_LT(a.final_loss, 0.02) << "initial " << a.initial_loss;
  EXPECT_LT(c.final_loss, 0.02) << "initial " << c.initial_loss;
  EXPECT_EQ(a.weights, b.weights);  // bit-identical with the same seed
  EXPECT_EQ(a.final_loss, b.final_loss);
  EXPECT_NE(a.weights, c.weights);
}

}  // namespace
}  // namespace hf
