// One pix2pix G + D training step (the translators' step, issue 12), side by side with
// ../shared/bench/torch_ref/bench_pix2pix.py: U-Net of 6 levels, ngf 32 (32, 64, 128, 256, 256, 256), batch norm,
// dropout on level 4, 4 -> 3 channels; 2-scale PatchGAN (32, 64, 128 stride 2, 256 stride 1, then 1 channel) on
// concat(x, y) = 7 channels; LSGAN + 100 L2; Adam(2e-4, 0.5, 0.999); batch 2 at 128². As the script: G step with D
// frozen (D on the fake), then D step (D on the detached fake and on the real, separately, halved). Differences from
// the script, kept because they are the translators' layers: SPADE's PatchGAN padding 2 (the script's pix2pix D pads
// 1: about 10 % more D pixels here) and instance norm in D where the script has batch norm. Run with
//   build/headforge-bench --benchmark_filter=Pix2pix --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "framework/core/rng.h"
#include "framework/ops/ops.h"
#include "framework/optim/adam.h"
#include "losses/multiscale_gan.h"
#include "losses/reconstruction.h"
#include "models/pix2pix/patch_discriminator.h"
#include "models/pix2pix/unet.h"

namespace hf {
namespace {

std::vector<Tensor> logits(const pix2pix::DiscriminatorOutputs& o) {
  std::vector<Tensor> l;
  for (const auto& s : o) l.push_back(s.back());
  return l;
}

void Pix2PixStep(benchmark::State& st) {
  Generator gen(0);
  pix2pix::UnetGenerator G(4, 3, {.depth = 6, .ngf = 32, .norm = "batch", .dropout = true}, gen);
  pix2pix::MultiscaleDiscriminator D(7, {.num_D = 2, .n_layers = 4, .ndf = 32, .norm = "instance"}, gen);
  AdamOptions a;
  a.lr = 2e-4;
  a.beta1 = 0.5;
  a.beta2 = 0.999;
  Adam g_opt(G.parameters(), a), d_opt(D.parameters(), a);
  const Tensor x = Tensor::randn({2, 4, 128, 128}, gen);
  const Tensor y = tanh(Tensor::randn({2, 3, 128, 128}, gen));
  const auto ls = losses::GanMode::ls;
  for (auto _ : st) {
    D.requires_grad_(false);
    const Tensor fake = G.forward(x, &gen);
    const Tensor loss_g = losses::g_loss(logits(D.forward(concat({x, fake}, 1))), ls) * 2.0 +  // sum over 2 scales
                          losses::l2_loss(fake, y) * 100.0;
    g_opt.zero_grad();
    loss_g.backward();
    g_opt.step();
    D.requires_grad_(true);
    // 0.5 x (sum over the 2 scales) of each term = the scale mean of each
    const Tensor loss_d = losses::d_fake_loss(logits(D.forward(concat({x, fake.detach()}, 1))), ls) +
                          losses::d_real_loss(logits(D.forward(concat({x, y}, 1))), ls);
    d_opt.zero_grad();
    loss_d.backward();
    d_opt.step();
    benchmark::DoNotOptimize(loss_d.item());
  }
}
BENCHMARK(Pix2PixStep)->Unit(benchmark::kMillisecond)->MinTime(5.0)->UseRealTime();

}  // namespace
}  // namespace hf
