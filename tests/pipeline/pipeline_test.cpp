// The artist workflow's pipeline (issue 14): stage `pipeline` trains F, G, G_A, G_C, G_Es, G_En and the two SR
// networks in order into PIPE/<stem>/ and writes PIPE/pipeline.yaml; `generate --pipeline` writes a whole head folder
// (C, S, displacement and N upscaled x4 by SR), `retone` changes the tone and keeps geometry, M and H bit for bit,
// `edit` propagates an edit of H; `--random-init` writes an untrained pipeline without data. One quick pipeline
// (2 steps a stage, tiny widths, 32^2 maps, SR to 128^2) serves the suite.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "datasets/prepare/prepare.h"
#include "experiments/stages/pipeline_run.h"
#include "experiments/stages/stages.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"
#include "models/pipeline/head_folder.h"
#include "models/pipeline/pipeline_file.h"
#include "tests/support/cli_run.h"
#include "tests/support/op_check.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"
#include "tests/support/tiny_scan_set.h"

namespace hf::stages {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = hf::test::source_root();
const fs::path kPipelineConfig = kRoot / "configs/small/pipeline.yaml";

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

class PipelineTest : public test::TempDirTest {
 protected:
  static void SetUpTestSuite() {
    suite_ = fs::temp_directory_path() / ("hf-pipeline-" + std::to_string(::getpid()));
    fs::remove_all(suite_);
    test::TinyScanSetOptions so;
    so.grid = 24;
    so.subjects = 8;
    so.with_M = so.with_displacement = so.with_alpha = true;
    test::write_tiny_scan_set(suite_ / "scans", so);
    data::PrepareOptions po;
    po.resolutions = {32};
    data::prepare_dataset(suite_ / "scans", suite_ / "data.h5", po);
    ASSERT_EQ(run_pipeline(kPipelineConfig, overrides(), {.out = suite_ / "pipe", .resume = "", .init = "", .log_level = "info", .quiet = true}),
              PipelineOutcome::finished);
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(suite_, ec);
  }

  // Every stage two steps at tiny widths; keys without a stage prefix reach each stage that has them.
  static std::vector<std::string> overrides() {
    return {"data=" + (suite_ / "data.h5").string(), "res=32", "train.epochs=0", "train.steps=2",
            "train.checkpoint_every=0",
            // F: the smallest hierarchy
            "geometry.model.cheb_k=2", "geometry.train.batch=4", "geometry.model.full_factors=[4]",
            "geometry.model.part_factors=[2]", "geometry.model.encoder_channels=[4]",
            "geometry.model.decoder_channels=[4]",
            // G
            "texture.model.z_dim=4", "texture.model.w_dim=8", "texture.model.mapping_layers=1",
            "texture.model.d_mapping_layers=1", "texture.model.channel_base=64", "texture.model.channel_max=8",
            "texture.train.batch=4",
            // the translators (model.depth is a U-Net key: only they have it); init_gain 1 so that two steps
            // leave networks that respond to their inputs beyond 16-bit rounding
            "model.depth=4", "model.ngf=4", "model.init_gain=1", "discriminator.n_layers=2", "discriminator.ndf=4", "displacement.patch=16",
            // a depth-2 G_C: local even untrained, so an edit's reach stays within its receptive field
            "reflectance.model.depth=2",
            // SR (x4, trained 8^2 -> 32^2, run 32^2 -> 128^2): one narrow block each
            "superres_colour.model.num_block=1", "superres_colour.model.num_feat=8",
            "superres_colour.model.num_grow_ch=4", "superres_data.model.num_block=1",
            "superres_data.model.num_feat=8", "superres_data.model.num_grow_ch=4"};
  }

  static test::CliResult headforge(const std::string& args) { return test::run_headforge(args, suite_); }

  // A head folder made once per test under dir_.
  fs::path generate(const std::string& name, const std::string& extra = "") {
    const fs::path out = dir_ / name;
    const test::CliResult r =
        headforge("generate --pipeline '" + (suite_ / "pipe").string() + "' --out '" + out.string() + "' --seed 3 " + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  }

  static fs::path suite_;
};

fs::path PipelineTest::suite_;

TEST_F(PipelineTest, PipelineFileNamesEveryStageInOrder) {
  const pipeline::PipelineFile p = pipeline::read_pipeline_file(suite_ / "pipe");
  const std::vector<std::string> names{"geometry",     "texture",         "skin_tone",    "reflectance",
                                       "specular",     "displacement",    "superres_colour", "superres_data"};
  ASSERT_EQ(p.stages.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    SCOPED_TRACE(names[i]);
    EXPECT_EQ(p.stages[i].stage, i < 6 ? names[i] : "superres");
    EXPECT_EQ(p.stages[i].name, names[i]);  // the config's stem
    const fs::path ck = (suite_ / "pipe" / p.stages[i].checkpoint).lexically_normal();
    EXPECT_EQ(ck, suite_ / "pipe" / names[i] / "checkpoints/ckpt-2.h5");
    EXPECT_EQ(p.stages[i].params_sha256, io::tensors_sha256(io::load_checkpoint(ck).model.parameters));
  }
  EXPECT_EQ(p.res_G, 32);
  EXPECT_EQ(p.res_C, 32);
  EXPECT_EQ(p.res_superres, std::vector<int64_t>{128});  // 32 x 4
  EXPECT_EQ(p.res_output, 128);
  EXPECT_FALSE(p.untrained);
  // The texture stage was conditioned on the pipeline's own F.
  const io::Checkpoint tex = io::load_checkpoint(p.checkpoint_of("texture"));
  EXPECT_NE(tex.config_yaml.find((suite_ / "pipe/geometry/checkpoints/latest.h5").string()), std::string::npos);
}

TEST_F(PipelineTest, ResumeAutoKeepsFinishedStages) {
  const std::string before = bytes_of(suite_ / "pipe/pipeline.yaml");
  const std::string ck = bytes_of(suite_ / "pipe/texture/checkpoints/ckpt-2.h5");
  EXPECT_EQ(run_pipeline(kPipelineConfig, overrides(), {.out = suite_ / "pipe", .resume = "auto", .init = "", .log_level = "info", .quiet = true}),
            PipelineOutcome::finished);
  EXPECT_EQ(bytes_of(suite_ / "pipe/pipeline.yaml"), before);
  EXPECT_EQ(bytes_of(suite_ / "pipe/texture/checkpoints/ckpt-2.h5"), ck);
  // Without --resume, a pipeline folder that holds checkpoints is refused.
  test::expect_error([&] { run_pipeline(kPipelineConfig, overrides(), {.out = suite_ / "pipe", .resume = "", .init = "", .log_level = "info", .quiet = true}); },
                     {"already holds checkpoints", "--resume auto"});
}

TEST_F(PipelineTest, BadOverridesAndConfigsAreNamed) {
  test::expect_error([&] { plan_pipeline(kPipelineConfig, {"data=x.h5", "no.such.key=1"}, dir_); },
                     {"override 'no.such.key=1'", "no stage of the pipeline"});
  test::expect_error([&] { plan_pipeline(kPipelineConfig, {"data=x.h5", "texture.no_key=1"}, dir_); },
                     {"stage texture", "no_key"});
  std::ofstream(dir_ / "p.yaml") << "stage: pipeline\nstages: [" << (kRoot / "configs/small/texture.yaml").string()
                                 << "]\n";
  test::expect_error([&] { plan_pipeline(dir_ / "p.yaml", {"data=x.h5"}, dir_); },
                     {"0 geometry configs", "exactly one"});
  // The SR levels are checked before anything trains: one without a network for S is named.
  {
    std::ofstream sr(dir_ / "sr.yaml");
    sr << "stage: pipeline\nstages: [";
    for (const char* c : {"geometry", "texture", "skin_tone", "reflectance", "specular", "displacement"})
      sr << (kRoot / "configs/small" / (std::string(c) + ".yaml")).string() << ", ";
    sr << (kRoot / "configs/small/superres_colour.yaml").string() << "]\n";
  }
  test::expect_error([&] { plan_pipeline(dir_ / "sr.yaml", {"data=x.h5"}, dir_); }, {"0 networks for S", "superres"});
  // The paper-size pipeline plans: its SR chain reaches 1024 and 4096.
  EXPECT_NO_THROW(plan_pipeline(kRoot / "configs/paper/pipeline.yaml", {"data=x.h5"}, dir_));
  EXPECT_TRUE(is_pipeline_config(kPipelineConfig));
  EXPECT_FALSE(is_pipeline_config(kRoot / "configs/small/texture.yaml"));
}

TEST_F(PipelineTest, GenerateWritesEveryMapAndIsDeterministic) {
  // Default: the highest resolution, SR's 128^2 for C, S, displacement and N; M, H and A at G's 32^2.
  const fs::path a = generate("a"), b = generate("b");
  for (const std::string& f : pipeline::head_map_files()) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(fs::is_regular_file(a / "maps" / f));
    const bool networks = f == "melanin_M.exr" || f == "detail_H.png" || f == "color_A.png";
    EXPECT_EQ(io::probe_image(a / "maps" / f).width, networks ? 32 : 128);
    EXPECT_EQ(io::probe_image(a / "maps" / f).height, networks ? 32 : 128);
    EXPECT_EQ(bytes_of(a / "maps" / f), bytes_of(b / "maps" / f));
  }
  for (const char* f : {"mesh.obj", "latent.yaml", "head.yaml", "preview.png", "head.glb"}) EXPECT_TRUE(fs::is_regular_file(a / f)) << f;
  const pipeline::HeadRecord r = pipeline::read_head_record(a);
  EXPECT_EQ(r.source, "generate");
  EXPECT_EQ(r.skin_tone_alpha, 1.0);
  EXPECT_EQ(r.texture_res, 128);
  EXPECT_FALSE(r.untrained);
  EXPECT_EQ(r.pipeline_sha256, pipeline::pipeline_sha256(suite_ / "pipe"));
  // N is the spectral normal map of the written (upscaled) displacement: unit vectors.
  const pipeline::HeadMaps m = pipeline::read_head_maps(a);
  const std::vector<float> n = m.derived.normal_N.to_vector<float>();
  for (int64_t i = 0; i < 128 * 128; i += 373) EXPECT_NEAR(std::hypot(n[i], n[16384 + i], n[32768 + i]), 1.0, 2e-4);
  // --texture-res at the highest resolution is the default; at G_C's (the intermediate) no SR runs.
  const fs::path high = generate("high", "--texture-res 128"), low = generate("low", "--texture-res 32");
  for (const std::string& f : pipeline::head_map_files()) {
    SCOPED_TRACE(f);
    EXPECT_EQ(bytes_of(a / "maps" / f), bytes_of(high / "maps" / f));
    EXPECT_EQ(io::probe_image(low / "maps" / f).width, 32);
  }
  EXPECT_EQ(pipeline::read_head_record(low).texture_res, 32);
  EXPECT_EQ(bytes_of(a / "maps/color_A.png"), bytes_of(low / "maps/color_A.png"));
  // A resolution the pipeline cannot write is named with those it can, before any head is written.
  const test::CliResult bad = headforge("generate --pipeline '" + (suite_ / "pipe").string() + "' --out '" +
                                        (dir_ / "c").string() + "' --texture-res 64");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--texture-res 64"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("32, 128"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "mesh.obj"));
}

TEST_F(PipelineTest, RetoneKeepsGeometryMelaninAndDetailBitForBit) {
  const fs::path head = generate("head");
  const fs::path out = dir_ / "dark";
  const test::CliResult r = headforge("retone '" + head.string() + "' --alpha 2.5 --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"mesh.obj", "maps/melanin_M.exr", "maps/detail_H.png"})
    EXPECT_EQ(bytes_of(head / f), bytes_of(out / f)) << f;
  const pipeline::HeadMaps a = pipeline::read_head_maps(head), b = pipeline::read_head_maps(out);
  EXPECT_GT(max(abs(a.derived.color_A - b.derived.color_A)).item(), 1e-3);
  EXPECT_EQ(b.derived.reflectance_C.size(1), 128);  // through SR, as the head was made
  const pipeline::HeadRecord rec = pipeline::read_head_record(out);
  EXPECT_EQ(rec.source, "retone");
  EXPECT_EQ(rec.texture_res, 128);
  EXPECT_EQ(rec.skin_tone_alpha, 2.5);
  EXPECT_EQ(rec.derived_from, fs::absolute(head).lexically_normal().string());
  // --alpha is required (a usage error), a folder that is not a head is named.
  EXPECT_EQ(headforge("retone '" + head.string() + "' --out '" + (dir_ / "x").string() + "'").code, 2);
  const test::CliResult bad = headforge("retone '" + dir_.string() + "' --alpha 2 --out '" + (dir_ / "y").string() + "'");
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("is not a head folder"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "y"));
}

TEST_F(PipelineTest, EditOfTheDetailMapChangesTheReflectanceMostlyInside) {
  const fs::path head = generate("head", "--texture-res 32");
  const pipeline::HeadMaps a = pipeline::read_head_maps(head);
  // Paint a square of H (wrinkles drawn in an image editor): texels 12..19 of the 32^2 map set to 0.8.
  std::vector<float> h = a.detail_H.to_vector<float>();
  for (int y = 12; y < 20; ++y)
    for (int x = 12; x < 20; ++x) h[y * 32 + x] = 0.8f;
  io::write_image(dir_ / "painted.png", Tensor::from_vector<float>(h, {1, 32, 32}), {.format = io::PixelFormat::uint16});
  const fs::path out = dir_ / "edited";
  const test::CliResult r = headforge("edit '" + head.string() + "' --detail-map '" + (dir_ / "painted.png").string() +
                                      "' --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const pipeline::HeadMaps b = pipeline::read_head_maps(out);
  EXPECT_EQ(bytes_of(head / "maps/melanin_M.exr"), bytes_of(out / "maps/melanin_M.exr"));
  EXPECT_EQ(bytes_of(head / "mesh.obj"), bytes_of(out / "mesh.obj"));
  const std::vector<float> c0 = a.derived.reflectance_C.to_vector<float>(), c1 = b.derived.reflectance_C.to_vector<float>();
  double inside = 0, total = 0;
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (int c = 0; c < 3; ++c) {
        const double d = std::abs(c1[c * 1024 + y * 32 + x] - c0[c * 1024 + y * 32 + x]);
        total += d;
        if (y >= 8 && y < 24 && x >= 8 && x < 24) inside += d;  // the square and 4 texels around it (1/4 of the map)
      }
  ASSERT_GT(total, 0.0);
  std::cout << "[ edit    ] share of |dC| within 4 texels of the painted square (1/4 of the map): " << inside / total
            << "\n";
  EXPECT_GT(inside / total, 0.5);
  // No edit given: a usage error; a map of the wrong aspect ratio is named and leaves no --out folder.
  EXPECT_EQ(headforge("edit '" + head.string() + "' --out '" + (dir_ / "n").string() + "'").code, 2);
  io::write_image(dir_ / "wide.png", Tensor::zeros({1, 16, 32}));
  const test::CliResult wide = headforge("edit '" + head.string() + "' --detail-map '" + (dir_ / "wide.png").string() +
                                         "' --out '" + (dir_ / "w").string() + "'");
  EXPECT_EQ(wide.code, 1);
  EXPECT_NE(wide.err.find("wide.png"), std::string::npos) << wide.err;
  EXPECT_FALSE(fs::exists(dir_ / "w"));
}

TEST_F(PipelineTest, EditThroughSuperresChangesEachMapByTheEditsDifference) {
  const fs::path head = generate("head");  // at SR's 128^2
  // An erase mask that covers nothing leaves H as it is: C' = C + SR(G_C(A, H)) - SR(G_C(A, H)) = C, bit for bit.
  io::write_image(dir_ / "none.png", Tensor::zeros({1, 32, 32}));
  const fs::path same = dir_ / "same";
  const test::CliResult r0 = headforge("edit '" + head.string() + "' --erase-mask '" + (dir_ / "none.png").string() +
                                       "' --out '" + same.string() + "'");
  ASSERT_EQ(r0.code, 0) << r0.err;
  for (const char* f : {"maps/reflectance_C.png", "maps/specular_S.png", "maps/displacement.exr", "maps/normal_N.png"})
    EXPECT_EQ(bytes_of(head / f), bytes_of(same / f)) << f;
  // A painted H changes the upscaled C; geometry, M and A stay.
  std::vector<float> h = pipeline::read_head_maps(head).detail_H.to_vector<float>();
  for (int y = 12; y < 20; ++y)
    for (int x = 12; x < 20; ++x) h[y * 32 + x] = 0.8f;
  io::write_image(dir_ / "painted.png", Tensor::from_vector<float>(h, {1, 32, 32}), {.format = io::PixelFormat::uint16});
  const fs::path out = dir_ / "edited";
  const test::CliResult r1 = headforge("edit '" + head.string() + "' --detail-map '" + (dir_ / "painted.png").string() +
                                       "' --out '" + out.string() + "'");
  ASSERT_EQ(r1.code, 0) << r1.err;
  const pipeline::HeadMaps a = pipeline::read_head_maps(head), b = pipeline::read_head_maps(out);
  EXPECT_EQ(b.derived.reflectance_C.size(1), 128);
  EXPECT_GT(max(abs(a.derived.reflectance_C - b.derived.reflectance_C)).item(), 1e-4);
  for (const char* f : {"mesh.obj", "maps/melanin_M.exr", "maps/color_A.png"}) EXPECT_EQ(bytes_of(head / f), bytes_of(out / f)) << f;
}

TEST_F(PipelineTest, RandomInitWritesAnUntrainedPipelineWithoutData) {
  std::vector<std::string> o = overrides();
  o.erase(o.begin());  // no data=
  const fs::path pipe = dir_ / "untrained";
  ASSERT_EQ(run_pipeline(kPipelineConfig, o, {.out = pipe, .resume = "", .init = "", .quiet = true, .random_init = true}),
            PipelineOutcome::finished);
  const pipeline::PipelineFile p = pipeline::read_pipeline_file(pipe);
  EXPECT_TRUE(p.untrained);
  ASSERT_EQ(p.stages.size(), 8u);
  for (const pipeline::PipelineStage& s : p.stages) {
    SCOPED_TRACE(s.name);
    const io::Checkpoint ck = io::load_checkpoint(pipe / s.checkpoint);
    EXPECT_EQ(ck.step, 0);
    EXPECT_EQ(s.params_sha256, io::tensors_sha256(ck.model.parameters));
    EXPECT_TRUE(fs::is_regular_file(pipe / s.name / "config.yaml"));
  }
  EXPECT_EQ(p.res_output, 128);
  // Its heads are complete and say untrained.
  const fs::path head = dir_ / "head";
  const test::CliResult r = headforge("generate --pipeline '" + pipe.string() + "' --out '" + head.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(pipeline::read_head_record(head).untrained);
  EXPECT_NE(bytes_of(head / "head.yaml").find("untrained: true"), std::string::npos);
  EXPECT_EQ(io::probe_image(head / "maps/reflectance_C.png").width, 128);
  // A folder that holds a pipeline's checkpoints is refused; --random-init takes a pipeline config.
  test::expect_error([&] { run_pipeline(kPipelineConfig, o, {.out = pipe, .resume = "", .init = "", .quiet = true, .random_init = true}); },
                     {"--random-init", "holds checkpoints already"});
  const test::CliResult one = headforge("train '" + (kRoot / "configs/small/texture.yaml").string() + "' --random-init");
  EXPECT_EQ(one.code, 1);
  EXPECT_NE(one.err.find("takes a pipeline config"), std::string::npos) << one.err;
}

TEST_F(PipelineTest, EraseMaskSetsTheDetailToTheSurroundingLevel) {
  const fs::path head = generate("head", "--texture-res 32");
  // A painted H that rises left to right (64^2, resampled to 32^2), and a mask over its middle square.
  std::vector<float> ramp(64 * 64), mask(64 * 64, 0.f);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      ramp[y * 64 + x] = static_cast<float>(x) / 63.f;
      if (y >= 24 && y < 40 && x >= 24 && x < 40) mask[y * 64 + x] = 1.f;
    }
  io::write_image(dir_ / "ramp.png", Tensor::from_vector<float>(ramp, {1, 64, 64}), {.format = io::PixelFormat::uint16});
  io::write_image(dir_ / "mask.png", Tensor::from_vector<float>(mask, {1, 64, 64}));
  const fs::path out = dir_ / "erased";
  const test::CliResult r = headforge("edit '" + head.string() + "' --detail-map '" + (dir_ / "ramp.png").string() +
                                      "' --erase-mask '" + (dir_ / "mask.png").string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<float> h = pipeline::read_head_maps(out).detail_H.to_vector<float>();
  // Inside (texels 13..18 at 32^2): one level, that of the ring around the square (the ramp's middle, ~0.5).
  for (int y = 13; y < 19; ++y)
    for (int x = 13; x < 19; ++x) EXPECT_NEAR(h[y * 32 + x], h[13 * 32 + 13], 1e-3) << y << "," << x;
  EXPECT_NEAR(h[16 * 32 + 16], 0.5, 0.05);
  // Far from it, the painted ramp.
  EXPECT_NEAR(h[2 * 32 + 2], 2.5 / 32, 0.03);
  EXPECT_NEAR(h[2 * 32 + 29], 29.5 / 32, 0.03);
}

}  // namespace
}  // namespace hf::stages
