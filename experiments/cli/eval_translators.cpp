// headforge eval skin-tone | edit-effect: the translators' figures (issue 12; eval/translator_figures.h): G_A's
// CIEDE2000 per alpha against the synthetic A_alpha (held-out alphas show interpolation), and how an edit of H (a
// mask erased, wrinkles drawn) changes G_C's C inside the edit and elsewhere.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "datasets/dataset/map_data.h"
#include "eval/translator_figures.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/ops/concat.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/shape.h"
#include "models/pix2pix/translator_model.h"

namespace hf::cli {

namespace {

struct EvalTranslatorOptions {
  std::string model, data, split = "test", subject, erase = "beard", out;
  std::vector<double> held_out;
  int64_t wrinkles = 3, margin = 2, sweep = 44;
  bool json = false;
};

std::vector<int64_t> subjects_of(const data::MapData& d, const std::string& split) {
  if (split == "all") {
    std::vector<int64_t> v(static_cast<size_t>(d.num_subjects()));
    for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<int64_t>(i);
    return v;
  }
  const std::vector<int64_t> v = d.indices(split == "train" ? 0 : 1);
  HF_CHECK(!v.empty(), d.file.string(), ": no subjects in the ", split, " split");
  return v;
}

void eval_skin_tone(const EvalTranslatorOptions& o) {
  const pix2pix::LoadedTranslator g = pix2pix::load_translator(o.model);
  const data::MapData d = data::read_map_data(o.data, g.model->task().res, {"M", "A_alpha"});
  const std::vector<int64_t> subjects = subjects_of(d, o.split);
  const eval::SkinToneError e = eval::skin_tone_error(*g.model, d, subjects, o.held_out);
  nlohmann::ordered_json j;
  j["model"] = o.model;
  j["data"] = o.data;
  j["split"] = o.split;
  j["subjects"] = e.subjects;
  j["skin_texels"] = e.texels;
  j["synthetic"] = d.synthetic;
  std::ostringstream text;
  text << "G_A dE2000 against A_alpha (" << o.split << " split, " << e.subjects << " subjects, " << e.texels
       << " skin texels each" << (d.synthetic ? ", SYNTHETIC" : "") << "):\n";
  for (const auto& a : e.alphas) {
    j["alphas"].push_back({{"alpha", a.alpha}, {"trained", a.trained}, {"mean", a.mean_de}, {"p95", a.p95_de},
                           {"truth_change_mean", a.change_de}});
    char line[160];
    std::snprintf(line, sizeof line, "  alpha %5.2f %-9s mean %6.3f  p95 %6.3f  (truth vs alpha 1: %6.3f)\n",
                  a.alpha, a.trained ? "trained" : "HELD OUT", a.mean_de, a.p95_de, a.change_de);
    text << line;
  }
  if (o.sweep > 0) {
    const eval::ToneSweep t = eval::tone_sweep(*g.model, d, subjects, o.sweep);
    for (const auto& p : t.points) j["tone_sweep"].push_back({{"alpha", p.alpha}, {"lightness", p.lightness}});
    for (const auto& p : t.truth) j["tone_truth"].push_back({{"alpha", p.alpha}, {"lightness", p.lightness}});
    j["tone_monotone"] = t.monotone;
    j["tone_reversals"] = t.reversals;
    j["tone_largest_step"] = t.largest_step;
    j["tone_smallest_step"] = t.smallest_step;
    char line[200];
    std::snprintf(line, sizeof line,
                  "mean L* of A(M, alpha) from alpha %.2f to %.2f in %lld steps: %.2f -> %.2f, %s (%lld reversals), "
                  "steps of L* %.3f to %.3f\n",
                  t.points.front().alpha, t.points.back().alpha, static_cast<long long>(o.sweep),
                  t.points.front().lightness, t.points.back().lightness, t.monotone ? "monotone" : "NOT monotone",
                  static_cast<long long>(t.reversals), t.smallest_step, t.largest_step);
    text << line;
  }
  std::cout << (o.json ? j.dump() + "\n" : text.str());
}

void eval_edit_effect(const EvalTranslatorOptions& o) {
  const pix2pix::LoadedTranslator g = pix2pix::load_translator(o.model);
  const data::MapData d = data::read_map_data(o.data, g.model->task().res, {"A", "H"});
  int64_t s = -1;
  if (o.subject.empty()) {
    s = subjects_of(d, "test").front();
  } else {
    for (size_t i = 0; i < d.ids.size(); ++i)
      if (d.ids[i] == o.subject) s = static_cast<int64_t>(i);
    HF_CHECK(s >= 0, o.data, ": no subject '", o.subject, "'");
  }
  const Tensor A = select(d.map("A"), 0, s), H = select(d.map("H"), 0, s);
  const Tensor H_edit = eval::edited_high_frequency(H, d, o.erase, o.wrinkles);
  const auto skin = d.masks.find("skin");
  const eval::EditEffect e =
      eval::edit_effect(*g.model, A, H, H_edit, skin == d.masks.end() ? Tensor() : skin->second, o.margin);
  if (!o.out.empty()) {
    std::filesystem::create_directories(o.out);
    const Tensor before = select(g.model->translate(unsqueeze(concat({A, H}, 0), 0)), 0, 0);
    const Tensor after = select(g.model->translate(unsqueeze(concat({A, H_edit}, 0), 0)), 0, 0);
    io::write_image(std::filesystem::path(o.out) / "H.png", H);
    io::write_image(std::filesystem::path(o.out) / "H_edit.png", H_edit);
    io::write_image(std::filesystem::path(o.out) / "C.png", clamp(before, 0.0, 1.0), {.format = io::PixelFormat::uint8});
    io::write_image(std::filesystem::path(o.out) / "C_edit.png", clamp(after, 0.0, 1.0),
                    {.format = io::PixelFormat::uint8});
  }
  nlohmann::ordered_json j{{"model", o.model},         {"data", o.data},
                           {"subject", d.ids[static_cast<size_t>(s)]},
                           {"erase", o.erase},         {"wrinkles", o.wrinkles},
                           {"margin", o.margin},       {"synthetic", d.synthetic},
                           {"inside_texels", e.inside}, {"inside_mean", e.inside_mean},
                           {"inside_max", e.inside_max}, {"outside_texels", e.outside},
                           {"outside_mean", e.outside_mean}, {"outside_p99", e.outside_p99},
                           {"outside_max", e.outside_max}, {"outside_below_1", e.outside_below_1}};
  char text[600];
  std::snprintf(text, sizeof text,
                "G_C edit of H on subject %s (erase '%s', %lld wrinkle lines%s):\n"
                "  inside the edit (+%lld texels): %lld texels, dE2000 mean %.3f, max %.3f\n"
                "  elsewhere: %lld texels, dE2000 mean %.3f, p99 %.3f, max %.3f; %.1f %% below 1\n",
                d.ids[static_cast<size_t>(s)].c_str(), o.erase.c_str(), static_cast<long long>(o.wrinkles),
                d.synthetic ? ", SYNTHETIC" : "", static_cast<long long>(o.margin), static_cast<long long>(e.inside),
                e.inside_mean, e.inside_max, static_cast<long long>(e.outside), e.outside_mean, e.outside_p99,
                e.outside_max, 100.0 * e.outside_below_1);
  std::cout << (o.json ? j.dump() + "\n" : std::string(text));
}

}  // namespace

void register_eval_translators(CLI::App* eval) {
  auto st = std::make_shared<EvalTranslatorOptions>();
  CLI::App* s = eval->add_subcommand("skin-tone", "G_A: CIEDE2000 of A(M, alpha) against the dataset's A_alpha over "
                                                  "the skin mask, per alpha");
  s->add_option("--model", st->model, "A skin_tone checkpoint")->required();
  s->add_option("--data", st->data, "The prepared dataset (with a C_alpha family)")->required();
  s->add_option("--split", st->split, "test, train or all")
      ->check(CLI::IsMember({"test", "train", "all"}))
      ->capture_default_str();
  s->add_option("--held-out", st->held_out, "The alphas left out of training (marked in the output)")->delimiter(',');
  s->add_option("--sweep", st->sweep, "Steps of the tone sweep: mean L* of A(M, alpha) on this many even steps "
                                      "between the smallest and largest alpha (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  s->add_flag("--json", st->json, "One JSON object on stdout");
  s->callback([st] { eval_skin_tone(*st); });

  auto ee = std::make_shared<EvalTranslatorOptions>();
  CLI::App* e = eval->add_subcommand("edit-effect", "G_C: how an edit of H (a mask erased, wrinkle lines drawn) "
                                                    "changes C inside the edit and elsewhere (CIEDE2000)");
  e->add_option("--model", ee->model, "A reflectance checkpoint")->required();
  e->add_option("--data", ee->data, "The prepared dataset")->required();
  e->add_option("--subject", ee->subject, "Subject id (default: the first test subject)");
  e->add_option("--erase", ee->erase, "Mask whose H is set to 0 (beard, lips, brows, ...; empty: none)")
      ->capture_default_str();
  e->add_option("--wrinkles", ee->wrinkles, "Lines of H = 1 drawn above the brows")->capture_default_str();
  e->add_option("--margin", ee->margin, "Texels around the edited ones that count as inside")->capture_default_str();
  e->add_option("--out", ee->out, "Also write H, H_edit, C, C_edit (PNG) into this folder");
  e->add_flag("--json", ee->json, "One JSON object on stdout");
  e->callback([ee] { eval_edit_effect(*ee); });
}

}  // namespace hf::cli
