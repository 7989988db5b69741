// headforge demo: trains a 2-32-32-1 tanh MLP with Adam on a fixed regression, a quick end-to-end check
// of tensors, autograd, nn and optim.
#include <cmath>
#include <cstdio>
#include <memory>

#include "experiments/cli/verbs.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/nn/mlp.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/reduce.h"
#include "framework/optim/adam.h"

namespace hf::cli {

namespace {

struct DemoOptions {
  int64_t steps = 300;
  uint64_t seed = 1;
  bool quiet = false;
};

constexpr int64_t kPoints = 256;
constexpr double kLr = 1e-2;

// y = sin(3 x0) cos(2 x1) on points uniform in [-1, 1]^2, from a fixed stream (the seed only changes the init).
void make_data(Tensor& x, Tensor& y) {
  Generator gen(20240601, 7);
  x = Tensor::empty({kPoints, 2});
  y = Tensor::empty({kPoints, 1});
  float* xp = x.data<float>();
  float* yp = y.data<float>();
  for (int64_t i = 0; i < kPoints; ++i) {
    const double a = 2.0 * gen.uniform() - 1.0, b = 2.0 * gen.uniform() - 1.0;
    xp[2 * i] = static_cast<float>(a);
    xp[2 * i + 1] = static_cast<float>(b);
    yp[i] = static_cast<float>(std::sin(3.0 * a) * std::cos(2.0 * b));
  }
}

void run_demo(const DemoOptions& o) {
  HF_CHECK(o.steps >= 1, "demo: --steps must be at least 1, got ", o.steps);
  Tensor x, y;
  make_data(x, y);
  Generator init_gen(o.seed, 1);
  auto mlp = std::make_shared<MLP>(std::vector<int64_t>{2, 32, 32, 1}, &hf::tanh, init_gen);
  Adam adam(mlp->parameters(), AdamOptions{.lr = kLr});
  auto loss_of = [&] {
    Tensor d = mlp->forward(x) - y;
    return mean(d * d);
  };
  double initial = 0.0, last = 0.0;
  for (int64_t step = 0; step < o.steps; ++step) {
    adam.zero_grad();
    Tensor loss = loss_of();
    if (step == 0) initial = loss.item();
    loss.backward();
    adam.step();
    const int64_t done = step + 1;
    if (!o.quiet && (done % 50 == 0 || done == o.steps)) {
      NoGradGuard no_grad;
      std::fprintf(stderr, "demo: step %lld/%lld loss %.6f\n", static_cast<long long>(done),
                   static_cast<long long>(o.steps), loss_of().item());
    }
  }
  {
    NoGradGuard no_grad;
    last = loss_of().item();
  }
  HF_CHECK(std::isfinite(last), "demo: training diverged (final loss ", last, ")");
  std::printf("demo: mlp 2-32-32-1, adam lr %g, %lld steps: loss %.4f -> %.4f\n", kLr, static_cast<long long>(o.steps),
              initial, last);
}

}  // namespace

void register_demo(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* sub = app.add_subcommand("demo", "Train a small MLP with Adam on a synthetic regression and report the loss");
  sub->add_option("--steps", opts->steps, "Number of Adam steps")->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of the weight initialisation")->capture_default_str();
  sub->add_flag("--quiet", opts->quiet, "No progress lines on stderr");
  sub->callback([opts] { run_demo(*opts); });
}

}  // namespace hf::cli
