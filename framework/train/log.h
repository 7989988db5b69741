// Training logs: plain lines in the run's log.txt and on stderr (stdout carries only results), at a level,
// and a status line that is \r-updated in place when stderr is a terminal.
#pragma once
#include <cstdio>
#include <filesystem>
#include <string>

namespace hf::train {

enum class LogLevel { debug = 0, info = 1, warn = 2, error = 3, off = 4 };

// "trace" (as debug), "debug", "info", "warn" (or "warning"), "error", "off"; hf::Error naming the value
// and the choices otherwise.
LogLevel parse_log_level(const std::string& s);
const char* log_level_name(LogLevel l);

class Log {
 public:
  Log();
  ~Log();
  Log(const Log&) = delete;
  Log& operator=(const Log&) = delete;

  // stderr shows messages at `level` and above; quiet: warnings and errors only, and no status line.
  void configure(LogLevel level, bool quiet);
  // Appends every message at `level` and above (info at most) to `file` as well, time-stamped.
  void open_file(const std::filesystem::path& file);
  void close_file();

  void debug(const std::string& msg) { write(LogLevel::debug, msg); }
  void info(const std::string& msg) { write(LogLevel::info, msg); }
  void warn(const std::string& msg) { write(LogLevel::warn, msg); }
  void error(const std::string& msg) { write(LogLevel::error, msg); }
  void write(LogLevel level, const std::string& msg);
  // To log.txt only (an error the caller reports on stderr itself).
  void file_only(LogLevel level, const std::string& msg);

  // A progress line: on a terminal it replaces the previous status line; elsewhere it is an info line.
  // The file always gets it as a plain line.
  void status(const std::string& line);
  // Ends a pending status line (a newline on the terminal).
  void end_status();
  bool tty() const { return tty_; }

 private:
  LogLevel level_ = LogLevel::info;
  bool quiet_ = false;
  bool tty_ = false;
  bool status_pending_ = false;
  std::FILE* file_ = nullptr;
};

}  // namespace hf::train
