// The design's verbs whose issue has not landed yet: each has its --help, and on use says which issue brings it
// and exits 1 (never a silent no-op). A verb's row goes when its own file experiments/cli/<verb>.cpp arrives.
#include <string>

#include "experiments/cli/verbs.h"
#include "framework/core/error.h"

namespace hf::cli {

namespace {

struct PendingVerb {
  const char* name;
  const char* description;
  const char* lands_with;
};

constexpr PendingVerb kPending[] = {
    {"experiment", "Reproduce a paper table end to end: table1, table2, table3", "a later evaluation issue"},
};

}  // namespace

void register_pending(CLI::App& app) {
  for (const PendingVerb& v : kPending) {
    CLI::App* sub = app.add_subcommand(v.name, std::string(v.description) + " [not available yet: " + v.lands_with + "]");
    sub->allow_extras();  // whatever arguments it is given, the answer is the same
    const std::string name = v.name, lands = v.lands_with;
    sub->callback([name, lands] { HF_FAIL(name, ": not available yet; it lands with ", lands); });
  }
}

}  // namespace hf::cli
