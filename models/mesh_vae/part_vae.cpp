// The part-based VAE F (paper §3.1; Aliari et al. 2023, src/models/neural_face.py; spec §2.2).
#include "models/mesh_vae/part_vae.h"

#include <cmath>
#include <sstream>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/nn/check_shape.h"
#include "framework/nn/init.h"
#include "framework/ops/activation.h"
#include "framework/ops/arith.h"
#include "framework/ops/concat.h"
#include "framework/ops/elementwise.h"
#include "framework/ops/index.h"
#include "framework/ops/shape.h"

namespace hf::mesh_vae {

namespace {

// Aliari et al. initialise every linear map Xavier-uniform with zero bias.
std::shared_ptr<Linear> xavier_linear(int64_t in, int64_t out, Generator& gen, DType dtype) {
  auto lin = std::make_shared<Linear>(in, out, true, gen, dtype);
  init::xavier_uniform_(lin->weight, gen);
  init::zeros_(lin->bias);
  return lin;
}

std::string list(const std::vector<int64_t>& v) {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

}  // namespace

const OptionList<PartVaeConfig>& part_vae_options() {
  static const OptionList<PartVaeConfig> list = [] {
    OptionList<PartVaeConfig> o;
    o.add("cheb_k", &PartVaeConfig::cheb_k, "Chebyshev terms K of every ChebConv").at_least(1);
    o.add("encoder_channels", &PartVaeConfig::encoder_channels,
          "each part encoder's ChebConv widths, one down-sampling each (as many as part_factors)")
        .at_least(1)
        .items_at_least(1);
    o.add("part_latent", &PartVaeConfig::part_latent, "latent size per part (z_g has 8 x part_latent entries)")
        .at_least(1);
    o.add("decoder_channels", &PartVaeConfig::decoder_channels,
          "the decoder's ChebConv widths, one up-sampling each (as many as full_factors)")
        .at_least(1)
        .items_at_least(1);
    o.add("full_factors", &PartVaeConfig::full_factors, "down-sampling factors of the whole template")
        .at_least(2)
        .items_at_least(1);
    o.add("part_factors", &PartVaeConfig::part_factors, "down-sampling factors of each part's sub-mesh")
        .at_least(2)
        .items_at_least(1);
    o.add_choice("mirror_hierarchy", &PartVaeConfig::mirror_hierarchy, {"off", "on", "auto"},
                 "decimate the mesh hierarchy mirror-symmetrically about x = 0, so the midline is down-sampled like "
                 "any other column (auto: when the template is symmetric)",
                 Recorded::no);
    o.add("hierarchy_cache", &PartVaeConfig::hierarchy_cache,
          "HDF5 cache of the mesh hierarchy, keyed by template hash and factors (empty: build every run)", Recorded::no);
    o.check(KeyCheck{.key = "encoder_channels", .test = [](const Config& c) -> std::optional<std::string> {
      if (c.get_list<int64_t>("encoder_channels").size() == c.get_list<int64_t>("part_factors").size())
        return std::nullopt;
      return "expected one entry per part_factors entry (one ChebConv before each down-sampling)";
    }});
    o.check(KeyCheck{.key = "decoder_channels", .test = [](const Config& c) -> std::optional<std::string> {
      if (c.get_list<int64_t>("decoder_channels").size() == c.get_list<int64_t>("full_factors").size())
        return std::nullopt;
      return "expected one entry per full_factors entry (one ChebConv after each up-sampling)";
    }});
    return o;
  }();
  return list;
}

PartEncoder::PartEncoder(const PartMesh& part, const PartVaeConfig& cfg, Generator& gen, DType dtype) {
  const MeshHierarchy& h = part.hierarchy;
  const auto levels = static_cast<int64_t>(cfg.encoder_channels.size());
  HF_CHECK(h.levels() == levels, "PartVae: part '", part.name, "' has a hierarchy of ", h.levels(),
           " levels but encoder_channels ", list(cfg.encoder_channels), " needs ", levels);
  HF_CHECK(static_cast<int64_t>(h.laplacians.size()) == levels + 1, "PartVae: part '", part.name, "' has ",
           h.laplacians.size(), " Laplacians, expected ", levels + 1);
  num_vertices = h.num_vertices.front();
  convs = register_module("convs", std::make_shared<ModuleList<ChebConv>>());
  int64_t in = 3;
  for (int64_t l = 0; l < levels; ++l) {
    const int64_t out = cfg.encoder_channels[static_cast<size_t>(l)];
    HF_CHECK(out > 0, "PartVae: encoder_channels must be positive, got ", list(cfg.encoder_channels));
    convs->append(
        std::make_shared<ChebConv>(h.laplacians[static_cast<size_t>(l)], in, out, cfg.cheb_k, gen, dtype));
    down.push_back(h.down[static_cast<size_t>(l)]);
    in = out;
  }
  const int64_t flat = h.num_vertices.back() * in;
  mu = register_module("mu", xavier_linear(flat, cfg.part_latent, gen, dtype));
  logvar = register_module("logvar", xavier_linear(flat, cfg.part_latent, gen, dtype));
}

Encoded PartEncoder::forward(const Tensor& x) const {
  check_shape(x, {-1, num_vertices, 3}, "PartEncoder");
  Tensor h = x;
  for (size_t l = 0; l < convs->size(); ++l) h = spmm(down[l], elu((*convs)[l](h)));
  h = flatten(h, 1);
  return {(*mu)(h), (*logvar)(h)};
}

MeshDecoder::MeshDecoder(const MeshHierarchy& full, int64_t latent_dim, const PartVaeConfig& cfg, Generator& gen,
                         DType dtype) {
  const auto levels = static_cast<int64_t>(cfg.decoder_channels.size());
  HF_CHECK(levels >= 1, "PartVae: decoder_channels must not be empty");
  HF_CHECK(full.levels() == levels, "PartVae: the full mesh has a hierarchy of ", full.levels(),
           " levels but decoder_channels ", list(cfg.decoder_channels), " needs ", levels);
  for (int64_t c : cfg.decoder_channels)
    HF_CHECK(c > 0, "PartVae: decoder_channels must be positive, got ", list(cfg.decoder_channels));
  coarse_vertices = full.num_vertices.back();
  coarse_channels = cfg.decoder_channels.front();
  fc = register_module("fc", xavier_linear(latent_dim, coarse_vertices * coarse_channels, gen, dtype));
  convs = register_module("convs", std::make_shared<ModuleList<ChebConv>>());
  int64_t in = coarse_channels;
  for (int64_t i = 0; i < levels; ++i) {
    const auto level = static_cast<size_t>(levels - 1 - i);  // the level this block up-samples to
    const int64_t out_c = cfg.decoder_channels[static_cast<size_t>(i)];
    up.push_back(full.up[level]);
    convs->append(std::make_shared<ChebConv>(full.laplacians[level], in, out_c, cfg.cheb_k, gen, dtype));
    in = out_c;
  }
  out = register_module("out", std::make_shared<ChebConv>(full.laplacians[0], in, 3, cfg.cheb_k, gen, dtype));
}

Tensor MeshDecoder::forward(const Tensor& z) const {
  check_shape(z, {-1, fc->in_features}, "MeshDecoder");
  Tensor h = reshape((*fc)(z), {z.size(0), coarse_vertices, coarse_channels});
  for (size_t i = 0; i < convs->size(); ++i) h = elu((*convs)[i](spmm(up[i], h)));
  return (*out)(h);
}

PartVae::PartVae(const TemplateHierarchy& hierarchy, const PartVaeConfig& cfg, Generator& gen, DType dtype)
    : cfg_(cfg), num_vertices_(hierarchy.full.num_vertices.empty() ? 0 : hierarchy.full.num_vertices.front()) {
  HF_CHECK(num_vertices_ > 0, "PartVae: the template hierarchy has no full mesh");
  HF_CHECK(!hierarchy.parts.empty(), "PartVae: the template hierarchy has no parts");
  HF_CHECK(cfg.cheb_k >= 1, "PartVae: cheb_k must be >= 1, got ", cfg.cheb_k);
  HF_CHECK(cfg.part_latent >= 1, "PartVae: part_latent must be >= 1, got ", cfg.part_latent);
  HF_CHECK(hierarchy.full_factors.empty() || hierarchy.full_factors == cfg.full_factors,
           "PartVae: the hierarchy was built with full factors ", list(hierarchy.full_factors), " but the config has ",
           list(cfg.full_factors));
  HF_CHECK(hierarchy.part_factors.empty() || hierarchy.part_factors == cfg.part_factors,
           "PartVae: the hierarchy was built with part factors ", list(hierarchy.part_factors),
           " but the config has ", list(cfg.part_factors));
  auto holder = register_module("encoders", std::make_shared<Module>());  // children named by part
  for (const PartMesh& part : hierarchy.parts) {
    HF_CHECK(!part.vertices.empty(), "PartVae: part '", part.name, "' has no vertices");
    HF_CHECK(!part.hierarchy.num_vertices.empty() &&
                 part.hierarchy.num_vertices.front() == static_cast<int64_t>(part.vertices.size()),
             "PartVae: part '", part.name, "' lists ", part.vertices.size(), " vertices but its hierarchy starts at ",
             part.hierarchy.num_vertices.empty() ? 0 : part.hierarchy.num_vertices.front());
    for (int64_t v : part.vertices)
      HF_CHECK(v >= 0 && v < num_vertices_, "PartVae: part '", part.name, "' names vertex ", v, " outside [0, ",
               num_vertices_, ")");
    part_vertices_.push_back(part.vertices);
    part_index_.push_back(Tensor::from_vector<int64_t>(part.vertices, {static_cast<int64_t>(part.vertices.size())}));
    encoders_.push_back(holder->register_module(part.name, std::make_shared<PartEncoder>(part, cfg, gen, dtype)));
  }
  decoder_ = register_module("decoder", std::make_shared<MeshDecoder>(hierarchy.full, latent_dim(), cfg, gen, dtype));
  scaler_mean = register_buffer("scaler_mean", Tensor::zeros({num_vertices_, 3}, dtype));
  scaler_std = register_buffer("scaler_std", Tensor::ones({num_vertices_, 3}, dtype));
}

namespace {
Generator& construction_stream() {
  static thread_local Generator g(0, 0);
  g.seed_stream(0, 0);
  return g;
}
}  // namespace

PartVae::PartVae(const TemplateHierarchy& hierarchy, const PartVaeConfig& cfg)
    : PartVae(hierarchy, cfg, construction_stream()) {}

Encoded PartVae::encode(const Tensor& x_std) const {
  HF_CHECK(x_std.defined() && x_std.dim() == 3 && x_std.size(1) == num_vertices_ && x_std.size(2) == 3,
           "PartVae::encode: input ", x_std.describe(), " must be [B, ", num_vertices_, ", 3]");
  Tensors mus, logvars;
  for (size_t p = 0; p < encoders_.size(); ++p) {
    const Encoded e = encoders_[p]->forward(index_select(x_std, 1, part_index_[p]));
    mus.push_back(e.mu);
    logvars.push_back(e.logvar);
  }
  return {concat(mus, 1), concat(logvars, 1)};
}

Tensor PartVae::decode(const Tensor& z) const {
  HF_CHECK(z.defined() && z.dim() == 2 && z.size(1) == latent_dim(), "PartVae::decode: latent ", z.describe(),
           " must be [B, ", latent_dim(), "]");
  return decoder_->forward(z);
}

Tensor PartVae::reparameterise(const Encoded& e, Generator& gen) {
  const Tensor eps = Tensor::randn(e.mu.shape(), gen, e.mu.dtype());
  return e.mu + eps * exp(e.logvar * 0.5);
}

void PartVae::set_scaler(const Tensor& mean, const Tensor& std) {
  const Shape want{num_vertices_, 3};
  HF_CHECK(mean.defined() && mean.shape() == want, "PartVae::set_scaler: mean ",
           mean.describe(), " must be [", num_vertices_, ", 3]");
  HF_CHECK(std.defined() && std.shape() == want, "PartVae::set_scaler: std ",
           std.describe(), " must be [", num_vertices_, ", 3]");
  NoGradGuard no_grad;
  const Tensor m = to_dtype(contiguous(mean.detach()), DType::f64), s = to_dtype(contiguous(std.detach()), DType::f64);
  const double* mp = m.data<double>();
  const double* sp = s.data<double>();
  Tensor m_out = Tensor::empty(want, DType::f64), s_out = Tensor::empty(want, DType::f64);
  double* mo = m_out.data<double>();
  double* so = s_out.data<double>();
  for (int64_t i = 0; i < num_vertices_ * 3; ++i) {
    HF_CHECK(std::isfinite(mp[i]) && std::isfinite(sp[i]) && sp[i] >= 0, "PartVae::set_scaler: entry ", i,
             " is not a finite mean with a non-negative std (mean ", mp[i], ", std ", sp[i], ")");
    mo[i] = mp[i];
    so[i] = sp[i] <= 1e-8 ? 1.0 : sp[i];  // StandardScaler leaves constant features unscaled
  }
  // Copied into the registered buffers so the checkpoint sees the values.
  scaler_mean.copy_(m_out);
  scaler_std.copy_(s_out);
}

void PartVae::fit_scaler(const Tensor& vertices_cm) {
  HF_CHECK(vertices_cm.defined() && vertices_cm.dim() == 3 && vertices_cm.size(0) >= 1 &&
               vertices_cm.size(1) == num_vertices_ && vertices_cm.size(2) == 3,
           "PartVae::fit_scaler: vertices ", vertices_cm.describe(),
           " must be [S >= 1, ", num_vertices_, ", 3]");
  const Tensor v = to_dtype(contiguous(vertices_cm.detach()), DType::f64);
  const double* p = v.data<double>();
  const int64_t S = v.size(0), n = num_vertices_ * 3;
  Tensor mean = Tensor::zeros({num_vertices_, 3}, DType::f64), std = Tensor::zeros({num_vertices_, 3}, DType::f64);
  double* m = mean.data<double>();
  double* s = std.data<double>();
  // Two passes in a fixed order (population std, as sklearn's StandardScaler).
  for (int64_t i = 0; i < S; ++i)
    for (int64_t j = 0; j < n; ++j) m[j] += p[i * n + j];
  for (int64_t j = 0; j < n; ++j) m[j] /= static_cast<double>(S);
  for (int64_t i = 0; i < S; ++i)
    for (int64_t j = 0; j < n; ++j) s[j] += (p[i * n + j] - m[j]) * (p[i * n + j] - m[j]);
  for (int64_t j = 0; j < n; ++j) s[j] = std::sqrt(s[j] / static_cast<double>(S));
  set_scaler(mean, std);
}

Tensor PartVae::standardise(const Tensor& vertices_cm) const {
  return (to_dtype(vertices_cm, scaler_mean.dtype()) - scaler_mean) / scaler_std;
}

Tensor PartVae::unstandardise(const Tensor& x_std) const { return x_std * scaler_std + scaler_mean; }

const std::vector<int64_t>& PartVae::part_vertices(int64_t p) const {
  HF_CHECK(p >= 0 && p < num_parts(), "PartVae: part index ", p, " outside [0, ", num_parts(), ")");
  return part_vertices_[static_cast<size_t>(p)];
}

}  // namespace hf::mesh_vae
