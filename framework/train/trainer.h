// The training loop every stage reuses: run directory, step loop, status line and log.txt, stats.jsonl
// ticks, periodic/final checkpoints (keep_last pruned, latest.h5), --resume auto|PATH and --init,
// SIGINT/SIGTERM (finish the step, checkpoint, return), and a stop with an error naming the step and the
// tensor when a loss or a gradient is not finite. A stage supplies its model, optimisers, random streams,
// data cursor and train_step().
#pragma once
#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/rng.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/nn/module.h"
#include "framework/optim/optimizer.h"
#include "framework/train/log.h"
#include "framework/train/run_dir.h"
#include "framework/train/tick.h"

namespace hf::train {

struct TrainerOptions {
  std::string stage;        // "regression": runs/<stage>/...
  std::string name;         // the run's name in runs/<stage>/<NNNNN>-<name>
  std::string model_type;   // stored in every checkpoint
  std::string config_yaml;  // the resolved config: config.yaml and every checkpoint
  int64_t steps = 0;             // train.steps: the run ends after this many steps
  int64_t checkpoint_every = 0;  // train.checkpoint_every (0: only the final checkpoint)
  int64_t keep_last = 0;         // train.keep_last (0: keep every checkpoint)
  int64_t tick_every = 10;       // steps between stats.jsonl lines and status updates
  std::filesystem::path out;         // --out
  std::filesystem::path config_dir;  // run.dir
  std::filesystem::path runs_root = "runs";
  std::string resume;            // "", "auto" or a checkpoint file
  std::filesystem::path init;    // --init: weights of another run, fresh optimiser, step 0
  LogLevel log_level = LogLevel::info;
  bool quiet = false;
  bool handle_signals = true;    // SIGINT/SIGTERM stop the run cleanly
};

// What one step did: named loss values (for the logs) and how many training images it consumed.
struct StepResult {
  std::vector<std::pair<std::string, double>> losses;
  int64_t images = 0;
};

enum class RunOutcome { finished, interrupted, already_finished };

class Trainer {
 public:
  explicit Trainer(TrainerOptions options);
  virtual ~Trainer() = default;
  Trainer(const Trainer&) = delete;
  Trainer& operator=(const Trainer&) = delete;

  // The whole run. Throws hf::Error on bad options, unreadable or mismatched checkpoints and non-finite
  // losses or gradients (after logging; the last checkpoint written stays as it was).
  RunOutcome run();

  const RunDir& run_dir() const { return dir_; }
  int64_t step() const { return step_; }          // steps done
  int64_t images_seen() const { return images_; }
  const TrainerOptions& options() const { return opt_; }
  Log& log() { return log_; }

  // The current state as a checkpoint, and writing it as checkpoints/ckpt-<step>.h5 (+ latest.h5, pruning,
  // and the stage's sample grid). Not const: the stage's optimizers() and generators() hand out live objects.
  io::Checkpoint capture();
  std::filesystem::path write_checkpoint();

  // Asks a running loop to stop after the current step, as SIGINT does.
  static void request_stop();

 protected:
  virtual Module& model() = 0;
  virtual const Module& model() const = 0;
  virtual Module* ema_model() { return nullptr; }
  virtual std::vector<std::pair<std::string, Optimizer*>> optimizers() = 0;
  virtual std::vector<std::pair<std::string, Generator*>> generators() = 0;
  virtual SavedState data_cursor() const = 0;
  virtual void restore_data_cursor(const SavedState& s) = 0;
  virtual int64_t epoch() const { return 0; }
  // One optimisation step: forward, check_loss, backward, check_gradients, optimiser step.
  virtual StepResult train_step() = 0;
  // A grid of the current model's samples, [C, H, W] sRGB-encoded in [0, 1], written beside every checkpoint
  // as samples-<kimg>.png (kimg = thousands of images seen); undefined when the stage has no images to show.
  virtual Tensor sample_grid() { return Tensor(); }
  // Called before every checkpoint is captured: a stage refreshes state derived from the model there (the
  // geometry stage's per-class latent statistics).
  virtual void before_checkpoint() {}
  // --init: loads `ck`'s weights (model type already checked). Default: the whole model, names and shapes checked,
  // and the EMA copy from the file's /ema (or the model's weights). A stage whose checkpoints carry optional parts
  // (super-resolution's D) overrides it.
  virtual void init_weights(const std::filesystem::path& file, const io::Checkpoint& ck);

  // hf::Error "step N: loss 'NAME' is nan" unless the (one-element) loss is finite.
  void check_loss(const std::string& name, const Tensor& loss) const;
  // hf::Error "step N: gradient of parameter 'DOTTED.NAME' holds inf at element i" for the first
  // non-finite gradient of m's parameters.
  void check_gradients(const Module& m) const;

 private:
  void open_run();
  // --resume auto|PATH restores a checkpoint, else a new run starts (from --init's weights when given); false when
  // the run had already finished.
  bool resume_or_start();
  bool restore_from(const std::filesystem::path& file);  // false: the run had already finished
  void init_from(const std::filesystem::path& file);
  StepResult checked_step();  // train_step(); a failure is logged with the last good checkpoint and rethrown
  void end_tick(const Tick& tick, int64_t first_step);  // stats.jsonl and the status line
  void trim_stats(int64_t max_step) const;
  void append_stats(const std::vector<std::pair<std::string, double>>& losses, double images_per_s);
  std::vector<std::string> optimizer_param_names(const Optimizer& opt) const;
  double elapsed() const;
  std::string last_checkpoint_note() const;

  TrainerOptions opt_;
  RunDir dir_;
  Log log_;
  int64_t step_ = 0, images_ = 0;
  double elapsed_before_ = 0.0;  // training time of earlier sessions of this run
  std::chrono::steady_clock::time_point started_;
  int64_t last_checkpoint_step_ = -1;
  bool fresh_dir_ = false;  // open_run made the run directory: a start that fails removes it again
  std::filesystem::path last_checkpoint_;
};

}  // namespace hf::train
