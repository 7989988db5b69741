// latent.yaml round trip (models/mesh_vae/latent_file.h).
#include "models/mesh_vae/latent_file.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::mesh_vae {
namespace {

using LatentFileTest = test::TempDirTest;

TEST_F(LatentFileTest, RoundTripIsBitExact) {
  LatentFile l;
  l.source = "generate";
  l.checkpoint = dir_.string() + "/a dir: odd/ckpt.h5";
  l.params_sha256 = "abc123";
  l.template_hash = "def456";
  l.classes = {{"age", "old"}, {"gender", "female"}};
  l.seed = 18446744073709551615ull;
  l.truncation = 0.7;
  Generator g(1);
  std::vector<float> z(16);
  for (float& v : z) v = static_cast<float>(g.normal() * 3.0) * 1.0e-3f;
  z[3] = 1.0e-30f;
  l.set_z({"a", "b", "c", "d"}, z);
  write_latent_file(dir_ / "latent.yaml", l);
  const LatentFile r = read_latent_file(dir_ / "latent.yaml");
  EXPECT_EQ(r.source, l.source);
  EXPECT_EQ(r.checkpoint, l.checkpoint);
  EXPECT_EQ(r.classes, l.classes);
  EXPECT_EQ(r.seed, l.seed);
  EXPECT_EQ(r.truncation, l.truncation);
  ASSERT_EQ(r.z_g.size(), 4u);
  EXPECT_EQ(r.z_g[2].first, "c");
  const std::vector<float> rz = r.z();
  ASSERT_EQ(rz.size(), z.size());
  EXPECT_EQ(std::memcmp(rz.data(), z.data(), z.size() * sizeof(float)), 0);
  // No temporary file left beside it.
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
}

TEST_F(LatentFileTest, ForeignOrBrokenFilesNameTheFile) {
  const auto p = dir_ / "x.yaml";
  std::ofstream(p) << "format: something-else\n";
  test::expect_error([&] { read_latent_file(p); }, {"x.yaml", "headforge-latent"});
  std::ofstream(p, std::ios::trunc) << "format: headforge-latent\nversion: 1\nz_g:\n  a: [1, 2]\n  b: [1]\n";
  test::expect_error([&] { read_latent_file(p); }, {"x.yaml", "z_g.b"});
  test::expect_error([&] { read_latent_file(dir_ / "missing.yaml"); }, {"missing.yaml", "not found"});
  LatentFile l;
  l.set_z({"a"}, {1.f});
  test::expect_error([&] { write_latent_file(dir_ / "no" / "such" / "l.yaml", l); }, {"does not exist"});
}

}  // namespace
}  // namespace hf::mesh_vae
