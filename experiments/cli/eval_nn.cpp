// headforge eval nn --data FILE.h5 [--heads DIR] [--res R] [--json] (spec §9.2; paper Table 2; issue 15):
// nearest-neighbour L2 of the training subjects to each other (data-data, self excluded) and, with --heads, of
// generated heads to the training subjects (generated-data): geometry as the smallest mean per-vertex distance in
// cm, M as the smallest RMS difference over texels and channels (M in [0, 1]), each the mean over the queries.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/map_data.h"
#include "eval/geometry_metrics.h"
#include "eval/nearest_neighbour.h"
#include "framework/core/error.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/ops/index_rows.h"
#include "framework/ops/ops.h"

namespace hf::cli {

namespace {

struct NnOptions {
  std::string data, heads;
  int64_t res = 0;
  bool json = false;
};

void eval_nn(const NnOptions& o) {
  std::error_code ec;
  HF_CHECK(std::filesystem::is_regular_file(o.data, ec), "--data '", o.data, "': file not found");
  int64_t res = o.res;
  {
    const io::H5File f = data::open_dataset(o.data);
    const std::vector<int64_t> have = data::map_resolutions(f);
    HF_CHECK(!have.empty(), "--data '", o.data, "': no /maps/<R> group");
    if (res == 0) res = have.back();
  }
  const data::GeometryData g = data::read_geometry_data(o.data);
  const data::MapData maps = data::read_map_data(o.data, res, {"M"});
  const std::vector<int64_t> train = g.indices(0);
  HF_CHECK(train.size() >= 2, "--data '", o.data, "': ", train.size(),
           " training subject(s); the data-data distance needs at least 2");
  const Tensor V = index_rows(g.vertices, train), M = index_rows(maps.map("M"), train);

  nlohmann::ordered_json j = {{"metric", "nn"}, {"data", o.data}, {"synthetic", g.synthetic}, {"res", res},
                              {"training_subjects", train.size()}};
  j["geometry_data_data_cm"] = eval::nearest_neighbour_distance(V, V, /*exclude_same_index=*/true);
  j["M_data_data"] = eval::nearest_rms_distance(M, M, /*exclude_same_index=*/true).mean;
  if (!o.heads.empty()) {
    const eval::GeneratedHeads h = eval::read_generated_heads(o.heads, g.tmpl.num_vertices(), res);
    j["heads"] = o.heads;
    j["generated_heads"] = h.folders.size();
    j["geometry_generated_data_cm"] = eval::nearest_neighbour_distance(h.vertices, V);
    j["M_generated_data"] = eval::nearest_rms_distance(h.melanin, M).mean;
  }
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("nearest-neighbour L2 on %s%s, %zu training subjects, M at %lld^2\n", o.data.c_str(),
              g.synthetic ? " (SYNTHETIC)" : "", train.size(), static_cast<long long>(res));
  std::printf("  data-data:      geometry %.4f cm, M %.4f\n", j["geometry_data_data_cm"].get<double>(),
              j["M_data_data"].get<double>());
  if (!o.heads.empty())
    std::printf("  generated-data: geometry %.4f cm, M %.4f (%zu heads of %s)\n",
                j["geometry_generated_data_cm"].get<double>(), j["M_generated_data"].get<double>(),
                j["generated_heads"].get<size_t>(), o.heads.c_str());
}

}  // namespace

void register_eval_nn(CLI::App* eval) {
  auto o = std::make_shared<NnOptions>();
  CLI::App* sub = eval->add_subcommand("nn", "Nearest-neighbour L2 (Table 2): geometry (cm) and M (RMS) of the "
                                             "training subjects to each other and of generated heads to them");
  sub->add_option("--data", o->data, "A prepared dataset (headforge prepare): /vertices, /maps/<R>/M, /split")
      ->required();
  sub->add_option("--heads", o->heads, "Folders written by generate (DIR/*/mesh.obj, DIR/*/maps/melanin_M.exr)");
  sub->add_option("--res", o->res, "The M resolution (default: the file's highest)");
  sub->add_flag("--json", o->json, "Print one JSON object on stdout instead of text");
  sub->callback([o] { eval_nn(*o); });
}

}  // namespace hf::cli
