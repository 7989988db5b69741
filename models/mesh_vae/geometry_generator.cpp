// Using a trained geometry generator F: load, encode, decode, per-part resampling (see geometry_generator.h).
#include "models/mesh_vae/geometry_generator.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "datasets/prepare/rigid_align.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/ops/ops.h"

namespace hf::mesh_vae {

namespace fs = std::filesystem;

ClassLatentStats class_latent_stats(const GeometryModel& model) {
  std::vector<LatentLabel> labels;
  for (const LabelClasses& l : model.labels()) labels.push_back({l.name, l.classes});
  std::vector<LatentClassStat> groups;
  for (const std::string& name : model.group_names()) {
    const LatentStats s = model.latent_stats(name);
    LatentClassStat c;
    if (name != "all") {  // "label=class,label=class" (latent_group_name)
      std::stringstream ss(name);
      for (std::string pair; std::getline(ss, pair, ',');) {
        const size_t eq = pair.find('=');
        HF_CHECK(eq != std::string::npos, "geometry model: latent group '", name, "' is malformed");
        c.classes.emplace_back(pair.substr(0, eq), pair.substr(eq + 1));
      }
    }
    c.count = s.count;
    c.mean = to_dtype(s.mean, DType::f32).to_vector<float>();
    c.std = to_dtype(s.std, DType::f32).to_vector<float>();
    groups.push_back(std::move(c));
  }
  return ClassLatentStats(std::move(labels), std::move(groups));
}

LoadedGeometry load_geometry(const fs::path& checkpoint) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(checkpoint, ec), "--geometry '", checkpoint.string(), "': checkpoint not found");
  const fs::path folder = checkpoint.parent_path().empty() ? fs::path(".") : checkpoint.parent_path();
  const fs::path cache = ::access(folder.c_str(), W_OK) == 0 ? folder / "mesh_hierarchy.h5" : fs::path();
  LoadedGeometry g;
  g.checkpoint = checkpoint;
  g.model = GeometryModel::load(checkpoint, cache);
  g.params_sha256 = io::tensors_sha256(io::module_state(*g.model).parameters);
  g.template_hash = data::template_hash(g.model->head_template());
  g.stats = std::make_unique<ClassLatentStats>(class_latent_stats(*g.model));
  return g;
}

Tensor encode_means(const LoadedGeometry& g, const Tensor& vertices_cm) {
  return g.model->encode_means(vertices_cm);
}

Tensor decode_vertices(const LoadedGeometry& g, const Tensor& z) {
  NoGradGuard no_grad;
  const int64_t D = g.latent_dim();
  HF_CHECK(z.dim() == 2 && z.size(1) == D, "decode: latents should be [N, ", D, "], got ", z.describe());
  const PartVae& vae = g.model->vae();
  Tensors out;
  constexpr int64_t kBatch = 16;
  for (int64_t b = 0; b < z.size(0); b += kBatch)
    out.push_back(vae.unstandardise(vae.decode(slice(z, 0, b, std::min(z.size(0), b + kBatch)))));
  return concat(out, 0).contiguous_copy();
}

std::vector<float> encode_mesh(const LoadedGeometry& g, const io::TriMesh& mesh, const std::string& what) {
  const data::HeadTemplate& t = g.head_template();
  io::check_same_topology(mesh, t.mesh, what);
  const data::RigidTransform align = data::kabsch(mesh.positions, t.mesh.positions);
  std::vector<float> flat;
  flat.reserve(mesh.positions.size() * 3);
  for (const auto& p : mesh.positions) {
    const std::array<float, 3> q = align.apply(p);
    flat.insert(flat.end(), q.begin(), q.end());
  }
  const Tensor x = Tensor::from_vector<float>(flat, {1, t.num_vertices(), 3});
  return to_dtype(encode_means(g, x), DType::f32).to_vector<float>();
}

io::TriMesh template_mesh_with(const data::HeadTemplate& t, const Tensor& vertices) {
  const int64_t V = t.num_vertices();
  HF_CHECK(vertices.dim() == 2 && vertices.size(0) == V && vertices.size(1) == 3, "mesh positions should be [", V,
           ", 3] (the template's vertices), got ", vertices.describe());
  const std::vector<float> v = to_dtype(vertices, DType::f32).to_vector<float>();
  io::TriMesh m = t.mesh;
  m.source_face.clear();
  for (int64_t i = 0; i < V; ++i) m.positions[i] = {v[i * 3], v[i * 3 + 1], v[i * 3 + 2]};
  return m;
}

int64_t part_index(const std::string& name) {
  const std::vector<std::string>& parts = data::part_names();
  const auto it = std::find(parts.begin(), parts.end(), name);
  if (it == parts.end()) {
    std::string list;
    for (const std::string& p : parts) list += (list.empty() ? "" : ", ") + p;
    HF_FAIL("--resample-part '", name, "': unknown part; the parts are ", list);
  }
  return static_cast<int64_t>(it - parts.begin());
}

std::vector<float> resample_part(const std::vector<float>& z, int64_t part, int64_t part_latent,
                                 const LatentGaussian& dist, double truncation, Generator& gen) {
  const size_t first = static_cast<size_t>(part * part_latent), last = first + static_cast<size_t>(part_latent);
  HF_CHECK(part >= 0 && last <= z.size() && dist.mean.size() == z.size() && dist.std.size() == z.size(),
           "resample_part: part ", part, " of ", part_latent, " numbers does not fit a latent of ", z.size(),
           " (distribution of ", dist.mean.size(), ")");
  HF_CHECK(truncation >= 0.0 && std::isfinite(truncation), "--truncation ", truncation, ": expected a finite value >= 0");
  std::vector<float> out = z;
  for (size_t d = first; d < last; ++d) out[d] = static_cast<float>(dist.mean[d] + truncation * dist.std[d] * gen.normal());
  return out;
}

}  // namespace hf::mesh_vae
