// headforge synth --out DIR --subjects N --res R --seed S [--template builtin|PATH] [--alphas LIST]: a synthetic
// biophysical scan set (issue 5; datasets/synth/synth.h). Progress on stderr; a summary line on stdout.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "datasets/skin/colour.h"
#include "datasets/synth/synth.h"
#include "datasets/template/load_template.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"

namespace hf::cli {

namespace {

struct SynthCliOptions {
  data::SynthOptions synth;
  std::string out;
  std::string alphas;  // comma-separated; empty = the default family
  bool quiet = false;
  bool ita_table = false;
};

std::vector<double> parse_alphas(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    HF_CHECK(used > 0 && item.find_first_not_of(" \t", used) == std::string::npos,
             "synth: --alphas should be a comma-separated list of positive numbers, got '", text, "' ('", item,
             "' is not a number)");
    out.push_back(v);
  }
  HF_CHECK(!out.empty(), "synth: --alphas is empty");
  return out;
}

// One line per subject: id, labels, and the ITA of its C over the template's skin mask (spec §9.3).
void print_ita_table(const data::ScanSet& set, int64_t res) {
  const Tensor masks = data::masks_at(set.tmpl, res);
  Tensor skin = Tensor::empty({res, res}, DType::u8);
  std::copy_n(masks.data<uint8_t>(), res * res, skin.data<uint8_t>());
  std::printf("%-8s %-6s %-7s %-9s %8s  %s\n", "id", "age", "gender", "ethnicity", "ITA", "category");
  for (const data::SubjectRecord& s : set.subjects) {
    io::ImageReadOptions ro;
    ro.file = ro.tensor = io::ColorEncoding::srgb;
    const double ita = data::ita_of_map(io::read_image(set.resolve(s.maps.at("C")), ro), skin);
    std::printf("%-8s %-6s %-7s %-9s %8.1f  %s\n", s.id.c_str(), s.labels[0].second.c_str(), s.labels[1].second.c_str(),
                s.labels[2].second.c_str(), ita, data::ita_category(ita).c_str());
  }
}

void run_synth(SynthCliOptions& o) {
  if (!o.alphas.empty()) o.synth.alphas = parse_alphas(o.alphas);
  data::validate_synth_options(o.synth);
  data::check_synth_output(o.out);  // before the template is built: a bad --out fails at once
  const auto start = std::chrono::steady_clock::now();
  const data::HeadTemplate tmpl = data::load_template(o.synth.template_spec);
  const bool quiet = o.quiet;
  const data::ScanSet set = data::synthesize(o.synth, tmpl, o.out, [quiet](int64_t done, int64_t total) {
    if (!quiet) std::fprintf(stderr, "\rsynth: %lld/%lld subjects", static_cast<long long>(done), static_cast<long long>(total));
    if (!quiet && done == total) std::fprintf(stderr, "\n");
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "synth: wrote " << set.subjects.size() << " subjects at " << o.synth.res << "x" << o.synth.res
            << " on template '" << tmpl.name << "' (" << tmpl.num_vertices() << " vertices) to " << o.out << " in "
            << seconds << " s\n";
  if (o.ita_table) print_ita_table(set, o.synth.res);
}

}  // namespace

void register_synth(CLI::App& app) {
  auto o = std::make_shared<SynthCliOptions>();
  CLI::App* sub = app.add_subcommand("synth", "Make a synthetic biophysical scan set (the embedded default)");
  sub->add_option("--out", o->out, "Output folder (must not exist, or be empty); written atomically")->required();
  sub->add_option("--subjects", o->synth.subjects, "Number of subjects")->capture_default_str();
  sub->add_option("--res", o->synth.res, "Map resolution (res x res), 8..4096")->capture_default_str();
  sub->add_option("--seed", o->synth.seed, "Random seed: the same seed gives the same files")->capture_default_str();
  sub->add_option("--template", o->synth.template_spec,
                  "builtin, an ICT-FaceKit folder, or a scan-set folder (its stored template)")
      ->capture_default_str();
  sub->add_option("--alphas", o->alphas, "The alpha family (melanin scale), comma-separated; default "
                                         "0.25,0.5,0.75,1,1.25,1.5,2,2.5,3");
  sub->add_option("--test-fraction", o->synth.test_fraction,
                  "Share of subjects marked split: test in the manifest (0: leave the split to prepare)")
      ->capture_default_str();
  sub->add_option("--name", o->synth.name, "The scan set's name (default synthetic-<template>)");
  sub->add_flag("--quiet", o->quiet, "No progress on stderr");
  sub->add_flag("--ita-table", o->ita_table, "Print each subject's labels and the ITA of its C over the skin mask");
  sub->callback([o] { run_synth(*o); });
}

}  // namespace hf::cli
