// A training run's folder: config.yaml (the resolved config and the git revision), log.txt, stats.jsonl (one
// JSON object per tick) and checkpoints/ (ckpt-<step>.h5, latest.h5). Layout in the README ("Run directory").
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace hf::train {

class RunDir {
 public:
  RunDir() = default;
  explicit RunDir(std::filesystem::path root) : root_(std::move(root)) {}

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path config() const { return root_ / "config.yaml"; }
  std::filesystem::path log() const { return root_ / "log.txt"; }
  std::filesystem::path stats() const { return root_ / "stats.jsonl"; }
  std::filesystem::path checkpoints() const { return root_ / "checkpoints"; }
  std::filesystem::path checkpoint(int64_t step) const;  // checkpoints/ckpt-<step>.h5
  std::filesystem::path latest() const { return checkpoints() / "latest.h5"; }

  // The complete checkpoints (ckpt-<step>.h5; temp files are hidden and ignored), by increasing step.
  std::vector<std::pair<int64_t, std::filesystem::path>> list_checkpoints() const;
  // Removes temp files a killed checkpoint write left behind; returns how many.
  int remove_stale_temps() const;
  // Points latest.h5 at `ckpt` atomically (a hard link under a temp name renamed over latest.h5; a copy
  // through a temp file where links are not supported).
  void update_latest(const std::filesystem::path& ckpt) const;
  // Deletes all but the newest `keep_last` ckpt-<step>.h5 (keep_last <= 0 keeps all); returns the deleted.
  std::vector<std::filesystem::path> prune(int64_t keep_last) const;

 private:
  std::filesystem::path root_;
};

// The run directory: `out` if given, else `config_dir` (run.dir) if given, else the next free
// `<runs_root>/<stage>/<NNNNN>-<name>/` (created, so two runs never share a number). With
// `reuse_latest`, the numbered case takes the highest-numbered existing folder of that name instead
// (for --resume auto), and creates a new one only when there is none.
std::filesystem::path choose_run_dir(const std::filesystem::path& out, const std::filesystem::path& config_dir,
                                     const std::string& stage, const std::string& name,
                                     const std::filesystem::path& runs_root = "runs", bool reuse_latest = false);

// `git rev-parse HEAD` of the source tree this binary was built from, or "unknown".
std::string git_revision();

// Writes `text` to `file` through a temp file in the same folder and a rename.
void write_file_atomic(const std::filesystem::path& file, const std::string& text);

}  // namespace hf::train
