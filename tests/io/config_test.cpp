// Configs: layered includes, overrides, schema validation with file:line:key messages, typed getters, dumps.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/stages/pipeline_run.h"
#include "experiments/stages/stages.h"
#include "framework/core/error.h"
#include "framework/io/config/training.h"
#include "framework/train/stage_registry.h"
#include "tests/support/source_root.h"
#include "tests/support/expect_has.h"

namespace hf {
namespace {

namespace fs = std::filesystem;

// A fresh folder under the system temp dir with a registry holding stage regression (and a spare model type).
class ConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("hf-config-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    train::StageRegistry::global().at("regression").register_types(registry_);
    Schema conv;
    conv.add(KeySpec::integer("channels", 8, "channels").at_least(1));
    conv.add(KeySpec::boolean("bias", true, "with a bias"));
    conv.add(KeySpec::float_list("gains", std::vector<double>{1.0, 0.5}, "per-layer gains").at_least(0));
    conv.add(KeySpec::string_list("tags", std::vector<std::string>{"a", "b"}, "free tags"));
    registry_.add("model", "conv", conv, "a test type");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes dir/name and returns its path.
  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p;
  }
  Config load(const fs::path& p, const std::vector<std::string>& overrides = {}) {
    return Config::load(p, overrides, training_schema(), registry_);
  }
  // The error message of loading p with overrides ("" when it loads).
  std::string error_of(const fs::path& p, const std::vector<std::string>& overrides = {}) {
    try {
      load(p, overrides);
    } catch (const Error& e) {
      return e.what();
    }
    return "";
  }
  std::string name(const std::string& file) const { return (dir_ / file).lexically_normal().string(); }

  fs::path dir_;
  TypeRegistry registry_;
};

// A valid regression config, the base for the malformed ones.
const char* kGood =
    "stage: regression\n"          // 1
    "run:\n"                       // 2
    "  seed: 3\n"                  // 3
    "train:\n"                     // 4
    "  steps: 10\n"                // 5
    "  batch: 4\n"                 // 6
    "model:\n"                     // 7
    "  type: mlp\n"                // 8
    "  sizes: [2, 8, 1]\n"         // 9
    "optim:\n"                     // 10
    "  lr: 0.01\n";                // 11

std::string replace_line(std::string text, int line, const std::string& with) {
  size_t start = 0;
  for (int i = 1; i < line; ++i) start = text.find('\n', start) + 1;
  const size_t end = text.find('\n', start);
  return text.replace(start, end - start, with);
}

// ---- malformed configs and overrides, each with its message ----

TEST_F(ConfigTest, UnknownKeySuggestsTheClosest) {
  auto p = write("x.yaml", replace_line(kGood, 5, "  stepz: 10"));
  EXPECT_HAS(error_of(p), name("x.yaml") + ":5: train.stepz: unknown key (did you mean train.steps?)");
}

TEST_F(ConfigTest, UnknownKeyInAnOverride) {
  auto p = write("x.yaml", kGood);
  EXPECT_EQ(error_of(p, {"train.stepz=3"}), "override 'train.stepz=3': train.stepz: unknown key (did you mean train.steps?)");
  EXPECT_HAS(error_of(p, {"loss.r1_gamma=10"}), "override 'loss.r1_gamma=10': loss: unknown key");
}

TEST_F(ConfigTest, StringForAnInteger) {
  auto p = write("x.yaml", replace_line(kGood, 5, "  steps: abc"));
  EXPECT_EQ(error_of(p), name("x.yaml") + ":5: train.steps: expected an integer >= 1, got \"abc\"");
  EXPECT_EQ(error_of(write("y.yaml", kGood), {"train.steps=abc"}),
            "override 'train.steps=abc': train.steps: expected an integer >= 1, got \"abc\"");
  EXPECT_HAS(error_of(write("z.yaml", replace_line(kGood, 5, "  steps: 1.5"))), "got \"1.5\"");
}

TEST_F(ConfigTest, ListOrMapForAScalar) {
  EXPECT_EQ(error_of(write("x.yaml", replace_line(kGood, 5, "  steps: [1, 2]"))),
            name("x.yaml") + ":5: train.steps: expected an integer >= 1, got a list");
  EXPECT_EQ(error_of(write("y.yaml", replace_line(kGood, 5, "  steps: {a: 1}"))),
            name("y.yaml") + ":5: train.steps: expected an integer >= 1, got a map");
  EXPECT_EQ(error_of(write("z.yaml", replace_line(kGood, 9, "  sizes: 3"))),
            name("z.yaml") + ":9: model.sizes: expected a list of at least 2 integers >= 1, got \"3\"");
}

TEST_F(ConfigTest, OutOfRange) {
  EXPECT_EQ(error_of(write("x.yaml", replace_line(kGood, 5, "  steps: 0"))),
            name("x.yaml") + ":5: train.steps: expected an integer >= 1, got \"0\"");
  EXPECT_EQ(error_of(write("y.yaml", kGood), {"optim.beta1=1.0"}),
            "override 'optim.beta1=1.0': optim.beta1: expected a number in [0, 1), got \"1.0\"");
  EXPECT_EQ(error_of(write("z.yaml", kGood), {"optim.lr=0"}),
            "override 'optim.lr=0': optim.lr: expected a number > 0, got \"0\"");
  EXPECT_HAS(error_of(write("w.yaml", kGood), {"optim.lr=.nan"}), "optim.lr: expected a number > 0, got \".nan\"");
  EXPECT_EQ(error_of(write("v.yaml", replace_line(kGood, 9, "  sizes: [2, 0, 1]"))),
            name("v.yaml") + ":9: model.sizes: expected a list of at least 2 integers >= 1, got \"0\" at index 1");
  EXPECT_EQ(error_of(write("u.yaml", replace_line(kGood, 9, "  sizes: [2]"))),
            name("u.yaml") + ":9: model.sizes: expected a list of at least 2 integers >= 1, got 1 item");
}

TEST_F(ConfigTest, EnumValueNotAllowed) {
  auto p = write("x.yaml", std::string(kGood) + "  beta2: 0.99\n");
  EXPECT_EQ(error_of(p, {"model.activation=sigmoid"}),
            "override 'model.activation=sigmoid': model.activation: expected one of tanh|relu, got \"sigmoid\"");
}

TEST_F(ConfigTest, MissingInclude) {
  auto p = write("x.yaml", std::string("defaults: [common/nope.yaml]\n") + kGood);
  EXPECT_EQ(error_of(p), name("x.yaml") + ":1: defaults: included file 'common/nope.yaml' not found (looked for " +
                             name("common/nope.yaml") + ")");
}

TEST_F(ConfigTest, IncludeCycle) {
  write("a.yaml", std::string("defaults: [b.yaml]\n") + kGood);
  write("b.yaml", "# b\ndefaults:\n  - c.yaml\n");
  write("c.yaml", "defaults: [a.yaml]\n");
  EXPECT_EQ(error_of(dir_ / "a.yaml"), name("c.yaml") + ":1: defaults: include cycle: a.yaml -> b.yaml -> c.yaml -> a.yaml");
  write("self.yaml", "defaults: self.yaml\n");
  EXPECT_HAS(error_of(dir_ / "self.yaml"), "self.yaml:1: defaults: include cycle: self.yaml -> self.yaml");
}

TEST_F(ConfigTest, YamlSyntaxErrorWithItsLine) {
  EXPECT_EQ(error_of(write("x.yaml", replace_line(kGood, 9, "  sizes: [2, 8, 1"))),
            name("x.yaml") + ":10: YAML syntax error: end of sequence flow not found");
  EXPECT_HAS(error_of(write("y.yaml", replace_line(kGood, 6, " batch: 4"))), name("y.yaml") + ":6: YAML syntax error");
}

TEST_F(ConfigTest, UnknownTypeListsTheRegisteredOnes) {
  EXPECT_EQ(error_of(write("x.yaml", replace_line(kGood, 8, "  type: transformer"))),
            name("x.yaml") + ":8: model.type: unknown model type 'transformer' (registered: conv, mlp)");
  EXPECT_EQ(error_of(write("y.yaml", replace_line(kGood, 1, "stage: gan"))),
            name("y.yaml") + ":1: stage: unknown stage type 'gan' (registered: regression)");
  EXPECT_EQ(error_of(write("z.yaml", replace_line(kGood, 8, "  kind: mlp"))),
            name("z.yaml") + ":7: model.type: missing (expected a model type: one of conv, mlp)");
}

TEST_F(ConfigTest, OverrideWithoutEqualsOrWithABadKey) {
  auto p = write("x.yaml", kGood);
  EXPECT_EQ(error_of(p, {"train.steps"}),
            "override 'train.steps': expected KEY=VALUE with a dotted key, e.g. train.steps=300");
  EXPECT_HAS(error_of(p, {"train..steps=3"}), "override 'train..steps=3': 'train..steps' is not a dotted key");
  EXPECT_HAS(error_of(p, {"=3"}), "override '=3': '' is not a dotted key");
}

TEST_F(ConfigTest, OverrideWithABadValue) {
  auto p = write("x.yaml", kGood);
  EXPECT_HAS(error_of(p, {"model.sizes=[2, 8"}), "override 'model.sizes=[2, 8': model.sizes: bad value (");
  EXPECT_EQ(error_of(p, {"train.steps.x=1"}),
            "override 'train.steps.x=1': train.steps is a value (\"10\" from " + name("x.yaml") + ":5), not a section");
}

TEST_F(ConfigTest, MissingRequiredKey) {
  auto p = write("x.yaml", replace_line(kGood, 6, "  # no batch"));
  EXPECT_EQ(error_of(p), name("x.yaml") + ":4: train.batch: missing (expected an integer >= 1: examples per step)");
  EXPECT_EQ(error_of(write("y.yaml", "train: {steps: 1, batch: 1}\n")),
            name("y.yaml") + ":1: stage: missing (expected a stage type: one of regression)");
}

TEST_F(ConfigTest, CrossKeyCheckNamesTheKey) {
  EXPECT_EQ(error_of(write("x.yaml", replace_line(kGood, 9, "  sizes: [3, 8, 1]"))),
            name("x.yaml") + ":9: model.sizes: expected 2 inputs and 1 output for the regression ([2, ..., 1]), got [3, 8, 1]");
  EXPECT_EQ(error_of(write("y.yaml", kGood), {"model.sizes=[2,4]"}),
            "override 'model.sizes=[2,4]': model.sizes: expected 2 inputs and 1 output for the regression ([2, ..., 1]), got [2, 4]");
}

TEST_F(ConfigTest, TopLevelMustBeAMap) {
  EXPECT_EQ(error_of(write("x.yaml", "- a\n- b\n")), name("x.yaml") + ":1: expected a map of keys at the top level, got a list");
  EXPECT_EQ(error_of(write("y.yaml", "just text\n")), name("y.yaml") + ":1: expected a map of keys at the top level, got \"just text\"");
}

TEST_F(ConfigTest, DuplicateKeys) {
  auto p = write("x.yaml", replace_line(kGood, 6, "  steps: 20"));
  EXPECT_EQ(error_of(p), name("x.yaml") + ":6: train.steps: duplicate key (first given at line 5)");
}

TEST_F(ConfigTest, SectionGivenAValue) {
  EXPECT_EQ(error_of(write("x.yaml", std::string(kGood) + "run: 5\n")), name("x.yaml") + ":12: run: duplicate key (first given at line 2)");
  const std::string head = "stage: regression\ntrain: {steps: 1, batch: 1}\n";
  EXPECT_EQ(error_of(write("y.yaml", head + "model: {type: mlp, sizes: [1, 1]}\nrun: 5\n")),
            name("y.yaml") + ":4: run: expected a section (a map of keys), got \"5\"");
  EXPECT_EQ(error_of(write("z.yaml", head + "model: mlp\n")),
            name("z.yaml") + ":3: model: expected a section (a map of keys), got \"mlp\"");
}

TEST_F(ConfigTest, KeysWithDotsAndMissingFiles) {
  EXPECT_HAS(error_of(write("x.yaml", std::string(kGood) + "train.steps: 3\n")),
             name("x.yaml") + ":12: train.steps: key names may not contain '.'");
  EXPECT_EQ(error_of(dir_ / "absent.yaml"), "config file '" + (dir_ / "absent.yaml").string() + "' not found");
}

TEST_F(ConfigTest, EveryProblemIsReported) {
  std::string text = replace_line(replace_line(kGood, 5, "  steps: -1"), 9, "  sizes: [a, 1]");
  const std::string err = error_of(write("x.yaml", text), {"optim.eps=0"});
  EXPECT_HAS(err, ":5: train.steps: expected an integer >= 1, got \"-1\"\n");
  EXPECT_HAS(err, ":9: model.sizes: expected a list of at least 2 integers >= 1, got \"a\" at index 0\n");
  EXPECT_HAS(err, "override 'optim.eps=0': optim.eps: expected a number > 0, got \"0\"");
}

TEST_F(ConfigTest, TypeChangedByAnOverrideChangesTheKeys) {
  auto p = write("x.yaml", kGood);
  EXPECT_EQ(error_of(p, {"model.type=conv"}), name("x.yaml") + ":9: model.sizes: unknown key");
  EXPECT_EQ(error_of(p, {"model.type=conv", "model.bias=maybe", "model.sizes=[1,1]"}),
            "override 'model.sizes=[1,1]': model.sizes: unknown key\n"
            "override 'model.bias=maybe': model.bias: expected true or false, got \"maybe\"");
}

// ---- what loads ----

TEST_F(ConfigTest, IncludesMergeInOrderAndOverridesComeLast) {
  write("common/a.yaml", "run: {seed: 1, dir: /tmp/a}\ntrain: {steps: 1, batch: 1, keep_last: 5}\n");
  write("common/b.yaml", "defaults: [../shared/c.yaml]\ntrain:\n  steps: 2\n");
  write("shared/c.yaml", "optim: {lr: 0.5, beta1: 0.5}\n");
  auto p = write("top.yaml",
                 "defaults: [common/a.yaml, common/b.yaml]\n"
                 "stage: regression\n"
                 "train: {batch: 3}\n"
                 "model: {type: mlp, sizes: [2, 1]}\n"
                 "optim: {beta1: 0.25}\n");
  Config cfg = load(p);
  EXPECT_EQ(cfg.get_int("train.steps"), 2);       // b.yaml comes after a.yaml
  EXPECT_EQ(cfg.get_int("train.batch"), 3);       // the including file beats its layers
  EXPECT_EQ(cfg.get_int("train.keep_last"), 5);   // maps merge: a.yaml's other keys stay
  EXPECT_EQ(cfg.get_int("run.seed"), 1);
  EXPECT_EQ(cfg.get_double("optim.lr"), 0.5);     // c.yaml, found relative to b.yaml
  EXPECT_EQ(cfg.get_double("optim.beta1"), 0.25);
  EXPECT_EQ(cfg.origin("train.steps").where(), name("common/b.yaml") + ":3");
  EXPECT_EQ(cfg.origin("optim.eps").where(), "default");

  Config over = load(p, {"train.steps=300", "run.dir=", "optim.lr=1e-4", "model.sizes=[2, 16, 1]", "train.steps=7"});
  EXPECT_EQ(over.get_int("train.steps"), 7);  // the last override wins
  EXPECT_EQ(over.get_path("run.dir"), fs::path());
  EXPECT_EQ(over.get_double("optim.lr"), 1e-4);
  EXPECT_EQ(over.get_list<int64_t>("model.sizes"), (std::vector<int64_t>{2, 16, 1}));
  EXPECT_EQ(over.origin("train.steps").where(), "override 'train.steps=7'");
}

TEST_F(ConfigTest, AnEmptySectionKeepsItsLayersAndAnEmptyConfigSaysSo) {
  write("base.yaml", kGood);
  Config cfg = load(write("x.yaml", "defaults: base.yaml\ntrain:\nrun:\n  dir: out\n"));
  EXPECT_EQ(cfg.get_int("train.steps"), 10);
  EXPECT_EQ(cfg.get_int("run.seed"), 3);
  EXPECT_EQ(cfg.get_path("run.dir"), fs::path("out"));
  Config empty;
  EXPECT_THROW(empty.get_int("train.steps"), Error);
}

TEST_F(ConfigTest, DefaultsAreFilledIn) {
  Config cfg = load(write("my-run.yaml", kGood));
  EXPECT_EQ(cfg.get_string("run.name"), "my-run");  // the file's stem
  EXPECT_EQ(cfg.get_path("run.dir"), fs::path());
  EXPECT_EQ(cfg.get_path("data"), fs::path());
  EXPECT_EQ(cfg.get_int("train.checkpoint_every"), 0);
  EXPECT_EQ(cfg.get_int("train.keep_last"), 3);
  EXPECT_EQ(cfg.get_string("model.activation"), "tanh");
  EXPECT_EQ(cfg.type_of("optim"), "adam");  // the section's default type
  EXPECT_DOUBLE_EQ(cfg.get_double("optim.beta2"), 0.999);
  EXPECT_DOUBLE_EQ(cfg.get_double("optim.eps"), 1e-8);
  EXPECT_EQ(cfg.get_double("optim.weight_decay"), 0.0);
  Config conv = load(write("c.yaml", replace_line(replace_line(kGood, 8, "  type: conv"), 9, "")));
  EXPECT_EQ(conv.get_bool("model.bias"), true);
  EXPECT_EQ(conv.get_list<double>("model.gains"), (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(conv.get_list<std::string>("model.tags"), (std::vector<std::string>{"a", "b"}));
}

TEST_F(ConfigTest, TypedGettersAndSections) {
  Config cfg = load(write("x.yaml", kGood), {"model.activation=relu", "run.name=null"});
  EXPECT_EQ(cfg.type_of(""), "regression");
  EXPECT_EQ(cfg.type_of("model"), "mlp");
  EXPECT_EQ(cfg.get_string("stage"), "regression");
  EXPECT_EQ(cfg.get_string("run.name"), "");  // YAML null reads as an empty string
  Config model = cfg.section("model");
  EXPECT_EQ(model.prefix(), "model");
  EXPECT_EQ(model.get_list<int>("sizes"), (std::vector<int>{2, 8, 1}));
  EXPECT_EQ(model.get_list<double>("sizes"), (std::vector<double>{2, 8, 1}));
  EXPECT_EQ(model.get_string("activation"), "relu");
  EXPECT_EQ(model.type_of(""), "mlp");
  EXPECT_EQ(cfg.section("optim").get_double("lr"), 0.01);
  EXPECT_EQ(cfg.get_double("train.steps"), 10.0);  // an int reads as a double too
  EXPECT_TRUE(cfg.has("train"));
  EXPECT_TRUE(cfg.has("train.steps"));
  EXPECT_FALSE(cfg.has("train.stepz"));
  EXPECT_EQ(model.keys().size(), 3u);
  EXPECT_EQ(cfg.spec("optim.beta1").range_text(), "[0, 1)");

  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message([&] { cfg.get_int("optim.lr"); }), "config: optim.lr is float; get_int does not apply");
  EXPECT_EQ(message([&] { cfg.get_bool("train.steps"); }), "config: train.steps is int; get_bool does not apply");
  EXPECT_EQ(message([&] { cfg.get_int("train.stepz"); }), "config: no key 'train.stepz' (did you mean train.steps?)");
  EXPECT_HAS(message([&] { cfg.section("modle"); }), "config: no section 'modle' (did you mean model?)");
  EXPECT_HAS(message([&] { cfg.type_of("train"); }), "'train' is not a typed section");
  EXPECT_HAS(message([&] { model.get_list<std::string>("sizes"); }), "model.sizes is list<int>");
}

// Every spelling of the one scalar parser (framework/core/scalar_parse.h) reads in a config, normalised.
TEST_F(ConfigTest, ScalarSpellingsOfTheSharedParser) {
  std::string text = replace_line(replace_line(kGood, 8, "  type: conv"), 9, "  channels: +16");
  for (const auto& [spelling, value] : std::vector<std::pair<std::string, bool>>{
           {"true", true}, {"True", true}, {"TRUE", true}, {"yes", true},
           {"false", false}, {"False", false}, {"FALSE", false}, {"no", false}}) {
    Config cfg = load(write("x.yaml", text), {"model.bias=" + spelling, "model.gains=[+1.5, .5, 2e-1]"});
    EXPECT_EQ(cfg.get_bool("model.bias"), value) << spelling;
    EXPECT_EQ(cfg.get_int("model.channels"), 16);
    EXPECT_EQ(cfg.get_list<double>("model.gains"), (std::vector<double>{1.5, 0.5, 0.2}));
  }
  EXPECT_HAS(error_of(write("x.yaml", text), {"model.bias=on"}), "model.bias: expected true or false, got \"on\"");
  EXPECT_HAS(error_of(write("x.yaml", replace_line(text, 9, "  channels: +-16"))),
             "model.channels: expected an integer >= 1, got \"+-16\"");
}

TEST_F(ConfigTest, DumpRoundTrips) {
  Config cfg = load(write("x.yaml", kGood), {"run.name=null", "run.dir='a dir: with colon'", "optim.eps=1e-12",
                                             "optim.weight_decay=3"});
  const std::string text = cfg.dump();
  EXPECT_HAS(text, "stage: regression\n");
  EXPECT_HAS(text, "  sizes: [2, 8, 1]\n");
  EXPECT_HAS(text, "  eps: 1e-12\n");
  EXPECT_HAS(text, "  weight_decay: 3.0\n");
  Config again = load(write("x-again.yaml", text));
  EXPECT_EQ(again.dump(), text);
  EXPECT_EQ(again.get_string("run.name"), "");
  EXPECT_EQ(again.get_string("run.dir"), "a dir: with colon");
  EXPECT_EQ(again.get_double("optim.eps"), 1e-12);
  EXPECT_EQ(cfg.section("model").dump(), "type: mlp\nsizes: [2, 8, 1]\nactivation: tanh\n");
  // A string that reads as null survives the trip quoted.
  Config named = load(write("y.yaml", kGood), {"run.name='null'"});
  EXPECT_EQ(named.get_string("run.name"), "null");
  EXPECT_EQ(load(write("y-again.yaml", named.dump())).get_string("run.name"), "null");
}

TEST_F(ConfigTest, ResolveKeysListsTheKeysThatApply) {
  auto p = write("x.yaml", replace_line(kGood, 5, "  steps: abc"));  // a bad value does not stop the listing
  std::vector<KeySpec> keys = Config::resolve_keys(p, {"model.type=conv"}, training_schema(), registry_);
  std::vector<std::string> names;
  for (const auto& k : keys) names.push_back(k.key);
  EXPECT_EQ(names, (std::vector<std::string>{"stage", "data", "run.seed", "run.dir", "run.name", "train.steps",
                                             "train.batch", "train.checkpoint_every", "train.keep_last", "model.type",
                                             "model.channels", "model.bias", "model.gains", "model.tags",
                                             "optim.type", "optim.lr", "optim.beta1", "optim.beta2", "optim.eps",
                                             "optim.weight_decay"}));
  const std::string table = format_key_table(keys);
  EXPECT_HAS(table, "train.steps");
  EXPECT_HAS(table, "(required)");
  EXPECT_HAS(table, "number of optimiser steps");
  EXPECT_HAS(table, "<config file stem>");
}

TEST(KeySpec, ExpectationsAndDefaults) {
  EXPECT_EQ(KeySpec::integer("a", 3, "").at_least(1).expectation(), "an integer >= 1");
  EXPECT_EQ(KeySpec::integer("a", 3, "").at_least(0).at_most(10).expectation(), "an integer in [0, 10]");
  EXPECT_EQ(KeySpec::number("a", 0.5, "").above(0).below(1).expectation(), "a number in (0, 1)");
  EXPECT_EQ(KeySpec::number("a", 0.5, "").at_most(2.5).expectation(), "a number <= 2.5");
  EXPECT_EQ(KeySpec::one_of("a", {"x", "y"}, "x", "").expectation(), "one of x|y");
  EXPECT_EQ(KeySpec::int_list("a", std::vector<int64_t>{1, 2}, "").default_text(), "[1, 2]");
  EXPECT_EQ(KeySpec::number("a", 1.0, "").default_text(), "1.0");
  EXPECT_EQ(KeySpec::integer("a", std::nullopt, "").default_text(), "(required)");
  EXPECT_STREQ(key_type_name(KeyType::FloatList), "list<float>");
}

// ---- the real configs ----

TEST(RealConfigs, EveryStageConfigOfConfigsSmallValidates) {
  stages::register_all();
  const fs::path small = hf::test::source_root() / "configs" / "small";
  int stage_configs = 0;
  for (const auto& entry : fs::directory_iterator(small)) {
    if (entry.path().extension() != ".yaml") continue;
    std::ifstream in(entry.path());
    std::string line;
    bool names_a_stage = false;
    while (std::getline(in, line)) names_a_stage |= line.rfind("stage:", 0) == 0;
    if (!names_a_stage) continue;  // a shared piece, included by others
    SCOPED_TRACE(entry.path().string());
    if (stages::is_pipeline_config(entry.path()))  // a pipeline names stage configs: each of them is checked here
      EXPECT_NO_THROW(stages::plan_pipeline(entry.path(), {"data=x.h5"}, "pipe"));
    else
      EXPECT_NO_THROW(load_training_config(entry.path()));
    ++stage_configs;
  }
  EXPECT_GE(stage_configs, 1);
}

TEST(RealConfigs, RegressionIncludesBase) {
  stages::register_all();
  Config cfg = load_training_config(hf::test::source_root() / "configs/small/regression.yaml");
  EXPECT_EQ(cfg.type_of(""), "regression");
  EXPECT_EQ(cfg.get_string("run.name"), "regression");
  EXPECT_EQ(cfg.get_int("train.steps"), 300);  // from base.yaml
  EXPECT_EQ(cfg.get_int("train.batch"), 256);
  EXPECT_EQ(cfg.get_list<int64_t>("model.sizes"), (std::vector<int64_t>{2, 32, 32, 1}));
  EXPECT_EQ(cfg.get_string("model.activation"), "tanh");
  EXPECT_EQ(cfg.type_of("optim"), "adam");
  EXPECT_EQ(cfg.get_double("optim.lr"), 0.01);
  EXPECT_HAS(cfg.origin("train.steps").where(), "base.yaml:");
}

}  // namespace
}  // namespace hf
