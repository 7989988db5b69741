#include "framework/optim/lr_scheduler.h"

#include <algorithm>
#include <utility>

#include <cmath>

#include "framework/core/error.h"

namespace hf {

LRScheduler::LRScheduler(Optimizer& optimizer) : optimizer_(optimizer), base_lr_(optimizer.lr()) {}

void LRScheduler::step() {
  ++epoch_;
  optimizer_.set_lr(lr_at(epoch_));
}

SavedState LRScheduler::state() const {
  SavedState s;
  s.counters.emplace_back("last_epoch", epoch_);
  s.scalars.emplace_back("base_lr", base_lr_);
  return s;
}

void LRScheduler::load_state(const SavedState& s) {
  HF_CHECK(s.tensors.empty(), "LRScheduler::load_state: a scheduler keeps no tensors, got '", s.tensors[0].first, "'");
  int64_t epoch = -1;
  double base = -1.0;
  for (const auto& [k, v] : s.counters) {
    HF_CHECK(k == "last_epoch", "LRScheduler::load_state: unexpected counter '", k, "'");
    epoch = v;
  }
  for (const auto& [k, v] : s.scalars) {
    HF_CHECK(k == "base_lr", "LRScheduler::load_state: unexpected scalar '", k, "'");
    base = v;
  }
  HF_CHECK(epoch >= 0, "LRScheduler::load_state: missing or negative counter 'last_epoch'");
  HF_CHECK(std::isfinite(base) && base >= 0.0, "LRScheduler::load_state: missing or invalid scalar 'base_lr'");
  epoch_ = epoch;
  base_lr_ = base;
  optimizer_.set_lr(lr_at(epoch_));
}

StepLR::StepLR(Optimizer& optimizer, int64_t step_size, double gamma)
    : LRScheduler(optimizer), step_size_(step_size), gamma_(gamma) {
  HF_CHECK(step_size >= 1, "StepLR: step_size must be at least 1, got ", step_size);
  HF_CHECK(std::isfinite(gamma) && gamma >= 0.0, "StepLR: invalid gamma ", gamma);
}

double StepLR::lr_at(int64_t epoch) const {
  return base_lr_ * std::pow(gamma_, static_cast<double>(epoch / step_size_));
}

MultiStepLR::MultiStepLR(Optimizer& optimizer, std::vector<int64_t> milestones, double gamma)
    : LRScheduler(optimizer), milestones_(std::move(milestones)), gamma_(gamma) {
  HF_CHECK(std::isfinite(gamma) && gamma >= 0.0, "MultiStepLR: invalid gamma ", gamma);
  HF_CHECK(std::is_sorted(milestones_.begin(), milestones_.end()), "MultiStepLR: milestones must be ascending");
}

double MultiStepLR::lr_at(int64_t epoch) const {
  const auto passed = std::upper_bound(milestones_.begin(), milestones_.end(), epoch) - milestones_.begin();
  return base_lr_ * std::pow(gamma_, static_cast<double>(passed));
}

ExponentialLR::ExponentialLR(Optimizer& optimizer, double gamma) : LRScheduler(optimizer), gamma_(gamma) {
  HF_CHECK(std::isfinite(gamma) && gamma >= 0.0, "ExponentialLR: invalid gamma ", gamma);
}

double ExponentialLR::lr_at(int64_t epoch) const { return base_lr_ * std::pow(gamma_, static_cast<double>(epoch)); }

}  // namespace hf
