// headforge demo: the whole artist workflow on the embedded default (a synthetic scan set the project makes itself,
// design.md §1 "Newcomer"; issue 14): synth a small biophysical scan set on the built-in template -> prepare it into
// an HDF5 dataset -> train the small pipeline (configs/small/pipeline.yaml: F, G, G_A, G_C, G_Es, G_En, --epochs
// each) -> four heads of different classes -> a retone strip of five alphas -> an edit (the beard region erased
// from H) -> a turntable render -> when ../shared/data is present, the paper's own use case: the Lee Perry-Smith
// scan (real, CC BY 3.0) imported, prepared, made a head folder (generate --subject) and its beard erased from H
// (edit --erase-mask) -> index.html showing them with their glTF files. Everything lands in --out (default
// demo-out/). A progress line a step on stderr, with the time so far; on a terminal each training stage shows its own
// status line with an ETA.
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "datasets/dataset/map_data.h"
#include "datasets/prepare/prepare.h"
#include "datasets/scan_set/import_scan.h"
#include "datasets/synth/synth.h"
#include "datasets/template/load_template.h"
#include "experiments/cli/run_verb.h"
#include "experiments/cli/verbs.h"
#include "experiments/stages/pipeline_run.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"
#include "framework/train/run_dir.h"

namespace hf::cli {

namespace {

namespace fs = std::filesystem;

struct DemoOptions {
  std::string out = "demo-out";
  int64_t subjects = 64;
  int64_t res = 64;
  int64_t epochs = 4;
  uint64_t seed = 1;
  bool quiet = false;
  std::string shared;  // the shared data folder (default: ../shared beside the source tree), "none" to skip
};

// configs/ lives in the source tree: beside the binary's folder (build/..), else under the working directory.
fs::path small_config(const std::string& name) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  for (const fs::path& root : {exe.parent_path().parent_path(), fs::current_path()}) {
    const fs::path p = root / "configs" / "small" / name;
    if (fs::is_regular_file(p, ec)) return p;
  }
  HF_FAIL("demo: cannot find configs/small/", name, " (run the demo from the source tree, or keep build/ inside it)");
}

// The Lee Perry-Smith scan's folder under --shared (or $HEADFORGE_SHARED, or ../shared beside the source tree);
// empty when absent.
fs::path lee_perry_smith(const std::string& shared) {
  std::error_code ec;
  if (shared == "none") return {};
  std::vector<fs::path> roots;
  if (!shared.empty()) {
    roots.push_back(shared);
  } else {
    if (const char* env = std::getenv("HEADFORGE_SHARED")) roots.push_back(env);  // as the tests find it
    const fs::path source = small_config("pipeline.yaml").parent_path().parent_path().parent_path();
    roots.push_back(source / ".." / "shared");
  }
  for (const fs::path& r : roots) {
    const fs::path d = r / "data" / "lee-perry-smith";
    if (fs::is_regular_file(d / "LeePerrySmith.obj", ec)) return fs::absolute(d).lexically_normal();
  }
  HF_CHECK(shared.empty(), "demo: --shared '", shared, "' holds no data/lee-perry-smith/LeePerrySmith.obj");
  return {};
}

// The licence text, as experiments/skin_statistics.sh passes it: the file without carriage returns, trimmed.
std::string read_licence(const fs::path& file) {
  std::ifstream in(file);
  HF_CHECK(in, "demo: cannot read the scan's licence '", file.string(), "'");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()), out;
  for (char c : text)
    if (c != '\r') out += c;
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return out;
}

constexpr const char* kDemoMarker = ".headforge-demo";

class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

std::string format_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", s);
  return buf;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
  return out;
}

void run_demo(const DemoOptions& o) {
  HF_CHECK(o.subjects >= 8, "demo: --subjects must be at least 8 (a train and a test split), got ", o.subjects);
  HF_CHECK(o.epochs >= 1, "demo: --epochs must be at least 1, got ", o.epochs);
  HF_CHECK(o.res >= 64 && o.res % 64 == 0, "demo: --res must be a multiple of 64 (the small translators' U-Nets halve "
           "the maps six times), got ", o.res);
  const fs::path out = o.out;
  std::error_code ec;
  // A folder an earlier demo made (it holds the marker) is made anew; anything else that is not empty is refused.
  const fs::path marker = out / kDemoMarker;
  if (fs::exists(marker, ec)) {
    fs::remove_all(out, ec);
    HF_CHECK(!ec, "demo: cannot remove the earlier demo's output '", o.out, "' (", ec.message(), ")");
  }
  HF_CHECK(!fs::exists(out, ec) || fs::is_empty(out, ec), "demo: --out '", o.out,
           "' exists and is not empty, and no earlier demo made it (choose another folder or remove it)");
  fs::create_directories(out, ec);
  HF_CHECK(fs::is_directory(out), "demo: cannot create --out '", o.out, "' (", ec.message(), ")");
  std::ofstream(marker) << "made by headforge demo; the next demo with this --out replaces this folder\n";
  Stopwatch clock;
  const fs::path lps = lee_perry_smith(o.shared);
  const int steps = lps.empty() ? 6 : 7;
  int step = 0;
  double elapsed = 0;
  auto say = [&](const std::string& line, double seconds) {
    elapsed += seconds;
    if (!o.quiet) std::fprintf(stderr, "demo [%d/%d] %s (%.1f s so far)\n", ++step, steps, line.c_str(), elapsed);
  };
  if (!o.quiet)
    std::fprintf(stderr, "demo: %d steps; training the pipeline takes most of the time%s\n", steps,
                 ::isatty(STDERR_FILENO) ? " (each stage shows its ETA)" : "");

  // 1. The embedded default: a SYNTHETIC scan set on the built-in template (issue 5).
  data::SynthOptions so;
  so.subjects = o.subjects;
  so.res = o.res;
  so.seed = o.seed;
  const data::HeadTemplate tmpl = data::load_template("builtin");
  const data::ScanSet set = data::synthesize(so, tmpl, out / "scans");
  const double t_synth = clock.lap();
  say("synthesised " + std::to_string(set.subjects.size()) + " subjects at " + std::to_string(o.res) + "^2 in " +
      format_seconds(t_synth) + " -> " + (out / "scans").string(), t_synth);

  // 2. Prepare: aligned vertices, C/A/H/M/S/N/displacement maps, masks, split, PCA, into one HDF5 file.
  data::PrepareOptions po;
  po.resolutions = {o.res};
  data::prepare_dataset(out / "scans", out / "dataset.h5", po);
  const double t_prepare = clock.lap();
  say("prepared " + (out / "dataset.h5").string() + " in " + format_seconds(t_prepare), t_prepare);

  // 3. The small pipeline, every stage for --epochs epochs: F, G, G_A, G_C, G_Es, G_En (a progress line per stage;
  // on a terminal the trainers' status lines, each with the stage's ETA, at log level info).
  const fs::path pipe = fs::absolute(out / "pipeline");
  const std::string log_level = o.quiet ? "off" : ::isatty(STDERR_FILENO) ? "info" : "warn";
  const auto outcome = stages::run_pipeline(
      small_config("pipeline.yaml"),
      {"data=" + fs::absolute(out / "dataset.h5").string(), "res=" + std::to_string(o.res),
       "train.epochs=" + std::to_string(o.epochs), "run.seed=" + std::to_string(o.seed)},
      {.out = pipe, .resume = "", .init = "", .log_level = log_level, .quiet = o.quiet});
  HF_CHECK(outcome == stages::PipelineOutcome::finished, "demo: the pipeline's training was interrupted (continue "
           "it with headforge train configs/small/pipeline.yaml ... --out ", pipe.string(), " --resume auto)");
  const double t_train = clock.lap();
  say("trained the small pipeline for " + std::to_string(o.epochs) + " epochs a stage in " + format_seconds(t_train) +
      " -> " + pipe.string(), t_train);

  // 4. Four heads of different classes (each with maps, head.yaml, preview.png, head.glb).
  const std::vector<std::vector<std::string>> classes{{"age=adult", "gender=female", "ethnicity=g1"},
                                                      {"age=adult", "gender=male", "ethnicity=g6"},
                                                      {"age=old", "gender=male", "ethnicity=g3"},
                                                      {"age=young", "gender=female", "ethnicity=g5"}};
  std::vector<fs::path> heads;
  for (size_t i = 0; i < classes.size(); ++i) {
    const fs::path dir = out / "heads" / ("head" + std::to_string(i));
    std::vector<std::string> args{"generate", "--pipeline", pipe.string(), "--out", dir.string(),
                                  "--seed", std::to_string(o.seed + i)};
    for (const std::string& c : classes[i]) args.insert(args.end(), {"--class", c});
    run_verb("demo", args);
    heads.push_back(dir);
  }
  const double t_generate = clock.lap();
  say("generated " + std::to_string(heads.size()) + " heads in " + format_seconds(t_generate), t_generate);

  // 5. A retone strip of five alphas of the first head, and an edit: the second head's beard region erased from H.
  const std::vector<std::string> alphas{"0.5", "0.75", "1", "1.5", "2.5"};
  std::vector<fs::path> retones;
  for (const std::string& a : alphas) {
    const fs::path dir = out / "retone" / ("alpha_" + a);
    run_verb("demo", {"retone", heads[0].string(), "--alpha", a, "--out", dir.string()});
    retones.push_back(dir);
  }
  run_verb("demo", {"render", heads[0].string(), "--turntable", "4", "--size", "256", "256", "--out",
            (out / "turntable.png").string()});
  const data::MapData d = data::read_map_data(out / "dataset.h5", o.res, {});
  const Tensor beard = to_dtype(unsqueeze(d.masks.at("beard"), 0), DType::f32);
  io::write_image(out / "beard_mask.png", beard);
  const fs::path edited = out / "edit" / "head1_no_beard";
  run_verb("demo",
           {"edit", heads[1].string(), "--erase-mask", (out / "beard_mask.png").string(), "--out", edited.string()});
  const double t_edit = clock.lap();
  say("retoned head 0 at " + std::to_string(alphas.size()) + " alphas, rendered its turntable, erased head 1's beard "
      "region in " + format_seconds(t_edit), t_edit);

  // 6. The paper's own use case (§5.3): a real scan's beard erased from its H and C, S, displacement, N re-derived.
  const fs::path real = out / "real_scan", real_head = real / "head", real_edit = real / "head_no_beard";
  std::string attribution;
  double t_real = 0;
  if (!lps.empty()) {
    data::ImportOptions io_;
    io_.mesh = lps / "LeePerrySmith.obj";
    io_.C = lps / "Map-COL.jpg";
    io_.S = lps / "Map-SPEC.jpg";
    io_.N = lps / "Infinite-Level_02_Tangent_SmoothUV.jpg";  // displacement integrated from N by prepare
    io_.scale = "3.5";  // scene units to cm: the bust spans 8.55 units, 30 cm
    io_.attribution = attribution = read_licence(lps / "LeePerrySmith_License.txt");
    io_.out = real / "scan";
    fs::create_directories(real, ec);
    data::import_scan(io_);
    data::PrepareOptions rp;
    rp.resolutions = {o.res};
    rp.progress = false;
    data::prepare_dataset(real / "scan", real / "scan.h5", rp);
    run_verb("demo", {"generate", "--pipeline", pipe.string(), "--subject", (real / "scan.h5").string(), "--id",
              "LeePerrySmith", "--out", real_head.string()});
    run_verb("demo", {"edit", real_head.string(), "--erase-mask", (real_head / "masks" / "beard.png").string(), "--out",
              real_edit.string()});
    for (const fs::path& d : {real_head, real_edit})
      run_verb("demo", {"render", d.string(), "--view", "three-quarter", "--size", "384", "384", "--out",
                (d / "three_quarter.png").string()});
    t_real = clock.lap();
    say("imported the Lee Perry-Smith scan (CC BY 3.0), made its head folder and erased its beard in " +
            format_seconds(t_real) + " -> " + real.string(),
        t_real);
  }

  // 7. index.html: every picture with its glTF beside it.
  std::ostringstream html;
  html << "<!doctype html><meta charset=utf-8><title>headforge demo (SYNTHETIC data)</title>\n"
       << "<h1>headforge demo</h1><p>Everything here comes from a SYNTHETIC scan set (" << set.subjects.size()
       << " subjects, " << o.res << "&sup2; maps) and the small pipeline trained " << o.epochs
       << " epochs a stage: expect early-training textures.</p>\n<h2>Four heads</h2>\n";
  auto figure = [&](const fs::path& dir, const std::string& caption) {
    const fs::path rel = fs::relative(dir, out);
    html << "<figure style='display:inline-block'><img src='" << (rel / "preview.png").string()
         << "' width=256><figcaption>" << html_escape(caption) << " &middot; <a href='" << (rel / "head.glb").string()
         << "'>glb</a></figcaption></figure>\n";
  };
  for (size_t i = 0; i < heads.size(); ++i) figure(heads[i], join(classes[i], ", "));
  html << "<h2>Retone: alpha " << join(alphas, ", ") << "</h2>\n";
  for (size_t i = 0; i < retones.size(); ++i) figure(retones[i], "alpha " + alphas[i]);
  html << "<h2>Turntable</h2><img src='turntable.png'>\n<h2>Edit: the beard region erased from H</h2>\n";
  figure(heads[1], "before");
  figure(edited, "after");
  if (!lps.empty()) {
    const int64_t real_res = io::probe_image(real_head / "maps" / "reflectance_C.png").width;
    html << "<h2>The paper's own use case: a real scan's beard erased</h2>\n<p>The Lee Perry-Smith scan (real data), "
         << "prepared at " << o.res << "&sup2;, made a head folder with <code>generate --subject</code> (C, S and the "
         << "displacement upscaled to " << real_res << "&sup2; by the pipeline's super-resolution, N recomputed); "
         << "its detail map H set to the surrounding skin's level inside the beard mask (<code>edit --erase-mask"
         << "</code>, the mask from 3D positions), and C, S, displacement and N re-derived by the networks' "
         << "differences.</p>\n";
    figure(real_head, "real scan, before");
    figure(real_edit, "beard erased");
    for (const auto& [d, caption] : {std::pair{real_head, "before, three-quarter"}, std::pair{real_edit, "after"}})
      html << "<figure style='display:inline-block'><img src='" << (fs::relative(d, out) / "three_quarter.png").string()
           << "' width=256><figcaption>" << caption << "</figcaption></figure>\n";
    html << "<p><small>" << html_escape(attribution) << " Changed: resampled to " << o.res << "&sup2;, upscaled to "
         << real_res << "&sup2;, re-lit, and its beard erased by headforge.</small></p>\n";
  }
  train::write_file_atomic(out / "index.html", html.str());

  say("wrote " + (out / "index.html").string(), clock.lap());
  std::printf("demo (SYNTHETIC data): synth %.1f s, prepare %.1f s, train %.1f s, generate %.1f s, retone+edit %.1f s"
              ", real scan %.1f s\n", t_synth, t_prepare, t_train, t_generate, t_edit, t_real);
  std::printf("  scan set:  %s (%zu subjects, %lld^2 maps)\n", (out / "scans").string().c_str(), set.subjects.size(),
              static_cast<long long>(o.res));
  std::printf("  dataset:   %s\n", (out / "dataset.h5").string().c_str());
  std::printf("  pipeline:  %s\n", (pipe / "pipeline.yaml").string().c_str());
  std::printf("  heads:     %s (4 classes), %s (5 alphas), %s\n", (out / "heads").string().c_str(),
              (out / "retone").string().c_str(), edited.string().c_str());
  if (!lps.empty())
    std::printf("  real scan: %s (Lee Perry-Smith, CC BY 3.0) -> %s\n", real_head.string().c_str(),
                real_edit.string().c_str());
  std::printf("  open:      %s\n", (out / "index.html").string().c_str());
}

}  // namespace

void register_demo(CLI::App& app) {
  auto opts = std::make_shared<DemoOptions>();
  CLI::App* sub = app.add_subcommand(
      "demo", "The whole workflow on the embedded default: synth -> prepare -> train the small pipeline -> four heads, "
              "a retone strip, an edit, renders and glTF -> index.html");
  sub->add_option("--out", opts->out,
                  "Folder for everything the demo makes (new, empty, or an earlier demo's, which is replaced)")
      ->capture_default_str();
  sub->add_option("--subjects", opts->subjects, "Synthetic subjects")->capture_default_str();
  sub->add_option("--res", opts->res, "Map resolution")->capture_default_str();
  sub->add_option("--epochs", opts->epochs, "Training epochs of every stage (train.epochs)")->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of every step")->capture_default_str();
  sub->add_flag("--quiet", opts->quiet, "No progress lines on stderr");
  sub->add_option("--shared", opts->shared,
                  "The shared data folder holding data/lee-perry-smith (default: ../shared beside the source tree, "
                  "used when present); none: skip the real scan");
  sub->callback([opts] { run_demo(*opts); });
}

}  // namespace hf::cli
