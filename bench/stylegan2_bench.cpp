// The texture generator's training steps (models/stylegan2, losses/r1.h), float32, side by side with
// ../shared/bench/torch_ref/bench_stylegan2.py's "nonfused" variant: 64^2, 4 image channels, width 128 at every
// resolution (channel_base 8192, channel_max 128), z and w 256, an 8-layer mapping, batch 8, one unconditioned D,
// Adam (0, 0.99). Differences from the script, which are stylegan2-ada's design: FIR [1,3,3,1] transposed-conv
// upsampling (the script: bilinear), FIR skip down-sampling in D (the script: avg-pool), per-layer noise and biases
// as stylegan2-ada. G step = G forward + D forward + gradients of G + Adam; D step = G forward (no grad) + D on fake
// and real + gradients of D + Adam; R1 step = D on reals + double backward of ||grad_x D||^2 + Adam; D-real step =
// the same without the penalty (the ratio's denominator, as in the script). Run with
//   build/headforge-bench --benchmark_filter=StyleGAN2 --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <memory>

#include "framework/autograd/grad_mode.h"
#include "framework/ops/ops.h"
#include "framework/optim/adam.h"
#include "losses/gan.h"
#include "losses/r1.h"
#include "models/stylegan2/discriminator.h"
#include "models/stylegan2/texture_generator.h"

namespace hf {
namespace {

using namespace stylegan2;

struct Setup {
  Setup() : gen(0, 1), noise(0, 2) {
    StyleGan2Options o;
    o.conditioning = "none";
    o.z_dim = 256;
    o.w_dim = 256;
    o.mapping_layers = 8;
    o.channel_base = 8192;
    o.channel_max = 128;
    G = std::make_shared<TextureGenerator>(o, 64, 0, gen);
    D = std::make_shared<Discriminator>(DiscriminatorOptions{.c_dim = 0, .img_resolution = 64, .img_channels = 4,
                                                             .channel_base = 8192, .channel_max = 128},
                                        gen);
    AdamOptions a{.lr = 2.5e-3, .beta1 = 0.0, .beta2 = 0.99, .eps = 1e-8};
    g_opt = std::make_unique<Adam>(G->parameters(), a);
    d_opt = std::make_unique<Adam>(D->parameters(), a);
    real = Tensor::randn({8, 4, 64, 64}, gen);
  }
  Tensor fake(bool with_grad) {
    GradModeGuard mode(with_grad);
    return G->forward(Tensor::randn({8, 256}, noise), Tensor(), 1.0, Noise{NoiseMode::random, &noise});
  }
  void step(Module& net, Optimizer& opt, const Tensor& loss) {
    G->zero_grad();
    D->zero_grad();
    const std::vector<Tensor> p = net.parameters();
    const Tensors g = grad({loss}, p, {}, false, std::nullopt, true);
    for (size_t i = 0; i < p.size(); ++i)
      if (g[i].defined()) Tensor(p[i]).set_grad(g[i]);
    opt.step();
  }
  void g_step() { step(*G, *g_opt, losses::nonsaturating_generator_loss(D->forward(fake(true), Tensor()))); }
  void d_step() {
    const Tensor f = fake(false);
    step(*D, *d_opt, losses::nonsaturating_discriminator_loss(D->forward(f, Tensor()), D->forward(real, Tensor())));
  }
  void d_real_step() { step(*D, *d_opt, mean(softplus(-D->forward(real, Tensor())))); }
  void r1_step() {
    const Tensor pen = mean(losses::r1_penalty([&](const Tensor& x) { return D->forward(x, Tensor()); }, real));
    step(*D, *d_opt, pen * (0.5 * 16));
  }

  Generator gen, noise;
  std::shared_ptr<TextureGenerator> G;
  std::shared_ptr<Discriminator> D;
  std::unique_ptr<Adam> g_opt, d_opt;
  Tensor real;
};

Setup& setup() {
  static Setup s;
  return s;
}

void StyleGAN2Step(benchmark::State& st) {
  Setup& s = setup();
  s.g_step();
  s.d_step();
  for (auto _ : st) {
    s.g_step();
    s.d_step();
  }
  st.counters["images/s"] = benchmark::Counter(8.0 * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void StyleGAN2R1Step(benchmark::State& st) {
  Setup& s = setup();
  s.r1_step();
  for (auto _ : st) s.r1_step();
}

void StyleGAN2DRealStep(benchmark::State& st) {
  Setup& s = setup();
  s.d_real_step();
  for (auto _ : st) s.d_real_step();
}

BENCHMARK(StyleGAN2Step)->Unit(benchmark::kMillisecond)->Iterations(4)->UseRealTime();
BENCHMARK(StyleGAN2R1Step)->Unit(benchmark::kMillisecond)->Iterations(4)->UseRealTime();
BENCHMARK(StyleGAN2DRealStep)->Unit(benchmark::kMillisecond)->Iterations(4)->UseRealTime();

}  // namespace
}  // namespace hf
