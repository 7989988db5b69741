// Grad mode: whether ops record a graph. Off inside NoGrad scopes and inside backward without create_graph.
#pragma once

namespace hf {

class GradMode {
 public:
  static bool enabled();
  static void set_enabled(bool on);
};

// Sets grad mode for a scope and restores the previous mode on exit.
class GradModeGuard {
 public:
  explicit GradModeGuard(bool enabled) : prev_(GradMode::enabled()) { GradMode::set_enabled(enabled); }
  ~GradModeGuard() { GradMode::set_enabled(prev_); }
  GradModeGuard(const GradModeGuard&) = delete;
  GradModeGuard& operator=(const GradModeGuard&) = delete;

 private:
  bool prev_;
};

// No-grad scope: ops inside record nothing (optimiser steps, EMA updates, evaluation).
class NoGradGuard : public GradModeGuard {
 public:
  NoGradGuard() : GradModeGuard(false) {}
};

}  // namespace hf
