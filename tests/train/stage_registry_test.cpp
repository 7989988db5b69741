// The stage registry: the stages registered from their own files are all there (none dropped by the linker), a
// config type registry is filled from them, and an unknown name is an error naming the registered ones.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/io/config/config.h"
#include "framework/train/stage_registry.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

TEST(StageRegistry, EveryStageRegistersItselfWithHelpAndFactory) {
  std::vector<std::string> names;
  for (const train::Stage* s : train::StageRegistry::global().stages()) {
    names.push_back(s->name);
    EXPECT_FALSE(s->help.empty()) << s->name;
    EXPECT_TRUE(s->keys && s->register_components && s->create) << s->name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"displacement", "geometry", "reflectance", "regression", "skin_tone",
                                             "specular", "superres", "texture", "uv_baseline"}));
}

TEST(StageRegistry, FillsAConfigTypeRegistry) {
  TypeRegistry registry;
  train::StageRegistry::global().at("regression").register_types(registry);
  EXPECT_EQ(registry.names("stage"), (std::vector<std::string>{"regression"}));
  EXPECT_EQ(registry.help("stage", "regression"), train::StageRegistry::global().at("regression").help);
  EXPECT_NE(registry.find("model", "mlp"), nullptr);
  EXPECT_NE(registry.find("optim", "adam"), nullptr);

  TypeRegistry all;
  train::StageRegistry::global().register_types(all);
  EXPECT_EQ(all.names("stage"), (std::vector<std::string>{"displacement", "geometry", "reflectance", "regression",
                                                          "skin_tone", "specular", "superres", "texture",
                                                          "uv_baseline"}));
  EXPECT_EQ(all.names("model"),
            (std::vector<std::string>{"mlp", "part_vae", "rrdbnet", "srvgg", "stylegan2", "unet", "uv_baseline"}));
  EXPECT_EQ(all.names("discriminator"), (std::vector<std::string>{"multiscale_patch", "unet_sn"}));
}

TEST(StageRegistry, UnknownStageNamesTheRegisteredOnes) {
  test::expect_error([] { train::StageRegistry::global().at("super_resolution"); },
                     {"stage 'super_resolution'",
                      "registered: displacement, geometry, reflectance, regression, skin_tone, specular, superres, "
                      "texture"});
}

TEST(StageRegistry, ANameRegisteredTwiceIsAnError) {
  train::StageRegistry registry;
  const train::Stage regression = train::StageRegistry::global().at("regression");
  registry.add(regression);
  test::expect_error([&] { registry.add(regression); }, {"stage 'regression'", "registered twice"});
}

}  // namespace
}  // namespace hf
