#include "framework/train/log.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>

#include "framework/core/error.h"

namespace hf::train {

LogLevel parse_log_level(const std::string& s) {
  if (s == "debug" || s == "trace") return LogLevel::debug;
  if (s == "info") return LogLevel::info;
  if (s == "warn" || s == "warning") return LogLevel::warn;
  if (s == "error") return LogLevel::error;
  if (s == "off") return LogLevel::off;
  HF_FAIL("--log-level: unknown level '", s, "' (expected trace, debug, info, warn, error or off)");
}

const char* log_level_name(LogLevel l) {
  switch (l) {
    case LogLevel::debug: return "debug";
    case LogLevel::info: return "info";
    case LogLevel::warn: return "warn";
    case LogLevel::error: return "error";
    case LogLevel::off: return "off";
  }
  return "?";
}

namespace {
std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}
}  // namespace

Log::Log() : tty_(::isatty(STDERR_FILENO) == 1) {}

Log::~Log() {
  end_status();
  close_file();
}

void Log::configure(LogLevel level, bool quiet) {
  level_ = level;
  quiet_ = quiet;
}

void Log::open_file(const std::filesystem::path& file) {
  close_file();
  file_ = std::fopen(file.c_str(), "a");
  HF_CHECK(file_, "log: cannot open ", file.string(), " for appending (", std::strerror(errno), ")");
}

void Log::close_file() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
}

void Log::file_only(LogLevel level, const std::string& msg) {
  const LogLevel file_level = level_ < LogLevel::info ? level_ : LogLevel::info;
  if (file_ && level >= file_level) {
    std::fprintf(file_, "%s %-5s %s\n", utc_now().c_str(), log_level_name(level), msg.c_str());
    std::fflush(file_);
  }
}

void Log::write(LogLevel level, const std::string& msg) {
  file_only(level, msg);
  const bool show = quiet_ ? level >= LogLevel::warn : level >= level_;
  if (!show) return;
  end_status();
  if (level >= LogLevel::warn)
    std::fprintf(stderr, "%s: %s\n", log_level_name(level), msg.c_str());
  else
    std::fprintf(stderr, "%s\n", msg.c_str());
  std::fflush(stderr);
}

void Log::status(const std::string& line) {
  if (!tty_) {
    write(LogLevel::info, line);
    return;
  }
  if (file_) {
    std::fprintf(file_, "%s %-5s %s\n", utc_now().c_str(), "info", line.c_str());
    std::fflush(file_);
  }
  if (quiet_ || level_ > LogLevel::info) return;
  std::fprintf(stderr, "\r\033[K%s", line.c_str());
  std::fflush(stderr);
  status_pending_ = true;
}

void Log::end_status() {
  if (!status_pending_) return;
  std::fprintf(stderr, "\n");
  std::fflush(stderr);
  status_pending_ = false;
}

}  // namespace hf::train
