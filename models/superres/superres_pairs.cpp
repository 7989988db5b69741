// Super-resolution's training and held-out pairs (paper §3.5; issue 13).
#include "models/superres/superres_pairs.h"

#include <algorithm>
#include <cmath>

#include "datasets/dataset/map_data.h"
#include "framework/core/error.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/index.h"
#include "framework/ops/index_rows.h"
#include "framework/ops/shape.h"
#include "models/superres/degradation.h"

namespace hf::superres {

namespace {

void check_finite(const Tensor& t, const std::string& what) {
  const std::vector<float> v = t.contiguous_copy().to_vector<float>();
  for (size_t i = 0; i < v.size(); ++i) HF_CHECK(std::isfinite(v[i]), what, " holds ", v[i], " at element ", i);
}

}  // namespace

SuperresPairs read_superres_pairs(const std::filesystem::path& file, const std::vector<std::string>& maps,
                                  int64_t res, int64_t scale, double blur, uint8_t split,
                                  std::vector<double> map_scale) {
  HF_CHECK(!maps.empty(), "superres: no maps to train on (maps: [C], [S], ...)");
  HF_CHECK(scale >= 1 && res % scale == 0, "superres: res ", res, " is not a multiple of the scale ", scale);
  for (const std::string& m : maps)
    HF_CHECK(m != "N", "superres: normals are never upscaled (they are recomputed from the upscaled displacement): "
                       "take N out of maps");
  const data::MapData d = data::read_map_data(file, res, maps);
  const int64_t lo_res = res / scale;
  std::vector<int64_t> have;
  {
    const io::H5File f = data::open_dataset(file);
    have = data::map_resolutions(f);
  }
  const bool lo_in_file = std::find(have.begin(), have.end(), lo_res) != have.end();
  data::MapData lo_data;
  if (lo_in_file) lo_data = data::read_map_data(file, lo_res, maps);
  const std::vector<int64_t> train = d.indices(0), chosen = d.indices(split);
  HF_CHECK(!train.empty(), "superres: ", file.string(), " has no training subjects");
  HF_CHECK(!chosen.empty(), "superres: ", file.string(), " has no ", split == 0 ? "training" : "test", " subjects");
  SuperresPairs out;
  out.maps = maps;
  out.subjects = static_cast<int64_t>(chosen.size());
  out.lo_from_dataset = lo_in_file;
  out.texel_cm = d.texel_cm;
  out.channels = d.map(maps[0]).size(1);
  const bool given = !map_scale.empty();
  HF_CHECK(!given || map_scale.size() == maps.size(), "superres: ", map_scale.size(), " map scales for ", maps.size(),
           " maps");
  Tensors los, his;
  for (size_t k = 0; k < maps.size(); ++k) {
    const std::string& m = maps[k];
    const std::string path = file.string() + ": dataset '/maps/" + std::to_string(res) + "/" + m + "'";
    const Tensor& all = d.map(m);
    HF_CHECK(all.size(1) == out.channels, "superres: maps ", maps[0], " (", out.channels, " channels) and ", m, " (",
             all.size(1), ") differ in channel count; one network takes maps of one channel count");
    check_finite(all, path);
    if (!given) {
      double s = 1;
      if (m == "displacement") {
        s = 0;
        for (float v : index_rows(all, train).to_vector<float>()) s = std::max(s, static_cast<double>(std::abs(v)));
        HF_CHECK(s > 0, "superres: ", path, " is zero on every training subject");
      }
      map_scale.push_back(s);
    }
    const Tensor hi = index_rows(all, chosen) / map_scale[k];
    Tensor lo;
    if (lo_in_file) {
      lo = index_rows(lo_data.map(m), chosen) / map_scale[k];
      check_finite(lo, file.string() + ": dataset '/maps/" + std::to_string(lo_res) + "/" + m + "'");
    } else {
      lo = degrade(hi, scale, blur);
    }
    his.push_back(hi);
    los.push_back(lo);
  }
  out.map_scale = map_scale;
  out.hi = (his.size() == 1 ? his[0] : concat(his, 0)).contiguous_copy();
  out.lo = (los.size() == 1 ? los[0] : concat(los, 0)).contiguous_copy();
  return out;
}

}  // namespace hf::superres
