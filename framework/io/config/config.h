// Layered YAML configs checked against schemas. A config file may include others with `defaults: [a.yaml, ...]`
// (paths relative to the including file; later layers, then the including file itself, override earlier ones; maps
// merge recursively); dotted command-line overrides (`train.steps=300`) are applied last. Every key must be declared
// by the schema (type, default, range, help); a section such as `model:` with `type: mlp` takes the keys that the
// registry holds for that type. Errors name the file (or the override), the 1-based line, the dotted key and what
// was expected: `configs/small/x.yaml:4: train.steps: expected an integer >= 1, got "abc"`.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace hf {

enum class KeyType { Int, Float, Bool, String, Path, Enum, IntList, FloatList, StringList };
// "int", "float", "bool", "string", "path", "enum", "list<int>", "list<float>", "list<string>".
const char* key_type_name(KeyType type);

// One declared key. Numbers (and the elements of number lists) may carry a range; enums their allowed values.
struct KeySpec {
  std::string key{};  // dotted, relative to the schema holding it
  KeyType type = KeyType::String;
  std::optional<std::string> default_value{};  // as YAML text ("0.9", "[2, 32, 1]", "tanh"); none: required
  bool default_is_file_stem = false;         // the default is the config file's stem (run.name)
  std::optional<double> min{}, max{};
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices{};  // KeyType::Enum
  int64_t min_items = 0;             // lists
  std::string help{};

  static KeySpec integer(std::string key, std::optional<int64_t> def, std::string help);
  static KeySpec number(std::string key, std::optional<double> def, std::string help);
  static KeySpec boolean(std::string key, std::optional<bool> def, std::string help);
  static KeySpec string(std::string key, std::optional<std::string> def, std::string help);
  static KeySpec path(std::string key, std::optional<std::string> def, std::string help);
  static KeySpec one_of(std::string key, std::vector<std::string> choices, std::optional<std::string> def,
                        std::string help);
  static KeySpec int_list(std::string key, std::optional<std::vector<int64_t>> def, std::string help);
  static KeySpec float_list(std::string key, std::optional<std::vector<double>> def, std::string help);
  static KeySpec string_list(std::string key, std::optional<std::vector<std::string>> def, std::string help);

  KeySpec& at_least(double v);  // >= v
  KeySpec& above(double v);     // > v
  KeySpec& at_most(double v);   // <= v
  KeySpec& below(double v);     // < v
  KeySpec& items_at_least(int64_t n);
  KeySpec& stem_default();  // default: the config file's stem

  // What a value must be: "an integer >= 1", "a number in [0, 1)", "one of tanh|relu",
  // "a list of at least 2 integers >= 1".
  std::string expectation() const;
  std::string range_text() const;    // ">= 1", "[0, 1)", "tanh|relu", or ""
  std::string default_text() const;  // "300", "(required)", "<config file stem>"
};

// A section whose type key (`type:`, or `stage:` at the root) picks which registered schema applies to the rest of it.
struct TypedSection {
  std::string key{};  // dotted; "" is the config's root
  std::string kind{};  // the registry's kind: "model", "optim", "stage", ...
  std::string type_key = "type";
  std::optional<std::string> default_type{};
  std::string help{};
};

class Config;

// A check across keys, run on a valid config: `test` sees the section holding the schema and returns a message
// (what was expected, what was got) when it fails; the error names `key`'s file, line and full dotted name.
struct KeyCheck {
  std::string key{};  // relative to the schema holding the check
  std::function<std::optional<std::string>(const Config& section)> test{};
};

// The keys of one component, in declaration order (the resolved config is dumped in that order).
class Schema {
 public:
  using Entry = std::variant<KeySpec, TypedSection, KeyCheck>;
  Schema& add(KeySpec spec);
  Schema& add(TypedSection section);
  Schema& add(KeyCheck check);
  Schema& add(const Schema& other);  // other's entries, appended
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::vector<Entry> entries_;
};

// kind -> type name -> schema, for the `type:` keys. Registering a name again replaces it.
class TypeRegistry {
 public:
  static TypeRegistry& global();
  void add(const std::string& kind, const std::string& name, Schema schema, std::string help = "");
  const Schema* find(const std::string& kind, const std::string& name) const;
  std::vector<std::string> names(const std::string& kind) const;  // sorted
  std::string help(const std::string& kind, const std::string& name) const;

 private:
  struct Entry {
    Schema schema;
    std::string help;
  };
  std::map<std::string, std::map<std::string, Entry>> kinds_;
};

// Where a value came from: "file:line", an override ("override 'train.steps=300'") or "default".
struct ConfigOrigin {
  std::string source;
  int line = 0;  // 1-based; 0 when there is none
  std::string where() const;
};

// A validated config with every default filled in. Cheap to copy; section() views share the data.
class Config {
 public:
  // Loads file (with its includes), applies overrides ("dotted.key=value", the value a YAML scalar or flow list),
  // resolves `type:` keys through registry and validates against schema. Throws hf::Error listing every problem.
  static Config load(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                     const Schema& schema, const TypeRegistry& registry = TypeRegistry::global());
  // The keys that apply to file + overrides (types resolved, full dotted names), values unchecked: --list-keys.
  static std::vector<KeySpec> resolve_keys(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                                           const Schema& schema, const TypeRegistry& registry = TypeRegistry::global());

  // Keys are relative to this view's section. A missing key or a getter of the wrong type throws hf::Error.
  bool has(std::string_view key) const;           // a key or a section
  int64_t get_int(std::string_view key) const;     // int
  double get_double(std::string_view key) const;   // float or int
  bool get_bool(std::string_view key) const;       // bool
  std::string get_string(std::string_view key) const;  // string, path or enum
  std::filesystem::path get_path(std::string_view key) const;  // path (as written: relative to the working dir)
  template <typename T>
  std::vector<T> get_list(std::string_view key) const;  // T: int64_t, int, double (int or float lists), std::string

  Config section(std::string_view key) const;       // a view of one section ("model", "train", ...)
  std::string type_of(std::string_view key) const;  // a typed section's type; "" is the root ("regression")
  const KeySpec& spec(std::string_view key) const;  // the key's declaration (full dotted name)
  ConfigOrigin origin(std::string_view key) const;  // where the value came from
  std::vector<KeySpec> keys() const;                // the declarations under this view, full dotted names

  std::string dump() const;  // the resolved values as YAML, loadable again
  const std::filesystem::path& file() const;  // the top config file, as given
  const std::string& prefix() const { return prefix_; }  // this view's section ("" for the whole config)

  struct Data;

 private:
  std::string full_key(std::string_view key) const;
  const Data& data() const;  // throws on a default-constructed Config
  std::shared_ptr<const Data> data_;
  std::string prefix_;
};

template <>
std::vector<int64_t> Config::get_list<int64_t>(std::string_view key) const;
template <>
std::vector<int> Config::get_list<int>(std::string_view key) const;
template <>
std::vector<double> Config::get_list<double>(std::string_view key) const;
template <>
std::vector<std::string> Config::get_list<std::string>(std::string_view key) const;

// A table of keys for --list-keys: key, type, default, range, help; one line each.
std::string format_key_table(const std::vector<KeySpec>& keys);

}  // namespace hf
