#include "framework/nn/init.h"

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"

namespace hf::init {

namespace {

// Draws t.numel() values in row-major order into a float64 scratch tensor and copies them in, so the
// values (not just their distribution) are the same for float32 and float64 targets and any strides.
template <typename Draw>
Tensor& fill_with(Tensor& t, const char* op, Draw draw) {
  HF_CHECK(t.defined(), "init::", op, ": undefined tensor");
  HF_CHECK(is_floating(t.dtype()), "init::", op, ": expected a floating-point tensor, got ", t.describe());
  Tensor v = Tensor::empty(t.shape(), DType::f64);
  double* p = v.data<double>();
  for (int64_t i = 0, n = v.numel(); i < n; ++i) p[i] = draw();
  NoGradGuard no_grad;
  t.copy_(v);
  return t;
}

int64_t fan(const Tensor& t, FanMode mode) {
  auto [in, out] = fan_in_and_fan_out(t);
  const int64_t f = mode == FanMode::fan_in ? in : out;
  HF_CHECK(f > 0, "init: kaiming init of ", t.describe(), " has a zero fan");
  return f;
}

}  // namespace

std::pair<int64_t, int64_t> fan_in_and_fan_out(const Tensor& t) {
  HF_CHECK(t.defined() && t.dim() >= 2, "init: fan in and fan out need a tensor with at least 2 dimensions, got ",
           t.describe());
  int64_t receptive = 1;
  for (int64_t d = 2; d < t.dim(); ++d) receptive *= t.size(d);
  return {t.size(1) * receptive, t.size(0) * receptive};
}

double leaky_relu_gain(double a) { return std::sqrt(2.0 / (1.0 + a * a)); }

Tensor& uniform_(Tensor& t, Generator& gen, double lo, double hi) {
  HF_CHECK(lo <= hi, "init::uniform_: lower bound ", lo, " exceeds upper bound ", hi);
  return fill_with(t, "uniform_", [&] { return lo + (hi - lo) * gen.uniform(); });
}

Tensor& normal_(Tensor& t, Generator& gen, double mean, double std) {
  HF_CHECK(std >= 0.0, "init::normal_: negative std ", std);
  return fill_with(t, "normal_", [&] { return mean + std * gen.normal(); });
}

Tensor& constant_(Tensor& t, double value) {
  HF_CHECK(t.defined(), "init::constant_: undefined tensor");
  NoGradGuard no_grad;
  t.fill_(value);
  return t;
}

Tensor& zeros_(Tensor& t) { return constant_(t, 0.0); }
Tensor& ones_(Tensor& t) { return constant_(t, 1.0); }

Tensor& xavier_uniform_(Tensor& t, Generator& gen, double gain) {
  auto [in, out] = fan_in_and_fan_out(t);
  HF_CHECK(in + out > 0, "init::xavier_uniform_: ", t.describe(), " has zero fans");
  const double a = gain * std::sqrt(6.0 / static_cast<double>(in + out));
  return uniform_(t, gen, -a, a);
}

Tensor& xavier_normal_(Tensor& t, Generator& gen, double gain) {
  auto [in, out] = fan_in_and_fan_out(t);
  HF_CHECK(in + out > 0, "init::xavier_normal_: ", t.describe(), " has zero fans");
  return normal_(t, gen, 0.0, gain * std::sqrt(2.0 / static_cast<double>(in + out)));
}

Tensor& kaiming_uniform_(Tensor& t, Generator& gen, double a, FanMode mode) {
  const double bound = leaky_relu_gain(a) * std::sqrt(3.0 / static_cast<double>(fan(t, mode)));
  return uniform_(t, gen, -bound, bound);
}

Tensor& kaiming_normal_(Tensor& t, Generator& gen, double a, FanMode mode) {
  return normal_(t, gen, 0.0, leaky_relu_gain(a) / std::sqrt(static_cast<double>(fan(t, mode))));
}

Tensor& fan_in_uniform_(Tensor& t, Generator& gen, int64_t fan_in) {
  HF_CHECK(fan_in > 0, "fan_in_uniform_: fan_in must be positive, got ", fan_in);
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  return uniform_(t, gen, -bound, bound);
}

}  // namespace hf::init
