// headforge eval METRIC ...: the paper's metrics. Working: the geometry generator's (issue 6; spec §10.20, mean
// per-vertex Euclidean distance): `reconstruction` (held-out encode μ -> decode error, per part, beside the data-data
// nearest-neighbour distance), `part-control` (Aliari et al. 2023: movement outside a part when only its latent
// block is resampled, as a fraction of the movement inside it) and `class-samples` (class-conditional samples'
// mean shape against the class means). The other metrics say which issue brings them and exit 1.
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "datasets/dataset/head_dataset.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"
#include "eval/geometry_metrics.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

struct EvalGeometryOptions {
  std::string geometry, data, split = "test", error_map, resample_from = "prior";
  int64_t res = 256, samples = 16;
  uint64_t seed = 0;
  bool json = false;
};

uint8_t split_value(const std::string& s) { return s == "train" ? 0 : 1; }

// The dataset's subjects of one split, checked against the model's template.
Tensor split_vertices(const data::GeometryData& d, const std::vector<int64_t>& idx, const std::string& what) {
  HF_CHECK(!idx.empty(), "--data '", d.file.string(), "': no subjects in the ", what, " split");
  return index_select(d.vertices, 0, Tensor::from_vector<int64_t>(idx, {static_cast<int64_t>(idx.size())}))
      .contiguous_copy();
}

data::GeometryData read_matching_data(const std::string& file, const mesh_vae::GeometryGenerator& g) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(file, ec), "--data '", file, "': file not found");
  data::GeometryData d = data::read_geometry_data(file);
  HF_CHECK(data::template_hash(d.tmpl) == g.template_hash(), "--data '", file, "': its template (", d.tmpl.name, ", hash ",
           data::template_hash(d.tmpl), ") is not the geometry model's (", g.head_template().name, ", hash ",
           g.template_hash(), ")");
  return d;
}

nlohmann::ordered_json header(const char* metric, const EvalGeometryOptions& o, const mesh_vae::GeometryGenerator& g) {
  return {{"metric", metric},
          {"checkpoint", o.geometry},
          {"params_sha256", g.params_sha256()},
          {"template", g.head_template().name},
          {"vertices", g.head_template().num_vertices()}};
}

void print(const nlohmann::ordered_json& j, bool json, const std::string& text) {
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << text;
  }
}

void eval_reconstruction(const EvalGeometryOptions& o) {
  const auto generator = mesh_vae::GeometryGenerator::open(o.geometry);
  const mesh_vae::GeometryGenerator& g = *generator;
  const data::GeometryData d = read_matching_data(o.data, g);
  const Tensor evaluated = split_vertices(d, d.indices(split_value(o.split)), o.split);
  const std::vector<int64_t> train_idx = d.indices(0);
  const Tensor refs = o.split == "test" && !train_idx.empty() ? split_vertices(d, train_idx, "train") : Tensor();
  const eval::ReconstructionReport r = eval::reconstruction_error(g, d.tmpl, evaluated, refs);

  nlohmann::ordered_json j = header("reconstruction", o, g);
  j["data"] = o.data;
  j["synthetic"] = d.synthetic;
  j["split"] = o.split;
  j["subjects"] = r.subjects;
  j["mean_cm"] = r.mean_cm;
  j["mean_mm"] = r.mean_cm * 10.0;
  nlohmann::ordered_json parts = nlohmann::ordered_json::object();
  std::ostringstream text;
  text << "reconstruction error on the " << o.split << " split of " << o.data << (d.synthetic ? " (SYNTHETIC)" : "")
       << ", " << r.subjects << " subjects: " << r.mean_cm * 10.0 << " mm mean per-vertex distance\n";
  for (size_t p = 0; p < r.part_mean_cm.size(); ++p) {
    parts[data::part_names()[p]] = {{"mean_cm", r.part_mean_cm[p]}, {"mean_mm", r.part_mean_cm[p] * 10.0}};
    text << "  " << data::part_names()[p] << ": " << r.part_mean_cm[p] * 10.0 << " mm\n";
  }
  j["parts"] = parts;
  if (r.nearest_neighbour_cm >= 0.0) {
    j["nearest_neighbour_cm"] = r.nearest_neighbour_cm;
    j["nearest_neighbour_mm"] = r.nearest_neighbour_cm * 10.0;
    j["reference_subjects"] = refs.size(0);
    text << "data-data nearest neighbour (each " << o.split << " subject -> nearest training subject): "
         << r.nearest_neighbour_cm * 10.0 << " mm\n";
  }
  if (!o.error_map.empty()) {
    double worst = 0.0;
    for (double e : r.vertex_mean_cm) worst = std::max(worst, e);
    const Tensor img = eval::error_heat_map(d.tmpl, r.vertex_mean_cm, worst > 0.0 ? worst : 1.0, o.res);
    io::ImageWriteOptions w;
    w.tensor = io::ColorEncoding::srgb;
    w.file = io::ColorEncoding::srgb;
    w.format = io::PixelFormat::uint8;
    io::write_image(o.error_map, img, w);
    j["error_map"] = o.error_map;
    j["error_map_max_mm"] = worst * 10.0;
    text << "error map: " << o.error_map << " (black 0 mm -> light yellow " << worst * 10.0 << " mm)\n";
  }
  print(j, o.json, text.str());
}

void eval_part_control(const EvalGeometryOptions& o) {
  HF_CHECK(o.samples >= 1, "--samples ", o.samples, ": expected at least 1");
  const auto generator = mesh_vae::GeometryGenerator::open(o.geometry);
  const mesh_vae::GeometryGenerator& g = *generator;
  const int64_t D = g.latent_dim();
  Generator gen(o.seed, 0);
  // Base latents: the encoder means of the data's split, or draws from the prior.
  Tensor base;
  std::string base_what;
  if (!o.data.empty()) {
    const data::GeometryData d = read_matching_data(o.data, g);
    std::vector<int64_t> idx = d.indices(split_value(o.split));
    if (static_cast<int64_t>(idx.size()) > o.samples) idx.resize(static_cast<size_t>(o.samples));
    base = to_dtype(g.encode_means(split_vertices(d, idx, o.split)), DType::f32);
    base_what = "encoder means of " + std::to_string(idx.size()) + " " + o.split + " subjects";
  } else {
    std::vector<float> z;
    const mesh_vae::SamplingDistribution prior = g.class_sampler().resolve({});
    for (int64_t i = 0; i < o.samples; ++i) {
      const std::vector<float> zi = mesh_vae::sample_latent(prior, 1.0, gen);
      z.insert(z.end(), zi.begin(), zi.end());
    }
    base = Tensor::from_vector<float>(z, {o.samples, D});
    base_what = std::to_string(o.samples) + " draws from N(0, I)";
  }
  HF_CHECK(o.resample_from == "prior" || o.resample_from == "data", "--resample-from '", o.resample_from,
           "': expected prior or data");
  const mesh_vae::ClassSampler sampler = g.class_sampler();
  mesh_vae::SamplingDistribution dist = sampler.resolve({});
  if (o.resample_from == "data") {
    dist.mean = sampler.global().mean;
    dist.std = sampler.global().std;
  }
  const std::vector<eval::PartControlRow> rows = eval::part_control(g, base, dist, gen);

  nlohmann::ordered_json j = header("part-control", o, g);
  j["base"] = base_what;
  j["resample_from"] = o.resample_from == "prior" ? "N(0, I)" : "the training subjects' encoder-mean statistics";
  j["seed"] = o.seed;
  std::ostringstream text;
  text << "part control (" << base_what << "; each part's block resampled from " << j["resample_from"].get<std::string>()
       << "): movement outside the part / inside it\n";
  nlohmann::ordered_json parts = nlohmann::ordered_json::object();
  double worst = 0.0, sum = 0.0;
  for (const auto& r : rows) {
    parts[r.part] = {{"inside_mm", r.inside_cm * 10.0}, {"outside_mm", r.outside_cm * 10.0}, {"ratio", r.ratio()}};
    text << "  " << r.part << ": inside " << r.inside_cm * 10.0 << " mm, outside " << r.outside_cm * 10.0 << " mm, "
         << r.ratio() * 100.0 << " %\n";
    worst = std::max(worst, r.ratio());
    sum += r.ratio();
  }
  j["parts"] = parts;
  j["mean_ratio"] = sum / static_cast<double>(rows.size());
  j["max_ratio"] = worst;
  text << "mean " << j["mean_ratio"].get<double>() * 100.0 << " %, max " << worst * 100.0 << " % (aim < 5 %)\n";
  print(j, o.json, text.str());
}

void eval_class_samples(const EvalGeometryOptions& o) {
  const auto generator = mesh_vae::GeometryGenerator::open(o.geometry);
  const mesh_vae::GeometryGenerator& g = *generator;
  const data::GeometryData d = read_matching_data(o.data, g);
  const std::vector<int64_t> idx = d.indices(split_value(o.split));
  HF_CHECK(!idx.empty(), "--data '", o.data, "': no subjects in the ", o.split, " split");
  Generator gen(o.seed, 0);
  const std::vector<eval::ClassSampleRow> rows = eval::class_samples(g, d, idx, o.samples, gen);
  nlohmann::ordered_json j = header("class-samples", o, g);
  j["data"] = o.data;
  j["synthetic"] = d.synthetic;
  j["split"] = o.split;
  j["samples_per_class"] = o.samples;
  j["classes"] = nlohmann::ordered_json::array();
  std::ostringstream text;
  text << "class-conditional samples (" << o.samples << " per class) against the " << o.split
       << " split's class means, mean per-vertex distance of the samples' mean shape:\n";
  for (const auto& r : rows) {
    nlohmann::ordered_json c = {{"label", r.label},
                                {"value", r.value},
                                {"data_subjects", r.data_subjects},
                                {"to_own_mean_mm", r.to_own_mean_cm * 10.0}};
    text << "  " << r.label << "=" << r.value << " (" << r.data_subjects << " subjects): own mean "
         << r.to_own_mean_cm * 10.0 << " mm";
    if (r.to_nearest_other_cm >= 0.0) {
      c["nearest_other"] = r.nearest_other;
      c["to_nearest_other_mean_mm"] = r.to_nearest_other_cm * 10.0;
      c["own_mean_to_nearest_other_mean_mm"] = r.own_to_nearest_other_cm * 10.0;
      text << ", nearest other (" << r.nearest_other << ") " << r.to_nearest_other_cm * 10.0
           << " mm; the two data means are " << r.own_to_nearest_other_cm * 10.0 << " mm apart";
    }
    text << "\n";
    j["classes"].push_back(c);
  }
  print(j, o.json, text.str());
}

void add_geometry_options(CLI::App* sub, EvalGeometryOptions& o, bool data_required) {
  sub->add_option("--geometry", o.geometry, "The geometry model's checkpoint")->required();
  auto* data = sub->add_option("--data", o.data, "A prepared dataset (headforge prepare) on the model's template");
  if (data_required) data->required();
  sub->add_option("--split", o.split, "Which split of --data")->check(CLI::IsMember({"train", "test"}))->capture_default_str();
  sub->add_flag("--json", o.json, "Print JSON on stdout instead of text");
}

}  // namespace

void register_eval_skin(CLI::App* eval);         // eval_skin.cpp
void register_eval_translators(CLI::App* eval);  // eval_translators.cpp
void register_eval_texture(CLI::App* eval);      // eval_texture.cpp
void register_eval_fid(CLI::App* eval);          // eval_fid.cpp
void register_eval_nn(CLI::App* eval);           // eval_nn.cpp
void register_eval_ita(CLI::App* eval);          // eval_ita.cpp
void register_eval_superres(CLI::App* eval);     // eval_superres.cpp
void register_eval_lip_hue(CLI::App* eval);      // eval_lip_hue.cpp

void register_eval(CLI::App& app) {
  CLI::App* eval = app.add_subcommand("eval", "The paper's metrics (working: reconstruction, part-control, "
                                              "class-samples, texture-gaps, skin-tone, edit-effect, skin-statistics, fid, kid, "
                                              "features, nn, ita, lip-hue, superres)");
  eval->require_subcommand(1);

  auto rec = std::make_shared<EvalGeometryOptions>();
  CLI::App* r = eval->add_subcommand("reconstruction", "Geometry: mean per-vertex error (cm, mm) of encode mu -> decode "
                                                       "on the test split, per part, beside the data-data nearest "
                                                       "neighbour distance");
  add_geometry_options(r, *rec, true);
  r->add_option("--error-map", rec->error_map, "Also write the per-vertex error over the UV atlas as a PNG heat map");
  r->add_option("--res", rec->res, "Resolution of --error-map")->capture_default_str();
  r->callback([rec] { eval_reconstruction(*rec); });

  auto pc = std::make_shared<EvalGeometryOptions>();
  CLI::App* p = eval->add_subcommand("part-control", "Geometry: how far the vertices outside a part move when only "
                                                     "that part's latent block is resampled, as a fraction of the "
                                                     "part's own movement (aim < 5 %)");
  add_geometry_options(p, *pc, false);
  p->add_option("--samples", pc->samples, "Base latents (test subjects' encoder means with --data, else prior draws)")
      ->capture_default_str();
  p->add_option("--seed", pc->seed, "Random seed")->capture_default_str();
  p->add_option("--resample-from", pc->resample_from,
                "Where a part's new block comes from: prior (N(0, I), as generate --resample-part without classes) "
                "or data (the training subjects' encoder-mean statistics)")
      ->capture_default_str();
  p->callback([pc] { eval_part_control(*pc); });

  auto cs = std::make_shared<EvalGeometryOptions>();
  cs->split = "train";
  CLI::App* c = eval->add_subcommand("class-samples", "Geometry: class-conditional samples' mean shape against the "
                                                      "data mean of their class and of the other classes");
  add_geometry_options(c, *cs, true);
  c->add_option("--samples", cs->samples, "Samples per class")->capture_default_str();
  c->add_option("--seed", cs->seed, "Random seed")->capture_default_str();
  c->callback([cs] { eval_class_samples(*cs); });

  register_eval_skin(eval);
  register_eval_translators(eval);
  register_eval_texture(eval);
  register_eval_fid(eval);
  register_eval_nn(eval);
  register_eval_ita(eval);
  register_eval_superres(eval);
  register_eval_lip_hue(eval);
}

}  // namespace hf::cli
