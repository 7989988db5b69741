// The texture checkpoint's buffers and the loading of G_ema (paper §3.2; issue 11).
#include "models/stylegan2/texture_checkpoint.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/checkpoint/record_tensors.h"

namespace hf::stylegan2 {

namespace {

// Holds one prefix's buffers ("arch", "geometry", "loss").
class Buffers : public Module {};

const Tensor& stored(const std::filesystem::path& file, const NamedTensors& buffers, const std::string& name) {
  return io::recorded_buffer(file, buffers, name, "texture");
}

}  // namespace

DiscriminatorOptions discriminator_options(const StyleGan2Options& o, int64_t res, int64_t c_dim, int64_t channels) {
  return DiscriminatorOptions{.c_dim = o.conditioned() ? c_dim : 0,
                              .img_resolution = res,
                              .img_channels = channels,
                              .channel_base = o.channel_base,
                              .channel_max = o.channel_max,
                              .mapping_layers = o.d_mapping_layers,
                              .mapping_lr_multiplier = o.mapping_lr_multiplier,
                              .mbstd_group_size = o.mbstd_group};
}

TextureGan::TextureGan(const StyleGan2Options& opt, int64_t res, int64_t z_g, const std::string& geometry_sha,
                       Generator& gen, DType dtype)
    : options(opt), resolution(res), z_g_dim(opt.conditioned() ? z_g : 0) {
  G = register_module("G", std::make_shared<TextureGenerator>(opt, res, z_g_dim, gen, dtype));
  D_M = register_module("D_M",
                        std::make_shared<Discriminator>(discriminator_options(opt, res, z_g_dim, 3), gen, dtype));
  D_H = register_module("D_H",
                        std::make_shared<Discriminator>(discriminator_options(opt, res, z_g_dim, 1), gen, dtype));
  D_MH = register_module("D_MH",
                        std::make_shared<Discriminator>(discriminator_options(opt, res, z_g_dim, 4), gen, dtype));
  auto arch = register_module("arch", std::make_shared<Buffers>());
  for (const auto& [key, t] : stylegan2_options().record(opt)) arch->register_buffer(key, t);
  arch->register_buffer("resolution", io::int64_tensor({res}));
  auto geometry = register_module("geometry", std::make_shared<Buffers>());
  geometry->register_buffer("params_sha256", io::text_tensor(opt.conditioned() ? geometry_sha : ""));
  geometry->register_buffer("z_g_dim", io::int64_tensor({z_g_dim}));
  auto loss = register_module("loss", std::make_shared<Buffers>());
  pl_mean = loss->register_buffer("pl_mean", Tensor::zeros({1}, dtype));
}

LoadedTexture load_texture_generator(const std::filesystem::path& file) {
  HF_CHECK(std::filesystem::exists(file), "texture checkpoint ", file.string(), " does not exist");
  const io::Checkpoint ck = io::load_checkpoint(file);
  HF_CHECK(ck.model_type == kModelType, "checkpoint ", file.string(), " holds a '", ck.model_type,
           "' model, not a texture generator (model type ", kModelType, ", stage texture)");
  const NamedTensors& b = ck.model.buffers;
  LoadedTexture out;
  out.options = stylegan2_options().from_record(
      [&](const std::string& key) { return stored(file, b, "arch." + key); },
      "checkpoint " + file.string() + ": buffer 'arch.");
  out.resolution = stored(file, b, "arch.resolution").to_vector<int64_t>().at(0);
  out.z_g_dim = stored(file, b, "geometry.z_g_dim").to_vector<int64_t>().at(0);
  out.geometry_params_sha256 = io::tensor_text(stored(file, b, "geometry.params_sha256"));
  out.params_sha256 = io::tensors_sha256(ck.model.parameters);
  out.checkpoint = file;
  out.G = restore_ema_generator(file, ck, out.options, out.resolution, out.z_g_dim, kTextureChannels);
  return out;
}

std::shared_ptr<TextureGenerator> restore_ema_generator(const std::filesystem::path& file, const io::Checkpoint& ck,
                                                        const StyleGan2Options& options, int64_t resolution,
                                                        int64_t c_dim, int64_t img_channels) {
  HF_CHECK(!ck.ema.empty(), "checkpoint ", file.string(), ": holds no EMA weights (G_ema), which generation uses");
  Generator gen(0, 0);
  auto g = std::make_shared<TextureGenerator>(options, resolution, c_dim, gen, DType::f32, img_channels);
  TextureEma holder(g);
  io::restore_module(file, "ema", ck.ema, holder);
  holder.eval();
  holder.requires_grad_(false);
  return g;
}

}  // namespace hf::stylegan2
