// latent.yaml: one head's geometry latent z_g (paper §3.1), split into the part blocks of the part-based VAE
// (Aliari et al. 2023; spec §2.2) by part name, with how it was made (classes, seed, truncation) and what it belongs
// to (the checkpoint's path and parameter hash, the template hash). Layout:
//   format: headforge-latent
//   version: 1
//   source: generate | encode | resample
//   checkpoint: PATH
//   params_sha256: HEX
//   template_hash: HEX
//   classes: {age: old, gender: female}     # as asked; {} for the prior
//   seed: 7                                 # absent for encode
//   stream: 0                               # the random stream of (seed, stream) the draw used
//   truncation: 1
//   resampled_part: nose                    # only for source: resample
//   mesh: PATH                              # only for source: encode
//   z_g:
//     cheeks: [0.12, -1.3, ...]             # part_latent numbers per part, in part_names() order
//     ...
//   texture_checkpoint: PATH                # optional, with generate --texture (paper §3.2's G):
//   texture_params_sha256: HEX              #   the texture checkpoint, its parameter hash,
//   texture_truncation: 1                   #   psi and the texture latent z_t
//   z_t: [0.3, ...]
// Numbers are written in the shortest form that reads back to the same float32, so a block copied through a file
// stays bit-identical.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "models/mesh_vae/class_statistics.h"

namespace hf::mesh_vae {

inline constexpr const char* kLatentFormat = "headforge-latent";
inline constexpr int64_t kLatentVersion = 1;

struct LatentFile {
  std::string source;  // generate, encode, resample
  std::string checkpoint;
  std::string params_sha256;
  std::string template_hash;
  ClassRequest classes;
  std::optional<uint64_t> seed;
  std::optional<uint64_t> stream;
  double truncation = 1.0;
  std::string resampled_part;  // empty unless source == resample
  std::string mesh;            // empty unless source == encode
  std::vector<std::pair<std::string, std::vector<float>>> z_g;  // part name -> its block, part order
  // The texture of the head (generate --texture); z_t empty when the file has none.
  std::string texture_checkpoint;
  std::string texture_params_sha256;
  double texture_truncation = 1.0;
  std::vector<float> z_t;

  // The blocks concatenated in order, float32 [D].
  std::vector<float> z() const;
  // Splits a flat z (D = parts · part_latent) into the named blocks.
  void set_z(const std::vector<std::string>& part_names, const std::vector<float>& z);
};

// Writes atomically (temporary file in the same folder, renamed).
void write_latent_file(const std::filesystem::path& path, const LatentFile& latent);
// Reads and checks the format, the version and that every block has the same length; errors name the file.
LatentFile read_latent_file(const std::filesystem::path& path);

}  // namespace hf::mesh_vae
