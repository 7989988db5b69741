// Runs build/headforge as a subprocess (it sits beside the test binary) and captures its exit code, stdout and stderr.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hf::test {

struct CliResult {
  int code = -1;  // the exit status; -1 when it died by a signal
  std::string out, err;
};

inline std::filesystem::path headforge_binary() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path() / "headforge";
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Runs `headforge ARGS` (ARGS as shell words) in working directory cwd.
inline CliResult run_headforge(const std::string& args, const std::filesystem::path& cwd) {
  const auto tmp = std::filesystem::temp_directory_path() / ("hf-cli-" + std::to_string(::getpid()));
  std::filesystem::create_directories(tmp);
  const auto out = tmp / "stdout", err = tmp / "stderr";
  const std::string cmd = "cd '" + cwd.string() + "' && '" + headforge_binary().string() + "' " + args + " >'" +
                          out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  std::filesystem::remove_all(tmp);
  return r;
}

}  // namespace hf::test
