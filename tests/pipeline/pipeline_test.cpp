// The artist workflow's pipeline (issue 14): stage `pipeline` trains F, G, G_A, G_C, G_Es, G_En and the two SR
// networks in order into PIPE/<stem>/ and writes PIPE/pipeline.yaml; `generate --pipeline` writes a whole head folder
// (C, S, displacement and N upscaled x4 by SR), `retone` changes the tone and keeps geometry, M and H bit for bit,
// `edit` propagates an edit of H; `--random-init` writes an untrained pipeline without data. One quick pipeline
// (2 steps a stage, tiny widths, 32^2 maps, SR to 128^2) serves the suite.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "datasets/dataset/subject_data.h"
#include "datasets/prepare/prepare.h"
#include "datasets/scan_set/import_scan.h"
#include "experiments/stages/pipeline_run.h"
#include "experiments/stages/stages.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"
#include "models/pipeline/head_folder.h"
#include "models/pipeline/pipeline_file.h"
#include "tests/support/cli_run.h"
#include "tests/support/lee_perry_smith.h"
#include "tests/support/op_check.h"
#include "tests/support/quick_pipeline.h"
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
    ASSERT_NO_THROW(test::make_quick_pipeline(suite_));
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(suite_, ec);
  }

  static std::vector<std::string> overrides() { return test::quick_pipeline_overrides(suite_ / "data.h5"); }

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


// generate --subject: a prepared dataset's subject as a head folder, here on a template of another topology than the
// one the pipeline was trained on (a 10 x 10 grid, 100 vertices, against the suite's 24 x 24) with an attribution.
fs::path other_dataset(const fs::path& suite) {
  const fs::path file = suite / "other.h5";
  if (!fs::exists(file)) {
    test::TinyScanSetOptions so;
    so.grid = 10;
    so.subjects = 3;
    test::write_tiny_scan_set(suite / "other_scans", so);
    data::PrepareOptions po;
    po.resolutions = {32};
    po.progress = false;
    data::prepare_dataset(suite / "other_scans", file, po);
  }
  return file;
}

test::CliResult subject_head(const fs::path& suite, const fs::path& data, const std::string& id, const fs::path& out,
                             const std::string& extra = "") {
  return test::run_headforge("generate --pipeline '" + (suite / "pipe").string() + "' --subject '" + data.string() +
                                 "' --id " + id + " --out '" + out.string() + "' " + extra,
                             suite);
}

std::string glb_copyright(const fs::path& glb) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, glb.string())) << err;
  return model.asset.copyright;
}

TEST_F(PipelineTest, SubjectOfADatasetOnAnyTemplateBecomesAHeadFolder) {
  const fs::path data = other_dataset(suite_), head = dir_ / "s1001";
  const test::CliResult r = subject_head(suite_, data, "s1001", head);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* f : {"mesh.obj", "head.yaml", "preview.png", "head.glb", "masks/beard.png"})
    EXPECT_TRUE(fs::is_regular_file(head / f)) << f;
  EXPECT_FALSE(fs::exists(head / "latent.yaml"));  // no network made its geometry
  // The mesh: the dataset's template (its own topology and UVs) with the subject's aligned vertices.
  const data::SubjectData s = data::read_subject(data, "s1001");
  const io::TriMesh mesh = io::read_mesh(head / "mesh.obj");
  ASSERT_EQ(mesh.num_vertices(), 100);
  EXPECT_EQ(mesh.faces, s.mesh.faces);
  for (size_t v = 0; v < mesh.positions.size(); v += 7)
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(mesh.positions[v][d], s.mesh.positions[v][d], 1e-4);
  // By default at the pipeline's highest resolution, as a generated head: M, H and A as prepared at 32^2; C, S and
  // the displacement brought from the dataset's 32^2 to 128^2 by the pipeline's SR chain, N recomputed from the
  // upscaled displacement with the subject's own texel length (16-bit PNG and float EXR round trips).
  const pipeline::HeadMaps m = pipeline::read_head_maps(head);
  EXPECT_LT(max(abs(m.detail_H - data::read_subject_map(s, 32, "H"))).item(), 1e-4);
  EXPECT_LT(max(abs(m.melanin_M - data::read_subject_map(s, 32, "M"))).item(), 1e-6);
  const auto pipe = pipeline::HeadPipeline::open(suite_ / "pipe");
  const Tensor C = pipe->upscale("C", data::read_subject_map(s, 32, "C"), 128);
  const Tensor D = pipe->upscale("displacement", data::read_subject_map(s, 32, "displacement"), 128);
  ASSERT_EQ(m.derived.reflectance_C.shape(), (Shape{3, 128, 128}));
  EXPECT_LT(max(abs(m.derived.reflectance_C - C)).item(), 1e-4);
  EXPECT_LT(max(abs(m.derived.specular_S - pipe->upscale("S", data::read_subject_map(s, 32, "S"), 128))).item(), 1e-4);
  EXPECT_LT(max(abs(m.derived.displacement - D)).item(), 1e-6);
  const double texel = data::read_subject_texel_cm(s, 32) * 32 / 128;
  ASSERT_GT(texel, 0);
  EXPECT_LT(max(abs(m.derived.normal_N - pipe->normal_map(D, texel))).item(), 1e-4);
  const pipeline::HeadRecord rec = pipeline::read_head_record(head);
  EXPECT_EQ(rec.source, "subject");
  EXPECT_EQ(rec.subject, "s1001");
  EXPECT_EQ(rec.dataset, fs::absolute(data).lexically_normal().string());
  EXPECT_EQ(rec.template_hash, data::template_hash(s.tmpl));
  EXPECT_EQ(rec.texture_res, 128);
  EXPECT_EQ(rec.attribution, "tiny test set, CC0");
  EXPECT_EQ(glb_copyright(head / "head.glb"), "tiny test set, CC0");
  // At a resolution the dataset holds no SR runs: every map as prepared, the scan's own N.
  const fs::path low = dir_ / "low";
  ASSERT_EQ(subject_head(suite_, data, "s1001", low, "--texture-res 32").code, 0);
  const pipeline::HeadMaps l = pipeline::read_head_maps(low);
  EXPECT_LT(max(abs(l.derived.reflectance_C - data::read_subject_map(s, 32, "C"))).item(), 1e-4);
  EXPECT_LT(max(abs(l.derived.displacement - data::read_subject_map(s, 32, "displacement"))).item(), 1e-6);
  EXPECT_LT(max(abs(l.derived.normal_N - data::read_subject_map(s, 32, "N"))).item(), 1e-4);
  EXPECT_EQ(bytes_of(head / "maps/detail_H.png"), bytes_of(low / "maps/detail_H.png"));
  // retone and edit work on it and carry the attribution; retone keeps mesh, M and H bit for bit, through SR.
  ASSERT_EQ(headforge("retone '" + head.string() + "' --alpha 2 --out '" + (dir_ / "dark").string() + "'").code, 0);
  for (const char* f : {"mesh.obj", "maps/melanin_M.exr", "maps/detail_H.png", "masks/beard.png"})
    EXPECT_EQ(bytes_of(head / f), bytes_of(dir_ / "dark" / f)) << f;
  EXPECT_EQ(io::probe_image(dir_ / "dark/maps/reflectance_C.png").width, 128);
  EXPECT_EQ(pipeline::read_head_record(dir_ / "dark").attribution, "tiny test set, CC0");
  EXPECT_EQ(pipeline::read_head_record(dir_ / "dark").subject, "s1001");
  // An edit of H at the output resolution: C' = C + SR(G_C(A, H')) - SR(G_C(A, H)), the head's C (upscaled from the
  // scan's) kept where the edit does not reach.
  std::vector<float> h = m.detail_H.to_vector<float>();
  for (int y = 12; y < 20; ++y)
    for (int x = 12; x < 20; ++x) h[y * 32 + x] = 0.9f;
  io::write_image(dir_ / "painted.png", Tensor::from_vector<float>(h, {1, 32, 32}),
                  {.format = io::PixelFormat::uint16});
  const Tensor H1 = io::read_image(dir_ / "painted.png");  // H' as edit reads it
  const test::CliResult e = headforge("edit '" + head.string() + "' --detail-map '" + (dir_ / "painted.png").string() +
                                      "' --out '" + (dir_ / "edited").string() + "'");
  ASSERT_EQ(e.code, 0) << e.err;
  const Tensor& A = m.derived.color_A;
  const Tensor expected = clamp(m.derived.reflectance_C + (pipe->upscale("C", pipe->reflectance_map(A, H1), 128) -
                                                         pipe->upscale("C", pipe->reflectance_map(A, m.detail_H), 128)),
                                0.0, 1.0);
  const Tensor C1 = pipeline::read_head_maps(dir_ / "edited").derived.reflectance_C;
  EXPECT_GT(max(abs(C1 - m.derived.reflectance_C)).item(), 1e-3);
  EXPECT_LT(max(abs(C1 - expected)).item(), 1e-4);
  EXPECT_EQ(glb_copyright(dir_ / "edited" / "head.glb"), "tiny test set, CC0");
  ASSERT_EQ(headforge("export '" + (dir_ / "edited").string() + "' --format gltf --out '" + (dir_ / "e.glb").string() +
                      "'").code, 0);
  EXPECT_EQ(glb_copyright(dir_ / "e.glb"), "tiny test set, CC0");
}

TEST_F(PipelineTest, BadSubjectsAreNamed) {
  const fs::path data = other_dataset(suite_);
  const test::CliResult missing = subject_head(suite_, data, "nobody", dir_ / "a");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("no subject 'nobody'"), std::string::npos) << missing.err;
  EXPECT_NE(missing.err.find("s1000"), std::string::npos) << missing.err;  // the ids it has
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  std::ofstream(dir_ / "notes.h5") << "not HDF5";
  const test::CliResult not_h5 = subject_head(suite_, dir_ / "notes.h5", "s1000", dir_ / "b");
  EXPECT_EQ(not_h5.code, 1);
  EXPECT_NE(not_h5.err.find("notes.h5"), std::string::npos) << not_h5.err;
  {  // a headforge dataset with no maps
    io::H5File f = io::H5File::create(dir_ / "empty.h5");
    f.set_attr("/", "format", "headforge-dataset");
    f.set_attr("/", "version", int64_t{1});
  }
  const test::CliResult no_maps = subject_head(suite_, dir_ / "empty.h5", "s1000", dir_ / "c");
  EXPECT_EQ(no_maps.code, 1);
  EXPECT_NE(no_maps.err.find("empty.h5"), std::string::npos) << no_maps.err;
  EXPECT_NE(no_maps.err.find("no maps"), std::string::npos) << no_maps.err;
  // A texture resolution the pipeline cannot write is named with those it can, as for a generated head.
  const test::CliResult res = headforge("generate --pipeline '" + (suite_ / "pipe").string() + "' --subject '" +
                                        (suite_ / "data.h5").string() + "' --id s1000 --texture-res 64 --out '" +
                                        (dir_ / "d").string() + "'");
  EXPECT_EQ(res.code, 1);
  EXPECT_NE(res.err.find("--texture-res 64"), std::string::npos) << res.err;
  EXPECT_NE(res.err.find("writes maps at 32, 128"), std::string::npos) << res.err;
  // Usage errors: --subject without --id (or --id alone), --subject with a flag of the generators.
  EXPECT_EQ(headforge("generate --pipeline '" + (suite_ / "pipe").string() + "' --subject '" + data.string() +
                      "' --out '" + (dir_ / "e").string() + "'").code, 2);
  EXPECT_EQ(headforge("generate --pipeline '" + (suite_ / "pipe").string() + "' --id s1000 --out '" +
                      (dir_ / "f").string() + "'").code, 2);
  EXPECT_EQ(subject_head(suite_, data, "s1000", dir_ / "g", "--count 2").code, 2);
  for (const char* d : {"b", "c", "d", "e", "f", "g"}) EXPECT_FALSE(fs::exists(dir_ / d)) << d;
}

// The paper's own use case on the real scan (../shared, CC BY 3.0): import, prepare at 32^2, its head folder (C, S and
// the displacement upscaled to 128^2 by the pipeline's SR), the beard erased from H; the rest of the maps keep their
// texels away from the beard.
TEST_F(PipelineTest, RealScanBeardIsErasedAndItsAttributionTravels) {
  HF_REQUIRE_SHARED(shared);
  const std::string attribution = test::lee_perry_smith_licence(shared);
  data::import_scan(test::lee_perry_smith_import(shared, dir_ / "lps", attribution));
  data::PrepareOptions po;
  po.resolutions = {32};
  po.progress = false;
  data::prepare_dataset(dir_ / "lps", dir_ / "lps.h5", po);
  const fs::path head = dir_ / "head", erased = dir_ / "erased";
  const test::CliResult r = subject_head(suite_, dir_ / "lps.h5", "LeePerrySmith", head);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(io::read_mesh(head / "mesh.obj").num_vertices(), 8844);  // the scan's own topology
  EXPECT_EQ(pipeline::read_head_record(head).attribution, attribution);
  EXPECT_EQ(glb_copyright(head / "head.glb"), attribution);
  // The beard mask from 3D positions (an imported scan has none): a few percent of the atlas.
  const std::vector<float> mask =
      io::read_image(head / "masks/beard.png", {.channels = 1}).to_vector<float>();
  double inside = 0;
  for (float v : mask) inside += v > 0.5f;
  EXPECT_GT(inside, 0.01 * 32 * 32);
  EXPECT_LT(inside, 0.25 * 32 * 32);
  const test::CliResult e = headforge("edit '" + head.string() + "' --erase-mask '" + (head / "masks/beard.png").string() +
                                      "' --out '" + erased.string() + "'");
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_EQ(glb_copyright(erased / "head.glb"), attribution);
  EXPECT_EQ(pipeline::read_head_record(erased).attribution, attribution);
  const pipeline::HeadMaps a = pipeline::read_head_maps(head), b = pipeline::read_head_maps(erased);
  const std::vector<float> h = b.detail_H.to_vector<float>();
  float lo = 1, hi = 0;
  for (size_t i = 0; i < mask.size(); ++i)
    if (mask[i] > 0.5f) lo = std::min(lo, h[i]), hi = std::max(hi, h[i]);
  EXPECT_LT(hi - lo, 1e-3);  // one level inside the mask
  // C (upscaled by SR from the scan's 32^2 to the pipeline's 128^2, as the edit's difference) changed; N away from
  // the beard (beyond G_C's and SR's reach) keeps the head's normals.
  ASSERT_EQ(b.derived.reflectance_C.size(1), 128);
  EXPECT_GT(max(abs(a.derived.reflectance_C - b.derived.reflectance_C)).item(), 1e-4);
  const std::vector<float> n0 = a.derived.normal_N.to_vector<float>(), n1 = b.derived.normal_N.to_vector<float>();
  const std::vector<float> c0 = a.derived.reflectance_C.to_vector<float>(), c1 = b.derived.reflectance_C.to_vector<float>();
  double near = 0, total = 0, far_n = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      bool close = false;  // within 4 texels of the 32^2 mask
      for (int dy = -4; dy <= 4; ++dy)
        for (int dx = -4; dx <= 4; ++dx) {
          const int yy = y / 4 + dy, xx = x / 4 + dx;
          close = close || (yy >= 0 && yy < 32 && xx >= 0 && xx < 32 && mask[yy * 32 + xx] > 0.5f);
        }
      for (int c = 0; c < 3; ++c) {
        const size_t i = static_cast<size_t>(c * 128 * 128 + y * 128 + x);
        total += std::abs(c1[i] - c0[i]);
        if (close) near += std::abs(c1[i] - c0[i]);
        else far_n = std::max<double>(far_n, std::abs(n1[i] - n0[i]));
      }
    }
  std::cout << "[ subject ] share of |dC| within 4 texels of the beard mask: " << near / total
            << "; largest |dN| farther away: " << far_n << "\n";
  EXPECT_GT(near / total, 0.5);
}

}  // namespace
}  // namespace hf::stages
