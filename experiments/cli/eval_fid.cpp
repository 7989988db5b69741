// headforge eval fid | kid | features (spec §9.1; paper Table 1; issue 15): FID as pytorch-fid computes it and KID,
// between two image folders, `eval features` matrices (.npy) or pytorch-fid statistics files (.npz), and the pool3
// features of a folder. The network is the converted pytorch-fid weights (--weights) or, labelled "not comparable
// to published FID" wherever a number appears, deterministic random weights (--features random-inception).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "eval/fid.h"
#include "eval/fid_inputs.h"
#include "framework/core/error.h"
#include "models/inception/fid_inception.h"

namespace hf::cli {

namespace {

struct FidOptions {
  std::string a, b, weights, features, images, out;
  uint64_t seed = 0, subset_seed = 0;
  int64_t batch = 8, subsets = 100, subset_size = 1000;
  double eps = 1e-6;
  bool json = false;
};

// The network for image folders: the converted weights, random weights on request, or none (then a folder
// input says what to pass).
std::optional<inception::LoadedInception> network(const FidOptions& o, bool required) {
  HF_CHECK(o.weights.empty() || o.features.empty(), "--weights and --features random-inception exclude each other");
  if (!o.weights.empty()) return inception::load_fid_inception(o.weights);
  if (o.features == "random-inception") {
    std::cerr << "headforge: warning: random-inception seed " << o.seed << ": random weights, numbers "
              << eval::kNotComparable << "\n";
    return inception::random_fid_inception(o.seed);
  }
  HF_CHECK(!required, "no FID Inception weights: pass --weights W.h5 (pytorch-fid's pt_inception-2015-12-05 "
                      "weights converted by scripts/convert_weights.py --kind fid-inception), or --features "
                      "random-inception --seed S for random weights (numbers ",
           eval::kNotComparable, ")");
  return std::nullopt;
}

bool known(const eval::FeatureSource& s) { return s.network.rfind("unknown", 0) != 0; }

// Both sides from one network, as far as their provenance tells.
void check_same_network(const eval::FidInput& a, const eval::FidInput& b) {
  if (known(a.source) && known(b.source)) {
    HF_CHECK(a.source.network == b.source.network, a.path, "'s features come from ", a.source.network, ", ", b.path,
             "'s from ", b.source.network, ": a distance compares features of one network");
  } else {
    const std::string which = known(a.source) ? "the network behind " + b.path + " is"
                              : known(b.source) ? "the network behind " + a.path + " is"
                                                : "the networks behind " + a.path + " and " + b.path + " are";
    std::cerr << "headforge: warning: " << which << " unknown; make sure both sides come from the same FID Inception\n";
  }
}

nlohmann::ordered_json side(const eval::FidInput& in) {
  nlohmann::ordered_json j = {{"path", in.path}, {"kind", in.kind}, {"network", in.source.network}};
  if (in.features) j["samples"] = in.features->size(0);
  return j;
}

std::string side_text(const eval::FidInput& in) {
  return in.path + " (" + (in.features ? std::to_string(in.features->size(0)) + " " + in.kind : "statistics") + ")";
}

void header(nlohmann::ordered_json& j, const eval::FidInput& a, const eval::FidInput& b) {
  const bool comparable = a.source.comparable && b.source.comparable;
  j["a"] = side(a);
  j["b"] = side(b);
  j["resize"] = eval::kFidResizeMode;
  j["comparable_to_published_fid"] = comparable;
  if (!comparable) j["note"] = eval::kNotComparable;
}

std::string label(const eval::FidInput& a, const eval::FidInput& b) {
  const bool comparable = a.source.comparable && b.source.comparable;
  return comparable ? "" : std::string(" [") + eval::kNotComparable + "]";
}

void eval_fid(const FidOptions& o) {
  const auto net = network(o, false);
  const eval::FidInput a = eval::read_fid_input(o.a, net ? &*net : nullptr, o.batch, false);
  const eval::FidInput b = eval::read_fid_input(o.b, net ? &*net : nullptr, o.batch, false);
  check_same_network(a, b);
  const eval::FrechetDistance d = eval::frechet_distance(a.statistics, b.statistics, o.eps, o.a, o.b);
  if (d.eps_fallback)
    std::cerr << "headforge: warning: the covariance product was singular; eps = " << o.eps << " added to both\n";
  if (o.json) {
    nlohmann::ordered_json j = {{"metric", "fid"}, {"fid", d.fid}};
    header(j, a, b);
    j["dims"] = a.statistics.mu.size();
    j["mean_term"] = d.mean_term;
    j["trace_sqrt_term"] = d.trace_sqrt;
    j["eps_fallback"] = d.eps_fallback;
    j["trace_sqrt_method"] = d.low_rank ? "singular values of the centred features' cross product (N1 + N2 <= D)"
                                        : "symmetric eigendecompositions";
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("FID %.6g between %s and %s%s\n", d.fid, side_text(a).c_str(), side_text(b).c_str(),
              label(a, b).c_str());
  std::printf("  network %s; resize %s%s\n", a.source.network.c_str(), eval::kFidResizeMode,
              d.eps_fallback ? "; eps added to the diagonals" : "");
}

void eval_kid(const FidOptions& o) {
  const auto net = network(o, false);
  const eval::FidInput a = eval::read_fid_input(o.a, net ? &*net : nullptr, o.batch, true);
  const eval::FidInput b = eval::read_fid_input(o.b, net ? &*net : nullptr, o.batch, true);
  check_same_network(a, b);
  const eval::KernelDistance k =
      eval::kernel_inception_distance(eval::feature_matrix(*a.features, o.a), eval::feature_matrix(*b.features, o.b),
                                      o.subsets, o.subset_size, o.subset_seed);
  if (o.json) {
    nlohmann::ordered_json j = {{"metric", "kid"}, {"kid", k.mean}, {"kid_std", k.std}};
    header(j, a, b);
    j["subsets"] = k.subsets;
    j["subset_size"] = k.subset_size;
    j["subset_seed"] = o.subset_seed;
    j["kernel"] = "(x.y / d + 1)^3";
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("KID %.6g +- %.3g (%lld subsets of %lld) between %s and %s%s\n", k.mean, k.std,
              static_cast<long long>(k.subsets), static_cast<long long>(k.subset_size), side_text(a).c_str(),
              side_text(b).c_str(), label(a, b).c_str());
}

void eval_features(const FidOptions& o) {
  const auto net = network(o, true);
  const auto files = eval::png_files(o.images);
  const Tensor f = eval::inception_features(*net->net, files, o.batch, [](int64_t done, int64_t total) {
    std::cerr << "\rfeatures: " << done << "/" << total << std::flush;
  });
  std::cerr << "\n";
  const eval::FeatureSource source{net->comparable ? "fid_inception " + net->params_sha256 : net->source,
                                   net->comparable};
  eval::write_features(o.out, f, source, o.images);
  if (o.json) {
    nlohmann::ordered_json j = {{"metric", "features"}, {"out", o.out},     {"images", o.images},
                                {"count", f.size(0)},   {"dims", f.size(1)}, {"network", source.network},
                                {"resize", eval::kFidResizeMode}};
    j["comparable_to_published_fid"] = source.comparable;
    if (!source.comparable) j["note"] = eval::kNotComparable;
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("wrote %s: [%lld, %lld] pool3 features of %s (network %s)%s\n", o.out.c_str(),
              static_cast<long long>(f.size(0)), static_cast<long long>(f.size(1)), o.images.c_str(),
              source.network.c_str(), source.comparable ? "" : (std::string(" [") + eval::kNotComparable + "]").c_str());
}

void add_network_options(CLI::App* sub, FidOptions& o) {
  sub->add_option("--weights", o.weights, "The FID Inception weights (scripts/convert_weights.py --kind fid-inception)");
  sub->add_option("--features", o.features, "random-inception: deterministic random weights (not comparable to "
                                            "published FID)")
      ->check(CLI::IsMember({"random-inception"}));
  sub->add_option("--seed", o.seed, "The seed of --features random-inception")->capture_default_str();
  sub->add_option("--batch", o.batch, "Images per forward pass")->capture_default_str();
  sub->add_flag("--json", o.json, "Print one JSON object on stdout instead of text");
}

}  // namespace

void register_eval_fid(CLI::App* eval) {
  auto fid = std::make_shared<FidOptions>();
  CLI::App* f = eval->add_subcommand("fid", "FID (pytorch-fid) between two image folders, .npy feature matrices "
                                            "(eval features) or .npz statistics (mu, sigma)");
  f->add_option("A", fid->a, "Image folder, features .npy or statistics .npz")->required();
  f->add_option("B", fid->b, "Image folder, features .npy or statistics .npz")->required();
  add_network_options(f, *fid);
  f->add_option("--eps", fid->eps, "Added to both covariance diagonals when their product's root is not finite")
      ->capture_default_str();
  f->callback([fid] { eval_fid(*fid); });

  auto kid = std::make_shared<FidOptions>();
  CLI::App* k = eval->add_subcommand("kid", "KID (unbiased MMD^2, cubic polynomial kernel; mean and std over random "
                                            "subsets) between two image folders or .npy feature matrices");
  k->add_option("A", kid->a, "Image folder or features .npy")->required();
  k->add_option("B", kid->b, "Image folder or features .npy")->required();
  add_network_options(k, *kid);
  k->add_option("--subsets", kid->subsets, "Random subset pairs")->capture_default_str();
  k->add_option("--subset-size", kid->subset_size, "Rows per subset (capped at the smaller set)")->capture_default_str();
  k->add_option("--subset-seed", kid->subset_seed, "Seed of the subset draws")->capture_default_str();
  k->callback([kid] { eval_kid(*kid); });

  auto feat = std::make_shared<FidOptions>();
  CLI::App* e = eval->add_subcommand("features", "Pool3 features [N, 2048] of a folder's *.png (sorted by name) as "
                                                 ".npy, with a .json sidecar naming the network");
  e->add_option("--images", feat->images, "Folder of *.png renders")->required();
  e->add_option("--out", feat->out, "Output .npy (FILE.json is written beside it)")->required();
  add_network_options(e, *feat);
  e->callback([feat] { eval_features(*feat); });
}

}  // namespace hf::cli
