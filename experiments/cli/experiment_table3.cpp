// Table 3 (paper §5.2, spec §9.3): the lip-hue error of ours against HSV skin-tone editing. The protocol is
// eval/lip_hue.h's (`eval lip-hue`): heads at two skin tones, the HSV baseline fitted to the same colour change, each
// compared on the lips' hue with its 5 closest training textures by ITA. The paper's finding: ours below HSV in both
// the mean and the standard deviation.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "eval/lip_hue.h"
#include "experiments/cli/experiment_plot.h"
#include "experiments/cli/experiment_tables.h"
#include "framework/core/error.h"
#include "models/pipeline/head_pipeline.h"

namespace hf::cli::tables {

namespace {

constexpr double kPaperHsvMean = 0.295, kPaperHsvStd = 0.235, kPaperOursMean = 0.252, kPaperOursStd = 0.116;

// The errors are head-major, `per_head` a head: a resample draws whole heads (a head's neighbours are not
// independent of each other).
eval::BootstrapInterval head_bootstrap(const std::vector<double>& errors, int64_t per_head, bool std_dev, int64_t B,
                                       uint64_t seed) {
  const int64_t heads = static_cast<int64_t>(errors.size()) / per_head;
  return eval::bootstrap(
      {heads},
      [&](const std::vector<std::vector<int64_t>>& d) {
        double s = 0, s2 = 0;
        for (int64_t h : d[0])
          for (int64_t k = 0; k < per_head; ++k) {
            const double e = errors[static_cast<size_t>(h * per_head + k)];
            s += e;
            s2 += e * e;
          }
        const double n = static_cast<double>(d[0].size() * per_head), m = s / n;
        return std_dev ? std::sqrt(std::max(0.0, s2 / n - m * m)) : m;
      },
      B, seed);
}

}  // namespace

void run_table3(TableRun& run) {
  const Config& cfg = run.cfg();
  const auto pipe_dir = run.pipeline();
  const std::vector<double> alphas = cfg.get_list<double>("lip_hue.alphas");
  HF_CHECK(alphas.size() == 2 && alphas[0] > 0 && alphas[1] > 0, cfg.file().string(),
           ": lip_hue.alphas: expected two skin-tone scalars > 0 (source, target), got ", alphas.size(), " values");
  const auto pipe = pipeline::HeadPipeline::open(pipe_dir);
  run.say("lip hue of " + std::to_string(cfg.get_int("heads")) + " heads at alpha " + std::to_string(alphas[0]) +
          " -> " + std::to_string(alphas[1]));
  const eval::LipHueResult r = eval::run_lip_hue(
      *pipe, run.data(),
      {.heads = cfg.get_int("heads"), .alpha_src = alphas[0], .alpha_tgt = alphas[1], .seed = run.seed()});
  const int64_t K = std::min<int64_t>(eval::kLipHueNeighbours, r.training_subjects), B = run.bootstrap_samples();
  const auto ours_mean = head_bootstrap(r.ours.errors, K, false, B, run.seed());
  const auto ours_std = head_bootstrap(r.ours.errors, K, true, B, run.seed() + 1);
  const auto hsv_mean = head_bootstrap(r.hsv.errors, K, false, B, run.seed() + 2);
  const auto hsv_std = head_bootstrap(r.hsv.errors, K, true, B, run.seed() + 3);
  const bool mean_holds = ours_mean.estimate < hsv_mean.estimate, std_holds = ours_std.estimate < hsv_std.estimate;

  std::ostringstream md;
  md << "# Table 3: lip-hue error" << (r.synthetic ? " (SYNTHETIC data)" : "") << "\n\n"
     << cfg.get_int("heads") << " heads of `" << pipe_dir.string() << "` at alpha " << alphas[0] << " (C_src) and "
     << alphas[1] << " (C_tgt); HSV: additive H, S, V offsets fitted (Ceres) to take C_src's mean skin colour to "
        "C_tgt's (mean residual ΔE*ab "
     << r.mean_fit_residual_lab << " of " << r.mean_source_target_lab
     << "). Each of C_tgt (ours) and C_hsv against its " << K << " closest training textures of `"
     << run.data().string() << "` by ITA: the circular hue distance (h in [0, 1]) averaged over the lips mask ("
     << r.lip_texels << " texels at " << r.res << "²), mean and std over every (head, neighbour) pair. Intervals: 95 % "
     << "bootstrap over heads (" << B << " resamples).\n\n"
     << "| Method | Mean ↓ | Std deviation ↓ |\n|---|---|---|\n"
     << "| HSV" << (r.synthetic ? " (SYNTHETIC)" : "") << " | " << format_interval(hsv_mean, 4) << " | "
     << format_interval(hsv_std, 4) << " |\n"
     << "| Ours" << (r.synthetic ? " (SYNTHETIC)" : "") << " | " << format_interval(ours_mean, 4) << " | "
     << format_interval(ours_std, 4) << " |\n"
     << "| HSV, paper (private scans) | " << kPaperHsvMean << " | " << kPaperHsvStd << " |\n"
     << "| Ours, paper (private scans) | " << kPaperOursMean << " | " << kPaperOursStd << " |\n\n"
     << "Does the paper's finding hold (ours below HSV)? Mean: " << (mean_holds ? "yes" : "no")
     << "; standard deviation: " << (std_holds ? "yes" : "no") << ".\n";

  nlohmann::ordered_json j = {{"table", "table3"},
                              {"synthetic", r.synthetic},
                              {"data", run.data().string()},
                              {"pipeline", pipe_dir.string()},
                              {"heads", cfg.get_int("heads")},
                              {"alphas", alphas},
                              {"neighbours", K},
                              {"res", r.res},
                              {"hue_scale", "circular distance, h in [0, 1]"},
                              {"ours", {{"mean", interval_json(ours_mean)}, {"std", interval_json(ours_std)}}},
                              {"hsv", {{"mean", interval_json(hsv_mean)}, {"std", interval_json(hsv_std)}}},
                              {"hsv_fit_residual_delta_e", r.mean_fit_residual_lab},
                              {"source_target_skin_delta_e", r.mean_source_target_lab},
                              {"ordering_holds", {{"mean", mean_holds}, {"std", std_holds}}},
                              {"paper",
                               {{"label", "paper (private scans)"},
                                {"hsv", {{"mean", kPaperHsvMean}, {"std", kPaperHsvStd}}},
                                {"ours", {{"mean", kPaperOursMean}, {"std", kPaperOursStd}}}}}};
  auto bar = [](const std::string& l, const eval::BootstrapInterval& b) { return Bar{l, b.estimate, b.low, b.high}; };
  const Tensor plot = bar_chart(
      std::string("Table 3: lip-hue error") + (r.synthetic ? " (SYNTHETIC)" : ""),
      {{"mean",
        {bar("HSV", hsv_mean), bar("ours", ours_mean), {"paper HSV", kPaperHsvMean, 0, 0, true},
         {"paper ours", kPaperOursMean, 0, 0, true}}},
       {"std",
        {bar("HSV", hsv_std), bar("ours", ours_std), {"paper HSV", kPaperHsvStd, 0, 0, true},
         {"paper ours", kPaperOursStd, 0, 0, true}}}});
  run.write_outputs(md.str(), j, &plot);
  std::printf("%s", md.str().c_str());
}

}  // namespace hf::cli::tables
