// The texture gaps (issue 11 "Figures"; eval/texture_gaps.h) on hand-made maps whose gaps are known.
#include <gtest/gtest.h>

#include "eval/texture_gaps.h"
#include "tests/support/op_check.h"

namespace hf::eval {
namespace {

constexpr int64_t R = 4;

// Skin everywhere but the last row; beard the top-left 2x2 block.
data::MapData masks() {
  data::MapData d;
  d.file = "hand-made";
  d.res = R;
  std::vector<uint8_t> skin(R * R, 1), beard(R * R, 0);
  for (int64_t x = 0; x < R; ++x) skin[static_cast<size_t>((R - 1) * R + x)] = 0;
  for (int64_t y = 0; y < 2; ++y)
    for (int64_t x = 0; x < 2; ++x) beard[static_cast<size_t>(y * R + x)] = 1;
  d.masks["skin"] = Tensor::from_vector<uint8_t>(skin, {R, R});
  d.masks["beard"] = Tensor::from_vector<uint8_t>(beard, {R, R});
  return d;
}

// Subject s: melanin = base everywhere, + beard_add inside the beard.
Tensor maps_of(const std::vector<std::pair<double, double>>& subjects) {
  const auto S = static_cast<int64_t>(subjects.size());
  std::vector<float> v(static_cast<size_t>(S * 3 * R * R), 0.5f);
  for (int64_t s = 0; s < S; ++s)
    for (int64_t y = 0; y < R; ++y)
      for (int64_t x = 0; x < R; ++x)
        v[static_cast<size_t>(((s * 3) * R + y) * R + x)] = static_cast<float>(
            subjects[static_cast<size_t>(s)].first + (y < 2 && x < 2 ? subjects[static_cast<size_t>(s)].second : 0));
  return Tensor::from_vector<float>(v, {S, 3, R, R});
}

TEST(TextureGaps, MelaninFiguresMatchHandComputation) {
  const data::MapData m = masks();
  const auto [skin, beard] = melanin_figures(maps_of({{0.2, 0.0}, {0.4, 0.3}}), m);
  ASSERT_EQ(skin.size(), 2u);
  EXPECT_NEAR(skin[0], 0.2, 1e-6);
  EXPECT_NEAR(skin[1], 0.4 + 0.3 * 4.0 / 12.0, 1e-6);  // 4 beard texels of 12 skin texels
  EXPECT_NEAR(beard[0], 0.0, 1e-6);
  EXPECT_NEAR(beard[1], 0.3, 1e-6);
}

TEST(TextureGaps, DatasetGapsFollowTheLabels) {
  data::MapData m = masks();
  // Subjects: (ethnicity, gender): g1 female, g1 male, g6 female, g6 male, and a test-split g6 male that is ignored.
  m.maps["M"] = maps_of({{0.1, 0.0}, {0.1, 0.2}, {0.5, 0.0}, {0.5, 0.2}, {0.9, 0.9}});
  data::GeometryData labels;
  labels.file = "hand-made";
  labels.split = {0, 0, 0, 0, 1};
  labels.labels = {{"ethnicity", {"g1", "g6"}, {0, 0, 1, 1, 1}}, {"gender", {"female", "male"}, {0, 1, 0, 1, 1}}};
  const TextureGaps g = dataset_texture_gaps(m, labels, 0);
  EXPECT_NEAR(g.group.gap, 0.4, 1e-6);
  EXPECT_EQ(g.group.n_a, 2);
  EXPECT_NEAR(g.beard.gap, 0.2, 1e-6);
  EXPECT_NEAR(g.beard.se, 0.0, 1e-6);
  test::expect_error([&] { dataset_texture_gaps(m, labels, 0, {.group_a = {"ethnicity", "g3"}}); },
                     {"no class 'g3'"});
  data::MapData no_beard = m;
  no_beard.masks.erase("beard");
  test::expect_error([&] { dataset_texture_gaps(no_beard, labels, 0); }, {"beard"});
}

}  // namespace
}  // namespace hf::eval
