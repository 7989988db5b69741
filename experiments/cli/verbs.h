// The headforge verbs: each file experiments/cli/<verb>.cpp adds its subcommand to the app.
#pragma once
#include <CLI/CLI.hpp>

namespace hf::cli {

void register_demo(CLI::App& app);
void register_train(CLI::App& app);
void register_info(CLI::App& app);
void register_synth(CLI::App& app);
void register_import(CLI::App& app);
void register_prepare(CLI::App& app);
void register_generate(CLI::App& app);
void register_encode(CLI::App& app);
void register_eval(CLI::App& app);
void register_maps(CLI::App& app);
void register_retone(CLI::App& app);
void register_edit(CLI::App& app);
void register_render(CLI::App& app);
void register_export(CLI::App& app);
void register_maps_upscale(CLI::App& maps);  // maps_upscale.cpp
void register_experiment(CLI::App& app);

// The exit code a verb's callback asks for (main returns it; 0 unless set). Errors are thrown, not set.
void set_exit_code(int code);

}  // namespace hf::cli
