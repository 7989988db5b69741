// Class statistics of the encoder means and class-conditional sampling (paper §3.1; spec §2.2, §10.2).
#include "models/mesh_vae/latent_stats.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "framework/core/error.h"

namespace hf::mesh_vae {

namespace {

std::string describe_request(const ClassRequest& c) {
  std::ostringstream os;
  for (size_t i = 0; i < c.size(); ++i) os << (i ? " " : "") << c[i].first << "=" << c[i].second;
  return os.str();
}

std::string join(const std::vector<std::string>& v) {
  std::ostringstream os;
  for (size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << v[i];
  return os.str();
}

}  // namespace

ClassLatentStats::ClassLatentStats(std::vector<LatentLabel> labels, std::vector<LatentClassStat> groups)
    : labels_(std::move(labels)), groups_(std::move(groups)) {
  std::sort(labels_.begin(), labels_.end(), [](const LatentLabel& a, const LatentLabel& b) { return a.name < b.name; });
  bool found = false;
  for (size_t i = 0; i < groups_.size(); ++i)
    if (groups_[i].classes.empty()) {
      global_ = i;
      found = true;
    }
  HF_CHECK(found, "latent statistics: no group of every training subject");
  latent_dim_ = static_cast<int64_t>(groups_[global_].mean.size());
  for (const LatentClassStat& g : groups_)
    HF_CHECK(static_cast<int64_t>(g.mean.size()) == latent_dim_ && static_cast<int64_t>(g.std.size()) == latent_dim_,
             "latent statistics: group ", describe_request(g.classes), " has ", g.mean.size(), " means and ",
             g.std.size(), " stds for a latent of ", latent_dim_);
}

const LatentClassStat* ClassLatentStats::find(const ClassRequest& sorted_classes) const {
  for (const LatentClassStat& e : groups_)
    if (e.classes == sorted_classes) return &e;
  return nullptr;
}

LatentGaussian ClassLatentStats::resolve(const ClassRequest& asked) const {
  LatentGaussian g;
  if (asked.empty()) {
    g.mean.assign(latent_dim_, 0.f);
    g.std.assign(latent_dim_, 1.f);
    return g;
  }
  // Validate and put in label order.
  std::vector<std::string> label_names;
  for (const LatentLabel& l : labels_) label_names.push_back(l.name);
  std::vector<std::pair<size_t, std::string>> by_label;
  for (const auto& [name, cls] : asked) {
    const auto it = std::find(label_names.begin(), label_names.end(), name);
    HF_CHECK(it != label_names.end(), "--class ", name, "=", cls, ": unknown label '", name, "'; the geometry model knows ",
             labels_.empty() ? std::string("no labels (its training data had none)") : "the labels " + join(label_names));
    const size_t li = static_cast<size_t>(it - label_names.begin());
    for (const auto& b : by_label)
      HF_CHECK(b.first != li, "--class ", name, "=", cls, ": label '", name, "' given twice");
    const std::vector<std::string>& classes = labels_[li].classes;
    HF_CHECK(std::find(classes.begin(), classes.end(), cls) != classes.end(), "--class ", name, "=", cls,
             ": unknown value '", cls, "' of label '", name, "'; its values are ", join(classes));
    by_label.emplace_back(li, cls);
  }
  std::sort(by_label.begin(), by_label.end());
  for (const auto& [li, cls] : by_label) g.classes.emplace_back(labels_[li].name, cls);

  // Each single value must have training subjects.
  std::vector<const LatentClassStat*> singles;
  for (const auto& c : g.classes) {
    const LatentClassStat* s = find({c});
    if (!s) {
      std::vector<std::string> present;
      for (const LatentClassStat& e : groups_)
        if (e.classes.size() == 1 && e.classes[0].first == c.first) present.push_back(e.classes[0].second);
      HF_FAIL("--class ", c.first, "=", c.second, ": no training subject has ", c.first, " ", c.second,
              "; the values with training subjects are ", join(present));
    }
    singles.push_back(s);
  }
  const LatentClassStat* exact = find(g.classes);
  if (exact && (exact->count >= 2 || g.classes.size() == 1)) {
    g.mean = exact->mean;
    g.std = exact->std;
    return g;
  }
  // Additive main effects for the mean, root mean square for the std.
  g.fallback = true;
  g.mean = global().mean;
  g.std.assign(latent_dim_, 0.f);
  for (int64_t d = 0; d < latent_dim_; ++d) {
    double m = global().mean[d], v = 0.0;
    for (const LatentClassStat* s : singles) {
      m += static_cast<double>(s->mean[d]) - global().mean[d];
      v += static_cast<double>(s->std[d]) * s->std[d];
    }
    g.mean[d] = static_cast<float>(m);
    g.std[d] = static_cast<float>(std::sqrt(v / static_cast<double>(singles.size())));
  }
  g.warning = "the class combination " + describe_request(g.classes) +
              (exact ? " has a single training subject" : " is absent from the training data") +
              "; sampling from the per-label statistics combined (mean: global mean plus each label's offset; std: "
              "root mean square of the labels' stds)";
  return g;
}

std::vector<float> sample_latent(const LatentGaussian& g, double truncation, Generator& gen) {
  HF_CHECK(truncation >= 0.0 && std::isfinite(truncation), "--truncation ", truncation, ": expected a finite value >= 0");
  std::vector<float> z(g.mean.size());
  for (size_t d = 0; d < z.size(); ++d)
    z[d] = static_cast<float>(g.mean[d] + truncation * g.std[d] * gen.normal());
  return z;
}

std::pair<std::string, std::string> parse_class_flag(const std::string& text) {
  const size_t eq = text.find('=');
  HF_CHECK(eq != std::string::npos && eq > 0 && eq + 1 < text.size(), "--class '", text,
           "': expected label=class (e.g. --class age=old)");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace hf::mesh_vae
