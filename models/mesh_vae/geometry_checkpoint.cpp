// The geometry generator's checkpoint layout: the template, labels, class statistics and architecture record as
// buffers, and the reading back (see geometry_checkpoint.h; issue 6, spec §2.2).
#include "models/mesh_vae/geometry_checkpoint.h"

#include <algorithm>
#include <array>
#include <type_traits>

#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/checkpoint/record_tensors.h"
#include "framework/ops/shape.h"

namespace hf::mesh_vae {

namespace {

using io::int64_tensor;
using io::tensor_text;
using io::text_tensor;

// Names become parts of dotted buffer names and HDF5 paths.
void check_name(const std::string& what, const std::string& n) {
  HF_CHECK(!n.empty() && n.find_first_of(".,=/\n") == std::string::npos, "geometry model: ", what, " '", n,
           "' must be non-empty and contain none of . , = / or a newline");
}

template <typename T, size_t N>
Tensor array_tensor(const std::vector<std::array<T, N>>& v) {
  std::vector<T> flat;
  flat.reserve(v.size() * N);
  for (const auto& a : v) flat.insert(flat.end(), a.begin(), a.end());
  return Tensor::from_vector<T>(flat, {static_cast<int64_t>(v.size()), static_cast<int64_t>(N)});
}

Tensor int_array_tensor(const std::vector<std::array<int32_t, 3>>& v) {
  std::vector<int64_t> flat;
  flat.reserve(v.size() * 3);
  for (const auto& a : v) flat.insert(flat.end(), a.begin(), a.end());
  return Tensor::from_vector<int64_t>(flat, {static_cast<int64_t>(v.size()), 3});
}

const Tensor& stored(const std::filesystem::path& file, const NamedTensors& buffers, const std::string& name) {
  return io::recorded_buffer(file, buffers, name, "part_vae");
}

std::vector<int64_t> stored_ints(const std::filesystem::path& f, const NamedTensors& b, const std::string& n) {
  return to_dtype(stored(f, b, n), DType::i64).to_vector<int64_t>();
}

template <typename T, size_t N>
std::vector<std::array<T, N>> stored_arrays(const std::filesystem::path& f, const NamedTensors& b,
                                            const std::string& n) {
  const Tensor& t = stored(f, b, n);
  HF_CHECK(t.dim() == 2 && t.size(1) == static_cast<int64_t>(N), "checkpoint ", f.string(), ": buffer '", n, "' ",
           t.describe(), " should have ", N, " columns");
  std::vector<std::array<T, N>> out(static_cast<size_t>(t.size(0)));
  if constexpr (std::is_same_v<T, float>) {
    const auto v = to_dtype(t, DType::f32).to_vector<float>();
    for (size_t i = 0; i < out.size(); ++i)
      for (size_t k = 0; k < N; ++k) out[i][k] = v[i * N + k];
  } else {
    const auto v = to_dtype(t, DType::i64).to_vector<int64_t>();
    for (size_t i = 0; i < out.size(); ++i)
      for (size_t k = 0; k < N; ++k) out[i][k] = static_cast<T>(v[i * N + k]);
  }
  return out;
}

}  // namespace

data::HeadTemplate read_template_buffers(const std::filesystem::path& file, const NamedTensors& b) {
  data::HeadTemplate t;
  t.name = tensor_text(stored(file, b, "template.name"));
  t.attribution = tensor_text(stored(file, b, "template.attribution"));
  t.mesh.positions = stored_arrays<float, 3>(file, b, "template.positions");
  t.mesh.faces = stored_arrays<int32_t, 3>(file, b, "template.faces");
  t.mesh.uvs = stored_arrays<float, 2>(file, b, "template.uvs");
  t.mesh.face_uvs = stored_arrays<int32_t, 3>(file, b, "template.face_uvs");
  for (int64_t p : stored_ints(file, b, "template.vertex_part")) t.vertex_part.push_back(static_cast<int32_t>(p));
  t.masks = stored(file, b, "template.masks").contiguous_copy();
  const auto lm = stored_ints(file, b, "template.landmarks");
  const auto lm_names = split_lines(tensor_text(stored(file, b, "template.landmark_names")));
  HF_CHECK(lm.size() == lm_names.size(), "checkpoint ", file.string(), ": ", lm.size(), " landmarks but ",
           lm_names.size(), " landmark names");
  for (size_t i = 0; i < lm.size(); ++i) t.landmarks.emplace_back(lm_names[i], static_cast<int32_t>(lm[i]));
  for (const auto& [n, x] : b)
    if (n == "template.identity_basis") t.identity_basis = x.contiguous_copy();
  data::validate_template(t, "checkpoint " + file.string() + " template");
  const std::string hash = tensor_text(stored(file, b, "template.hash"));
  HF_CHECK(data::template_hash(t) == hash, "checkpoint ", file.string(), ": the stored template's hash ",
           data::template_hash(t), " differs from the recorded ", hash, " (a damaged file)");
  return t;
}

void register_arch_buffers(Module& holder, const PartVaeConfig& cfg, bool mirrored) {
  for (const auto& [key, t] : part_vae_options().record(cfg)) holder.register_buffer(key, t);
  if (mirrored) holder.register_buffer("mirror_hierarchy", int64_tensor({1}));
}

void register_template_buffers(Module& t, const data::HeadTemplate& tmpl) {
  t.register_buffer("positions", array_tensor(tmpl.mesh.positions));
  t.register_buffer("faces", int_array_tensor(tmpl.mesh.faces));
  t.register_buffer("uvs", array_tensor(tmpl.mesh.uvs));
  t.register_buffer("face_uvs", int_array_tensor(tmpl.mesh.face_uvs));
  std::vector<int64_t> part(tmpl.vertex_part.begin(), tmpl.vertex_part.end());
  t.register_buffer("vertex_part", int64_tensor(part));
  t.register_buffer("masks", tmpl.masks.contiguous_copy());
  std::vector<int64_t> lm_index;
  std::vector<std::string> lm_names;
  for (const auto& [n, i] : tmpl.landmarks) {
    HF_CHECK(n.find('\n') == std::string::npos, "geometry model: landmark name '", n, "' holds a newline");
    lm_names.push_back(n);
    lm_index.push_back(i);
  }
  t.register_buffer("landmarks", int64_tensor(lm_index));
  if (tmpl.identity_basis.defined()) t.register_buffer("identity_basis", tmpl.identity_basis.contiguous_copy());
  t.register_buffer("name", text_tensor(tmpl.name));
  t.register_buffer("attribution", text_tensor(tmpl.attribution));
  t.register_buffer("landmark_names", text_tensor(join(lm_names, "\n")));
  t.register_buffer("hash", text_tensor(data::template_hash(tmpl)));
}

void register_label_buffers(Module& holder, const std::vector<LabelClasses>& labels) {
  for (const auto& lc : labels) {
    check_name("label", lc.name);
    for (const auto& c : lc.classes) check_name("class of label '" + lc.name + "'", c);
    holder.register_buffer(lc.name, text_tensor(join(lc.classes, "\n")));
  }
}

ClassStatisticsBuffers register_class_statistics_buffers(Module& holder, int64_t latent_dim) {
  return {holder.register_buffer("mean", Tensor::zeros({latent_dim})),
          holder.register_buffer("std", Tensor::ones({latent_dim})),
          holder.register_buffer("count", Tensor::zeros({1}, DType::i64))};
}

GeometryCheckpoint read_geometry_checkpoint(const std::filesystem::path& file) {
  GeometryCheckpoint out;
  out.checkpoint = io::load_checkpoint(file);
  HF_CHECK(out.checkpoint.model_type == kGeometryModelType, "checkpoint ", file.string(), ": model type '",
           out.checkpoint.model_type, "', expected '", kGeometryModelType, "' (a checkpoint of the geometry stage)");
  const NamedTensors& b = out.checkpoint.model.buffers;
  out.head_template = read_template_buffers(file, b);
  out.arch = part_vae_options().from_record([&](const std::string& key) { return stored(file, b, "arch." + key); },
                                            "checkpoint " + file.string() + ": buffer 'arch.");
  // Written only when the hierarchy was built mirrored: older checkpoints are plain.
  const auto mirrored =
      std::find_if(b.begin(), b.end(), [](const auto& x) { return x.first == "arch.mirror_hierarchy"; });
  const bool on = mirrored != b.end() && to_dtype(mirrored->second, DType::i64).to_vector<int64_t>().at(0) != 0;
  out.arch.mirror_hierarchy = on ? "on" : "off";
  const std::string lp = "labels.", sp = "latent_stats.", mean_suffix = ".mean";
  for (const auto& [n, x] : b) {
    if (n.rfind(lp, 0) == 0) out.labels.push_back({n.substr(lp.size()), split_lines(tensor_text(x))});
    if (n.rfind(sp, 0) == 0 && n.size() > mean_suffix.size() &&
        n.compare(n.size() - mean_suffix.size(), mean_suffix.size(), mean_suffix) == 0)
      out.groups.push_back(parse_class_group(n.substr(sp.size(), n.size() - sp.size() - mean_suffix.size()),
                                             "checkpoint " + file.string()));
  }
  return out;
}

}  // namespace hf::mesh_vae
