// headforge generate --geometry CKPT --out DIR [--class label=value ...] [--seed S] [--count N] [--truncation T]
//                    [--from latent.yaml [--resample-part PART]]
// The geometry of new heads from the geometry generator F (paper §3.1; spec §2.2 "Sampling"): z_g ~ N(μ_c,
// diag(T·σ_c)²) from the checkpoint's class statistics, or N(0, I)·T without --class, decoded to DIR/mesh.obj
// (template topology and UVs, cm, the dataset's aligned frame) with DIR/latent.yaml; --count N writes DIR/0000 ...
// DIR/<N-1>. --from decodes a latent file again; with --resample-part only that part's block is drawn anew
// (Aliari et al. 2023's per-part editing). Sample i uses random stream (seed, i), so --count does not change sample 0.
// --texture CKPT [--texture-truncation psi] also writes DIR/maps/melanin_M.exr and DIR/maps/detail_H.png from the
// texture generator G_ema (paper §3.2) for the head's own z_g and a z_t drawn next from the head's stream (with --from:
// the stored z_t, or one from stream (seed, 0) when the file has none), recorded in latent.yaml.
// --pipeline PIPE (in place of --geometry) takes F and G from a trained pipeline and derives every other map through
// its translators (paper Fig. 2: A = G_A(M, alpha), C = G_C(A, H), S, displacement, N), writing the head folder of
// models/pipeline/head_folder.h (maps/, head.yaml, preview.png as the render verb draws it, head.glb).
// --uv-baseline CKPT (in place of --geometry / --pipeline; exactly one of the three) writes heads of the UV-space
// StyleGAN2 baseline (uv_baseline_heads.h): mesh.obj and maps/reflectance_C.png from one pass of its G_ema; there
// --truncation is G's psi.
// --pipeline PIPE --subject DATA.h5 --id ID writes the head folder of a prepared dataset's subject (subject_head.h).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "experiments/cli/subject_head.h"
#include "experiments/cli/uv_baseline_heads.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"
#include "framework/io/mesh/mesh.h"
#include "framework/ops/shape.h"
#include "models/mesh_vae/geometry_generator.h"
#include "models/mesh_vae/latent_file.h"
#include "models/pipeline/head_folder.h"
#include "models/pipeline/head_pipeline.h"
#include "models/stylegan2/texture_checkpoint.h"
#include "models/stylegan2/texture_maps.h"
#include "render/export_gltf.h"
#include "render/head_preview.h"
#include "render/head_render.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

struct GenerateOptions {
  std::string geometry, out, from, resample_part;
  std::vector<std::string> classes;
  uint64_t seed = 0;
  int64_t count = 1;
  bool count_given = false;
  double truncation = 1.0;
  bool preview = false;
  std::string texture;
  double texture_truncation = 1.0;
  std::string pipeline;
  std::string uv_baseline;
  double alpha = 1.0;
  int64_t texture_res = 0;
  bool verbose = false;
};

// The texture model of --texture and the z_t of the head being written.
struct HeadTexture {
  stylegan2::LoadedTexture* model = nullptr;  // null without --texture
  double psi = 1.0;
  std::vector<float> z_t;
  const pipeline::HeadPipeline* pipeline = nullptr;  // --pipeline: every map and head.yaml
  double alpha = 1.0;
  int64_t texture_res = 0;
  bool verbose = false;  // --verbose: each step's wall time on stderr
};

// --verbose: "headforge: DIR: STEP S s" on stderr, the seconds since `since`, which then restarts.
void report_time(bool verbose, const fs::path& dir, const char* step, std::chrono::steady_clock::time_point& since) {
  const auto now = std::chrono::steady_clock::now();
  if (verbose)
    std::fprintf(stderr, "headforge: %s: %s %.3f s\n", dir.string().c_str(), step,
                 std::chrono::duration<double>(now - since).count());
  since = now;
}

// --pipeline: the maps after M and H, head.yaml and the textured preview.
void write_pipeline_maps(const fs::path& dir, const io::TriMesh& head, const stylegan2::TextureMaps& maps,
                         const mesh_vae::LatentFile& latent, const HeadTexture& texture) {
  const pipeline::HeadPipeline& p = *texture.pipeline;
  pipeline::HeadMaps m;
  m.melanin_M = contiguous(select(maps.melanin_map, 0, 0));
  m.detail_H = contiguous(select(maps.detail_map, 0, 0));
  m.derived = p.derive(m.melanin_M, m.detail_H, texture.alpha, texture.texture_res);
  if (texture.verbose)
    for (const auto& [step, s] : m.derived.seconds)
      std::fprintf(stderr, "headforge: %s: %s %.3f s\n", dir.string().c_str(), step.c_str(), s);
  auto since = std::chrono::steady_clock::now();
  pipeline::write_head_maps(dir, m);
  report_time(texture.verbose, dir, "write maps", since);
  pipeline::HeadRecord r;
  r.source = latent.source;
  r.classes = latent.classes;
  r.seed = latent.seed;
  r.stream = latent.stream;
  r.skin_tone_alpha = texture.alpha;
  r.texture_res = texture.texture_res;
  r.untrained = p.untrained();
  r.pipeline = fs::absolute(p.path()).lexically_normal().string();
  r.pipeline_sha256 = pipeline::pipeline_sha256(p.path());
  r.maps = pipeline::head_map_files();
  pipeline::write_head_record(dir, r);
  render::write_head_render(dir, dir / "preview.png");  // as `headforge render DIR` draws it
  report_time(texture.verbose, dir, "preview.png", since);
  render::write_head_glb(dir, dir / "head.glb");
  report_time(texture.verbose, dir, "head.glb", since);
}

mesh_vae::ClassRequest parse_classes(const std::vector<std::string>& flags) {
  mesh_vae::ClassRequest out;
  for (const std::string& f : flags) out.push_back(mesh_vae::parse_class_flag(f));
  return out;
}

void write_head(const mesh_vae::GeometryGenerator& g, const fs::path& dir, const std::vector<float>& z,
                mesh_vae::LatentFile latent, bool preview, const HeadTexture& texture) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  HF_CHECK(fs::is_directory(dir), "--out '", dir.string(), "': cannot create the folder (", ec.message(), ")");
  auto since = std::chrono::steady_clock::now();
  const Tensor v = g.decode_vertices(Tensor::from_vector<float>(z, {1, g.latent_dim()}));
  const io::TriMesh head = mesh_vae::template_mesh_with(g.head_template(), reshape(v, {v.size(1), 3}));
  report_time(texture.verbose, dir, "F", since);
  io::write_obj(dir / "mesh.obj", head);
  if (preview && !texture.pipeline) render::write_head_preview(dir / "preview.png", head);
  latent.checkpoint = fs::absolute(g.checkpoint()).lexically_normal().string();
  latent.params_sha256 = g.params_sha256();
  latent.template_hash = g.template_hash();
  latent.set_z(data::part_names(), z);
  if (texture.model) {
    stylegan2::LoadedTexture& t = *texture.model;
    const auto zt = static_cast<int64_t>(texture.z_t.size());
    since = std::chrono::steady_clock::now();
    const stylegan2::TextureMaps maps =
        stylegan2::generate_texture_maps(*t.G, Tensor::from_vector<float>(texture.z_t, {1, zt}),
                                         Tensor::from_vector<float>(z, {1, g.latent_dim()}), texture.psi);
    report_time(texture.verbose, dir, "G", since);
    if (texture.pipeline)
      write_pipeline_maps(dir, head, maps, latent, texture);
    else
      stylegan2::write_texture_maps(dir, maps);
    latent.texture_checkpoint = fs::absolute(t.checkpoint).lexically_normal().string();
    latent.texture_params_sha256 = t.params_sha256;
    latent.texture_truncation = texture.psi;
    latent.z_t = texture.z_t;
  }
  mesh_vae::write_latent_file(dir / "latent.yaml", latent);
}

void warn(const std::string& text) { std::cerr << "headforge: warning: " << text << "\n"; }

// --from [--resample-part]: the stored latent again, or with one part's block drawn anew.
void generate_from(const GenerateOptions& o, const mesh_vae::GeometryGenerator& g, const mesh_vae::ClassRequest& asked,
                   HeadTexture texture) {
  const mesh_vae::LatentFile in = mesh_vae::read_latent_file(o.from);
  HF_CHECK(in.template_hash == g.template_hash(), "--from '", o.from, "': the latent belongs to template ", in.template_hash,
           ", the checkpoint '", g.checkpoint().string(), "' to template ", g.template_hash());
  if (in.params_sha256 != g.params_sha256())
    warn("--from '" + o.from + "' was made with another geometry model (parameters " + in.params_sha256 + ", not " +
         g.params_sha256() + "); its blocks may mean something else here");
  const std::vector<std::string>& parts = data::part_names();
  HF_CHECK(in.z_g.size() == parts.size(), "--from '", o.from, "': ", in.z_g.size(), " part blocks, the model has ",
           parts.size());
  for (size_t p = 0; p < parts.size(); ++p) {
    HF_CHECK(in.z_g[p].first == parts[p], "--from '", o.from, "': block ", p, " is '", in.z_g[p].first, "', expected '",
             parts[p], "' (part_names() order)");
    HF_CHECK(static_cast<int64_t>(in.z_g[p].second.size()) == g.part_latent(), "--from '", o.from, "': z_g.", parts[p],
             " has ", in.z_g[p].second.size(), " numbers, the model's part latent has ", g.part_latent());
  }
  mesh_vae::LatentFile out = in;
  std::vector<float> z = in.z();
  if (!o.resample_part.empty()) {
    const int64_t part = mesh_vae::part_index(o.resample_part);
    out.classes = asked.empty() ? in.classes : asked;  // the classes recorded in the latent file unless overridden
    const mesh_vae::SamplingDistribution dist = g.class_sampler().resolve(out.classes);
    if (dist.fallback) warn(dist.warning);
    Generator gen(o.seed, 0);
    z = mesh_vae::resample_part(z, part, g.part_latent(), dist, o.truncation, gen);
    out.source = "resample";
    out.resampled_part = o.resample_part;
    out.seed = o.seed;
    out.stream = 0;
    out.truncation = o.truncation;
    out.mesh.clear();
  }
  if (texture.model) {
    const int64_t z_dim = texture.model->options.z_dim;
    if (!in.z_t.empty()) {
      HF_CHECK(static_cast<int64_t>(in.z_t.size()) == z_dim, "--from '", o.from, "': z_t has ", in.z_t.size(),
               " numbers, the texture model '", o.texture, "' takes ", z_dim);
      texture.z_t = in.z_t;
    } else {
      Generator gen(o.seed, 0);
      texture.z_t = stylegan2::draw_texture_latent(z_dim, gen);
    }
  }
  write_head(g, o.out, z, out, o.preview, texture);
  std::cerr << "headforge: wrote " << (fs::path(o.out) / "mesh.obj").string() << " and latent.yaml\n";
}

void run_generate(const GenerateOptions& o) {
  HF_CHECK(o.count >= 1, "--count ", o.count, ": expected at least 1");
  HF_CHECK(o.truncation >= 0.0, "--truncation ", o.truncation, ": expected a value >= 0");
  HF_CHECK(o.resample_part.empty() || !o.from.empty(), "--resample-part ", o.resample_part,
           ": needs --from latent.yaml (the head whose other parts are kept)");
  HF_CHECK(o.from.empty() || !o.count_given, "--count: not with --from (one latent file makes one head)");
  HF_CHECK(o.from.empty() || o.classes.empty() || !o.resample_part.empty(),
           "--class: with --from it only applies to --resample-part (the stored latent is decoded as it is)");
  if (!o.resample_part.empty()) mesh_vae::part_index(o.resample_part);  // an unknown part fails before loading
  const mesh_vae::ClassRequest asked = parse_classes(o.classes);
  HF_CHECK(o.texture_truncation >= 0.0, "--texture-truncation ", o.texture_truncation, ": expected a value >= 0");
  HF_CHECK(o.alpha > 0.0, "--alpha ", o.alpha, ": expected a skin-tone scalar > 0");
  HeadTexture texture;
  std::unique_ptr<pipeline::HeadPipeline> pipe;
  std::unique_ptr<mesh_vae::GeometryGenerator> generator;
  if (!o.pipeline.empty()) {
    pipe = pipeline::HeadPipeline::open(o.pipeline);
    texture.pipeline = pipe.get();
    texture.model = &pipe->texture();
    texture.psi = o.texture_truncation;
    texture.alpha = o.alpha;
    texture.texture_res = o.texture_res > 0 ? o.texture_res : pipe->output_resolutions().back();
    texture.verbose = o.verbose;
    pipe->check_texture_res(texture.texture_res);  // before any head is written
  } else {
    generator = mesh_vae::GeometryGenerator::open(o.geometry);
  }
  const mesh_vae::GeometryGenerator& g = pipe ? pipe->geometry() : *generator;
  std::optional<stylegan2::LoadedTexture> tex;
  if (!o.texture.empty()) {
    tex = stylegan2::load_texture_generator(o.texture);
    HF_CHECK(tex->z_g_dim == 0 || tex->z_g_dim == g.latent_dim(), "--texture '", o.texture, "' takes z_g of size ",
             tex->z_g_dim, " but the geometry model '", o.geometry, "' makes z_g of size ", g.latent_dim());
    if (!tex->geometry_params_sha256.empty() && tex->geometry_params_sha256 != g.params_sha256())
      warn("--texture '" + o.texture + "' was trained with another geometry model (parameters " +
           tex->geometry_params_sha256 + ", not " + g.params_sha256() + "); its z_g may mean something else here");
    texture.model = &*tex;
    texture.psi = o.texture_truncation;
  }
  if (!o.from.empty()) return generate_from(o, g, asked, texture);

  const mesh_vae::SamplingDistribution dist = g.class_sampler().resolve(asked);
  if (dist.fallback) warn(dist.warning);
  for (int64_t i = 0; i < o.count; ++i) {
    Generator gen(o.seed, static_cast<uint64_t>(i));
    const std::vector<float> z = mesh_vae::sample_latent(dist, o.truncation, gen);
    if (texture.model) texture.z_t = stylegan2::draw_texture_latent(texture.model->options.z_dim, gen);
    mesh_vae::LatentFile latent;
    latent.source = "generate";
    latent.classes = dist.classes;
    latent.seed = o.seed;
    latent.stream = static_cast<uint64_t>(i);
    latent.truncation = o.truncation;
    char name[32];
    std::snprintf(name, sizeof name, "%04lld", static_cast<long long>(i));
    const fs::path dir = o.count_given ? fs::path(o.out) / name : fs::path(o.out);
    write_head(g, dir, z, latent, o.preview, texture);
  }
  std::cerr << "headforge: wrote " << o.count << (o.count == 1 ? " head" : " heads") << " under " << o.out << "\n";
}

}  // namespace

void register_generate(CLI::App& app) {
  auto o = std::make_shared<GenerateOptions>();
  CLI::App* sub = app.add_subcommand(
      "generate", "Generate heads from a trained pipeline: geometry (mesh.obj + latent.yaml) from the geometry model, "
                  "and with --texture the M and H maps from the texture generator");
  auto* geometry = sub->add_option("--geometry", o->geometry,
                                   "The geometry model's checkpoint (headforge train configs/*/geometry.yaml)");
  auto* pipe = sub->add_option("--pipeline", o->pipeline,
                  "A trained pipeline (headforge train configs/*/pipeline.yaml --out PIPE), in place of --geometry: "
                  "every map, head.yaml and a textured preview.png");
  geometry->excludes(pipe);
  auto* uv = sub->add_option("--uv-baseline", o->uv_baseline,
                             "A UV-space baseline checkpoint (headforge train configs/*/uv_baseline.yaml), in place of "
                             "--geometry / --pipeline: mesh.obj and maps/reflectance_C.png from its one generator");
  uv->excludes(geometry)->excludes(pipe);
  sub->add_option("--alpha", o->alpha, "With --pipeline: the skin-tone scalar alpha (1: the sampled tone)")
      ->capture_default_str();
  sub->add_option("--texture-res", o->texture_res,
                  "With --pipeline: the resolution of C, S, displacement and N (default: the pipeline's highest)");
  sub->add_flag("--verbose", o->verbose, "With --pipeline: print each network's wall time per head on stderr");
  sub->add_option("--out", o->out, "Output folder: mesh.obj and latent.yaml (with --count N: 0000/ ... <N-1>/)")
      ->required();
  sub->add_option("--class", o->classes, "label=value, repeatable (e.g. --class age=old --class gender=female)");
  sub->add_option("--seed", o->seed, "Random seed")->capture_default_str();
  auto* count = sub->add_option("--count", o->count, "Number of heads (one folder each)")->capture_default_str();
  sub->add_option("--truncation", o->truncation, "Scales the sampling standard deviation")->capture_default_str();
  sub->add_flag("--preview", o->preview, "Also write preview.png: the untextured head, front and three-quarter views");
  sub->add_option("--from", o->from, "A latent.yaml to decode again (or edit with --resample-part)");
  sub->add_option("--resample-part", o->resample_part,
                  "With --from: draw this part's latent block anew and keep every other block");
  auto* texture = sub->add_option("--texture", o->texture,
                  "A texture checkpoint (headforge train configs/*/texture.yaml): also write maps/melanin_M.exr and "
                  "maps/detail_H.png from its EMA generator");
  sub->add_option("--texture-truncation", o->texture_truncation, "Texture truncation psi (1: none; 0: w_avg)")
      ->capture_default_str();
  texture->excludes(pipe);
  for (const char* name : {"--texture", "--texture-truncation", "--from", "--resample-part", "--class", "--alpha",
                           "--texture-res"})
    uv->excludes(sub->get_option(name));
  auto subject = std::make_shared<SubjectHeadOptions>();
  auto* from_subject = sub->add_option("--subject", subject->subject,
                  "With --pipeline: a prepared dataset (headforge prepare) whose subject --id becomes the head, in place "
                  "of the generators (its mesh and maps; C, S and displacement upscaled by the pipeline's SR to "
                  "--texture-res; any template)");
  auto* id = sub->add_option("--id", subject->id, "With --subject: the subject's id in the dataset");
  from_subject->needs(pipe)->needs(id);
  id->needs(from_subject);
  for (const char* flag : {"--class", "--count", "--from", "--resample-part", "--alpha", "--seed", "--truncation",
                           "--texture-truncation", "--preview"})
    from_subject->excludes(sub->get_option(flag));
  sub->callback([o, count, subject] {
    if (!subject->subject.empty()) {
      subject->pipeline = o->pipeline, subject->out = o->out, subject->texture_res = o->texture_res;
      return write_subject_head(*subject);
    }
    if (o->geometry.empty() && o->pipeline.empty() && o->uv_baseline.empty())
      throw CLI::RequiredError("exactly one of --geometry, --pipeline or --uv-baseline");
    o->count_given = count->count() > 0;
    if (!o->uv_baseline.empty())
      return generate_uv_baseline_heads({.checkpoint = o->uv_baseline, .out = o->out, .seed = o->seed,
                                         .count = o->count, .count_given = o->count_given,
                                         .truncation = o->truncation, .preview = o->preview});
    run_generate(*o);
  });
}

}  // namespace hf::cli
