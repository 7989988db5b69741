// The resolved config as YAML (run directories record it; it loads again to the same values).
#include <yaml-cpp/yaml.h>

#include "framework/io/config/config.h"
#include "framework/io/config/config_internal.h"

namespace hf {

using namespace config_internal;

namespace {
// Scalars that YAML would read back as null (or that are empty) are quoted so a string stays a string.
void emit_scalar(YAML::Emitter& e, KeyType type, const std::string& s) {
  const bool textual = type == KeyType::String || type == KeyType::Path || type == KeyType::Enum ||
                       type == KeyType::StringList;
  if (textual && (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL")) e << YAML::DoubleQuoted;
  e << s;
}

struct DumpChild;

struct DumpNode {
  std::vector<DumpChild> children;  // not pairs: clang rejects a std::pair of the incomplete DumpNode here
  const KeySpec* spec = nullptr;
  const Checked* value = nullptr;
  DumpNode& child(const std::string& k);
};

struct DumpChild {
  std::string first;
  DumpNode second;
};

DumpNode& DumpNode::child(const std::string& k) {
  for (auto& [name, node] : children)
    if (name == k) return node;
  children.push_back(DumpChild{k, DumpNode{}});
  return children.back().second;
}

void emit(YAML::Emitter& e, const DumpNode& n) {
  if (n.spec) {
    if (!is_list(n.spec->type)) return emit_scalar(e, n.spec->type, n.value->scalar);
    e << YAML::Flow << YAML::BeginSeq;
    for (const auto& item : n.value->items) emit_scalar(e, n.spec->type, item);
    e << YAML::EndSeq;
    return;
  }
  e << YAML::BeginMap;
  for (const auto& [k, child] : n.children) {
    e << YAML::Key << k << YAML::Value;
    emit(e, child);
  }
  e << YAML::EndMap;
}
}  // namespace

std::string Config::dump() const {
  DumpNode root;
  const size_t skip = prefix_.empty() ? 0 : prefix_.size() + 1;
  for (const auto& k : keys()) {
    DumpNode* n = &root;
    for (const auto& part : split_dotted(k.key.substr(skip))) n = &n->child(part);
    n->spec = &data().flat.keys[data().flat.index.at(k.key)];
    n->value = &data().values.at(k.key);
  }
  YAML::Emitter e;
  emit(e, root);
  return std::string(e.c_str()) + "\n";
}

}  // namespace hf
