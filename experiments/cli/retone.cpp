// headforge retone DIR --alpha A --out DIR2 (paper §5.2, Fig. 5): the same head at another skin tone. Geometry, M and
// H are copied bit for bit; A = G_A(M, alpha) and everything after it (C, S, displacement, N) follow through the
// pipeline's networks, as the paper does. The pipeline is the one head.yaml names.
#include <iostream>
#include <memory>
#include <string>

#include "experiments/cli/head_output.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"

namespace hf::cli {

namespace {

struct RetoneOptions {
  std::string dir, out;
  double alpha = 1.0;
};

void run_retone(const RetoneOptions& o) {
  HF_CHECK(o.alpha > 0.0, "--alpha ", o.alpha, ": expected a skin-tone scalar > 0");
  const SourceHead src = open_head(o.dir);
  const pipeline::DerivedMaps derived =
      src.pipeline->derive(src.maps.melanin_M, src.maps.detail_H, o.alpha, src.record.texture_res);
  pipeline::HeadRecord r = src.record;
  r.source = "retone";
  r.skin_tone_alpha = o.alpha;
  write_derived_head(src, o.out, derived, r);
  std::cerr << "headforge: wrote " << o.out << " (alpha " << o.alpha << ")\n";
}

}  // namespace

void register_retone(CLI::App& app) {
  auto o = std::make_shared<RetoneOptions>();
  CLI::App* sub = app.add_subcommand(
      "retone", "A head at another skin tone: same geometry, M and H; A, C, S, displacement and N from the networks");
  sub->add_option("dir", o->dir, "The head folder (from headforge generate --pipeline)")->required();
  sub->add_option("--alpha", o->alpha, "The skin-tone scalar alpha (1: the head's sampled tone)")->required();
  sub->add_option("--out", o->out, "The new head folder (must not exist, or be empty)")->required();
  sub->callback([o] { run_retone(*o); });
}

}  // namespace hf::cli
