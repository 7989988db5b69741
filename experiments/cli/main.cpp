// headforge: one subcommand per verb. A failure (hf::Error or any other exception) ends as one
// "headforge: error: ..." line on stderr with exit code 1; a command-line usage error exits with 2.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "experiments/cli/verbs.h"
#include "framework/core/error.h"

int main(int argc, char** argv) {
  CLI::App app{"headforge: a C++ deep-learning engine for 3D-head texture generation"};
  app.require_subcommand(1);
  try {
    hf::cli::register_demo(app);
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
  return 0;
}
