// retone / edit's shared input and output (head_output.h).
#include "experiments/cli/head_output.h"

#include <unistd.h>

#include <iostream>

#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "render/export_gltf.h"
#include "render/head_render.h"

namespace hf::cli {

namespace fs = std::filesystem;

SourceHead open_head(const fs::path& dir) {
  SourceHead h;
  h.dir = dir;
  h.record = pipeline::read_head_record(dir);
  HF_CHECK(!h.record.pipeline.empty(), "head '", dir.string(), "': head.yaml names no pipeline");
  h.pipeline = pipeline::HeadPipeline::open(h.record.pipeline);
  if (!h.record.pipeline_sha256.empty() && pipeline::pipeline_sha256(h.record.pipeline) != h.record.pipeline_sha256)
    std::cerr << "headforge: warning: the pipeline '" << h.record.pipeline << "' changed since head '" << dir.string()
              << "' was made (its pipeline.yaml hash differs)\n";
  h.maps = pipeline::read_head_maps(dir);
  return h;
}

void write_head_folder_atomically(const fs::path& out, const std::function<void(const fs::path&)>& fill,
                                  const fs::path& source) {
  std::error_code ec;
  const fs::path target = fs::absolute(out).lexically_normal();
  HF_CHECK(source.empty() || target != fs::absolute(source).lexically_normal(), "--out '", out.string(),
           "': the head itself (write the result to another folder)");
  HF_CHECK(!fs::exists(target, ec) || (fs::is_directory(target, ec) && fs::is_empty(target, ec)), "--out '",
           out.string(), "' already exists and is not empty");
  const fs::path parent = target.parent_path();
  fs::create_directories(parent, ec);
  HF_CHECK(fs::is_directory(parent), "--out '", out.string(), "': cannot create the folder '", parent.string(), "' (",
           ec.message(), ")");
  const fs::path tmp = parent / detail::concat(".", target.filename().string(), ".tmp-", ::getpid());
  fs::remove_all(tmp, ec);
  try {
    fs::create_directories(tmp / "maps");
    fill(tmp);
    if (fs::exists(target)) fs::remove(target);
    fs::rename(tmp, target);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    HF_FAIL("--out '", out.string(), "': ", e.what());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

void write_head_views(const fs::path& dir) {
  render::write_head_render(dir, dir / "preview.png");
  render::write_head_glb(dir, dir / "head.glb");
}

void write_derived_head(const SourceHead& src, const fs::path& out, const pipeline::DerivedMaps& derived,
                        pipeline::HeadRecord record, const Tensor& detail_map) {
  write_head_folder_atomically(
      out,
      [&](const fs::path& tmp) {
        for (const char* f : {"mesh.obj", "latent.yaml", "maps/melanin_M.exr", "maps/detail_H.png"})
          if (fs::exists(src.dir / f)) fs::copy_file(src.dir / f, tmp / f, fs::copy_options::overwrite_existing);
        if (fs::is_directory(src.dir / "masks")) fs::copy(src.dir / "masks", tmp / "masks", fs::copy_options::recursive);
        if (detail_map.defined())
          io::write_image(tmp / "maps/detail_H.png", detail_map, {.format = io::PixelFormat::uint16});
        pipeline::write_derived_maps(tmp, derived);
        record.derived_from = fs::absolute(src.dir).lexically_normal().string();
        record.maps = pipeline::head_map_files();
        record.pipeline = fs::absolute(src.pipeline->path()).lexically_normal().string();
        record.pipeline_sha256 = pipeline::pipeline_sha256(src.pipeline->path());
        pipeline::write_head_record(tmp, record);
        write_head_views(tmp);
      },
      src.dir);
}

}  // namespace hf::cli
