#include "experiments/stages/regression_train.h"
#include "experiments/stages/stage_options.h"

#include <cmath>

#include "experiments/stages/regression_schema.h"
#include "framework/core/error.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/index.h"
#include "framework/ops/reduce.h"
#include "framework/optim/adam_config.h"
#include "framework/train/stage_registry.h"

namespace hf::stages {

void regression_data(Tensor& x, Tensor& y) {
  // The demo's stream: the data never depends on run.seed.
  Generator gen(20240601, 7);
  x = Tensor::empty({kRegressionPoints, 2});
  y = Tensor::empty({kRegressionPoints, 1});
  float* xp = x.data<float>();
  float* yp = y.data<float>();
  for (int64_t i = 0; i < kRegressionPoints; ++i) {
    const double a = 2.0 * gen.uniform() - 1.0, b = 2.0 * gen.uniform() - 1.0;
    xp[2 * i] = static_cast<float>(a);
    xp[2 * i + 1] = static_cast<float>(b);
    yp[i] = static_cast<float>(std::sin(3.0 * a) * std::cos(2.0 * b));
  }
}

namespace {

Activation activation_of(const std::string& name) {
  if (name == "tanh") return &hf::tanh;
  if (name == "relu") return &hf::relu;
  HF_FAIL("regression: model.activation '", name, "' is not tanh or relu");
}

}  // namespace

RegressionTrainer::RegressionTrainer(const Config& cfg, train::TrainerOptions options)
    : Trainer(std::move(options)),
      batch_(cfg.get_int("train.batch")),
      init_(seed_of(cfg), 1),
      sampler_(kRegressionPoints, seed_of(cfg), 11) {
  const std::vector<int64_t> sizes = cfg.get_list<int64_t>("model.sizes");
  HF_CHECK(sizes.size() >= 2 && sizes.front() == 2 && sizes.back() == 1, "regression: model.sizes must run from 2 "
           "inputs to 1 output (the data is y = f(x0, x1)), got [", [&] {
             std::string s;
             for (size_t i = 0; i < sizes.size(); ++i) s += (i ? ", " : "") + std::to_string(sizes[i]);
             return s;
           }(), "]");
  mlp_ = std::make_shared<MLP>(sizes, activation_of(cfg.get_string("model.activation")), init_);
  adam_ = std::make_unique<Adam>(mlp_->parameters(), adam_options(cfg.section("optim")));
  regression_data(x_, y_);
}

train::StepResult RegressionTrainer::train_step() {
  const Tensor index = Tensor::from_vector<int64_t>(sampler_.next(batch_), {batch_});
  const Tensor d = mlp_->forward(index_select(x_, 0, index)) - index_select(y_, 0, index);
  const Tensor loss = mean(d * d);
  adam_->zero_grad();
  check_loss("mse", loss);
  loss.backward();
  check_gradients(*mlp_);
  adam_->step();
  return {{{"mse", loss.item()}}, batch_};
}

namespace {

// The types the stage's sections take.
void register_components(TypeRegistry& registry) {
  registry.add("model", "mlp", mlp_schema(), "multilayer perceptron (framework/nn/mlp.h)");
  register_adam(registry);
}

const train::StageRegistrar kRegressionStage({.name = "regression",
                                              .help = "an MLP fitted to a fixed synthetic 2-D regression",
                                              .keys = regression_schema,
                                              .register_components = register_components,
                                              .create = train::make_trainer<RegressionTrainer>,
                                              .untrained = nullptr});  // not a pipeline stage

}  // namespace

}  // namespace hf::stages
