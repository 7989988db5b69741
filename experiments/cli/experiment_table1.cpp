// Table 1 (paper §5.1, spec §9.1): FID between renders of generated heads and renders of the training scans, for
// ours (G conditioned on z_g), ours un-conditioned and the UV-space StyleGAN2 baseline (spec §8). Every head and
// every scan goes through the same renderer, cameras and light (render/head_render.h), PNG as clean-fid advises.
// The paper's finding: ours <= ours un-conditioned <= baseline.
#include <algorithm>
#include <cstdio>
#include <sstream>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/map_data.h"
#include "eval/fid.h"
#include "eval/fid_inputs.h"
#include "experiments/cli/experiment_plot.h"
#include "experiments/cli/experiment_tables.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/image/image.h"
#include "framework/ops/index_rows.h"
#include "framework/ops/ops.h"
#include "models/pipeline/pipeline_file.h"
#include "render/head_render.h"

namespace hf::cli::tables {

namespace {

namespace fs = std::filesystem;

constexpr double kPaperOurs = 11.44, kPaperUnconditioned = 11.53, kPaperBaseline = 21.28;

// PIPE with its texture stage swapped for `texture`: the un-conditioned row shares F and the translators.
fs::path unconditioned_pipeline(const fs::path& pipe, const fs::path& texture, const fs::path& dir) {
  pipeline::PipelineFile pf = pipeline::read_pipeline_file(pipe);
  std::error_code ec;
  fs::create_directories(dir, ec);
  HF_CHECK(fs::is_directory(dir), "experiment table1: cannot create '", dir.string(), "' (", ec.message(), ")");
  const fs::path abs_dir = fs::absolute(dir);
  for (pipeline::PipelineStage& s : pf.stages) {
    const fs::path ckpt = s.stage == "texture" ? fs::absolute(texture) : pf.dir / s.checkpoint;
    s.checkpoint = fs::relative(ckpt, abs_dir).string();
    if (s.stage == "texture") {
      s.params_sha256 = io::tensors_sha256(io::load_checkpoint(ckpt).model.parameters);
      s.name += "_unconditioned";
    }
  }
  pipeline::write_pipeline_file(abs_dir, pf);
  return abs_dir;
}

std::string png_name(const std::string& id, const std::string& view) { return id + "_" + view + ".png"; }

// Every head folder of `heads` (sorted) from every view, into `dir`.
std::vector<fs::path> render_heads(const fs::path& heads, const std::vector<std::string>& views,
                                   const render::HeadRenderOptions& base, const fs::path& dir) {
  std::vector<fs::path> folders;
  for (const auto& e : fs::directory_iterator(heads))
    if (e.is_directory()) folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  HF_CHECK(!folders.empty(), "experiment table1: no head folders in ", heads.string());
  fs::create_directories(dir);
  std::vector<fs::path> out;
  for (const fs::path& f : folders)
    for (const std::string& v : views) {
      render::HeadRenderOptions o = base;
      o.view = v;
      out.push_back(dir / png_name(f.filename().string(), v));
      render::write_head_render(f, out.back(), o);
    }
  return out;
}

// The training scans as the renderer sees a head folder: the template's mesh at each subject's vertices, its C
// (decoded to linear), S and N (stored (n + 1) / 2, as normal_N.png holds it).
std::vector<fs::path> render_scans(const data::GeometryData& g, const fs::path& data, int64_t res, int64_t limit,
                                   const std::vector<std::string>& views, const render::HeadRenderOptions& base,
                                   const fs::path& dir) {
  const data::MapData maps = data::read_map_data(data, res, {"C", "S", "N"});
  std::vector<int64_t> train = g.indices(0);
  if (limit > 0 && static_cast<int64_t>(train.size()) > limit) train.resize(static_cast<size_t>(limit));
  fs::create_directories(dir);
  std::vector<fs::path> out;
  const Tensor C = maps.map("C"), S = maps.map("S"), N = maps.map("N");
  for (int64_t i : train) {
    io::TriMesh mesh = g.tmpl.mesh;
    const std::vector<float> v = select(g.vertices, 0, i).contiguous_copy().to_vector<float>();
    for (size_t k = 0; k < mesh.positions.size(); ++k) mesh.positions[k] = {v[3 * k], v[3 * k + 1], v[3 * k + 2]};
    render::SurfaceMaps sm;
    std::vector<float> c = select(C, 0, i).contiguous_copy().to_vector<float>();
    for (float& x : c) x = static_cast<float>(io::srgb_to_linear(x));
    sm.reflectance = Tensor::from_vector<float>(c, {3, res, res});
    sm.specular = select(S, 0, i).contiguous_copy();
    sm.normal = add(mul(select(N, 0, i), 0.5), 0.5).contiguous_copy();
    for (const std::string& view : views) {
      render::HeadRenderOptions o = base;
      o.view = view;
      out.push_back(dir / png_name(g.ids[static_cast<size_t>(i)], view));
      io::write_image(out.back(), render::render_head(mesh, sm, o));
    }
  }
  return out;
}

}  // namespace

void run_table1(TableRun& run) {
  const Config& cfg = run.cfg();
  const fs::path pipe = run.pipeline();
  const pipeline::PipelineFile pf = pipeline::read_pipeline_file(pipe);
  const fs::path texture_u = run.stage_checkpoint(
      "texture_unconditioned", "train.texture_config",
      {"model.conditioning=none", "geometry=" + pf.checkpoint_of("geometry").string()});
  const fs::path pipe_u = unconditioned_pipeline(pipe, texture_u, run.out() / "pipeline_unconditioned");
  const fs::path baseline = run.stage_checkpoint("uv_baseline", "train.uv_baseline_config", {});

  struct Method {
    std::string key, label;
    std::vector<std::string> generate;
    double paper;
  };
  const std::vector<Method> methods{{"ours", "Ours", {"--pipeline", pipe.string()}, kPaperOurs},
                                    {"ours_unconditioned", "Ours un-conditioned", {"--pipeline", pipe_u.string()},
                                     kPaperUnconditioned},
                                    {"baseline", "Baseline (UV-space StyleGAN2)", {"--uv-baseline", baseline.string()},
                                     kPaperBaseline}};
  render::HeadRenderOptions ro;
  ro.width = ro.height = cfg.get_int("renders.size");
  ro.light = cfg.get_string("renders.light");
  const std::vector<std::string> views = cfg.get_list<std::string>("renders.views");
  for (const std::string& v : views) render::view_yaw(v);  // an unknown view fails before anything runs

  const fs::path renders = run.out() / "renders";
  std::error_code ec;
  fs::remove_all(renders, ec);
  run.say("rendering the training scans at " + std::to_string(pf.res_C) + "^2");
  const data::GeometryData g = data::read_geometry_data(run.data());
  const std::vector<fs::path> real = render_scans(g, run.data(), pf.res_C, cfg.get_int("renders.real_subjects"),
                                                  views, ro, renders / "real");
  std::vector<std::vector<fs::path>> generated;
  for (const Method& m : methods) {
    const fs::path heads = run.generate_heads(m.key, m.generate);
    run.say("rendering " + m.key);
    generated.push_back(render_heads(heads, views, ro, renders / m.key));
  }

  const fs::path weights = run.config_path("fid.weights");
  const uint64_t fid_seed = static_cast<uint64_t>(cfg.get_int("fid.seed"));
  const inception::LoadedInception net =
      weights.empty() ? inception::random_fid_inception(fid_seed) : inception::load_fid_inception(weights);
  if (!net.comparable)
    run.say("FID with random-inception features (fid.weights is empty): " + std::string(eval::kNotComparable));
  run.say("Inception features of " + std::to_string(real.size()) + " real renders");
  const Tensor real_f = eval::inception_features(*net.net, real);

  nlohmann::ordered_json rows_json = nlohmann::ordered_json::array();
  std::vector<eval::BootstrapInterval> fids;
  for (size_t k = 0; k < methods.size(); ++k) {
    run.say("Inception features of " + std::to_string(generated[k].size()) + " renders: " + methods[k].key);
    const Tensor f = eval::inception_features(*net.net, generated[k]);
    fids.push_back(eval::bootstrap(
        {f.size(0), real_f.size(0)},
        [&](const std::vector<std::vector<int64_t>>& d) {
          return eval::frechet_distance(eval::feature_statistics(index_rows(f, d[0])),
                                        eval::feature_statistics(index_rows(real_f, d[1])))
              .fid;
        },
        run.bootstrap_samples(), run.seed() + k));
    rows_json.push_back({{"method", methods[k].key},
                         {"label", methods[k].label},
                         {"fid", interval_json(fids.back())},
                         {"renders", generated[k].size()},
                         {"paper_fid", methods[k].paper}});
  }
  const bool order = fids[0].estimate <= fids[1].estimate && fids[1].estimate <= fids[2].estimate;
  const std::string note = net.comparable ? "FID Inception weights " + weights.string()
                                          : std::string("random-inception features (seed ") +
                                                std::to_string(cfg.get_int("fid.seed")) + "): " + eval::kNotComparable;

  std::ostringstream md;
  md << "# Table 1: FID on renders" << (g.synthetic ? " (SYNTHETIC data)" : "") << "\n\n"
     << "FID between renders of generated heads and renders of " << real.size() / views.size()
     << " training scans of `" << run.data().string() << "`, each from " << views.size() << " view(s) ("
     << join(views, ", ") << ") at " << ro.width << "² under the " << ro.light << " light, " << cfg.get_int("heads")
     << " heads a method. Features: " << note << "; resize " << eval::kFidResizeMode
     << ". Intervals: 95 % bootstrap over both render sets (" << run.bootstrap_samples() << " resamples).\n\n"
     << "| Method | FID ↓ (ours" << (g.synthetic ? ", SYNTHETIC" : "") << ") | FID, paper (private scans) |\n"
     << "|---|---|---|\n";
  for (size_t k = 0; k < methods.size(); ++k)
    md << "| " << methods[k].label << " | " << format_interval(fids[k], 2) << " | " << methods[k].paper << " |\n";
  md << "\nDoes the paper's ordering hold (ours ≤ un-conditioned ≤ baseline)? " << (order ? "yes" : "no") << ".\n";
  if (!net.comparable) md << "\nThese FIDs are " << eval::kNotComparable << " (random Inception weights).\n";

  nlohmann::ordered_json j = {{"table", "table1"},
                              {"synthetic", g.synthetic},
                              {"data", run.data().string()},
                              {"pipeline", pipe.string()},
                              {"views", views},
                              {"size", ro.width},
                              {"light", ro.light},
                              {"real_renders", real.size()},
                              {"network", net.source},
                              {"comparable_to_published_fid", net.comparable},
                              {"resize", eval::kFidResizeMode},
                              {"rows", rows_json},
                              {"ordering_holds", order},
                              {"paper_label", "paper (private scans)"}};
  if (!net.comparable) j["note"] = eval::kNotComparable;
  std::vector<Bar> bars, paper;
  for (size_t k = 0; k < methods.size(); ++k) {
    bars.push_back({methods[k].key, fids[k].estimate, fids[k].low, fids[k].high});
    paper.push_back({methods[k].key, methods[k].paper, 0, 0, true});
  }
  const Tensor plot = bar_chart(std::string("Table 1: FID on renders") + (g.synthetic ? " (SYNTHETIC)" : "") +
                                    (net.comparable ? "" : ", random Inception"),
                                {{"ours (this run)", bars}, {"paper (private scans)", paper}});
  run.write_outputs(md.str(), j, &plot);
  std::printf("%s", md.str().c_str());
}

}  // namespace hf::cli::tables
