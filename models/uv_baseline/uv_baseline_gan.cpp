// The UV-space StyleGAN2 baseline's model, checkpoint loading and heads (spec §8).
#include "models/uv_baseline/uv_baseline_gan.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/checkpoint/record_tensors.h"
#include "framework/ops/ops.h"
#include "models/mesh_vae/geometry_checkpoint.h"
#include "models/stylegan2/texture_checkpoint.h"

namespace hf::uv_baseline {

namespace {

class Buffers : public Module {};  // one prefix's buffers

const Tensor& stored(const std::filesystem::path& file, const NamedTensors& buffers, const std::string& name) {
  return io::recorded_buffer(file, buffers, name, kModelType);
}

}  // namespace

UvBaselineGan::UvBaselineGan(const stylegan2::StyleGan2Options& opt, int64_t res, const PositionEncoding& enc,
                             const data::HeadTemplate& tmpl, Generator& gen, DType dtype)
    : options(opt), resolution(res) {
  HF_CHECK(!opt.conditioned(), "uv_baseline: the UV-space baseline is unconditional (spec §8); model.conditioning "
                               "must be none");
  G = register_module("G", std::make_shared<stylegan2::TextureGenerator>(opt, res, 0, gen, dtype, kChannels));
  D = register_module("D", std::make_shared<stylegan2::Discriminator>(
                               stylegan2::discriminator_options(opt, res, 0, kChannels), gen, dtype));
  auto arch = register_module("arch", std::make_shared<Buffers>());
  for (const auto& [key, t] : stylegan2::stylegan2_options().record(opt)) arch->register_buffer(key, t);
  arch->register_buffer("resolution", io::int64_tensor({res}));
  auto positions = register_module("positions", std::make_shared<Buffers>());
  positions->register_buffer("mean", Tensor::from_vector<float>({enc.mean[0], enc.mean[1], enc.mean[2]}, {3}));
  positions->register_buffer("scale", Tensor::from_vector<float>({enc.scale}, {1}));
  mesh_vae::register_template_buffers(*register_module("template", std::make_shared<Buffers>()), tmpl);
  auto loss = register_module("loss", std::make_shared<Buffers>());
  pl_mean = loss->register_buffer("pl_mean", Tensor::zeros({1}, dtype));
}

Tensor reflectance_map(const Tensor& img) { return slice(img, 1, 0, 3); }
Tensor position_map(const Tensor& img) { return slice(img, 1, 3, 6); }

LoadedUvBaseline load_uv_baseline(const std::filesystem::path& file) {
  HF_CHECK(std::filesystem::exists(file), "UV baseline checkpoint ", file.string(), " does not exist");
  const io::Checkpoint ck = io::load_checkpoint(file);
  HF_CHECK(ck.model_type == kModelType, "checkpoint ", file.string(), " holds a '", ck.model_type,
           "' model, not the UV-space baseline (model type ", kModelType, ", stage uv_baseline)");
  const NamedTensors& b = ck.model.buffers;
  LoadedUvBaseline out;
  out.options = stylegan2::stylegan2_options().from_record(
      [&](const std::string& key) { return stored(file, b, "arch." + key); },
      "checkpoint " + file.string() + ": buffer 'arch.");
  out.resolution = stored(file, b, "arch.resolution").to_vector<int64_t>().at(0);
  const std::vector<float> mean = stored(file, b, "positions.mean").to_vector<float>();
  const std::vector<float> scale = stored(file, b, "positions.scale").to_vector<float>();
  HF_CHECK(mean.size() == 3 && scale.size() == 1 && scale[0] > 0, "checkpoint ", file.string(),
           ": positions.mean should hold 3 numbers and positions.scale one > 0");
  out.encoding = PositionEncoding{{mean[0], mean[1], mean[2]}, scale[0]};
  out.head_template = mesh_vae::read_template_buffers(file, b);
  out.params_sha256 = io::tensors_sha256(ck.model.parameters);
  out.checkpoint = file;
  out.G = stylegan2::restore_ema_generator(file, ck, out.options, out.resolution, 0, kChannels);
  return out;
}

UvBaselineHead generate_uv_baseline_head(const LoadedUvBaseline& model, const Tensor& z, double psi) {
  NoGradGuard ng;
  const Tensor img =
      model.G->forward(z, Tensor(), psi, stylegan2::Noise{stylegan2::NoiseMode::constant, nullptr});
  UvBaselineHead h;
  h.reflectance = contiguous(select(clamp((reflectance_map(img) + 1.0) * 0.5, 0.0, 1.0), 0, 0));
  h.vertices = read_vertices(contiguous(select(position_map(img), 0, 0)), model.head_template.mesh, model.encoding);
  return h;
}

}  // namespace hf::uv_baseline
