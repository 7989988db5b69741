// headforge eval fid | kid | features | nn | ita (issue 15): JSON on stdout, labels on random-weight numbers,
// pytorch-fid's own FID on its .npz statistics, features of one network only, the nearest-neighbour figures on a
// tiny prepared dataset (heads copied from training subjects sit at distance 0), ITA of known colours; bad input
// exits 1 naming the file or flag.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/map_data.h"
#include "datasets/prepare/prepare.h"
#include "datasets/skin/colour.h"
#include "eval/fid_inputs.h"
#include "eval/geometry_metrics.h"
#include "eval/nearest_neighbour.h"
#include "framework/core/rng.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "framework/io/npy/npy.h"
#include "framework/ops/ops.h"
#include "models/inception/fid_inception.h"
#include "tests/support/cli_run.h"
#include "tests/support/expect_has.h"
#include "tests/support/fixtures.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"

namespace hf {
namespace {

namespace fs = std::filesystem;
using test::run_headforge;

class EvalMetricsCliTest : public test::TempDirTest {
 protected:
  test::CliResult eval(const std::string& args) const { return run_headforge("eval " + args, dir_); }
  void write_pngs(const std::string& folder, int n, uint64_t seed) const {
    fs::create_directories(dir_ / folder);
    Generator gen(seed, 0);
    for (int i = 0; i < n; ++i)
      io::write_image(dir_ / folder / ("img" + std::to_string(i) + ".png"), Tensor::rand({3, 24, 32}, gen),
                      {.format = io::PixelFormat::uint8});
  }
};

TEST_F(EvalMetricsCliTest, FidOfPytorchFidStatisticsFiles) {
  const fs::path fx = test::fixtures_dir() / "inception";
  const test::CliResult r = eval("fid '" + (fx / "stats_a.npz").string() + "' '" + (fx / "stats_b.npz").string() +
                                 "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["metric"], "fid");
  const double want = test::Fixture::named("inception/fid_reference").number("fid");
  EXPECT_NEAR(j["fid"].get<double>(), want, 1e-9 * want);
  EXPECT_EQ(j["dims"], 8);
  EXPECT_EQ(j["a"]["kind"], "statistics");
  EXPECT_HAS(j["resize"].get<std::string>(), "align_corners=False");
  // Text by default, naming both inputs.
  const test::CliResult t = eval("fid '" + (fx / "stats_a.npz").string() + "' '" + (fx / "stats_b.npz").string() + "'");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_HAS(t.out, "FID 13.99");
  // KID has no features to work on in a statistics file.
  const test::CliResult k = eval("kid '" + (fx / "stats_a.npz").string() + "' '" + (fx / "stats_b.npz").string() + "'");
  EXPECT_EQ(k.code, 1);
  EXPECT_HAS(k.err, "stats_a.npz: a statistics file (mu, sigma) has no features");
}

TEST_F(EvalMetricsCliTest, FeaturesOfRandomInception) {
  write_pngs("a", 2, 1);
  // No weights: the command says what to pass and stops.
  test::CliResult r = eval("features --images a --out fa.npy");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "no FID Inception weights: pass --weights W.h5");
  EXPECT_HAS(r.err, "--features random-inception --seed S");
  EXPECT_FALSE(fs::exists(dir_ / "fa.npy"));
  r = eval("fid a a");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "a: an image folder needs the network");

  r = eval("features --images a --out fa.npy --features random-inception --seed 7 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["count"], 2);
  EXPECT_EQ(j["network"], "random-inception seed 7");
  EXPECT_EQ(j["note"], "not comparable to published FID");
  EXPECT_EQ(j["comparable_to_published_fid"], false);
  EXPECT_HAS(r.err, "not comparable to published FID");
  const Tensor f = io::read_npy(dir_ / "fa.npy");
  ASSERT_EQ(f.shape(), (Shape{2, 2048}));
  // Row i is image i in file-name order, through the network the library builds for the same seed.
  const Tensor img = unsqueeze(io::read_image(dir_ / "a" / "img1.png"), 0);
  const Tensor want = inception::random_fid_inception(7).net->features(img);
  test::expect_close("row 1", select(f, 0, 1), select(want, 0, 0), {1e-5, 1e-5});
  const auto side = nlohmann::json::parse(test::slurp(dir_ / "fa.npy.json"));
  EXPECT_EQ(side["network"], "random-inception seed 7");
  EXPECT_EQ(side["comparable"], false);
}

TEST_F(EvalMetricsCliTest, FidAndKidOfFeatureFiles) {
  const eval::FeatureSource random7{"random-inception seed 7", false};
  auto features = [](int64_t n, double shift, uint64_t seed) {
    Generator gen(seed, 0);
    Tensor t = Tensor::randn({n, 16}, gen);
    return add(t, shift);
  };
  eval::write_features(dir_ / "fa.npy", features(20, 0.0, 1), random7, "a");
  eval::write_features(dir_ / "fb.npy", features(15, 0.5, 2), random7, "b");
  test::CliResult r = eval("fid fa.npy fa.npy --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["fid"].get<double>(), 0.0, 1e-9);
  EXPECT_EQ(j["note"], "not comparable to published FID");
  EXPECT_EQ(j["a"]["network"], "random-inception seed 7");
  EXPECT_EQ(j["a"]["samples"], 20);
  r = eval("fid fa.npy fb.npy --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const double ab = nlohmann::json::parse(r.out)["fid"].get<double>();
  EXPECT_GT(ab, 1.0);
  r = eval("fid fb.npy fa.npy");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_HAS(r.out, "[not comparable to published FID]");
  r = eval("kid fa.npy fb.npy --subsets 10 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["metric"], "kid");
  EXPECT_EQ(j["subset_size"], 15);
  EXPECT_GT(j["kid"].get<double>(), 0.0);
  EXPECT_TRUE(j["kid_std"].is_number());
  EXPECT_EQ(j["note"], "not comparable to published FID");

  // Features of another network are refused; an .npy without sidecar is compared with a warning.
  eval::write_features(dir_ / "fc.npy", features(15, 0.5, 2), {"random-inception seed 8", false}, "c");
  r = eval("fid fa.npy fc.npy");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "a distance compares features of one network");
  io::write_npy(dir_ / "bare.npy", features(15, 0.5, 2));
  r = eval("fid fa.npy bare.npy");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_HAS(r.err, "the network behind bare.npy is unknown");
}

TEST_F(EvalMetricsCliTest, BadInputsAreNamed) {
  test::CliResult r = eval("fid missing.npz other.npz");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "missing.npz: no such file");
  std::ofstream(dir_ / "notes.txt") << "x";
  r = eval("fid notes.txt notes.txt");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "notes.txt: expected an image folder, an .npy feature matrix or an .npz statistics file");
  r = eval("features --images . --out f.npy --weights nope.h5");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "nope.h5");
  r = eval("features --images . --out f.npy --features other");
  EXPECT_EQ(r.code, 2);
  r = eval("ita missing.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "missing.png: no such image");
  r = eval("nn --data missing.h5");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "--data 'missing.h5': file not found");
}

TEST_F(EvalMetricsCliTest, ItaOfKnownColours) {
  // Left half sRGB red (L* 53.24, a* 80.09, b* 67.20), right half white (L* 100, b* 0).
  const int64_t h = 4, w = 8;
  Tensor img = Tensor::zeros({3, h, w}), mask = Tensor::zeros({1, h, w});
  float* p = img.data<float>();
  float* m = mask.data<float>();
  for (int64_t y = 0; y < h; ++y)
    for (int64_t x = 0; x < w; ++x) {
      const bool left = x < w / 2;
      p[y * w + x] = 1.0f;
      p[h * w + y * w + x] = p[2 * h * w + y * w + x] = left ? 0.0f : 1.0f;
      m[y * w + x] = left ? 1.0f : 0.0f;
    }
  io::write_image(dir_ / "c.png", img, {.format = io::PixelFormat::uint8});
  io::write_image(dir_ / "mask.png", mask, {.format = io::PixelFormat::uint8});
  test::CliResult r = eval("ita c.png --mask mask.png --json");
  ASSERT_EQ(r.code, 0) << r.err;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["metric"], "ita");
  EXPECT_EQ(j["pixels"], 16);
  EXPECT_NEAR(j["L"].get<double>(), 53.24, 0.01);
  EXPECT_NEAR(j["a"].get<double>(), 80.09, 0.01);
  EXPECT_NEAR(j["b"].get<double>(), 67.20, 0.01);
  EXPECT_NEAR(j["ita"].get<double>(), std::atan((53.2408 - 50.0) / 67.2032) * 180.0 / std::acos(-1.0), 0.01);
  // Without a mask: the mean over every pixel.
  r = eval("ita c.png --json");
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["pixels"], 32);
  EXPECT_NEAR(j["L"].get<double>(), (53.2408 + 100.0) / 2.0, 0.01);
  io::write_image(dir_ / "small.png", Tensor::ones({1, 2, 2}), {.format = io::PixelFormat::uint8});
  r = eval("ita c.png --mask small.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_HAS(r.err, "--mask small.png: 2x2, expected the image's 8x4");
}

TEST_F(EvalMetricsCliTest, NearestNeighbourOnATinyDataset) {
  test::TinyScanSetOptions so;
  so.with_M = true;
  test::write_tiny_scan_set(dir_ / "scans", so);
  data::PrepareOptions po;
  po.resolutions = {16, 32};
  data::prepare_dataset(dir_ / "scans", dir_ / "data.h5", po);
  const data::GeometryData g = data::read_geometry_data(dir_ / "data.h5");
  const data::MapData maps = data::read_map_data(dir_ / "data.h5", 32, {"M"});
  const std::vector<int64_t> train = g.indices(0);
  ASSERT_GE(train.size(), 3u);
  const Tensor idx = Tensor::from_vector<int64_t>(train, {static_cast<int64_t>(train.size())});
  const Tensor V = index_select(g.vertices, 0, idx).contiguous_copy();
  const Tensor M = index_select(maps.map("M"), 0, idx).contiguous_copy();

  // Heads that are copies of two training subjects: generated-data distances of 0.
  for (int k = 0; k < 2; ++k) {
    const fs::path head = dir_ / "heads" / ("000" + std::to_string(k));
    fs::create_directories(head / "maps");
    io::TriMesh mesh = g.tmpl.mesh;
    const std::vector<float> v = select(V, 0, k).contiguous_copy().to_vector<float>();
    for (size_t i = 0; i < mesh.positions.size(); ++i) mesh.positions[i] = {v[3 * i], v[3 * i + 1], v[3 * i + 2]};
    io::write_obj(head / "mesh.obj", mesh);
    io::write_image(head / "maps" / "melanin_M.exr", select(M, 0, k), {.format = io::PixelFormat::float32});
  }
  const test::CliResult r = eval("nn --data data.h5 --heads heads --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["metric"], "nn");
  EXPECT_EQ(j["res"], 32);  // the file's highest
  EXPECT_EQ(j["generated_heads"], 2);
  EXPECT_NEAR(j["geometry_data_data_cm"].get<double>(), eval::nearest_neighbour_distance(V, V, true), 1e-9);
  EXPECT_NEAR(j["M_data_data"].get<double>(), eval::nearest_rms_distance(M, M, true).mean, 1e-9);
  EXPECT_GT(j["geometry_data_data_cm"].get<double>(), 0.0);
  EXPECT_GT(j["M_data_data"].get<double>(), 0.0);
  EXPECT_NEAR(j["geometry_generated_data_cm"].get<double>(), 0.0, 1e-4);
  EXPECT_NEAR(j["M_generated_data"].get<double>(), 0.0, 1e-4);
  // --res 16 without heads; a resolution the file lacks is named.
  test::CliResult t = eval("nn --data data.h5 --res 16");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_HAS(t.out, "data-data:");
  t = eval("nn --data data.h5 --res 64");
  EXPECT_EQ(t.code, 1);
  EXPECT_HAS(t.err, "64");
  t = eval("nn --data data.h5 --res 16 --heads heads");
  EXPECT_EQ(t.code, 1);
  EXPECT_HAS(t.err, "melanin_M.exr");
}

}  // namespace
}  // namespace hf
