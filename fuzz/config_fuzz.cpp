// libFuzzer target: the config parser with a real schema (the regression stage's: typed sections, enums, lists,
// ranges). Input: YAML text, then optionally a line "%%" followed by one override per line. Every outcome must be a
// loaded config or an hf::Error; anything else (a crash, another exception, a sanitizer report) is a finding.
#include <string>
#include <vector>

#include "experiments/stages/regression_schema.h"
#include "framework/core/error.h"
#include "framework/io/config/training.h"
#include "framework/optim/adam_config.h"
#include "fuzz/fuzz_file.h"

namespace {

hf::TypeRegistry& registry() {
  static hf::TypeRegistry* r = [] {
    auto* reg = new hf::TypeRegistry;
    hf::register_stage("regression", hf::stages::regression_schema(), "the fuzzed stage", *reg);
    reg->add("model", "mlp", hf::stages::mlp_schema());
    hf::register_adam(*reg);
    return reg;
  }();
  return *r;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t split = text.find("\n%%\n");
  const std::string yaml = text.substr(0, split);
  std::vector<std::string> overrides;
  if (split != std::string::npos) {
    size_t at = split + 4;
    while (at <= text.size()) {
      const size_t end = std::min(text.find('\n', at), text.size());
      overrides.push_back(text.substr(at, end - at));
      at = end + 1;
    }
  }
  const auto file = hf::fuzz::write_input("x.yaml", reinterpret_cast<const uint8_t*>(yaml.data()), yaml.size());
  try {
    const hf::Config cfg = hf::Config::load(file, overrides, hf::training_schema(), registry());
    (void)cfg.dump();  // the resolved config must print too
  } catch (const hf::Error&) {
  }
  return 0;
}
