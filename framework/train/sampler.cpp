#include "framework/train/sampler.h"

#include "framework/core/error.h"

namespace hf::train {

EpochSampler::EpochSampler(int64_t n, uint64_t seed, uint64_t stream) : n_(n), gen_(seed, stream) {
  HF_CHECK(n >= 1, "EpochSampler: needs at least one item, got ", n);
  order_.resize(static_cast<size_t>(n));
  shuffle();
}

void EpochSampler::shuffle() {
  for (int64_t i = 0; i < n_; ++i) order_[static_cast<size_t>(i)] = i;
  // Fisher-Yates from the sampler's own stream.
  for (int64_t i = n_ - 1; i > 0; --i)
    std::swap(order_[static_cast<size_t>(i)], order_[gen_.below(static_cast<uint64_t>(i + 1))]);
  position_ = 0;
}

std::vector<int64_t> EpochSampler::next(int64_t batch) {
  HF_CHECK(batch >= 1, "EpochSampler: batch must be at least 1, got ", batch);
  std::vector<int64_t> out;
  out.reserve(static_cast<size_t>(batch));
  while (static_cast<int64_t>(out.size()) < batch) {
    if (position_ == n_) {
      ++epoch_;
      shuffle();
    }
    out.push_back(order_[static_cast<size_t>(position_++)]);
  }
  return out;
}

SavedState EpochSampler::state() const {
  SavedState s;
  s.tensors.emplace_back("order", Tensor::from_vector<int64_t>(order_, {n_}));
  s.counters = {{"epoch", epoch_}, {"position", position_}, {"size", n_}};
  return s;
}

void EpochSampler::load_state(const SavedState& s) {
  const Tensor* order = nullptr;
  for (const auto& [k, t] : s.tensors) {
    HF_CHECK(k == "order", "data cursor: unexpected tensor '", k, "'");
    order = &t;
  }
  HF_CHECK(order, "data cursor: missing tensor 'order'");
  int64_t epoch = -1, position = -1, size = -1;
  for (const auto& [k, v] : s.counters) {
    if (k == "epoch") epoch = v;
    else if (k == "position") position = v;
    else if (k == "size") size = v;
    else HF_FAIL("data cursor: unexpected counter '", k, "'");
  }
  HF_CHECK(size == n_, "data cursor: the checkpoint samples ", size, " items, this data set has ", n_);
  HF_CHECK(epoch >= 0 && position >= 0 && position <= n_, "data cursor: invalid epoch ", epoch, " / position ", position);
  HF_CHECK(order->dtype() == DType::i64 && order->shape() == Shape{n_}, "data cursor: tensor 'order' is ",
           order->describe(), ", expected int64[", n_, "]");
  std::vector<int64_t> o = order->to_vector<int64_t>();
  std::vector<bool> seen(static_cast<size_t>(n_), false);
  for (int64_t v : o) {
    HF_CHECK(v >= 0 && v < n_ && !seen[static_cast<size_t>(v)], "data cursor: tensor 'order' is not a permutation of 0..",
             n_ - 1);
    seen[static_cast<size_t>(v)] = true;
  }
  order_ = std::move(o);
  epoch_ = epoch;
  position_ = position;
}

}  // namespace hf::train
