#include "framework/train/run_dir.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

#include "framework/core/error.h"
#include "framework/core/unwritable.h"

namespace hf::train {

namespace fs = std::filesystem;

namespace {

// "ckpt-<digits>.h5" -> step.
std::optional<int64_t> checkpoint_step(const std::string& name) {
  if (name.size() < 9 || name.rfind("ckpt-", 0) != 0 || name.substr(name.size() - 3) != ".h5") return std::nullopt;
  const std::string digits = name.substr(5, name.size() - 8);
  if (digits.empty() || digits.size() > 18 || !std::all_of(digits.begin(), digits.end(), ::isdigit)) return std::nullopt;
  return std::stoll(digits);
}

// "<5 digits>-<name>" -> number.
std::optional<int64_t> run_number(const std::string& entry, const std::string& name) {
  if (entry.size() != 6 + name.size() || entry[5] != '-' || entry.substr(6) != name) return std::nullopt;
  const std::string digits = entry.substr(0, 5);
  if (!std::all_of(digits.begin(), digits.end(), ::isdigit)) return std::nullopt;
  return std::stoll(digits);
}

std::string pid_suffix() { return ".tmp." + std::to_string(::getpid()); }

}  // namespace

fs::path RunDir::checkpoint(int64_t step) const { return checkpoints() / ("ckpt-" + std::to_string(step) + ".h5"); }

std::vector<std::pair<int64_t, fs::path>> RunDir::list_checkpoints() const {
  std::vector<std::pair<int64_t, fs::path>> out;
  std::error_code ec;
  if (!fs::is_directory(checkpoints(), ec)) return out;
  for (const auto& e : fs::directory_iterator(checkpoints(), ec)) {
    if (!e.is_regular_file(ec)) continue;
    if (auto s = checkpoint_step(e.path().filename().string())) out.emplace_back(*s, e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

int RunDir::remove_stale_temps() const {
  int n = 0;
  std::error_code ec;
  if (!fs::is_directory(checkpoints(), ec)) return 0;
  for (const auto& e : fs::directory_iterator(checkpoints(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp.") != std::string::npos) {
      std::error_code rm;
      if (fs::remove(e.path(), rm)) ++n;
    }
  }
  return n;
}

void RunDir::update_latest(const fs::path& ckpt) const {
  const fs::path tmp = checkpoints() / (".latest.h5" + pid_suffix());
  std::error_code ec;
  fs::remove(tmp, ec);
  fs::create_hard_link(ckpt, tmp, ec);
  if (ec) {
    // No hard links here: a full copy, still renamed into place.
    ec.clear();
    fs::copy_file(ckpt, tmp, fs::copy_options::overwrite_existing, ec);
    HF_CHECK(!ec, "run directory ", root_.string(), ": cannot copy ", ckpt.string(), " to ", tmp.string(), " (",
             ec.message(), ")");
  }
  fs::rename(tmp, latest(), ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    HF_FAIL("run directory ", root_.string(), ": cannot rename ", tmp.string(), " to ", latest().string(), " (",
            ec.message(), ")");
  }
  int fd = ::open(checkpoints().c_str(), O_RDONLY | O_DIRECTORY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

std::vector<fs::path> RunDir::prune(int64_t keep_last) const {
  std::vector<fs::path> removed;
  if (keep_last <= 0) return removed;
  auto all = list_checkpoints();
  const int64_t drop = static_cast<int64_t>(all.size()) - keep_last;
  for (int64_t i = 0; i < drop; ++i) {
    std::error_code ec;
    if (fs::remove(all[static_cast<size_t>(i)].second, ec)) removed.push_back(all[static_cast<size_t>(i)].second);
  }
  return removed;
}

fs::path choose_run_dir(const fs::path& out, const fs::path& config_dir, const std::string& stage,
                        const std::string& name, const fs::path& runs_root, bool reuse_latest) {
  if (!out.empty()) return out;
  if (!config_dir.empty()) return config_dir;
  HF_CHECK(!stage.empty() && !name.empty() && name.find('/') == std::string::npos && stage.find('/') == std::string::npos,
           "run directory: the stage ('", stage, "') and run name ('", name, "') must be non-empty and hold no '/'");
  const fs::path parent = runs_root / stage;
  std::error_code ec;
  fs::create_directories(parent, ec);
  HF_CHECK(!ec, "run directory: cannot create ", parent.string(), " (", ec.message(), ")");
  int64_t highest = -1;
  for (const auto& e : fs::directory_iterator(parent, ec))
    if (auto n = run_number(e.path().filename().string(), name)) highest = std::max(highest, *n);
  if (reuse_latest && highest >= 0) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%05lld", static_cast<long long>(highest));
    return parent / (std::string(buf) + "-" + name);
  }
  // Numbers are per folder, not per name: the next one above every numbered entry.
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string entry = e.path().filename().string();
    if (entry.size() > 6 && entry[5] == '-' && std::all_of(entry.begin(), entry.begin() + 5, ::isdigit))
      highest = std::max(highest, static_cast<int64_t>(std::stoll(entry.substr(0, 5))));
  }
  for (int64_t n = highest + 1; n < 100000; ++n) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "%05lld", static_cast<long long>(n));
    const fs::path dir = parent / (std::string(buf) + "-" + name);
    // create_directory is atomic: a concurrent run that took this number makes us try the next.
    if (fs::create_directory(dir, ec)) return dir;
    HF_CHECK(!ec || ec == std::errc::file_exists, "run directory: cannot create ", dir.string(), " (", ec.message(), ")");
  }
  HF_FAIL("run directory: ", parent.string(), " has no free run number left (00000-99999)");
}

std::string git_revision() {
  static const std::string rev = [] {
#ifdef HEADFORGE_SOURCE_ROOT
    const std::string cmd = std::string("git -C '") + HEADFORGE_SOURCE_ROOT + "' rev-parse HEAD 2>/dev/null";
    if (std::FILE* p = ::popen(cmd.c_str(), "r")) {
      char buf[128] = {0};
      std::string out;
      if (std::fgets(buf, sizeof buf, p)) out = buf;
      const int rc = ::pclose(p);
      while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
      if (rc == 0 && out.size() == 40) return out;
    }
#endif
    return std::string("unknown");
  }();
  return rev;
}

void write_file_atomic(const fs::path& file, const std::string& text) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  const fs::path tmp = dir / ("." + file.filename().string() + pid_suffix());
  {
    std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
    os << text;
    os.flush();
    if (!os) {
      const std::string message = with_write_reason("cannot write " + file.string(), dir);
      os.close();
      std::error_code ignore;
      fs::remove(tmp, ignore);
      HF_FAIL(message);
    }
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    HF_FAIL("cannot rename ", tmp.string(), " to ", file.string(), " (", ec.message(), ")");
  }
}

}  // namespace hf::train
