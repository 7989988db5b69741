// headforge: one subcommand per verb. Exit codes: 0 ok; 1 bad input or a failure (hf::Error or any other
// exception, reported as one "headforge: error: ..." message on stderr); 2 a command-line usage error.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <string>

#include "experiments/cli/verbs.h"
#include "framework/core/error.h"

namespace hf::cli {
namespace {
int g_exit_code = 0;
}
void set_exit_code(int code) { g_exit_code = code; }
}  // namespace hf::cli

int main(int argc, char** argv) {
  CLI::App app{"headforge: a C++ deep-learning engine for 3D-head texture generation"};
  app.require_subcommand(1);
  try {
    hf::cli::register_demo(app);
    hf::cli::register_train(app);
    hf::cli::register_info(app);
    hf::cli::register_synth(app);
    hf::cli::register_import(app);
    hf::cli::register_prepare(app);
    hf::cli::register_generate(app);
    hf::cli::register_encode(app);
    hf::cli::register_eval(app);
    hf::cli::register_maps(app);
    hf::cli::register_retone(app);
    hf::cli::register_edit(app);
    hf::cli::register_render(app);
    hf::cli::register_export(app);
    hf::cli::register_experiment(app);
    // CLI11 would answer a mistyped verb with "A subcommand is required"; name the word and the verbs instead.
    if (argc > 1 && argv[1][0] != '-') {
      std::string verbs;
      bool known = false;
      for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
        known = known || sub->check_name(argv[1]);
        verbs += (verbs.empty() ? "" : ", ") + sub->get_name();
      }
      if (!known) {
        std::cerr << "headforge: error: unknown verb '" << argv[1] << "' (expected one of: " << verbs << ")\n";
        return 2;
      }
    }
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::cerr << "headforge: error: " << e.what() << "\nRun with --help for more information.\n";
    return 2;  // a usage error, as argparse reports it
  } catch (const hf::Error& e) {
    std::cerr << "headforge: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "headforge: error: " << e.what() << "\n";
    return 1;
  }
  return hf::cli::g_exit_code;
}
