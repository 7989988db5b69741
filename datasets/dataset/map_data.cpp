#include "datasets/dataset/map_data.h"

#include <algorithm>
#include <optional>

#include "datasets/dataset/head_dataset.h"
#include "datasets/template/head_template.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/scalar_parse.h"
#include "framework/core/strings.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/ops/shape.h"

namespace hf::data {

namespace {

int64_t channels_of(const std::string& name, const std::string& file) {
  if (name == "C" || name == "A" || name == "A_alpha" || name == "M" || name == "N") return 3;
  if (name == "H" || name == "S" || name == "displacement") return 1;
  throw Error(file + ": no map named '" + name + "' (a dataset has C, A, A_alpha, H, M, S, N, displacement)");
}

// Stored channels last (NHWC); the networks take channels first.
Tensor channels_first(const Tensor& stored) {
  NoGradGuard no_grad;
  std::vector<int64_t> dims(static_cast<size_t>(stored.dim()));
  for (size_t i = 0; i < dims.size(); ++i) dims[i] = static_cast<int64_t>(i);
  // [..., R, R, C] -> [..., C, R, R]
  const size_t n = dims.size();
  std::rotate(dims.begin() + static_cast<std::ptrdiff_t>(n - 3), dims.begin() + static_cast<std::ptrdiff_t>(n - 1),
              dims.end());
  return permute(stored, dims).contiguous_copy();
}

}  // namespace

std::vector<int64_t> MapData::indices(uint8_t which) const {
  std::vector<int64_t> out;
  for (size_t i = 0; i < split.size(); ++i)
    if (split[i] == which) out.push_back(static_cast<int64_t>(i));
  return out;
}

const Tensor& MapData::map(const std::string& name) const {
  const auto it = maps.find(name);
  HF_CHECK(it != maps.end(), file.string(), ": map '/maps/", res, "/", name, "' was not read");
  return it->second;
}

io::H5File open_dataset(const std::filesystem::path& file) {
  io::H5File f = io::H5File::open(file);
  const std::string name = file.string();
  HF_CHECK(f.has_attr("/", "format") && f.attr_string("/", "format") == kDatasetFormat, name,
           ": not a headforge dataset (no root attribute format = \"", kDatasetFormat,
           "\"; make one with headforge prepare)");
  const int64_t version = f.attr_int("/", "version");
  HF_CHECK(version >= 1 && version <= kDatasetVersion, name, ": dataset format version ", version,
           ", this build reads versions 1 to ", kDatasetVersion);
  return f;
}

std::vector<int64_t> map_resolutions(const io::H5File& f) {
  std::vector<int64_t> out;
  if (!f.is_group("/maps")) return out;
  for (const std::string& child : f.children("/maps")) {
    const std::optional<int64_t> r = parse_int(child);
    if (r && *r > 0) out.push_back(*r);
  }
  std::sort(out.begin(), out.end());
  return out;
}

MapData read_map_data(const std::filesystem::path& file, int64_t res, const std::vector<std::string>& names) {
  const io::H5File f = open_dataset(file);
  const std::string name = file.string();
  MapData d;
  d.file = file;
  d.res = res;
  const std::vector<int64_t> have = map_resolutions(f);
  if (std::find(have.begin(), have.end(), res) == have.end()) {
    std::vector<std::string> listed;
    for (int64_t r : have) listed.push_back(std::to_string(r));
    throw Error(name + ": the dataset has no maps at resolution " + std::to_string(res) + " (it has " +
                (listed.empty() ? std::string("none") : join(listed, ", ")) + "; prepare it with --res " +
                std::to_string(res) + ")");
  }
  d.synthetic = f.has_attr("/", "synthetic") && f.attr_int("/", "synthetic") != 0;
  d.template_hash = f.has_attr("/template", "hash") ? f.attr_string("/template", "hash") : "";
  d.ids = f.read_strings("/ids");
  const int64_t S = static_cast<int64_t>(d.ids.size());
  const Tensor split = f.read("/split");
  HF_CHECK(split.dtype() == DType::u8 && split.dim() == 1 && split.size(0) == S, name,
           ": dataset '/split' should be uint8 [", S, "], got ", split.describe());
  d.split = split.to_vector<uint8_t>();
  for (uint8_t s : d.split) HF_CHECK(s <= 1, name, ": dataset '/split' holds ", int(s), " (0 train, 1 test)");
  if (f.exists("/alphas")) d.alphas = f.read("/alphas").to_double_vector();
  const std::string group = "/maps/" + std::to_string(res);
  const std::string norm = "/normalisation/" + std::to_string(res);
  if (f.exists(norm) && f.has_attr(norm, "texel_cm")) d.texel_cm = f.attr_double(norm, "texel_cm");
  for (const std::string& map : names) {
    const int64_t C = channels_of(map, name);
    const std::string ds = group + "/" + map;
    if (!f.exists(ds)) {
      HF_CHECK(map != "A_alpha", name, ": dataset '", ds,
               "' is missing: the scan set had no C_alpha family (no /alphas), which this needs");
      throw Error(name + ": dataset '" + ds + "' is missing");
    }
    const Tensor t = f.read(ds);
    const bool family = map == "A_alpha";
    const int64_t K = static_cast<int64_t>(d.alphas.size());
    const Shape want = family ? Shape{S, K, res, res, C} : Shape{S, res, res, C};
    HF_CHECK(t.dtype() == DType::f32 && t.shape() == want, name, ": dataset '", ds, "' should be float32 [",
             family ? std::to_string(S) + ", " + std::to_string(K) : std::to_string(S), ", ", res, ", ", res, ", ", C,
             "], got ", t.describe());
    d.maps[map] = channels_first(t);
  }
  for (const std::string& mask : mask_names()) {
    const std::string ds = "/masks/" + std::to_string(res) + "/" + mask;
    if (!f.exists(ds)) continue;
    const Tensor m = f.read(ds);
    HF_CHECK(m.dtype() == DType::u8 && m.shape() == (Shape{res, res}), name, ": dataset '", ds, "' should be uint8 [",
             res, ", ", res, "], got ", m.describe());
    d.masks[mask] = m;
  }
  return d;
}

}  // namespace hf::data
