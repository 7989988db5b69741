// The geometry generator F: the part-based VAE with its template and class statistics as buffers, loading, encoding
// and decoding (paper §3.1; spec §2.2; see geometry_generator.h).
#include "models/mesh_vae/geometry_generator.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/geometry/rigid_align.h"
#include "framework/ops/ops.h"

namespace hf::mesh_vae {

namespace fs = std::filesystem;

GeometryGenerator::GeometryGenerator(const data::HeadTemplate& tmpl, const TemplateHierarchy& hierarchy,
                                     const PartVaeConfig& cfg, std::vector<LabelClasses> labels,
                                     const std::vector<ClassRequest>& groups, Generator& gen)
    : tmpl_(tmpl), labels_(std::move(labels)) {
  data::validate_template(tmpl_, "geometry model template");
  template_hash_ = data::template_hash(tmpl_);
  HF_CHECK(hierarchy.full.num_vertices.empty() || hierarchy.full.num_vertices.front() == tmpl_.num_vertices(),
           "geometry model: the hierarchy's full mesh has ", hierarchy.full.num_vertices.front(),
           " vertices, the template ", tmpl_.num_vertices());
  vae_ = register_module("vae", std::make_shared<PartVae>(hierarchy, cfg, gen));
  register_arch_buffers(*register_module("arch", std::make_shared<Module>()), cfg, hierarchy.mirrored);
  register_template_buffers(*register_module("template", std::make_shared<Module>()), tmpl_);
  register_label_buffers(*register_module("labels", std::make_shared<Module>()), labels_);

  auto s = register_module("latent_stats", std::make_shared<Module>());
  for (const auto& key : groups) {
    for (const auto& [label, cls] : key) {
      auto it = std::find_if(labels_.begin(), labels_.end(), [&](const auto& x) { return x.name == label; });
      HF_CHECK(it != labels_.end() && std::find(it->classes.begin(), it->classes.end(), cls) != it->classes.end(),
               "geometry model: latent group '", class_group_name(key), "' names ", label, "=", cls,
               ", which is not among the model's labels");
    }
    const std::string name = class_group_name(key);
    HF_CHECK(!has_group(name), "geometry model: latent group '", name, "' given twice");
    auto g = s->register_module(name, std::make_shared<Module>());
    groups_.push_back({key, register_class_statistics_buffers(*g, vae_->latent_dim())});
  }
}

std::unique_ptr<GeometryGenerator> GeometryGenerator::load(const fs::path& file, const fs::path& hierarchy_cache) {
  const GeometryCheckpoint ck = read_geometry_checkpoint(file);
  const PartVaeConfig& cfg = ck.arch;
  const TemplateHierarchy h =
      build_template_hierarchy(ck.head_template, cfg.full_factors, cfg.part_factors, hierarchy_cache,
                               parse_mirror_hierarchy(cfg.mirror_hierarchy));
  Generator gen(0, 0);
  auto model = std::make_unique<GeometryGenerator>(ck.head_template, h, cfg, ck.labels, ck.groups, gen);
  io::restore_module(file, "model", ck.checkpoint.model, *model);
  model->checkpoint_ = file;
  return model;
}

std::unique_ptr<GeometryGenerator> GeometryGenerator::open(const fs::path& checkpoint) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(checkpoint, ec), "--geometry '", checkpoint.string(), "': checkpoint not found");
  const fs::path folder = checkpoint.parent_path().empty() ? fs::path(".") : checkpoint.parent_path();
  const fs::path cache = ::access(folder.c_str(), W_OK) == 0 ? folder / "mesh_hierarchy.h5" : fs::path();
  return load(checkpoint, cache);
}

std::string GeometryGenerator::params_sha256() const { return io::tensors_sha256(io::module_state(*this).parameters); }

std::vector<std::string> GeometryGenerator::group_names() const {
  std::vector<std::string> out;
  for (const auto& g : groups_) out.push_back(class_group_name(g.classes));
  return out;
}

bool GeometryGenerator::has_group(const std::string& name) const {
  return std::any_of(groups_.begin(), groups_.end(),
                     [&](const Group& g) { return class_group_name(g.classes) == name; });
}

ClassStatistics GeometryGenerator::class_statistics(const std::string& name) const {
  for (const auto& g : groups_)
    if (class_group_name(g.classes) == name)
      return {g.classes, static_cast<int64_t>(g.stats.count.item()),
              to_dtype(g.stats.mean, DType::f32).to_vector<float>(), to_dtype(g.stats.std, DType::f32).to_vector<float>()};
  HF_FAIL("geometry model: no latent statistics for group '", name, "'; the groups are: ", join(group_names()));
}

ClassSampler GeometryGenerator::class_sampler() const {
  std::vector<ClassStatistics> groups;
  for (const std::string& name : group_names()) groups.push_back(class_statistics(name));
  return ClassSampler(labels_, std::move(groups));
}

void GeometryGenerator::update_class_statistics(const data::GeometryData& data, const std::vector<int64_t>& subjects) {
  HF_CHECK(!subjects.empty(), "geometry model: no subjects to compute the latent statistics from");
  const Tensor idx = Tensor::from_vector<int64_t>(subjects, {static_cast<int64_t>(subjects.size())});
  const Tensor mu = to_dtype(encode_means(index_select(data.vertices, 0, idx)), DType::f64);
  const double* m = mu.data<double>();
  const int64_t D = vae_->latent_dim();
  std::map<std::string, const data::Label*> by_name;
  for (const auto& l : data.labels) by_name[l.name] = &l;
  for (Group& g : groups_) {
    std::vector<double> sum(static_cast<size_t>(D), 0.0), sq(static_cast<size_t>(D), 0.0);
    std::vector<int64_t> members;
    for (size_t i = 0; i < subjects.size(); ++i) {
      bool in = true;
      for (const auto& [label, cls] : g.classes) {
        auto it = by_name.find(label);
        HF_CHECK(it != by_name.end(), "geometry model: the data has no label '", label, "' (group '",
                 class_group_name(g.classes), "')");
        const auto& classes = it->second->classes;
        const int64_t v = it->second->values[static_cast<size_t>(subjects[i])];
        in = in && classes[static_cast<size_t>(v)] == cls;
      }
      if (in) members.push_back(static_cast<int64_t>(i));
    }
    for (int64_t i : members)
      for (int64_t d = 0; d < D; ++d) sum[d] += m[i * D + d];
    const auto n = static_cast<double>(members.size());
    std::vector<float> mean(static_cast<size_t>(D), 0.f), std(static_cast<size_t>(D), 1.f);
    if (!members.empty()) {
      for (int64_t d = 0; d < D; ++d) sum[d] /= n;
      for (int64_t i : members)
        for (int64_t d = 0; d < D; ++d) sq[d] += (m[i * D + d] - sum[d]) * (m[i * D + d] - sum[d]);
      for (int64_t d = 0; d < D; ++d) {
        mean[d] = static_cast<float>(sum[d]);
        std[d] = static_cast<float>(std::sqrt(sq[d] / n));
      }
    }
    g.stats.mean.copy_(Tensor::from_vector<float>(mean, {D}));
    g.stats.std.copy_(Tensor::from_vector<float>(std, {D}));
    g.stats.count.copy_(Tensor::from_vector<int64_t>({static_cast<int64_t>(members.size())}, {1}));
  }
}

Tensor GeometryGenerator::encode_means(const Tensor& vertices_cm, int64_t batch) const {
  HF_CHECK(batch >= 1, "encode_means: batch must be >= 1");
  NoGradGuard no_grad;
  Tensors mus;
  const int64_t N = vertices_cm.size(0);
  for (int64_t b = 0; b < N; b += batch) {
    const Tensor x = slice(vertices_cm, 0, b, std::min(N, b + batch));
    mus.push_back(vae_->encode(vae_->standardise(x)).mu);
  }
  HF_CHECK(!mus.empty(), "encode_means: no meshes");
  return concat(mus, 0);
}

Tensor GeometryGenerator::decode_vertices(const Tensor& z) const {
  NoGradGuard no_grad;
  const int64_t D = latent_dim();
  HF_CHECK(z.dim() == 2 && z.size(1) == D, "decode: latents should be [N, ", D, "], got ", z.describe());
  Tensors out;
  constexpr int64_t kBatch = 16;
  for (int64_t b = 0; b < z.size(0); b += kBatch)
    out.push_back(vae_->unstandardise(vae_->decode(slice(z, 0, b, std::min(z.size(0), b + kBatch)))));
  return concat(out, 0).contiguous_copy();
}

std::vector<float> GeometryGenerator::encode_mesh(const io::TriMesh& mesh, const std::string& what) const {
  io::check_same_topology(mesh, tmpl_.mesh, what);
  const geometry::RigidTransform align = geometry::kabsch(mesh.positions, tmpl_.mesh.positions);
  std::vector<float> flat;
  flat.reserve(mesh.positions.size() * 3);
  for (const auto& p : mesh.positions) {
    const std::array<float, 3> q = align.apply(p);
    flat.insert(flat.end(), q.begin(), q.end());
  }
  const Tensor x = Tensor::from_vector<float>(flat, {1, tmpl_.num_vertices(), 3});
  return to_dtype(encode_means(x), DType::f32).to_vector<float>();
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

int64_t part_index(const std::string& name) { return data::part_index(name, "--resample-part"); }

}  // namespace hf::mesh_vae
