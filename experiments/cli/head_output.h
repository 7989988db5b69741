// What retone and edit share: a head folder opened with its pipeline, and a derived head written whole or not at all
// (into a temp folder beside --out, renamed when complete).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "models/pipeline/head_folder.h"
#include "models/pipeline/head_pipeline.h"

namespace hf::cli {

struct SourceHead {
  std::filesystem::path dir;
  pipeline::HeadRecord record;
  pipeline::HeadMaps maps;
  std::unique_ptr<pipeline::HeadPipeline> pipeline;  // the one head.yaml names
};

// hf::Error naming DIR when it is not a head folder or a map is missing; a warning when the pipeline file changed.
SourceHead open_head(const std::filesystem::path& dir);

// Builds a head folder: `fill(tmp)` writes into a temp folder beside `out`, renamed to `out` when it returns. `out`
// must not exist or be an empty folder, nor be `source` (the head it is made from, when given); nothing of it stays
// on failure. `fill` ends with preview.png and head.glb (write_head_views).
void write_head_folder_atomically(const std::filesystem::path& out,
                                  const std::function<void(const std::filesystem::path&)>& fill,
                                  const std::filesystem::path& source = {});
// preview.png (as `headforge render DIR` draws it) and head.glb (as `headforge export DIR --format gltf`).
void write_head_views(const std::filesystem::path& dir);

// Writes `out` from `src`: mesh.obj, latent.yaml, maps/melanin_M.exr and maps/detail_H.png copied bit for bit (H
// written instead when `detail_map` is defined), the derived maps, head.yaml (`record`, its derived_from and maps
// filled in), masks/ when the source has them, preview.png and head.glb; written by write_head_folder_atomically.
void write_derived_head(const SourceHead& src, const std::filesystem::path& out, const pipeline::DerivedMaps& derived,
                        pipeline::HeadRecord record, const Tensor& detail_map = Tensor());

}  // namespace hf::cli
