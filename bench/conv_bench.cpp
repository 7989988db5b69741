// Convolution kernels (oneDNN backend), float32, all threads, side by side with
// ../shared/bench/torch_ref/bench_conv.py. Args: N/Cin/H/W/Cout/K/stride/pad. Activations are channels-last (the
// layout the kernels read and return without reorders); the *Nchw variants take NCHW-contiguous inputs.
// Fwd = forward kernel; FwdBwd = forward + input gradient + weight gradient. GFLOP/s count
// 2·N·Cout·Hout·Wout·Cin·k·k per pass (×3 for FwdBwd). Run with
//   build/headforge-bench --benchmark_filter=Conv --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "framework/core/rng.h"
#include "framework/ops/conv_kernels.h"

namespace hf {
namespace {

Tensor randn_layout(const Shape& s, Generator& g, bool nhwc) {
  Tensor v = Tensor::randn(s, g);
  if (!nhwc) return v;
  Tensor base = Tensor::empty({shape_numel(s)});
  return Tensor::make_view(base.storage(), 0, s, {s[2] * s[3] * s[1], 1, s[3] * s[1], s[1]}, DType::f32).copy_(v);
}

struct Problem {
  Shape xs, ws, ys;
  Conv2dGeometry g;
  double flops;
};

Problem problem(const benchmark::State& st) {
  const int64_t n = st.range(0), ci = st.range(1), h = st.range(2), w = st.range(3), co = st.range(4),
                k = st.range(5), s = st.range(6), p = st.range(7);
  Problem r;
  r.g.stride_h = r.g.stride_w = s;
  r.g.pad_h = r.g.pad_w = p;
  const int64_t ho = conv_out_size(h, k, s, p, 1), wo = conv_out_size(w, k, s, p, 1);
  r.xs = {n, ci, h, w};
  r.ws = {co, ci, k, k};
  r.ys = {n, co, ho, wo};
  r.flops = 2.0 * n * co * ho * wo * ci * k * k;
  return r;
}

void report(benchmark::State& st, double flops_per_iter) {
  st.counters["GFLOP/s"] =
      benchmark::Counter(flops_per_iter * static_cast<double>(st.iterations()) / 1e9, benchmark::Counter::kIsRate);
}

void conv_fwd(benchmark::State& st, bool nhwc) {
  const Problem p = problem(st);
  Generator gen(1);
  const Tensor x = randn_layout(p.xs, gen, nhwc), w = Tensor::randn(p.ws, gen);
  const ConvKernels& k = conv_onednn_kernels();
  benchmark::DoNotOptimize(k.forward(x, w, p.g));  // builds and caches the primitive
  for (auto _ : st) benchmark::DoNotOptimize(k.forward(x, w, p.g));
  report(st, p.flops);
}

void conv_fwd_bwd(benchmark::State& st, bool nhwc) {
  const Problem p = problem(st);
  Generator gen(2);
  const Tensor x = randn_layout(p.xs, gen, nhwc), w = Tensor::randn(p.ws, gen), gy = randn_layout(p.ys, gen, nhwc);
  const ConvKernels& k = conv_onednn_kernels();
  auto step = [&] {
    benchmark::DoNotOptimize(k.forward(x, w, p.g));
    benchmark::DoNotOptimize(k.backward_input(gy, w, p.xs, p.g));
    benchmark::DoNotOptimize(k.backward_weight(x, gy, p.ws, p.g));
  };
  step();
  for (auto _ : st) step();
  report(st, 3 * p.flops);
}

void Conv2dFwd(benchmark::State& st) { conv_fwd(st, true); }
void Conv2dFwdBwd(benchmark::State& st) { conv_fwd_bwd(st, true); }
void Conv2dFwdNchw(benchmark::State& st) { conv_fwd(st, false); }
void Conv2dFwdBwdNchw(benchmark::State& st) { conv_fwd_bwd(st, false); }

// Transposed conv, args N/Cin/H/W/Cout/K/stride/pad of the transposed conv itself (Cin -> Cout, H -> H·stride).
// It is the adjoint of the strided conv Cout -> Cin: its forward is that conv's input gradient, its input
// gradient that conv's forward, its weight gradient that conv's weight gradient with the roles of x and gy swapped.
void ConvTranspose2dFwdBwd(benchmark::State& st) {
  const int64_t n = st.range(0), ci = st.range(1), h = st.range(2), w = st.range(3), co = st.range(4),
                k = st.range(5), s = st.range(6), pd = st.range(7);
  Conv2dGeometry g;
  g.stride_h = g.stride_w = s;
  g.pad_h = g.pad_w = pd;
  const int64_t ho = (h - 1) * s - 2 * pd + k, wo = (w - 1) * s - 2 * pd + k;
  const Shape xs = {n, ci, h, w}, ws = {ci, co, k, k}, ys = {n, co, ho, wo};  // ws: PyTorch's [Cin, Cout, k, k]
  Generator gen(3);
  const Tensor x = randn_layout(xs, gen, true), wt = Tensor::randn(ws, gen), gy = randn_layout(ys, gen, true);
  const ConvKernels& kk = conv_onednn_kernels();
  auto step = [&] {
    benchmark::DoNotOptimize(kk.backward_input(x, wt, ys, g));  // y = convT(x)
    benchmark::DoNotOptimize(kk.forward(gy, wt, g));            // gx
    benchmark::DoNotOptimize(kk.backward_weight(gy, x, ws, g));  // gw
  };
  step();
  for (auto _ : st) step();
  report(st, 3 * 2.0 * n * ci * h * w * co * k * k);
}

#define HF_CONV_SHAPES(B)                                                                          \
  BENCHMARK(B)                                                                                      \
      ->Args({8, 64, 64, 64, 64, 3, 1, 1})                                                          \
      ->Args({8, 128, 32, 32, 128, 3, 1, 1})                                                        \
      ->Args({8, 256, 16, 16, 256, 3, 1, 1})                                                        \
      ->Args({8, 512, 8, 8, 512, 3, 1, 1})                                                          \
      ->Args({4, 3, 256, 256, 64, 3, 1, 1})                                                         \
      ->Args({4, 64, 128, 128, 128, 4, 2, 1})                                                       \
      ->Unit(benchmark::kMillisecond)                                                               \
      ->UseRealTime()

HF_CONV_SHAPES(Conv2dFwd);
HF_CONV_SHAPES(Conv2dFwdBwd);
HF_CONV_SHAPES(Conv2dFwdNchw);
HF_CONV_SHAPES(Conv2dFwdBwdNchw);
BENCHMARK(ConvTranspose2dFwdBwd)->Args({4, 128, 64, 64, 64, 4, 2, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hf
