// Optimiser base: a parameter list, per-parameter state (tensors created on the first step a parameter
// has a gradient, and a step counter) and a learning rate, all exportable as SavedState so a checkpoint
// restores the exact optimiser state.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/tensor.h"

namespace hf {

// Named tensors, integer counters and real scalars: the form optimisers and schedulers save and restore.
struct SavedState {
  std::vector<std::pair<std::string, Tensor>> tensors;
  std::vector<std::pair<std::string, int64_t>> counters;
  std::vector<std::pair<std::string, double>> scalars;
};

class Optimizer {
 public:
  // params: distinct, contiguous floating leaves (a Module's parameters()).
  Optimizer(std::vector<Tensor> params, double lr, const char* name);
  virtual ~Optimizer() = default;
  Optimizer(const Optimizer&) = delete;
  Optimizer& operator=(const Optimizer&) = delete;

  // One update of every parameter whose grad is defined (under no-grad, in place); others are skipped.
  virtual void step() = 0;
  void zero_grad();  // grads become undefined (torch's set_to_none)

  double lr() const { return lr_; }
  void set_lr(double lr);
  const std::vector<Tensor>& params() const { return params_; }
  const char* name() const { return name_; }

  // Tensors "<param index>.<slot>" (e.g. "0.exp_avg"), counters "<param index>.step", scalar "lr".
  SavedState state() const;
  // Restores what state() gave (copied, so the source may be freed). Throws hf::Error naming every entry
  // that does not fit these parameters or this optimiser (wrong index, slot or shape; a parameter without
  // its step counter), and then changes nothing.
  void load_state(const SavedState& s);

 protected:
  struct ParamState {
    int64_t step = 0;
    std::vector<Tensor> slots;  // one per slot_names(), undefined until first used
  };
  virtual std::vector<std::string> slot_names() const = 0;
  // The parameter's state, with its slots sized to slot_names().
  ParamState& param_state(size_t i);
  // grad of params_[i] as a contiguous tensor of the parameter's dtype (undefined when it has none).
  Tensor contiguous_grad(size_t i) const;

  std::vector<Tensor> params_;
  double lr_;

 private:
  std::vector<ParamState> state_;
  const char* name_;
};

}  // namespace hf
