#include "experiments/cli/run_verb.h"

#include <CLI/CLI.hpp>

#include "experiments/cli/verbs.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"

namespace hf::cli {

void run_verb(const std::string& what, const std::vector<std::string>& args) {
  CLI::App app{"headforge"};
  app.require_subcommand(1);
  register_generate(app);
  register_retone(app);
  register_edit(app);
  register_render(app);
  register_export(app);
  register_eval(app);
  std::vector<std::string> words{"headforge"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    HF_FAIL(what, ": headforge ", join(args, " "), ": ", e.what());
  }
}

}  // namespace hf::cli
