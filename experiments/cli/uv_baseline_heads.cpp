// `generate --uv-baseline`: the UV-space baseline's head folders (spec §8).
#include "experiments/cli/uv_baseline_heads.h"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "framework/train/run_dir.h"
#include "models/mesh_vae/geometry_generator.h"
#include "models/pipeline/head_folder.h"
#include "models/stylegan2/texture_maps.h"
#include "models/uv_baseline/uv_baseline_gan.h"
#include "render/head_render.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

void write_latent(const fs::path& dir, const uv_baseline::LoadedUvBaseline& m, const UvBaselineGenerate& o,
                  uint64_t stream, const std::vector<float>& z) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "checkpoint" << YAML::Value << YAML::DoubleQuoted
    << fs::absolute(m.checkpoint).lexically_normal().string() << YAML::Key << "params_sha256" << YAML::Value
    << m.params_sha256 << YAML::Key << "template_hash" << YAML::Value << data::template_hash(m.head_template)
    << YAML::Key << "seed" << YAML::Value << o.seed << YAML::Key << "stream" << YAML::Value << stream << YAML::Key
    << "truncation" << YAML::Value << o.truncation << YAML::Key << "z" << YAML::Value << YAML::Flow << z
    << YAML::EndMap;
  train::write_file_atomic(dir / "uv_baseline.yaml",
                           "# The UV-space baseline's latent of this head (experiments/cli/uv_baseline_heads.h)\n" +
                               std::string(e.c_str()) + "\n");
}

}  // namespace

void generate_uv_baseline_heads(const UvBaselineGenerate& o) {
  HF_CHECK(o.count >= 1, "--count ", o.count, ": expected at least 1");
  HF_CHECK(o.truncation >= 0.0, "--truncation ", o.truncation, ": expected a value >= 0");
  const uv_baseline::LoadedUvBaseline m = uv_baseline::load_uv_baseline(o.checkpoint);
  for (int64_t i = 0; i < o.count; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%04lld", static_cast<long long>(i));
    const fs::path dir = o.count_given ? o.out / name : o.out;
    std::error_code ec;
    fs::create_directories(dir / "maps", ec);
    HF_CHECK(fs::is_directory(dir / "maps"), "--out '", dir.string(), "': cannot create the folder (", ec.message(),
             ")");
    const auto stream = static_cast<uint64_t>(i);
    Generator gen(o.seed, stream);
    const std::vector<float> z = stylegan2::draw_texture_latent(m.options.z_dim, gen);
    const uv_baseline::UvBaselineHead head = uv_baseline::generate_uv_baseline_head(
        m, Tensor::from_vector<float>(z, {1, m.options.z_dim}), o.truncation);
    io::write_obj(dir / "mesh.obj", mesh_vae::template_mesh_with(m.head_template, head.vertices));
    io::write_image(dir / "maps/reflectance_C.png", head.reflectance,
                    {.tensor = io::ColorEncoding::srgb, .file = io::ColorEncoding::srgb,
                     .format = io::PixelFormat::uint16});
    pipeline::HeadRecord r;
    r.source = "uv_baseline";
    r.seed = o.seed;
    r.stream = stream;
    r.texture_res = m.resolution;
    r.maps = {"reflectance_C.png"};
    pipeline::write_head_record(dir, r);
    write_latent(dir, m, o, stream, z);
    if (o.preview) render::write_head_render(dir, dir / "preview.png");
  }
  std::cerr << "headforge: wrote " << o.count << (o.count == 1 ? " head" : " heads") << " of the UV baseline under "
            << o.out.string() << "\n";
}

}  // namespace hf::cli
