// The pipeline's SR chain (models/pipeline/superres_levels.h; paper §3.5, spec §7.3): levels by trained resolution,
// each multiplying G's resolution by its largest scale, one network a map each, bad chains named.
#include <gtest/gtest.h>

#include "models/pipeline/superres_levels.h"
#include "tests/support/op_check.h"

namespace hf::pipeline {
namespace {

TEST(SuperresLevels, SmallPipelineRunsItsX4NetworksFromGsResolution) {
  // Trained 16² -> 64² on the 64² dataset, run 64² -> 256².
  const std::vector<SuperresNetwork> n{{"superres_colour", {"C", "A"}, 64, 4}, {"superres_data", {"S", "displacement"}, 64, 4}};
  const std::vector<SuperresLevel> l = superres_levels(64, 64, n, "p.yaml");
  ASSERT_EQ(l.size(), 1u);
  EXPECT_EQ(l[0].res, 256);
  EXPECT_EQ(l[0].network_for(n, "C"), 0u);
  EXPECT_EQ(l[0].network_for(n, "S"), 1u);
  EXPECT_EQ(l[0].network_for(n, "displacement"), 1u);
  EXPECT_TRUE(superres_levels(64, 64, {}, "p.yaml").empty());
}

TEST(SuperresLevels, PaperChainGoesTo1024Then4096) {
  const std::vector<SuperresNetwork> n{{"superres_1k_colour_x2", {"C"}, 1024, 2},
                                       {"superres_1k_data", {"S", "displacement"}, 1024, 4},
                                       {"superres_4k_colour", {"C", "A"}, 4096, 4},
                                       {"superres_4k_data", {"S", "displacement"}, 4096, 4}};
  const std::vector<SuperresLevel> l = superres_levels(256, 512, n, "p.yaml");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].res, 1024);  // 256 x 4; the x2 network takes C at 512
  EXPECT_EQ(l[1].res, 4096);
  EXPECT_EQ(l[0].network_for(n, "C"), 0u);
  EXPECT_EQ(l[1].network_for(n, "C"), 2u);
  EXPECT_EQ(l[1].network_for(n, "displacement"), 3u);
}

TEST(SuperresLevels, BadChainsAreNamed) {
  test::expect_error([] { superres_levels(64, 64, {{"colour", {"C", "A"}, 64, 4}}, "p.yaml"); },
                     {"p.yaml", "0 networks for S"});
  test::expect_error(
      [] {
        superres_levels(64, 64, {{"a", {"C"}, 64, 4}, {"b", {"C", "S", "displacement"}, 64, 4}}, "p.yaml");
      },
      {"2 networks for C", "(a, b)"});
  test::expect_error([] { superres_levels(64, 64, {{"one", {"C", "S", "displacement"}, 64, 1}}, "p.yaml"); },
                     {"superres stage one", "scale > 1"});
  // A level that does not go above the translators' output.
  test::expect_error([] { superres_levels(64, 256, {{"x", {"C", "S", "displacement"}, 64, 4}}, "p.yaml"); },
                     {"not above the translators' 256"});
}

}  // namespace
}  // namespace hf::pipeline
