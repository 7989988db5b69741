// Core engine micro-benchmarks: elementwise with broadcasting, reductions, matmul forward + backward.
// The conv-family benchmarks of the paper's networks live beside these (bench/conv_bench.cpp, a later issue).
#include <benchmark/benchmark.h>

#include "framework/ops/ops.h"

namespace hf {
namespace {

void BroadcastAddMul(benchmark::State& state) {
  const int64_t n = state.range(0);
  Generator g(1);
  Tensor x = Tensor::randn({8, 64, n, n}, g), b = Tensor::randn({1, 64, 1, 1}, g);
  for (auto _ : state) benchmark::DoNotOptimize((x + b) * b);
  state.SetBytesProcessed(state.iterations() * x.numel() * 4 * 2);
}
BENCHMARK(BroadcastAddMul)->Arg(32)->Arg(64)->Unit(benchmark::kMicrosecond)->UseRealTime();

void SumAll(benchmark::State& state) {
  Generator g(2);
  Tensor x = Tensor::randn({state.range(0)}, g);
  for (auto _ : state) benchmark::DoNotOptimize(sum(x));
  state.SetBytesProcessed(state.iterations() * x.numel() * 4);
}
BENCHMARK(SumAll)->Arg(1 << 20)->Arg(1 << 24)->Unit(benchmark::kMicrosecond)->UseRealTime();

void MatmulFwdBwd(benchmark::State& state) {
  const int64_t n = state.range(0);
  Generator g(3);
  Tensor a = Tensor::randn({n, n}, g).set_requires_grad(), b = Tensor::randn({n, n}, g).set_requires_grad();
  for (auto _ : state) {
    Tensor y = sum(matmul(a, b));
    y.backward();
    a.set_grad(Tensor());
    b.set_grad(Tensor());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(6.0 * n * n * n * state.iterations() / 1e9, benchmark::Counter::kIsRate);
}
BENCHMARK(MatmulFwdBwd)->Arg(256)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hf
