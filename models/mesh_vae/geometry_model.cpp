// GeometryModel: the part-based VAE F with its template, architecture and latent statistics as buffers, so a
// checkpoint is self-contained (issue 6; spec §2.2).
#include "models/mesh_vae/geometry_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/ops/concat.h"
#include "framework/ops/index.h"
#include "framework/ops/shape.h"

namespace hf::mesh_vae {

namespace {

class Holder : public Module {};

Tensor bytes_tensor(const std::string& s) {
  std::vector<uint8_t> b(s.begin(), s.end());
  return Tensor::from_vector<uint8_t>(b, {static_cast<int64_t>(b.size())});
}

std::string tensor_string(const Tensor& t) {
  const auto b = t.to_vector<uint8_t>();
  return std::string(b.begin(), b.end());
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::string cur;
  for (char c : s) {
    if (c == '\n') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

Tensor i64_tensor(const std::vector<int64_t>& v) {
  return Tensor::from_vector<int64_t>(v, {static_cast<int64_t>(v.size())});
}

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

}  // namespace

std::string latent_group_name(const LatentGroupKey& key) {
  if (key.empty()) return "all";
  std::string s;
  for (size_t i = 0; i < key.size(); ++i) s += (i ? "," : "") + key[i].first + "=" + key[i].second;
  return s;
}

std::vector<LatentGroupKey> latent_groups(const data::GeometryData& data, const std::vector<int64_t>& subjects) {
  std::vector<const data::Label*> labels;
  for (const auto& l : data.labels) labels.push_back(&l);
  std::sort(labels.begin(), labels.end(), [](auto* a, auto* b) { return a->name < b->name; });
  HF_CHECK(labels.size() <= 10, "geometry model: ", labels.size(), " labels; at most 10 are supported");
  std::vector<LatentGroupKey> out{LatentGroupKey{}};
  const auto L = static_cast<int64_t>(labels.size());
  // Subsets by size, then by the labels' order; within a subset, value tuples in value order.
  for (int64_t size = 1; size <= L; ++size)
    for (uint32_t mask = 1; mask < (1u << L); ++mask) {
      if (static_cast<int64_t>(__builtin_popcount(mask)) != size) continue;
      std::set<std::vector<int64_t>> tuples;
      for (int64_t s : subjects) {
        std::vector<int64_t> t;
        for (int64_t l = 0; l < L; ++l)
          if (mask & (1u << l)) t.push_back(labels[l]->values[static_cast<size_t>(s)]);
        tuples.insert(t);
      }
      for (const auto& t : tuples) {
        LatentGroupKey key;
        size_t k = 0;
        for (int64_t l = 0; l < L; ++l)
          if (mask & (1u << l)) key.emplace_back(labels[l]->name, labels[l]->classes[static_cast<size_t>(t[k++])]);
        out.push_back(key);
      }
    }
  return out;
}

GeometryModel::GeometryModel(const data::HeadTemplate& tmpl, const TemplateHierarchy& hierarchy,
                             const PartVaeConfig& cfg, std::vector<LabelClasses> labels,
                             const std::vector<LatentGroupKey>& groups, Generator& gen)
    : tmpl_(tmpl), labels_(std::move(labels)) {
  data::validate_template(tmpl_, "geometry model template");
  HF_CHECK(hierarchy.full.num_vertices.empty() || hierarchy.full.num_vertices.front() == tmpl_.num_vertices(),
           "geometry model: the hierarchy's full mesh has ", hierarchy.full.num_vertices.front(),
           " vertices, the template ", tmpl_.num_vertices());
  vae_ = register_module("vae", std::make_shared<PartVae>(hierarchy, cfg, gen));

  auto arch = register_module("arch", std::make_shared<Holder>());
  arch->register_buffer("cheb_k", i64_tensor({cfg.cheb_k}));
  arch->register_buffer("encoder_channels", i64_tensor(cfg.encoder_channels));
  arch->register_buffer("part_latent", i64_tensor({cfg.part_latent}));
  arch->register_buffer("decoder_channels", i64_tensor(cfg.decoder_channels));
  arch->register_buffer("full_factors", i64_tensor(cfg.full_factors));
  arch->register_buffer("part_factors", i64_tensor(cfg.part_factors));

  auto t = register_module("template", std::make_shared<Holder>());
  t->register_buffer("positions", array_tensor(tmpl_.mesh.positions));
  t->register_buffer("faces", int_array_tensor(tmpl_.mesh.faces));
  t->register_buffer("uvs", array_tensor(tmpl_.mesh.uvs));
  t->register_buffer("face_uvs", int_array_tensor(tmpl_.mesh.face_uvs));
  std::vector<int64_t> part(tmpl_.vertex_part.begin(), tmpl_.vertex_part.end());
  t->register_buffer("vertex_part", i64_tensor(part));
  t->register_buffer("masks", tmpl_.masks.contiguous_copy());
  std::vector<int64_t> lm_index;
  std::vector<std::string> lm_names;
  for (const auto& [n, i] : tmpl_.landmarks) {
    HF_CHECK(n.find('\n') == std::string::npos, "geometry model: landmark name '", n, "' holds a newline");
    lm_names.push_back(n);
    lm_index.push_back(i);
  }
  t->register_buffer("landmarks", i64_tensor(lm_index));
  if (tmpl_.identity_basis.defined()) t->register_buffer("identity_basis", tmpl_.identity_basis.contiguous_copy());
  t->register_buffer("name", bytes_tensor(tmpl_.name));
  t->register_buffer("attribution", bytes_tensor(tmpl_.attribution));
  t->register_buffer("landmark_names", bytes_tensor(join(lm_names, "\n")));
  t->register_buffer("hash", bytes_tensor(data::template_hash(tmpl_)));

  auto l = register_module("labels", std::make_shared<Holder>());
  for (const auto& lc : labels_) {
    check_name("label", lc.name);
    for (const auto& c : lc.classes) check_name("class of label '" + lc.name + "'", c);
    l->register_buffer(lc.name, bytes_tensor(join(lc.classes, "\n")));
  }

  auto s = register_module("latent_stats", std::make_shared<Holder>());
  const int64_t D = vae_->latent_dim();
  for (const auto& key : groups) {
    for (const auto& [label, cls] : key) {
      auto it = std::find_if(labels_.begin(), labels_.end(), [&](const auto& x) { return x.name == label; });
      HF_CHECK(it != labels_.end() && std::find(it->classes.begin(), it->classes.end(), cls) != it->classes.end(),
               "geometry model: latent group '", latent_group_name(key), "' names ", label, "=", cls,
               ", which is not among the model's labels");
    }
    const std::string name = latent_group_name(key);
    HF_CHECK(!has_group(name), "geometry model: latent group '", name, "' given twice");
    auto g = s->register_module(name, std::make_shared<Holder>());
    Group grp{key, g->register_buffer("mean", Tensor::zeros({D})), g->register_buffer("std", Tensor::ones({D})),
              g->register_buffer("count", Tensor::zeros({1}, DType::i64))};
    groups_.push_back(std::move(grp));
  }
}

std::vector<std::string> GeometryModel::group_names() const {
  std::vector<std::string> out;
  for (const auto& g : groups_) out.push_back(latent_group_name(g.key));
  return out;
}

bool GeometryModel::has_group(const std::string& name) const {
  return std::any_of(groups_.begin(), groups_.end(), [&](const Group& g) { return latent_group_name(g.key) == name; });
}

LatentStats GeometryModel::latent_stats(const std::string& name) const {
  for (const auto& g : groups_)
    if (latent_group_name(g.key) == name) return {g.mean, g.std, static_cast<int64_t>(g.count.item())};
  HF_FAIL("geometry model: no latent statistics for group '", name, "'; the groups are: ", join(group_names(), ", "));
}

Tensor GeometryModel::encode_means(const Tensor& vertices_cm, int64_t batch) const {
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

void GeometryModel::update_latent_stats(const data::GeometryData& data, const std::vector<int64_t>& subjects) {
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
      for (const auto& [label, cls] : g.key) {
        auto it = by_name.find(label);
        HF_CHECK(it != by_name.end(), "geometry model: the data has no label '", label, "' (group '",
                 latent_group_name(g.key), "')");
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
    g.mean.copy_(Tensor::from_vector<float>(mean, {D}));
    g.std.copy_(Tensor::from_vector<float>(std, {D}));
    g.count.copy_(Tensor::from_vector<int64_t>({static_cast<int64_t>(members.size())}, {1}));
  }
}

namespace {

const Tensor& stored(const std::filesystem::path& file, const NamedTensors& buffers, const std::string& name) {
  for (const auto& [n, t] : buffers)
    if (n == name) return t;
  HF_FAIL("checkpoint ", file.string(), ": no buffer '", name, "' (not a complete part_vae checkpoint)");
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

std::unique_ptr<GeometryModel> GeometryModel::load(const std::filesystem::path& file,
                                                   const std::filesystem::path& hierarchy_cache) {
  const io::Checkpoint ck = io::load_checkpoint(file);
  HF_CHECK(ck.model_type == kGeometryModelType, "checkpoint ", file.string(), ": model type '", ck.model_type,
           "', expected '", kGeometryModelType, "' (a checkpoint of the geometry stage)");
  const NamedTensors& b = ck.model.buffers;
  data::HeadTemplate t;
  t.name = tensor_string(stored(file, b, "template.name"));
  t.attribution = tensor_string(stored(file, b, "template.attribution"));
  t.mesh.positions = stored_arrays<float, 3>(file, b, "template.positions");
  t.mesh.faces = stored_arrays<int32_t, 3>(file, b, "template.faces");
  t.mesh.uvs = stored_arrays<float, 2>(file, b, "template.uvs");
  t.mesh.face_uvs = stored_arrays<int32_t, 3>(file, b, "template.face_uvs");
  for (int64_t p : stored_ints(file, b, "template.vertex_part")) t.vertex_part.push_back(static_cast<int32_t>(p));
  t.masks = stored(file, b, "template.masks").contiguous_copy();
  const auto lm = stored_ints(file, b, "template.landmarks");
  const auto lm_names = split_lines(tensor_string(stored(file, b, "template.landmark_names")));
  HF_CHECK(lm.size() == lm_names.size(), "checkpoint ", file.string(), ": ", lm.size(), " landmarks but ",
           lm_names.size(), " landmark names");
  for (size_t i = 0; i < lm.size(); ++i) t.landmarks.emplace_back(lm_names[i], static_cast<int32_t>(lm[i]));
  for (const auto& [n, x] : b)
    if (n == "template.identity_basis") t.identity_basis = x.contiguous_copy();
  data::validate_template(t, "checkpoint " + file.string() + " template");
  const std::string hash = tensor_string(stored(file, b, "template.hash"));
  HF_CHECK(data::template_hash(t) == hash, "checkpoint ", file.string(), ": the stored template's hash ",
           data::template_hash(t), " differs from the recorded ", hash, " (a damaged file)");

  PartVaeConfig cfg;
  cfg.cheb_k = stored_ints(file, b, "arch.cheb_k").at(0);
  cfg.encoder_channels = stored_ints(file, b, "arch.encoder_channels");
  cfg.part_latent = stored_ints(file, b, "arch.part_latent").at(0);
  cfg.decoder_channels = stored_ints(file, b, "arch.decoder_channels");
  cfg.full_factors = stored_ints(file, b, "arch.full_factors");
  cfg.part_factors = stored_ints(file, b, "arch.part_factors");

  std::vector<LabelClasses> labels;
  std::vector<LatentGroupKey> groups;
  const std::string lp = "labels.", sp = "latent_stats.", mean_suffix = ".mean";
  for (const auto& [n, x] : b) {
    if (n.rfind(lp, 0) == 0) labels.push_back({n.substr(lp.size()), split_lines(tensor_string(x))});
    if (n.rfind(sp, 0) == 0 && n.size() > mean_suffix.size() &&
        n.compare(n.size() - mean_suffix.size(), mean_suffix.size(), mean_suffix) == 0) {
      const std::string g = n.substr(sp.size(), n.size() - sp.size() - mean_suffix.size());
      LatentGroupKey key;
      if (g != "all") {
        std::stringstream ss(g);
        std::string pair;
        while (std::getline(ss, pair, ',')) {
          const auto eq = pair.find('=');
          HF_CHECK(eq != std::string::npos, "checkpoint ", file.string(), ": latent group '", g, "' is malformed");
          key.emplace_back(pair.substr(0, eq), pair.substr(eq + 1));
        }
      }
      groups.push_back(key);
    }
  }
  const TemplateHierarchy h = build_template_hierarchy(t, cfg.full_factors, cfg.part_factors, hierarchy_cache);
  Generator gen(0, 0);
  auto model = std::make_unique<GeometryModel>(t, h, cfg, labels, groups, gen);
  io::restore_module(file, "model", ck.model, *model);
  return model;
}

}  // namespace hf::mesh_vae
