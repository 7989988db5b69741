// Learning-rate schedules driving an optimiser's lr (torch.optim.lr_scheduler, closed forms), with their
// epoch counter saveable. The scheduler holds a reference: the optimiser must outlive it.
#pragma once
#include <cstdint>
#include <vector>

#include "framework/optim/optimizer.h"

namespace hf {

class LRScheduler {
 public:
  // Takes the optimiser's current lr as the base lr (epoch 0).
  explicit LRScheduler(Optimizer& optimizer);
  virtual ~LRScheduler() = default;

  void step();  // epoch += 1 and sets the optimiser's lr to lr_at(epoch)
  int64_t last_epoch() const { return epoch_; }
  double base_lr() const { return base_lr_; }
  double last_lr() const { return optimizer_.lr(); }
  virtual double lr_at(int64_t epoch) const = 0;

  SavedState state() const;  // counter "last_epoch", scalar "base_lr"
  void load_state(const SavedState& s);  // also sets the optimiser's lr to lr_at(last_epoch)

 protected:
  Optimizer& optimizer_;
  double base_lr_;
  int64_t epoch_ = 0;
};

// lr = base_lr * gamma^floor(epoch / step_size).
class StepLR : public LRScheduler {
 public:
  StepLR(Optimizer& optimizer, int64_t step_size, double gamma = 0.1);
  double lr_at(int64_t epoch) const override;

 private:
  int64_t step_size_;
  double gamma_;
};

// lr = base_lr * gamma^(number of milestones <= epoch); milestones ascending (torch's MultiStepLR; Real-ESRGAN
// counts its epochs in iterations).
class MultiStepLR : public LRScheduler {
 public:
  MultiStepLR(Optimizer& optimizer, std::vector<int64_t> milestones, double gamma = 0.1);
  double lr_at(int64_t epoch) const override;

 private:
  std::vector<int64_t> milestones_;
  double gamma_;
};

// lr = base_lr * gamma^epoch.
class ExponentialLR : public LRScheduler {
 public:
  ExponentialLR(Optimizer& optimizer, double gamma);
  double lr_at(int64_t epoch) const override;

 private:
  double gamma_;
};

}  // namespace hf
