// One COMA mesh-autoencoder training step (issue 16), side by side with ../shared/bench/torch_ref/bench_coma.py:
// ChebConv K = 6 (headforge's, the part VAE's layer), encoder [ChebConv -> ELU -> D] with 16, 16, 16, 32 filters
// over the 4 levels, Linear to a latent of 64 and back, decoder [U -> ChebConv -> ELU] with 32, 16, 16, 16, a last
// ChebConv to 3 channels; L1 loss against the input, Adam(8e-3); batch 16 of the synthetic 5023-vertex head plus
// 0.01 N(0, 1) noise (bench/coma_synthetic_head.h builds the script's mesh and matrices). Initialisation differs
// (headforge's Xavier-uniform ChebConv, torch-default Linear); speed does not depend on it. Run with
//   HEADFORGE_THREADS=2 build/headforge-bench --benchmark_filter=ComaStep --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <memory>

#include "bench/coma_synthetic_head.h"
#include "framework/core/rng.h"
#include "framework/nn/linear.h"
#include "framework/nn/module_list.h"
#include "framework/ops/ops.h"
#include "framework/optim/adam.h"
#include "losses/reconstruction.h"
#include "models/mesh_vae/cheb_conv.h"

namespace hf {
namespace {

using mesh_vae::ChebConv;

constexpr int64_t kBatch = 16, kCheb = 6, kLatent = 64;
const std::vector<int64_t> kFilters{16, 16, 16, 32};

class Coma : public Module {
 public:
  Coma(const bench::SyntheticHead& h, Generator& gen) : head_(h) {
    enc_ = register_module("enc", std::make_shared<ModuleList<ChebConv>>());
    dec_ = register_module("dec", std::make_shared<ModuleList<ChebConv>>());
    int64_t in = 3;
    for (size_t l = 0; l < kFilters.size(); ++l) {
      enc_->append(std::make_shared<ChebConv>(h.laplacians[l], in, kFilters[l], kCheb, gen));
      in = kFilters[l];
    }
    coarse_ = h.num_vertices.back();
    fc_e_ = register_module("fc_e", std::make_shared<Linear>(coarse_ * kFilters.back(), kLatent, gen));
    fc_d_ = register_module("fc_d", std::make_shared<Linear>(kLatent, coarse_ * kFilters.back(), gen));
    for (size_t i = 0; i < kFilters.size(); ++i) {  // 32 -> 32, 16, 16, 16 at levels 3, 2, 1, 0
      const int64_t out = kFilters[kFilters.size() - 1 - i];
      dec_->append(std::make_shared<ChebConv>(h.laplacians[kFilters.size() - 1 - i], in, out, kCheb, gen));
      in = out;
    }
    out_ = register_module("out", std::make_shared<ChebConv>(h.laplacians[0], in, 3, kCheb, gen));
  }

  Tensor forward(const Tensor& x_in) const {
    Tensor x = x_in;
    for (size_t l = 0; l < enc_->size(); ++l) x = spmm(head_.down[l], elu((*enc_)[l](x)));
    const Tensor z = (*fc_e_)(reshape(x, {x.size(0), -1}));
    x = reshape((*fc_d_)(z), {-1, coarse_, kFilters.back()});
    for (size_t i = 0; i < dec_->size(); ++i) x = elu((*dec_)[i](spmm(head_.up[dec_->size() - 1 - i], x)));
    return (*out_)(x);
  }

 private:
  const bench::SyntheticHead& head_;
  int64_t coarse_ = 0;
  std::shared_ptr<ModuleList<ChebConv>> enc_, dec_;
  std::shared_ptr<Linear> fc_e_, fc_d_;
  std::shared_ptr<ChebConv> out_;
};

double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void ComaStep(benchmark::State& st) {
  static const bench::SyntheticHead head = bench::synthetic_head();
  Generator gen(0);
  Coma model(head, gen);
  AdamOptions a;
  a.lr = 8e-3;
  Adam opt(model.parameters(), a);
  const int64_t v = head.num_vertices[0];
  Tensor base = Tensor::empty({1, v, 3});
  std::copy(head.positions.begin(), head.positions.end(), base.data<float>());
  const Tensor data = (base + Tensor::randn({kBatch, v, 3}, gen) * 0.01).contiguous_copy();
  const double cpu0 = process_cpu_seconds();
  for (auto _ : st) {
    const Tensor loss = losses::l1_loss(model.forward(data), data);
    opt.zero_grad();
    loss.backward();
    opt.step();
    benchmark::DoNotOptimize(loss.item());
  }
  // CPU seconds of all threads a step (user + system): steadier than real time on a loaded machine.
  st.counters["process_cpu_ms"] = (process_cpu_seconds() - cpu0) * 1e3 / static_cast<double>(st.iterations());
  for (size_t l = 0; l < head.laplacians.size(); ++l) {
    st.counters["V" + std::to_string(l)] = static_cast<double>(head.num_vertices[l]);
    st.counters["nnzL" + std::to_string(l)] = static_cast<double>(head.laplacians[l]->nnz());
  }
}
BENCHMARK(ComaStep)->Unit(benchmark::kMillisecond)->MinTime(3.0)->UseRealTime();

}  // namespace
}  // namespace hf
