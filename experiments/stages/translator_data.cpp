// The translators' training examples (spec §4-6; issue 12).
#include "experiments/stages/translator_data.h"

#include <algorithm>
#include <cmath>

#include "datasets/dataset/map_data.h"
#include "datasets/prepare/prepare.h"
#include "datasets/template/builtin_head.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/ops/concat.h"
#include "framework/ops/index.h"
#include "framework/ops/shape.h"

namespace hf::stages {

namespace {

Tensor index_tensor(const std::vector<int64_t>& v) {
  return Tensor::from_vector<int64_t>(v, {static_cast<int64_t>(v.size())});
}

// Channel codings: unit maps [0, 1] -> [-1, 1].
void add_unit_channels(std::vector<double>& offset, std::vector<double>& scale, int64_t channels) {
  for (int64_t c = 0; c < channels; ++c) offset.push_back(0.5), scale.push_back(0.5);
}

std::vector<int64_t> training_subjects(const data::MapData& d, const std::string& stage) {
  std::vector<int64_t> t = d.indices(0);
  HF_CHECK(!t.empty(), stage, ": ", d.file.string(), " has no training subjects (every /split entry is 1)");
  return t;
}

void check_finite(const Tensor& t, const std::string& what) {
  const std::vector<float> v = t.contiguous_copy().to_vector<float>();
  for (size_t i = 0; i < v.size(); ++i)
    HF_CHECK(std::isfinite(v[i]), what, " holds ", v[i], " at element ", i);
}

// Subjects `train` of the maps, coded, concatenated along channels: [S_train, C, R, R].
Tensor coded_inputs(const data::MapData& d, const std::vector<std::string>& names, const std::vector<int64_t>& train,
                    const pix2pix::TranslatorTask& task) {
  Tensors parts;
  for (const std::string& n : names) {
    check_finite(d.map(n), d.file.string() + ": dataset '/maps/" + std::to_string(d.res) + "/" + n + "'");
    parts.push_back(index_select(d.map(n), 0, index_tensor(train)));
  }
  return task.encode_input(parts.size() == 1 ? parts[0] : concat(parts, 1)).contiguous_copy();
}

Tensor coded_target(const data::MapData& d, const std::string& name, const std::vector<int64_t>& train,
                    const pix2pix::TranslatorTask& task) {
  check_finite(d.map(name), d.file.string() + ": dataset '/maps/" + std::to_string(d.res) + "/" + name + "'");
  return task.encode_target(index_select(d.map(name), 0, index_tensor(train))).contiguous_copy();
}

pix2pix::TranslatorTask base_task(const std::string& stage, const data::MapData& d, int64_t res) {
  pix2pix::TranslatorTask t;
  t.stage = stage;
  t.res = t.patch = res;
  t.texel_cm = d.texel_cm;
  return t;
}

TranslatorData skin_tone(const Config& cfg, const std::filesystem::path& file, int64_t res) {
  data::MapData d = data::read_map_data(file, res, {"M"});
  HF_CHECK(!d.alphas.empty(), "skin_tone: ", file.string(),
           " has no /alphas (the scan set had no C_alpha family, so there are no A_alpha targets); G_A trains on "
           "(M, alpha, A_alpha) tuples: synthesise or import a scan set with C_alpha maps and prepare it again");
  d.maps["A_alpha"] = data::read_map_data(file, res, {"A_alpha"}).maps.at("A_alpha");
  const std::vector<double> range = cfg.get_list<double>("alpha.range");
  HF_CHECK(range.size() == 2 && range[1] > range[0], "skin_tone: alpha.range must be [lo, hi] with hi > lo");
  const std::vector<double> held = cfg.get_list<double>("alpha.held_out");
  std::vector<int64_t> kept;
  for (size_t k = 0; k < d.alphas.size(); ++k)
    if (std::none_of(held.begin(), held.end(), [&](double h) { return std::abs(h - d.alphas[k]) < 1e-9; }))
      kept.push_back(static_cast<int64_t>(k));
  for (double h : held)
    HF_CHECK(std::any_of(d.alphas.begin(), d.alphas.end(), [&](double a) { return std::abs(h - a) < 1e-9; }),
             "skin_tone: alpha.held_out value ", h, " is not one of ", file.string(), "'s /alphas");
  HF_CHECK(!kept.empty(), "skin_tone: alpha.held_out leaves no alpha of ", file.string(), " to train on");
  const std::vector<int64_t> train = training_subjects(d, "skin_tone");
  pix2pix::TranslatorTask task = base_task("skin_tone", d, res);
  task.inputs = {"M", "alpha"};
  task.target = "A";
  task.in_channels = 4;
  task.out_channels = 3;
  add_unit_channels(task.input_offset, task.input_scale, 3);
  task.input_offset.push_back(0.5 * (range[0] + range[1]));
  task.input_scale.push_back(0.5 * (range[1] - range[0]));
  add_unit_channels(task.target_offset, task.target_scale, 3);
  // M coded through the task's first three channels; the alpha plane per example.
  pix2pix::TranslatorTask m_only = task;
  m_only.input_offset.resize(3);
  m_only.input_scale.resize(3);
  const Tensor M = coded_inputs(d, {"M"}, train, m_only);
  const Tensor& Aa = d.map("A_alpha");  // [S, K, 3, R, R]
  check_finite(Aa, file.string() + ": dataset '/maps/" + std::to_string(res) + "/A_alpha'");
  const int64_t K = Aa.size(1);
  const Tensor A_flat = reshape(contiguous(Aa), {Aa.size(0) * K, 3, res, res});
  TranslatorData out;
  out.task = task;
  out.num_examples = static_cast<int64_t>(train.size() * kept.size());
  const std::vector<double> alphas = d.alphas;
  out.batch = [=](const std::vector<int64_t>& idx, Generator&) {
    std::vector<int64_t> subj, rows;
    std::vector<double> a;
    for (int64_t e : idx) {
      const int64_t s = e / static_cast<int64_t>(kept.size()), k = kept[static_cast<size_t>(e) % kept.size()];
      subj.push_back(s);
      rows.push_back(train[static_cast<size_t>(s)] * K + k);
      a.push_back(alphas[static_cast<size_t>(k)]);
    }
    TranslatorBatch b;
    b.input = concat({index_select(M, 0, index_tensor(subj)), alpha_planes(a, range[0], range[1], res, res)}, 1);
    b.target = task.encode_target(index_select(A_flat, 0, index_tensor(rows)));
    return b;
  };
  return out;
}

// reflectance, specular, displacement: whole-map pairs of subjects, optionally cropped.
TranslatorData paired(const std::string& stage, const Config& cfg, const std::filesystem::path& file, int64_t res,
                      const std::vector<std::string>& inputs, const std::string& target) {
  std::vector<std::string> names = inputs;
  names.push_back(target);
  const data::MapData d = data::read_map_data(file, res, names);
  const std::vector<int64_t> train = training_subjects(d, stage);
  pix2pix::TranslatorTask task = base_task(stage, d, res);
  task.inputs = inputs;
  task.target = target;
  for (const std::string& n : inputs) {
    const int64_t c = d.map(n).size(1);
    task.in_channels += c;
    add_unit_channels(task.input_offset, task.input_scale, c);
  }
  task.out_channels = d.map(target).size(1);
  if (target == "displacement") {
    // Heights (cm) to [-1, 1] by the training split's largest magnitude: tanh's range covers every target.
    const Tensor t = index_select(d.map(target), 0, index_tensor(train));
    double m = 0;
    for (float v : t.contiguous_copy().to_vector<float>()) m = std::max(m, static_cast<double>(std::abs(v)));
    HF_CHECK(m > 0, stage, ": ", file.string(), ": '/maps/", res, "/displacement' is zero on every training subject");
    task.target_offset.assign(1, 0.0);
    task.target_scale.assign(1, m);
  } else {
    add_unit_channels(task.target_offset, task.target_scale, task.out_channels);
  }
  if (cfg.has("patch") && cfg.get_int("patch") > 0) {
    task.patch = cfg.get_int("patch");
    HF_CHECK(task.patch <= res, stage, ": patch ", task.patch, " is larger than the maps (", res, ")");
  }
  const Tensor X = coded_inputs(d, inputs, train, task), Y = coded_target(d, target, train, task);
  TranslatorData out;
  out.task = task;
  out.num_examples = static_cast<int64_t>(train.size());
  const int64_t P = task.patch;
  out.batch = [=](const std::vector<int64_t>& idx, Generator& crops) {
    TranslatorBatch b;
    if (P == res) {
      b.input = index_select(X, 0, index_tensor(idx));
      b.target = index_select(Y, 0, index_tensor(idx));
      return b;
    }
    Tensors xs, ys;
    for (int64_t e : idx) {
      const auto r = static_cast<int64_t>(crops.below(static_cast<uint64_t>(res - P + 1)));
      const auto c = static_cast<int64_t>(crops.below(static_cast<uint64_t>(res - P + 1)));
      xs.push_back(slice(slice(select(X, 0, e), 1, r, r + P), 2, c, c + P));
      ys.push_back(slice(slice(select(Y, 0, e), 1, r, r + P), 2, c, c + P));
    }
    b.input = stack(xs, 0);
    b.target = stack(ys, 0);
    return b;
  };
  return out;
}

}  // namespace

Tensor alpha_planes(const std::vector<double>& alphas, double lo, double hi, int64_t rows, int64_t cols) {
  const auto B = static_cast<int64_t>(alphas.size());
  Tensor t = Tensor::empty({B, 1, rows, cols});
  float* p = t.data<float>();
  for (int64_t b = 0; b < B; ++b) {
    const auto v = static_cast<float>((alphas[static_cast<size_t>(b)] - 0.5 * (lo + hi)) / (0.5 * (hi - lo)));
    std::fill(p + b * rows * cols, p + (b + 1) * rows * cols, v);
  }
  return t;
}

pix2pix::TranslatorTask untrained_translator_task(const std::string& stage, const Config& cfg) {
  const int64_t res = cfg.get_int("res");
  pix2pix::TranslatorTask t;
  t.stage = stage;
  t.res = t.patch = res;
  t.texel_cm = data::texel_length_cm(data::builtin_head_template(), 1.0, res);
  auto unit = [](std::vector<double>& offset, std::vector<double>& scale, int64_t c) {
    add_unit_channels(offset, scale, c);
  };
  if (stage == "skin_tone") {
    const std::vector<double> range = cfg.get_list<double>("alpha.range");
    HF_CHECK(range.size() == 2 && range[1] > range[0], "skin_tone: alpha.range must be [lo, hi] with hi > lo");
    t.inputs = {"M", "alpha"}, t.target = "A", t.in_channels = 4, t.out_channels = 3;
    unit(t.input_offset, t.input_scale, 3);
    t.input_offset.push_back(0.5 * (range[0] + range[1]));
    t.input_scale.push_back(0.5 * (range[1] - range[0]));
    unit(t.target_offset, t.target_scale, 3);
    return t;
  }
  if (stage == "reflectance") t.inputs = {"A", "H"}, t.target = "C", t.in_channels = 4, t.out_channels = 3;
  else if (stage == "specular") t.inputs = {"C"}, t.target = "S", t.in_channels = 3, t.out_channels = 1;
  else {
    HF_CHECK(stage == "displacement", "translator: unknown stage '", stage, "'");
    t.inputs = {"C"}, t.target = "displacement", t.in_channels = 3, t.out_channels = 1;
  }
  unit(t.input_offset, t.input_scale, t.in_channels);
  if (t.target == "displacement") t.target_offset.assign(1, 0.0), t.target_scale.assign(1, 1.0);
  else unit(t.target_offset, t.target_scale, t.out_channels);
  if (cfg.has("patch") && cfg.get_int("patch") > 0) t.patch = cfg.get_int("patch");
  HF_CHECK(t.patch <= res, stage, ": patch ", t.patch, " is larger than the maps (", res, ")");
  return t;
}

TranslatorData read_translator_data(const std::string& stage, const Config& cfg) {
  const std::filesystem::path file = cfg.get_path("data");
  HF_CHECK(!file.empty(), stage, ": no dataset; give data=FILE.h5 (made by headforge prepare)");
  const int64_t res = cfg.get_int("res");
  if (stage == "skin_tone") return skin_tone(cfg, file, res);
  if (stage == "reflectance") return paired(stage, cfg, file, res, {"A", "H"}, "C");
  if (stage == "specular") return paired(stage, cfg, file, res, {"C"}, "S");
  HF_CHECK(stage == "displacement", "translator: unknown stage '", stage, "'");
  return paired(stage, cfg, file, res, {"C"}, "displacement");
}

}  // namespace hf::stages
