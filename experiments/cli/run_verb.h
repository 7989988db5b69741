// Runs a headforge verb inside this process, as `headforge ARGS...` would: the demo and the table experiments are
// what a user would type, step by step, and say which step failed.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace hf::cli {

// `what` names the caller in errors ("demo", "experiment table1"). A usage error is an hf::Error naming the command.
void run_verb(const std::string& what, const std::vector<std::string>& args);

}  // namespace hf::cli
