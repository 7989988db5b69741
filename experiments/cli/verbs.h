// The headforge verbs: each file experiments/cli/<verb>.cpp adds its subcommand to the app.
#pragma once
#include <CLI/CLI.hpp>

namespace hf::cli {

void register_demo(CLI::App& app);

}  // namespace hf::cli
