// The training loop: the run opened, resumed or started, the steps with their ticks, the final checkpoint.
#include "framework/train/trainer.h"

#include <csignal>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/core/unwritable.h"

namespace hf::train {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void on_stop_signal(int sig) {
  // A second Ctrl-C means "now": the default action (the checkpoint in flight is a temp file, never lost).
  if (g_stop_signal != 0) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_stop_signal = sig;
}

// Installs the SIGINT/SIGTERM handlers for the loop and restores the previous ones after it.
class SignalScope {
 public:
  explicit SignalScope(bool on) : on_(on) {
    g_stop_signal = 0;
    if (!on_) return;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    if (!on_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  bool on_;
  struct sigaction old_int_ {}, old_term_ {};
};

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long long t = static_cast<long long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

std::string format_losses(const std::vector<std::pair<std::string, double>>& losses) {
  std::ostringstream os;
  os.precision(6);
  for (const auto& [n, v] : losses) os << "  " << n << " " << v;
  return os.str();
}

}  // namespace

void Trainer::request_stop() { g_stop_signal = SIGINT; }

Trainer::Trainer(TrainerOptions options) : opt_(std::move(options)), started_(std::chrono::steady_clock::now()) {
  HF_CHECK(opt_.steps >= 1, "train: train.steps must be at least 1, got ", opt_.steps);
  HF_CHECK(opt_.checkpoint_every >= 0, "train: train.checkpoint_every must be >= 0, got ", opt_.checkpoint_every);
  HF_CHECK(opt_.keep_last >= 0, "train: train.keep_last must be >= 0, got ", opt_.keep_last);
  HF_CHECK(opt_.tick_every >= 1, "train: the tick interval must be at least 1, got ", opt_.tick_every);
  HF_CHECK(opt_.resume.empty() || opt_.init.empty(), "train: --resume and --init exclude each other (--init starts a new "
           "run from another run's weights; --resume continues this one)");
  log_.configure(opt_.log_level, opt_.quiet);
}

double Trainer::elapsed() const {
  return elapsed_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
}

std::string Trainer::last_checkpoint_note() const {
  return last_checkpoint_.empty() ? std::string("no checkpoint was written") :
                                    "the last good checkpoint is " + last_checkpoint_.string();
}

void Trainer::open_run() {
  fs::path resume_dir;
  if (!opt_.resume.empty() && opt_.resume != "auto" && opt_.out.empty() && opt_.config_dir.empty()) {
    // --resume PATH continues the run that holds PATH (<run>/checkpoints/<file>) when it is one.
    const fs::path p = fs::absolute(opt_.resume);
    if (p.parent_path().filename() == "checkpoints") resume_dir = p.parent_path().parent_path();
  }
  const fs::path given = !resume_dir.empty() ? resume_dir : !opt_.out.empty() ? fs::path(opt_.out) : opt_.config_dir;
  std::error_code ec;
  const bool existed = !given.empty() && fs::exists(given, ec);
  const fs::path root = !resume_dir.empty()
                            ? resume_dir
                            : choose_run_dir(opt_.out, opt_.config_dir, opt_.stage, opt_.name, opt_.runs_root,
                                             opt_.resume == "auto");
  // A numbered folder is fresh when choose_run_dir has just made it (empty); a given one when it did not exist.
  fresh_dir_ = given.empty() ? fs::is_empty(root, ec) : !existed;
  dir_ = RunDir(root);
  fs::create_directories(dir_.checkpoints(), ec);
  HF_CHECK(!ec, "train: cannot create the run directory ", dir_.checkpoints().string(), " (", ec.message(), ")");
  log_.open_file(dir_.log());
}

void Trainer::trim_stats(int64_t max_step) const {
  std::ifstream is(dir_.stats());
  if (!is) return;
  std::string line, kept;
  bool dropped = false;
  while (std::getline(is, line)) {
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded() && j.is_object() && j.contains("step") && j["step"].is_number_integer() &&
        j["step"].get<int64_t>() <= max_step) {
      kept += line + "\n";
    } else {
      dropped = true;
    }
  }
  is.close();
  // Ticks past the checkpoint (or a line cut by a kill) belong to the lost part of the run.
  if (dropped) write_file_atomic(dir_.stats(), kept);
}

void Trainer::append_stats(const std::vector<std::pair<std::string, double>>& losses, double images_per_s) {
  nlohmann::json j;
  j["step"] = step_;
  j["images_seen"] = images_;
  j["epoch"] = epoch();
  nlohmann::json l = nlohmann::json::object();
  for (const auto& [n, v] : losses) l[n] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  j["losses"] = l;
  j["images_per_s"] = images_per_s;
  j["time_s"] = elapsed();
  j["timestamp"] = static_cast<int64_t>(std::time(nullptr));
  std::FILE* f = std::fopen(dir_.stats().c_str(), "a");
  HF_CHECK(f, with_write_reason("train: cannot append to " + dir_.stats().string(), dir_.root()));
  const std::string s = j.dump() + "\n";
  const bool written = std::fwrite(s.data(), 1, s.size(), f) == s.size();
  if ((std::fclose(f) != 0) | !written)  // both run: the file is closed either way
    HF_FAIL(with_write_reason("train: cannot append to " + dir_.stats().string(), dir_.root()), "; stopping (",
            last_checkpoint_note(), ")");
}

void Trainer::check_loss(const std::string& name, const Tensor& loss) const {
  HF_CHECK(loss.defined() && loss.numel() == 1, opt_.stage, ": step ", step_ + 1, ": loss '", name,
           "' should be one value, got ", loss.describe());
  const double v = loss.item();
  HF_CHECK(std::isfinite(v), opt_.stage, ": step ", step_ + 1, ": loss '", name, "' is ", v);
}

void Trainer::check_gradients(const Module& m) const {
  for (const auto& [name, p] : m.named_parameters()) {
    Tensor g = p.grad();
    if (!g.defined()) continue;
    Tensor c = g.is_contiguous() ? g : g.contiguous_copy();
    dispatch_float(c.dtype(), "check_gradients", [&]<typename T>() {
      const T* d = c.data<T>();
      const int64_t n = c.numel();
      for (int64_t i = 0; i < n; ++i)
        if (!std::isfinite(d[i]))
          HF_FAIL(opt_.stage, ": step ", step_ + 1, ": gradient of parameter '", name, "' ", c.describe(), " holds ",
                  static_cast<double>(d[i]), " at element ", i);
    });
  }
}

bool Trainer::resume_or_start() {
  bool resumed = false;
  if (opt_.resume == "auto") {
    const int stale = dir_.remove_stale_temps();
    if (stale > 0) log_.info(opt_.stage + ": removed " + std::to_string(stale) + " unfinished checkpoint temp file(s)");
    auto all = dir_.list_checkpoints();
    // The newest checkpoint that loads; an unreadable one (a disk fault) falls back to the one before.
    for (auto it = all.rbegin(); it != all.rend(); ++it) {
      try {
        if (!restore_from(it->second)) {
          log_.info(opt_.stage + ": run " + dir_.root().string() + " already finished at step " +
                    std::to_string(step_) + " (train.steps = " + std::to_string(opt_.steps) + "); nothing to do");
          return false;
        }
        resumed = true;
        break;
      } catch (const Error& e) {
        if (std::next(it) == all.rend()) throw;
        log_.warn(std::string(e.what()) + "; trying the checkpoint before it");
      }
    }
    if (!resumed) log_.info(opt_.stage + ": no checkpoint in " + dir_.root().string() + "; starting a new run");
  } else if (!opt_.resume.empty()) {
    if (!restore_from(opt_.resume)) {
      log_.info(opt_.stage + ": " + opt_.resume + " is at step " + std::to_string(step_) + ", train.steps is " +
                std::to_string(opt_.steps) + ": the run already finished; nothing to do");
      return false;
    }
    resumed = true;
  } else {
    auto existing = dir_.list_checkpoints();
    HF_CHECK(existing.empty(), "train: run directory ", dir_.root().string(), " already holds checkpoints (newest ",
             existing.empty() ? std::string() : existing.back().second.filename().string(),
             "): continue it with --resume auto, or choose another --out");
    if (!opt_.init.empty()) init_from(opt_.init);
  }
  if (resumed) {
    trim_stats(step_);
  } else {
    std::error_code ec;
    fs::remove(dir_.stats(), ec);
    log_.info(opt_.stage + ": run " + dir_.root().string() + ", " + std::to_string(opt_.steps) + " steps");
  }
  return true;
}

StepResult Trainer::checked_step() {
  try {
    return train_step();
  } catch (const Error& e) {
    log_.end_status();
    const std::string msg = std::string(e.what()) + "; stopping (" + last_checkpoint_note() + ")";
    log_.file_only(LogLevel::error, msg);  // stderr gets it from whoever catches the throw
    log_.close_file();
    throw Error(msg);
  }
}

void Trainer::end_tick(const Tick& tick, int64_t first_step) {
  append_stats(tick.losses, tick.images_per_s);
  const double per_step =
      std::chrono::duration<double>(tick.end - started_).count() / static_cast<double>(step_ - first_step);
  char head[96];
  std::snprintf(head, sizeof head, "%s step %lld/%lld", opt_.stage.c_str(), static_cast<long long>(step_),
                static_cast<long long>(opt_.steps));
  char rate[64];
  std::snprintf(rate, sizeof rate, "  %.1f img/s", tick.images_per_s);
  log_.status(head + format_losses(tick.losses) + rate + "  ETA " +
              format_duration(per_step * static_cast<double>(opt_.steps - step_)));
}

RunOutcome Trainer::run() {
  open_run();
  try {
    if (!resume_or_start()) return RunOutcome::already_finished;
  } catch (...) {
    // A bad --init or --resume file: nothing started, so nothing of this attempt stays behind.
    if (fresh_dir_) {
      log_.close_file();
      std::error_code ec;
      fs::remove_all(dir_.root(), ec);
    }
    throw;
  }
  write_file_atomic(dir_.config(), "# headforge " + opt_.stage + " run\n# git revision: " + git_revision() + "\n" +
                                       opt_.config_yaml + (opt_.config_yaml.empty() || opt_.config_yaml.back() == '\n' ? "" : "\n"));

  SignalScope signals(opt_.handle_signals);
  started_ = std::chrono::steady_clock::now();
  const int64_t first_step = step_;
  TickAccumulator tick;
  while (step_ < opt_.steps && g_stop_signal == 0) {
    const StepResult r = checked_step();
    ++step_;
    images_ += r.images;
    tick.add(r.losses, r.images);
    if (step_ % opt_.tick_every == 0 || step_ == opt_.steps) end_tick(tick.finish(), first_step);
    if (opt_.checkpoint_every > 0 && step_ % opt_.checkpoint_every == 0) write_checkpoint();
  }
  log_.end_status();
  // A final checkpoint whatever checkpoint_every is (unless this very step was just saved).
  if (last_checkpoint_step_ != step_ || last_checkpoint_ != dir_.checkpoint(step_)) write_checkpoint();
  if (g_stop_signal != 0 && step_ < opt_.steps) {
    log_.warn(opt_.stage + ": stopped by signal " + std::to_string(static_cast<int>(g_stop_signal)) + " at step " +
              std::to_string(step_) + "; checkpoint " + last_checkpoint_.string() + "; continue with --resume auto");
    return RunOutcome::interrupted;
  }
  log_.info(opt_.stage + ": finished at step " + std::to_string(step_) + "; checkpoint " + last_checkpoint_.string());
  return RunOutcome::finished;
}

}  // namespace hf::train
