// G_ema's M and H maps of a head, and their files (paper §3.2; issue 11, `generate --texture`).
#include "models/stylegan2/texture_maps.h"

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"

namespace hf::stylegan2 {

TextureMaps generate_texture_maps(TextureGenerator& G, const Tensor& z_t, const Tensor& z_g, double psi) {
  NoGradGuard ng;
  const Tensor img = G.forward(z_t, G.c_dim > 0 ? z_g : Tensor(), psi, Noise{NoiseMode::constant, nullptr});
  const Tensor unit = clamp((img + 1.0) * 0.5, 0.0, 1.0);
  return {melanin_map(unit).contiguous_copy(), detail_map(unit).contiguous_copy()};
}

std::vector<float> draw_texture_latent(int64_t z_dim, Generator& gen) {
  std::vector<float> z(static_cast<size_t>(z_dim));
  for (float& v : z) v = static_cast<float>(gen.normal());
  return z;
}

void write_texture_maps(const std::filesystem::path& dir, const TextureMaps& maps, int64_t n) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "maps", ec);
  HF_CHECK(std::filesystem::is_directory(dir / "maps"), "cannot create the folder '", (dir / "maps").string(), "' (",
           ec.message(), ")");
  io::write_image(dir / "maps/melanin_M.exr", contiguous(select(maps.melanin_map, 0, n)),
                  {.format = io::PixelFormat::float32});
  io::write_image(dir / "maps/detail_H.png", contiguous(select(maps.detail_map, 0, n)),
                  {.format = io::PixelFormat::uint16});
}

}  // namespace hf::stylegan2
