#include "framework/optim/ema.h"

#include <cmath>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/threads.h"

namespace hf {

double beta_from_half_life(int64_t batch, double half_life_images) {
  HF_CHECK(batch >= 1, "beta_from_half_life: batch must be at least 1, got ", batch);
  HF_CHECK(half_life_images > 0.0, "beta_from_half_life: half life must be positive, got ", half_life_images);
  return std::pow(0.5, static_cast<double>(batch) / half_life_images);
}

namespace {

void check_same(const NamedTensors& a, const NamedTensors& b, const char* what) {
  HF_CHECK(a.size() == b.size(), "EMA: source has ", a.size(), " ", what, ", average has ", b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    HF_CHECK(a[i].first == b[i].first, "EMA: ", what, " ", i, " is '", a[i].first, "' in the source and '",
             b[i].first, "' in the average");
    HF_CHECK(a[i].second.shape() == b[i].second.shape(), "EMA: '", a[i].first, "' is ", a[i].second.describe(),
             " in the source and ", b[i].second.describe(), " in the average");
    HF_CHECK(a[i].second.storage() != b[i].second.storage(), "EMA: '", a[i].first,
             "' shares storage between source and average (pass a separately built module)");
  }
}

}  // namespace

EMA::EMA(std::shared_ptr<Module> source, std::shared_ptr<Module> average)
    : source_(std::move(source)), average_(std::move(average)) {
  HF_CHECK(source_ && average_, "EMA: null module");
  HF_CHECK(source_ != average_, "EMA: the average must be a separate module");
  src_params_ = source_->named_parameters();
  avg_params_ = average_->named_parameters();
  src_buffers_ = source_->named_buffers();
  avg_buffers_ = average_->named_buffers();
  check_same(src_params_, avg_params_, "parameters");
  check_same(src_buffers_, avg_buffers_, "buffers");
  for (const auto& [n, t] : avg_params_)
    HF_CHECK(t.is_contiguous(), "EMA: average parameter '", n, "' (", t.describe(), ") must be contiguous");
  average_->requires_grad_(false);
  average_->eval();
  average_->load_state_dict(source_->state_dict());
}

void EMA::update(double beta) {
  HF_CHECK(beta >= 0.0 && beta <= 1.0, "EMA::update: beta must be in [0, 1], got ", beta);
  NoGradGuard no_grad;
  for (size_t i = 0; i < avg_params_.size(); ++i) {
    Tensor& e = avg_params_[i].second;
    Tensor p = src_params_[i].second;
    if (p.dtype() != e.dtype() || !p.is_contiguous()) {
      Tensor c = Tensor::empty(p.shape(), e.dtype());
      c.copy_(p);
      p = c;
    }
    dispatch_float(e.dtype(), "EMA::update", [&]<typename T>() {
      T* ep = e.data<T>();
      const T* pp = p.data<T>();
      const T w = static_cast<T>(beta), w1 = T(1) - w;
      const int64_t n = e.numel();
      constexpr int64_t kBlock = 1 << 14;
      parallel_for((n + kBlock - 1) / kBlock, [&](int64_t b) {
        const int64_t end = std::min(n, (b + 1) * kBlock);
        // torch.lerp(p, ema, beta), as StyleGAN2 writes it: p + beta (ema - p), or ema - (ema - p)(1 - beta)
        // for beta >= 0.5 (the form that is exact at beta = 1).
        if (beta < 0.5) {
          for (int64_t j = b * kBlock; j < end; ++j) ep[j] = pp[j] + w * (ep[j] - pp[j]);
        } else {
          for (int64_t j = b * kBlock; j < end; ++j) ep[j] = ep[j] - (ep[j] - pp[j]) * w1;
        }
      }, n >= 2 * kBlock);
    });
    e.bump_version();
  }
  for (size_t i = 0; i < avg_buffers_.size(); ++i) avg_buffers_[i].second.copy_(src_buffers_[i].second);
}

}  // namespace hf
