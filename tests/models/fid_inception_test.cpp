// The FID Inception-v3 against pytorch-fid's network built on torchvision (scripts/make_inception_fixtures.py), both
// with the deterministic random weights of seed 7: the state dict's names and shapes, each block type alone, the
// trunk at 75x75 and the whole pool3 path (resize to 299 included).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

#include "framework/autograd/grad_mode.h"
#include "framework/ops/ops.h"
#include "models/inception/fid_inception.h"
#include "models/inception/random_weights.h"
#include "tests/support/fixtures.h"

namespace hf::inception {
namespace {

// float32 through ~50 layers against a float64 reference: relative to the output's largest magnitude.
void expect_near_scaled(const std::string& what, const Tensor& got, const Tensor& want, double rel) {
  double peak = 0.0;
  for (double v : want.to_double_vector()) peak = std::max(peak, std::abs(v));
  test::expect_close(what, to_dtype(got, DType::f64), want, {rel, rel * peak});
}

TEST(FidInception, StateDictIsTorchvisions) {
  const test::Fixture fx = test::Fixture::named("inception/fid_inception_pool3");
  FidInception net;
  const StateDict sd = net.state_dict();
  std::ostringstream lines;
  for (size_t i = 0; i < sd.size(); ++i) {
    if (i) lines << "\n";
    lines << sd[i].first << ":";
    for (int64_t d = 0; d < sd[i].second.dim(); ++d) lines << (d ? "x" : "") << sd[i].second.size(d);
  }
  EXPECT_EQ(static_cast<int64_t>(sd.size()), fx.integer("state_dict_entries"));
  EXPECT_EQ(static_cast<int64_t>(fnv1a64(lines.str())), fx.integer("state_dict_fnv1a64"));
}

TEST(FidInception, BlocksMatchPytorchFid) {
  const test::Fixture fx = test::Fixture::named("inception/fid_inception_blocks");
  const LoadedInception li = random_fid_inception(static_cast<uint64_t>(fx.integer("seed")));
  const FidInception& n = *li.net;
  const std::vector<std::pair<std::string, std::function<Tensor(const Tensor&)>>> blocks = {
      {"Mixed_5b", [&](const Tensor& x) { return n.Mixed_5b->forward(x); }},
      {"Mixed_6a", [&](const Tensor& x) { return n.Mixed_6a->forward(x); }},
      {"Mixed_6b", [&](const Tensor& x) { return n.Mixed_6b->forward(x); }},
      {"Mixed_7a", [&](const Tensor& x) { return n.Mixed_7a->forward(x); }},
      {"Mixed_7b", [&](const Tensor& x) { return n.Mixed_7b->forward(x); }},
      {"Mixed_7c", [&](const Tensor& x) { return n.Mixed_7c->forward(x); }},
  };
  NoGradGuard ng;
  for (const auto& [name, f] : blocks) expect_near_scaled(name, f(fx.get("x_" + name)), fx.get("y_" + name), 1e-5);
}

TEST(FidInception, Pool3MatchesPytorchFid) {
  const test::Fixture fx = test::Fixture::named("inception/fid_inception_pool3");
  const LoadedInception li = random_fid_inception(static_cast<uint64_t>(fx.integer("seed")));
  EXPECT_FALSE(li.comparable);
  const Tensor y75 = li.net->trunk(fx.get("x75"));
  ASSERT_EQ(y75.shape(), (Shape{1, kFeatureDim}));
  expect_near_scaled("trunk at 75x75", y75, fx.get("y75"), 1e-4);
  const Tensor y = li.net->features(fx.get("x"));
  ASSERT_EQ(y.shape(), (Shape{2, kFeatureDim}));
  expect_near_scaled("pool3 of 40x48 images", y, fx.get("y"), 1e-4);
  // Deterministic: a second pass gives the same bits.
  EXPECT_EQ(li.net->trunk(fx.get("x75")).to_vector<float>(), y75.to_vector<float>());
}

TEST(FidInception, RandomWeightsDependOnTheSeed) {
  FidInception a, b;
  fill_random_weights(a, 1);
  fill_random_weights(b, 2);
  EXPECT_NE(a.Conv2d_1a_3x3->conv->weight.to_vector<float>(), b.Conv2d_1a_3x3->conv->weight.to_vector<float>());
}

TEST(FidInception, RejectsBadInput) {
  FidInception net;
  try {
    net.features(Tensor::zeros({1, 4, 32, 32}));
    FAIL() << "a 4-channel input was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("FID Inception images"), std::string::npos) << e.what();
  }
  try {
    net.trunk(Tensor::zeros({1, 3, 64, 64}));
    FAIL() << "a 64x64 trunk input was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("75x75"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hf::inception
