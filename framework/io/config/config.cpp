// Config loading: YAML -> a tree that remembers each value's file and line, includes merged, overrides applied,
// `type:` keys resolved into one flat list of declared keys, then every value checked and normalised.
#include "framework/io/config/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "framework/core/error.h"

namespace hf {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------------------------
// Key declarations

const char* key_type_name(KeyType type) {
  switch (type) {
    case KeyType::Int: return "int";
    case KeyType::Float: return "float";
    case KeyType::Bool: return "bool";
    case KeyType::String: return "string";
    case KeyType::Path: return "path";
    case KeyType::Enum: return "enum";
    case KeyType::IntList: return "list<int>";
    case KeyType::FloatList: return "list<float>";
    case KeyType::StringList: return "list<string>";
  }
  return "?";
}

namespace {

// Shortest text that reads back as the same double, always with a '.' or an exponent so it stays a float.
std::string format_double(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string format_number(double v) {
  if (std::floor(v) == v && std::fabs(v) < 1e15) return std::to_string(static_cast<int64_t>(v));
  return format_double(v);
}

template <typename T, typename F>
std::string flow_list(const std::vector<T>& items, F&& fmt) {
  std::string s = "[";
  for (size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + fmt(items[i]);
  return s + "]";
}

bool is_list(KeyType t) { return t == KeyType::IntList || t == KeyType::FloatList || t == KeyType::StringList; }

}  // namespace

KeySpec KeySpec::integer(std::string key, std::optional<int64_t> def, std::string help) {
  KeySpec s{.key = std::move(key), .type = KeyType::Int, .help = std::move(help)};
  if (def) s.default_value = std::to_string(*def);
  return s;
}
KeySpec KeySpec::number(std::string key, std::optional<double> def, std::string help) {
  KeySpec s{.key = std::move(key), .type = KeyType::Float, .help = std::move(help)};
  if (def) s.default_value = format_double(*def);
  return s;
}
KeySpec KeySpec::boolean(std::string key, std::optional<bool> def, std::string help) {
  KeySpec s{.key = std::move(key), .type = KeyType::Bool, .help = std::move(help)};
  if (def) s.default_value = *def ? "true" : "false";
  return s;
}
KeySpec KeySpec::string(std::string key, std::optional<std::string> def, std::string help) {
  return KeySpec{.key = std::move(key), .type = KeyType::String, .default_value = std::move(def), .help = std::move(help)};
}
KeySpec KeySpec::path(std::string key, std::optional<std::string> def, std::string help) {
  return KeySpec{.key = std::move(key), .type = KeyType::Path, .default_value = std::move(def), .help = std::move(help)};
}
KeySpec KeySpec::one_of(std::string key, std::vector<std::string> choices, std::optional<std::string> def,
                        std::string help) {
  return KeySpec{.key = std::move(key), .type = KeyType::Enum, .default_value = std::move(def),
                 .choices = std::move(choices), .help = std::move(help)};
}
KeySpec KeySpec::int_list(std::string key, std::optional<std::vector<int64_t>> def, std::string help) {
  KeySpec s{.key = std::move(key), .type = KeyType::IntList, .help = std::move(help)};
  if (def) s.default_value = flow_list(*def, [](int64_t v) { return std::to_string(v); });
  return s;
}
KeySpec KeySpec::float_list(std::string key, std::optional<std::vector<double>> def, std::string help) {
  KeySpec s{.key = std::move(key), .type = KeyType::FloatList, .help = std::move(help)};
  if (def) s.default_value = flow_list(*def, format_double);
  return s;
}
KeySpec KeySpec::string_list(std::string key, std::optional<std::vector<std::string>> def, std::string help) {
  KeySpec s{.key = std::move(key), .type = KeyType::StringList, .help = std::move(help)};
  if (def) {
    YAML::Emitter e;
    e << YAML::Flow << *def;
    s.default_value = e.c_str();
  }
  return s;
}

KeySpec& KeySpec::at_least(double v) { min = v; min_exclusive = false; return *this; }
KeySpec& KeySpec::above(double v) { min = v; min_exclusive = true; return *this; }
KeySpec& KeySpec::at_most(double v) { max = v; max_exclusive = false; return *this; }
KeySpec& KeySpec::below(double v) { max = v; max_exclusive = true; return *this; }
KeySpec& KeySpec::items_at_least(int64_t n) { min_items = n; return *this; }
KeySpec& KeySpec::stem_default() { default_is_file_stem = true; return *this; }

namespace {
std::string number_range(const KeySpec& k) {
  if (k.min && k.max) {
    return std::string(k.min_exclusive ? "(" : "[") + format_number(*k.min) + ", " + format_number(*k.max) +
           (k.max_exclusive ? ")" : "]");
  }
  if (k.min) return std::string(k.min_exclusive ? "> " : ">= ") + format_number(*k.min);
  if (k.max) return std::string(k.max_exclusive ? "< " : "<= ") + format_number(*k.max);
  return "";
}
}  // namespace

std::string KeySpec::range_text() const {
  if (type == KeyType::Enum) {
    std::string s;
    for (size_t i = 0; i < choices.size(); ++i) s += (i ? "|" : "") + choices[i];
    return s;
  }
  const std::string r = number_range(*this);
  if (is_list(type) && min_items > 0) return (r.empty() ? "" : r + ", ") + std::to_string(min_items) + "+ items";
  return r;
}

std::string KeySpec::expectation() const {
  const std::string range = type == KeyType::Enum ? range_text() : number_range(*this);
  auto ranged = [&](std::string what) {
    if (range.empty()) return what;
    return what + (range[0] == '[' || range[0] == '(' ? " in " : " ") + range;
  };
  switch (type) {
    case KeyType::Int: return ranged("an integer");
    case KeyType::Float: return ranged("a number");
    case KeyType::Bool: return "true or false";
    case KeyType::String: return "a string";
    case KeyType::Path: return "a path";
    case KeyType::Enum: return "one of " + range;
    case KeyType::IntList:
    case KeyType::FloatList:
    case KeyType::StringList: {
      std::string items = type == KeyType::IntList ? "integers" : type == KeyType::FloatList ? "numbers" : "strings";
      std::string count = min_items > 0 ? "at least " + std::to_string(min_items) + " " : "";
      return ranged("a list of " + count + items);
    }
  }
  return "?";
}

std::string KeySpec::default_text() const {
  if (default_is_file_stem) return "<config file stem>";
  if (!default_value) return "(required)";
  if (default_value->empty()) return "\"\"";
  return *default_value;
}

Schema& Schema::add(KeySpec spec) {
  entries_.emplace_back(std::move(spec));
  return *this;
}
Schema& Schema::add(TypedSection section) {
  entries_.emplace_back(std::move(section));
  return *this;
}
Schema& Schema::add(KeyCheck check) {
  entries_.emplace_back(std::move(check));
  return *this;
}
Schema& Schema::add(const Schema& other) {
  entries_.insert(entries_.end(), other.entries_.begin(), other.entries_.end());
  return *this;
}

TypeRegistry& TypeRegistry::global() {
  static TypeRegistry registry;
  return registry;
}
void TypeRegistry::add(const std::string& kind, const std::string& name, Schema schema, std::string help) {
  kinds_[kind][name] = Entry{std::move(schema), std::move(help)};
}
const Schema* TypeRegistry::find(const std::string& kind, const std::string& name) const {
  auto k = kinds_.find(kind);
  if (k == kinds_.end()) return nullptr;
  auto n = k->second.find(name);
  return n == k->second.end() ? nullptr : &n->second.schema;
}
std::vector<std::string> TypeRegistry::names(const std::string& kind) const {
  std::vector<std::string> out;
  auto k = kinds_.find(kind);
  if (k != kinds_.end())
    for (const auto& [name, entry] : k->second) out.push_back(name);
  return out;
}
std::string TypeRegistry::help(const std::string& kind, const std::string& name) const {
  auto k = kinds_.find(kind);
  if (k == kinds_.end()) return "";
  auto n = k->second.find(name);
  return n == k->second.end() ? "" : n->second.help;
}

std::string ConfigOrigin::where() const { return line > 0 ? source + ":" + std::to_string(line) : source; }

// ---------------------------------------------------------------------------------------------------------------
// The raw tree: YAML values that remember where they came from

namespace {

struct Value {
  enum class Kind { Null, Scalar, Seq, Map } kind = Kind::Null;
  std::string scalar;
  std::vector<Value> items;                         // Seq
  std::vector<std::pair<std::string, Value>> map;  // Map, in file order
  ConfigOrigin origin;

  Value* find(const std::string& key) {
    for (auto& [k, v] : map)
      if (k == key) return &v;
    return nullptr;
  }
  const Value* find(const std::string& key) const { return const_cast<Value*>(this)->find(key); }
  void set(const std::string& key, Value v) {
    if (Value* old = find(key)) *old = std::move(v);
    else map.emplace_back(key, std::move(v));
  }
};

std::string join(const std::string& prefix, const std::string& key) {
  if (prefix.empty()) return key;
  if (key.empty()) return prefix;
  return prefix + "." + key;
}

std::vector<std::string> split_dotted(std::string_view key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    size_t dot = key.find('.', start);
    parts.emplace_back(key.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

const Value* find_path(const Value& root, const std::string& dotted) {
  if (dotted.empty()) return &root;
  const Value* v = &root;
  for (const auto& part : split_dotted(dotted)) {
    if (v->kind != Value::Kind::Map) return nullptr;
    v = v->find(part);
    if (!v) return nullptr;
  }
  return v;
}

// How a wrong value is shown in a message.
std::string describe(const Value& v) {
  switch (v.kind) {
    case Value::Kind::Null: return "nothing";
    case Value::Kind::Scalar: return "\"" + v.scalar + "\"";
    case Value::Kind::Seq: return "a list";
    case Value::Kind::Map: return "a map";
  }
  return "?";
}

// YAML node -> Value; keys must be plain names without dots, each at most once per map.
Value from_yaml(const YAML::Node& node, const std::string& source, const std::string& path) {
  Value v;
  v.origin = {source, node.Mark().line >= 0 ? node.Mark().line + 1 : 0};
  if (!node.IsDefined() || node.IsNull()) return v;
  if (node.IsScalar()) {
    v.kind = Value::Kind::Scalar;
    v.scalar = node.Scalar();
  } else if (node.IsSequence()) {
    v.kind = Value::Kind::Seq;
    for (const auto& item : node) v.items.push_back(from_yaml(item, source, path));
  } else if (node.IsMap()) {
    v.kind = Value::Kind::Map;
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      const int line = kv.first.Mark().line + 1;
      const std::string where = ConfigOrigin{source, line}.where();
      HF_CHECK(kv.first.IsScalar() && !kv.first.Scalar().empty(), where, ": ", path.empty() ? "" : path + ": ",
               "expected a plain key name");
      const std::string key = kv.first.Scalar();
      const std::string full = join(path, key);
      HF_CHECK(key.find('.') == std::string::npos, where, ": ", full,
               ": key names may not contain '.' (write nested maps instead)");
      auto [it, fresh] = first_line.emplace(key, line);
      HF_CHECK(fresh, where, ": ", full, ": duplicate key (first given at line ", it->second, ")");
      Value child = from_yaml(kv.second, source, full);
      // A key with an empty value sits on the key's line, not the next one.
      if (child.kind == Value::Kind::Null || child.kind == Value::Kind::Map) child.origin.line = line;
      v.map.emplace_back(key, std::move(child));
    }
  }
  return v;
}

// Recursive merge: maps merge key by key, anything else replaces.
void merge_into(Value& dst, Value src) {
  if (dst.kind == Value::Kind::Map && src.kind == Value::Kind::Null) return;  // an empty `train:` keeps the layers'
  if (dst.kind == Value::Kind::Map && src.kind == Value::Kind::Map) {
    for (auto& [k, v] : src.map) {
      if (Value* old = dst.find(k)) merge_into(*old, std::move(v));
      else dst.map.emplace_back(k, std::move(v));
    }
    dst.origin = src.origin;
    return;
  }
  dst = std::move(src);
}

std::string read_text(const fs::path& file, const std::string& where_from) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(file, ec), where_from, "config file '", file.string(), "' not found");
  std::ifstream in(file, std::ios::binary);
  HF_CHECK(in, where_from, "cannot read config file '", file.string(), "'");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// Loads one file and the layers it includes (depth first), merged in order, the file itself last.
Value load_layers(const fs::path& file, std::vector<fs::path>& stack, const std::string& where_from) {
  const std::string name = file.lexically_normal().string();
  const std::string text = read_text(file, where_from);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    HF_FAIL(ConfigOrigin{name, e.mark.line >= 0 ? e.mark.line + 1 : 0}.where(), ": YAML syntax error: ", e.msg);
  }
  Value own = from_yaml(doc, name, "");
  if (own.kind == Value::Kind::Null) {
    own.kind = Value::Kind::Map;
    own.origin = {name, 1};
  }
  HF_CHECK(own.kind == Value::Kind::Map, own.origin.where(), ": expected a map of keys at the top level, got ",
           describe(own));

  Value merged;
  merged.kind = Value::Kind::Map;
  merged.origin = {name, 1};
  auto defaults = std::find_if(own.map.begin(), own.map.end(), [](const auto& kv) { return kv.first == "defaults"; });
  if (defaults != own.map.end()) {
    Value includes = std::move(defaults->second);
    own.map.erase(defaults);
    if (includes.kind == Value::Kind::Scalar) {  // a single include may be written without the list
      Value single = includes;
      includes.kind = Value::Kind::Seq;
      includes.items = {std::move(single)};
    }
    HF_CHECK(includes.kind == Value::Kind::Seq || includes.kind == Value::Kind::Null, includes.origin.where(),
             ": defaults: expected a list of config files to include, got ", describe(includes));
    const fs::path canonical = fs::weakly_canonical(file);
    stack.push_back(canonical);
    for (const Value& inc : includes.items) {
      HF_CHECK(inc.kind == Value::Kind::Scalar && !inc.scalar.empty(), inc.origin.where(),
               ": defaults: expected a config file name, got ", describe(inc));
      fs::path target = fs::path(inc.scalar).is_absolute() ? fs::path(inc.scalar) : file.parent_path() / inc.scalar;
      std::error_code ec;
      HF_CHECK(fs::is_regular_file(target, ec), inc.origin.where(), ": defaults: included file '", inc.scalar,
               "' not found (looked for ", target.lexically_normal().string(), ")");
      const fs::path target_canonical = fs::weakly_canonical(target);
      auto cycle = std::find(stack.begin(), stack.end(), target_canonical);
      if (cycle != stack.end()) {
        std::string chain;
        for (auto it = cycle; it != stack.end(); ++it) chain += it->filename().string() + " -> ";
        HF_FAIL(inc.origin.where(), ": defaults: include cycle: ", chain, target_canonical.filename().string());
      }
      merge_into(merged, load_layers(target, stack, inc.origin.where() + ": defaults: "));
    }
    stack.pop_back();
  }
  merge_into(merged, std::move(own));
  return merged;
}

// "a.b.c=value": value parsed as YAML (a scalar or a flow list), set at the dotted key, sections created as needed.
void apply_override(Value& root, const std::string& text) {
  const std::string where = "override '" + text + "'";
  const size_t eq = text.find('=');
  HF_CHECK(eq != std::string::npos, where, ": expected KEY=VALUE with a dotted key, e.g. train.steps=300");
  const std::string key = text.substr(0, eq);
  const auto parts = split_dotted(key);
  for (const auto& p : parts)
    HF_CHECK(!p.empty() && p.find_first_of(" \t") == std::string::npos, where, ": '", key,
             "' is not a dotted key (e.g. train.steps)");
  YAML::Node node;
  try {
    node = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    HF_FAIL(where, ": ", key, ": bad value (", e.msg, "); expected a YAML scalar or a flow list such as [1, 2]");
  }
  Value value;
  try {
    value = from_yaml(node, where, key);
  } catch (const Error&) {
    HF_FAIL(where, ": ", key, ": bad value (a map key is not a plain name)");
  }
  auto set_origin = [&](auto& self, Value& v) -> void {
    v.origin = {where, 0};
    for (auto& item : v.items) self(self, item);
    for (auto& [k, child] : v.map) self(self, child);
  };
  set_origin(set_origin, value);

  Value* at = &root;
  std::string path;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    path = join(path, parts[i]);
    Value* next = at->find(parts[i]);
    if (!next) {
      at->map.emplace_back(parts[i], Value{});
      next = &at->map.back().second;
      next->kind = Value::Kind::Map;
      next->origin = {where, 0};
    } else if (next->kind == Value::Kind::Null) {
      next->kind = Value::Kind::Map;
    }
    HF_CHECK(next->kind == Value::Kind::Map, where, ": ", path, " is a value (", describe(*next), " from ",
             next->origin.where(), "), not a section");
    at = next;
  }
  at->set(parts.back(), std::move(value));
}

Value load_tree(const fs::path& file, const std::vector<std::string>& overrides) {
  std::vector<fs::path> stack;
  Value root = load_layers(file, stack, "");
  for (const auto& o : overrides) apply_override(root, o);
  return root;
}

// ---------------------------------------------------------------------------------------------------------------
// Types resolved: one flat list of declared keys with full dotted names

struct FlatSchema {
  std::vector<KeySpec> keys;
  std::vector<std::pair<std::string, KeyCheck>> checks;  // the section it runs on, the check (key made full)
  std::map<std::string, size_t> index;
  std::set<std::string> sections;             // every proper prefix of a key ("" excluded)
  std::map<std::string, std::string> types;   // typed section -> its type name
  std::map<std::string, std::string> type_keys;  // typed section -> the full name of its type key

  void add(KeySpec spec) {
    auto parts = split_dotted(spec.key);
    std::string prefix;
    for (size_t i = 0; i + 1 < parts.size(); ++i) sections.insert(prefix = join(prefix, parts[i]));
    auto [it, fresh] = index.emplace(spec.key, keys.size());
    if (fresh) keys.push_back(std::move(spec));
    else keys[it->second] = std::move(spec);  // a later declaration of the same key wins
  }
};

void resolve(const Schema& schema, const std::string& prefix, const Value& tree, const TypeRegistry& registry,
             const fs::path& file, FlatSchema& flat, int depth) {
  HF_CHECK(depth < 32, "config: schema types nest too deeply under '", prefix, "'");
  for (const auto& entry : schema.entries()) {
    if (const auto* spec = std::get_if<KeySpec>(&entry)) {
      KeySpec s = *spec;
      s.key = join(prefix, s.key);
      flat.add(std::move(s));
      continue;
    }
    if (const auto* check = std::get_if<KeyCheck>(&entry)) {
      KeyCheck c = *check;
      c.key = join(prefix, c.key);
      flat.checks.emplace_back(prefix, std::move(c));
      continue;
    }
    const auto& ts = std::get<TypedSection>(entry);
    const std::string path = join(prefix, ts.key);
    const std::string type_key = join(path, ts.type_key);
    const std::vector<std::string> registered = registry.names(ts.kind);
    std::string names;
    for (size_t i = 0; i < registered.size(); ++i) names += (i ? ", " : "") + registered[i];
    if (names.empty()) names = "none";

    const Value* section = find_path(tree, path);
    if (section && section->kind != Value::Kind::Map && section->kind != Value::Kind::Null)
      HF_FAIL(section->origin.where(), ": ", path, ": expected a section (a map of keys), got ", describe(*section));
    const Value* type_value = section ? find_path(tree, type_key) : nullptr;
    std::string type_name;
    if (type_value) {
      HF_CHECK(type_value->kind == Value::Kind::Scalar, type_value->origin.where(), ": ", type_key, ": expected a ",
               ts.kind, " type (one of ", names, "), got ", describe(*type_value));
      type_name = type_value->scalar;
    } else if (ts.default_type) {
      type_name = *ts.default_type;
    } else {
      const std::string where = section ? section->origin.where() : file.lexically_normal().string();
      HF_FAIL(where, ": ", type_key, ": missing (expected a ", ts.kind, " type: one of ", names, ")");
    }
    const Schema* type_schema = registry.find(ts.kind, type_name);
    if (!type_schema) {
      const std::string where = type_value ? type_value->origin.where() : file.lexically_normal().string();
      HF_FAIL(where, ": ", type_key, ": unknown ", ts.kind, " type '", type_name, "' (registered: ", names, ")");
    }
    KeySpec type_spec = KeySpec::one_of(type_key, registered, ts.default_type,
                                        ts.help.empty() ? "the " + ts.kind + " type" : ts.help);
    flat.add(std::move(type_spec));
    flat.types[path] = type_name;
    flat.type_keys[path] = type_key;
    resolve(*type_schema, path, tree, registry, file, flat, depth + 1);
  }
}

// ---------------------------------------------------------------------------------------------------------------
// Values checked and normalised

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& key, const FlatSchema& flat) {
  std::string best;
  size_t best_d = std::max<size_t>(2, key.size() / 4) + 1;  // closer than that is a typo, not a different key
  auto consider = [&](const std::string& candidate) {
    size_t d = edit_distance(key, candidate);
    if (d < best_d) best_d = d, best = candidate;
  };
  for (const auto& k : flat.keys) consider(k.key);
  for (const auto& s : flat.sections) consider(s);
  return best.empty() ? "" : " (did you mean " + best + "?)";
}

std::optional<int64_t> parse_int(const std::string& s) {
  int64_t v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e || b == e) return std::nullopt;
  return v;
}

std::optional<double> parse_double(const std::string& s) {
  double v = 0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  auto r = std::from_chars(b, e, v);
  if (r.ec != std::errc() || r.ptr != e || b == e || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::optional<bool> parse_bool(const std::string& s) {
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  return std::nullopt;
}

bool in_range(const KeySpec& spec, double v) {
  if (spec.min && (spec.min_exclusive ? !(v > *spec.min) : !(v >= *spec.min))) return false;
  if (spec.max && (spec.max_exclusive ? !(v < *spec.max) : !(v <= *spec.max))) return false;
  return true;
}

// One scalar of type `type` (an element type for lists): its normalised text, or nullopt when it does not fit.
std::optional<std::string> check_scalar(const KeySpec& spec, KeyType type, const Value& v) {
  if (v.kind == Value::Kind::Null && (type == KeyType::String || type == KeyType::Path)) return std::string();
  if (v.kind != Value::Kind::Scalar) return std::nullopt;
  switch (type) {
    case KeyType::Int: {
      auto i = parse_int(v.scalar);
      if (!i || !in_range(spec, static_cast<double>(*i))) return std::nullopt;
      return std::to_string(*i);
    }
    case KeyType::Float: {
      auto d = parse_double(v.scalar);
      if (!d || !in_range(spec, *d)) return std::nullopt;
      return format_double(*d);
    }
    case KeyType::Bool: {
      auto b = parse_bool(v.scalar);
      if (!b) return std::nullopt;
      return std::string(*b ? "true" : "false");
    }
    case KeyType::Enum:
      if (std::find(spec.choices.begin(), spec.choices.end(), v.scalar) == spec.choices.end()) return std::nullopt;
      return v.scalar;
    default: return v.scalar;
  }
}

KeyType element_type(KeyType t) {
  return t == KeyType::IntList ? KeyType::Int : t == KeyType::FloatList ? KeyType::Float : KeyType::String;
}

// A checked value: scalars as one normalised text, lists as their items' texts.
struct Checked {
  std::vector<std::string> items;
  std::string scalar;
  ConfigOrigin origin;
};

std::optional<std::string> check_value(const KeySpec& spec, const Value& v, Checked& out) {
  out.origin = v.origin;
  auto fail = [&](const std::string& extra) {
    return v.origin.where() + ": " + spec.key + ": expected " + spec.expectation() + ", got " + extra;
  };
  if (!is_list(spec.type)) {
    auto s = check_scalar(spec, spec.type, v);
    if (!s) return fail(describe(v));
    out.scalar = *s;
    return std::nullopt;
  }
  if (v.kind != Value::Kind::Seq) return fail(describe(v));
  for (size_t i = 0; i < v.items.size(); ++i) {
    auto s = check_scalar(spec, element_type(spec.type), v.items[i]);
    if (!s) return fail(describe(v.items[i]) + " at index " + std::to_string(i));
    out.items.push_back(*s);
  }
  if (static_cast<int64_t>(v.items.size()) < spec.min_items)
    return fail(std::to_string(v.items.size()) + (v.items.size() == 1 ? " item" : " items"));
  return std::nullopt;
}

void walk(const Value& map, const std::string& prefix, const FlatSchema& flat, std::map<std::string, Checked>& out,
          std::vector<std::string>& errors) {
  for (const auto& [k, v] : map.map) {
    const std::string full = join(prefix, k);
    auto it = flat.index.find(full);
    if (it != flat.index.end()) {
      Checked c;
      if (auto err = check_value(flat.keys[it->second], v, c)) errors.push_back(*err);
      else out[full] = std::move(c);
    } else if (flat.sections.count(full)) {
      if (v.kind == Value::Kind::Map) walk(v, full, flat, out, errors);
      else if (v.kind != Value::Kind::Null)
        errors.push_back(v.origin.where() + ": " + full + ": expected a section (a map of keys), got " + describe(v));
    } else {
      errors.push_back(v.origin.where() + ": " + full + ": unknown key" + suggestion(full, flat));
    }
  }
}

// The nearest enclosing section's origin, for a key that is missing.
std::string missing_where(const Value& tree, const std::string& key, const fs::path& file) {
  auto parts = split_dotted(key);
  std::string prefix, where = file.lexically_normal().string();
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    prefix = join(prefix, parts[i]);
    const Value* v = find_path(tree, prefix);
    if (!v) break;
    where = v->origin.where();
  }
  return where;
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------------
// Config

struct Config::Data {
  fs::path file;
  FlatSchema flat;
  std::map<std::string, Checked> values;
};

Config Config::load(const fs::path& file, const std::vector<std::string>& overrides, const Schema& schema,
                    const TypeRegistry& registry) {
  Value tree = load_tree(file, overrides);
  auto data = std::make_shared<Data>();
  data->file = file;
  resolve(schema, "", tree, registry, file, data->flat, 0);
  std::vector<std::string> errors;
  walk(tree, "", data->flat, data->values, errors);
  for (const auto& spec : data->flat.keys) {
    if (data->values.count(spec.key)) continue;
    Checked c;
    c.origin = {"default", 0};
    if (spec.default_is_file_stem) {
      c.scalar = file.stem().string();
    } else if (spec.default_value && !is_list(spec.type) && spec.type != KeyType::Int &&
               spec.type != KeyType::Float && spec.type != KeyType::Bool) {
      c.scalar = *spec.default_value;  // text as declared, not read as YAML
    } else if (spec.default_value) {
      Value v = from_yaml(YAML::Load(*spec.default_value), "default", spec.key);
      if (check_value(spec, v, c)) HF_FAIL("config schema: ", spec.key, ": default ", *spec.default_value,
                                           " is not ", spec.expectation());
      c.origin = {"default", 0};
    } else {
      const bool in_error = std::any_of(errors.begin(), errors.end(), [&](const std::string& e) {
        return e.find(": " + spec.key + ":") != std::string::npos;
      });
      if (!in_error)
        errors.push_back(missing_where(tree, spec.key, file) + ": " + spec.key + ": missing (expected " +
                         spec.expectation() + (spec.help.empty() ? "" : ": " + spec.help) + ")");
      continue;
    }
    data->values[spec.key] = std::move(c);
  }
  if (!errors.empty()) {
    std::string msg;
    for (size_t i = 0; i < errors.size(); ++i) msg += (i ? "\n" : "") + errors[i];
    throw Error(msg);
  }
  Config cfg;
  cfg.data_ = std::move(data);
  for (const auto& [section, check] : cfg.data_->flat.checks) {
    const Config view = section.empty() ? cfg : cfg.section(section);
    if (auto problem = check.test(view)) {
      const auto it = cfg.data_->values.find(check.key);
      const std::string where = it != cfg.data_->values.end() ? it->second.origin.where() : file.lexically_normal().string();
      errors.push_back(where + ": " + check.key + ": " + *problem);
    }
  }
  if (!errors.empty()) {
    std::string msg;
    for (size_t i = 0; i < errors.size(); ++i) msg += (i ? "\n" : "") + errors[i];
    throw Error(msg);
  }
  return cfg;
}

std::vector<KeySpec> Config::resolve_keys(const fs::path& file, const std::vector<std::string>& overrides,
                                          const Schema& schema, const TypeRegistry& registry) {
  Value tree = load_tree(file, overrides);
  FlatSchema flat;
  resolve(schema, "", tree, registry, file, flat, 0);
  return flat.keys;
}

std::string Config::full_key(std::string_view key) const { return join(prefix_, std::string(key)); }

const Config::Data& Config::data() const {
  HF_CHECK(data_ != nullptr, "config: this Config is empty (default-constructed, never loaded)");
  return *data_;
}

bool Config::has(std::string_view key) const {
  const std::string full = full_key(key);
  return data().flat.index.count(full) || data().flat.sections.count(full);
}

const KeySpec& Config::spec(std::string_view key) const {
  const std::string full = full_key(key);
  auto it = data().flat.index.find(full);
  if (it == data().flat.index.end()) {
    HF_FAIL("config: no key '", full, "'", suggestion(full, data().flat));
  }
  return data().flat.keys[it->second];
}

namespace {
const Checked& checked_value(const Config::Data& d, const std::string& full) { return d.values.at(full); }
void expect_type(const KeySpec& spec, std::initializer_list<KeyType> types, const char* getter) {
  HF_CHECK(std::find(types.begin(), types.end(), spec.type) != types.end(), "config: ", spec.key, " is ",
           key_type_name(spec.type), "; ", getter, " does not apply");
}
}  // namespace

int64_t Config::get_int(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::Int}, "get_int");
  return *parse_int(checked_value(data(), s.key).scalar);
}
double Config::get_double(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::Float, KeyType::Int}, "get_double");
  return *parse_double(checked_value(data(), s.key).scalar);
}
bool Config::get_bool(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::Bool}, "get_bool");
  return checked_value(data(), s.key).scalar == "true";
}
std::string Config::get_string(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::String, KeyType::Path, KeyType::Enum}, "get_string");
  return checked_value(data(), s.key).scalar;
}
fs::path Config::get_path(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::Path}, "get_path");
  return checked_value(data(), s.key).scalar;
}

template <>
std::vector<int64_t> Config::get_list<int64_t>(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::IntList}, "get_list<int64_t>");
  std::vector<int64_t> out;
  for (const auto& item : checked_value(data(), s.key).items) out.push_back(*parse_int(item));
  return out;
}
template <>
std::vector<int> Config::get_list<int>(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::IntList}, "get_list<int>");
  std::vector<int> out;
  for (const auto& item : checked_value(data(), s.key).items) {
    const int64_t v = *parse_int(item);
    HF_CHECK(v >= INT32_MIN && v <= INT32_MAX, "config: ", s.key, ": ", v, " does not fit an int");
    out.push_back(static_cast<int>(v));
  }
  return out;
}
template <>
std::vector<double> Config::get_list<double>(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::FloatList, KeyType::IntList}, "get_list<double>");
  std::vector<double> out;
  for (const auto& item : checked_value(data(), s.key).items) out.push_back(*parse_double(item));
  return out;
}
template <>
std::vector<std::string> Config::get_list<std::string>(std::string_view key) const {
  const KeySpec& s = spec(key);
  expect_type(s, {KeyType::StringList}, "get_list<std::string>");
  return checked_value(data(), s.key).items;
}

Config Config::section(std::string_view key) const {
  const std::string full = full_key(key);
  HF_CHECK(data().flat.sections.count(full), "config: no section '", full, "'", suggestion(full, data().flat));
  Config c = *this;
  c.prefix_ = full;
  return c;
}

std::string Config::type_of(std::string_view key) const {
  const std::string full = full_key(key);
  auto it = data().flat.types.find(full);
  HF_CHECK(it != data().flat.types.end(), "config: '", full.empty() ? "(root)" : full, "' is not a typed section");
  return it->second;
}

ConfigOrigin Config::origin(std::string_view key) const { return checked_value(data(), spec(key).key).origin; }

std::vector<KeySpec> Config::keys() const {
  std::vector<KeySpec> out;
  for (const auto& k : data().flat.keys)
    if (prefix_.empty() || k.key.rfind(prefix_ + ".", 0) == 0) out.push_back(k);
  return out;
}

const fs::path& Config::file() const { return data().file; }

namespace {
// Scalars that YAML would read back as null (or that are empty) are quoted so a string stays a string.
void emit_scalar(YAML::Emitter& e, KeyType type, const std::string& s) {
  const bool textual = type == KeyType::String || type == KeyType::Path || type == KeyType::Enum ||
                       type == KeyType::StringList;
  if (textual && (s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL")) e << YAML::DoubleQuoted;
  e << s;
}

struct DumpNode {
  std::vector<std::pair<std::string, DumpNode>> children;
  const KeySpec* spec = nullptr;
  const Checked* value = nullptr;
  DumpNode& child(const std::string& k) {
    for (auto& [name, node] : children)
      if (name == k) return node;
    children.emplace_back(k, DumpNode{});
    return children.back().second;
  }
};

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

std::string format_key_table(const std::vector<KeySpec>& keys) {
  size_t wk = 3, wt = 4, wd = 7, wr = 5;
  for (const auto& k : keys) {
    wk = std::max(wk, k.key.size());
    wt = std::max(wt, std::string(key_type_name(k.type)).size());
    wd = std::max(wd, k.default_text().size());
    wr = std::max(wr, k.range_text().size());
  }
  auto pad = [](std::string s, size_t w) { return s + std::string(w > s.size() ? w - s.size() : 0, ' '); };
  std::string out = pad("key", wk) + "  " + pad("type", wt) + "  " + pad("default", wd) + "  " + pad("range", wr) +
                    "  help\n";
  for (const auto& k : keys)
    out += pad(k.key, wk) + "  " + pad(key_type_name(k.type), wt) + "  " + pad(k.default_text(), wd) + "  " +
           pad(k.range_text(), wr) + "  " + k.help + "\n";
  return out;
}

}  // namespace hf
