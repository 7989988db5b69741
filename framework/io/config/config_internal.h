// Private to framework/io/config: the pieces the loading steps hand each other. A config is read in four steps,
// one file each: the raw YAML tree with includes and overrides (config_tree.cpp), the schema resolved into one flat
// list of declared keys (resolve.cpp), every value checked and normalised (check.cpp), then the Config accessors
// (config.cpp) and the YAML dump (dump.cpp) read the checked values.
#pragma once
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "framework/io/config/config.h"

namespace hf::config_internal {

// Shortest text that reads back as the same double, always with a '.' or an exponent so it stays a float.
std::string format_double(double v);

inline bool is_list(KeyType t) {
  return t == KeyType::IntList || t == KeyType::FloatList || t == KeyType::StringList;
}

// "a.b" + "c" -> "a.b.c"; either side may be empty.
std::string dotted(const std::string& prefix, const std::string& key);
std::vector<std::string> split_dotted(std::string_view key);

struct MapEntry;

// A YAML value that remembers where it came from.
struct Value {
  enum class Kind { Null, Scalar, Seq, Map } kind = Kind::Null;
  std::string scalar;
  std::vector<Value> items;    // Seq
  std::vector<MapEntry> map;  // Map, in file order
  ConfigOrigin origin;

  Value* find(const std::string& key);
  const Value* find(const std::string& key) const;
  void set(const std::string& key, Value v);
};

// One key of a Map. Not a std::pair: a pair of an incomplete Value inside Value itself is rejected by clang's
// libstdc++ checks (the fuzz build), while a vector of an incomplete struct is standard C++17.
struct MapEntry {
  MapEntry(std::string k, Value v) : first(std::move(k)), second(std::move(v)) {}
  std::string first;
  Value second;
};

const Value* find_path(const Value& root, const std::string& dotted_key);
// How a wrong value is shown in a message: "\"abc\"", "a list", "a map", "nothing".
std::string describe(const Value& v);
// YAML node -> Value; keys must be plain names without dots, each at most once per map.
Value from_yaml(const YAML::Node& node, const std::string& source, const std::string& path);
// The file with its `defaults:` layers merged, then the overrides applied.
Value load_tree(const std::filesystem::path& file, const std::vector<std::string>& overrides);

// The schema with every `type:` resolved: one flat list of declared keys with full dotted names.
struct FlatSchema {
  std::vector<KeySpec> keys;
  std::vector<std::pair<std::string, KeyCheck>> checks;  // the section it runs on, the check (key made full)
  std::map<std::string, size_t> index;
  std::set<std::string> sections;                // every proper prefix of a key ("" excluded)
  std::map<std::string, std::string> types;      // typed section -> its type name
  std::map<std::string, std::string> type_keys;  // typed section -> the full name of its type key

  void add(KeySpec spec);  // a later declaration of the same key wins
};

void resolve(const Schema& schema, const std::string& prefix, const Value& tree, const TypeRegistry& registry,
             const std::filesystem::path& file, FlatSchema& flat, int depth);
// " (did you mean train.steps?)" for a near miss among the keys and sections, else "".
std::string suggestion(const std::string& key, const FlatSchema& flat);

// A checked value: scalars as one normalised text, lists as their items' texts.
struct Checked {
  std::vector<std::string> items;
  std::string scalar;
  ConfigOrigin origin;
};

// Every declared key's checked value (defaults filled in); throws hf::Error listing every problem.
std::map<std::string, Checked> check_tree(const Value& tree, const std::filesystem::path& file,
                                          const FlatSchema& flat);
// Throws hf::Error with one problem a line; returns when there are none.
void throw_problems(const std::vector<std::string>& problems);

}  // namespace hf::config_internal

namespace hf {

struct Config::Data {
  std::filesystem::path file;
  config_internal::FlatSchema flat;
  std::map<std::string, config_internal::Checked> values;
};

}  // namespace hf
