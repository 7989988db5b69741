// A head folder from a prepared dataset's subject (subject_head.h).
#include "experiments/cli/subject_head.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <vector>

#include "datasets/dataset/subject_data.h"
#include "datasets/template/beard_from_positions.h"
#include "experiments/cli/head_output.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "framework/ops/ops.h"
#include "models/pipeline/head_folder.h"
#include "models/pipeline/head_pipeline.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

bool has(const std::vector<int64_t>& v, int64_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// The dataset's beard mask at R, or one from 3D positions when the template's is empty (an imported scan has none).
Tensor beard_mask(const data::SubjectData& s, int64_t R) {
  const Tensor m = data::read_subject_mask(s, R, "beard");
  const std::vector<uint8_t> v = m.to_vector<uint8_t>();
  const bool empty = std::none_of(v.begin(), v.end(), [](uint8_t x) { return x != 0; });
  return to_dtype(unsqueeze(empty ? data::beard_mask_from_positions(s.mesh, R) : m, 0), DType::f32);
}

}  // namespace

void write_subject_head(const SubjectHeadOptions& o) {
  const std::unique_ptr<pipeline::HeadPipeline> pipe = pipeline::HeadPipeline::open(o.pipeline);
  // --texture-res as for a generated head: by default the pipeline's highest; one it cannot write is an error.
  const int64_t texture_res = o.texture_res > 0 ? o.texture_res : pipe->output_resolutions().back();
  pipe->check_texture_res(texture_res);
  const data::SubjectData s = data::read_subject(o.subject, o.id);
  // The maps at the dataset's resolution: the highest at or below the texture resolution (else its lowest), then C,
  // S and the displacement through the pipeline's SR chain as a generated head's (N from the upscaled displacement).
  int64_t source_res = s.resolutions.front();
  for (int64_t r : s.resolutions)
    if (r <= texture_res) source_res = r;
  // M, H and A at G's resolution, as a generated head has them, when the dataset has it (G_C upsamples them).
  const int64_t res_G = pipe->file().res_G;
  const int64_t R = res_G > 0 && has(s.resolutions, res_G) ? res_G : source_res;
  pipeline::HeadMaps m;
  m.melanin_M = data::read_subject_map(s, R, "M");
  m.detail_H = data::read_subject_map(s, R, "H");
  m.derived.color_A = clamp(data::read_subject_map(s, R, "A"), 0.0, 1.0);  // a PCA projection: not clipped as stored
  m.derived.reflectance_C = data::read_subject_map(s, source_res, "C");
  m.derived.specular_S = data::read_subject_map(s, source_res, "S");
  m.derived.displacement = data::read_subject_map(s, source_res, "displacement");
  m.derived.normal_N = data::read_subject_map(s, source_res, "N");  // the scan's own where no SR runs
  if (source_res != texture_res) {
    const double texel = data::read_subject_texel_cm(s, source_res);  // the subject's atlas, not G_En's template
    pipe->upscale_maps(m.derived, texture_res,
                       texel * static_cast<double>(source_res) / static_cast<double>(texture_res));
  }
  const Tensor beard = beard_mask(s, R);

  pipeline::HeadRecord r;
  r.source = "subject";
  r.classes = s.classes;
  r.skin_tone_alpha = 1.0;  // the scan's own tone
  r.texture_res = texture_res;
  r.pipeline = fs::absolute(pipe->path()).lexically_normal().string();
  r.pipeline_sha256 = pipeline::pipeline_sha256(pipe->path());
  r.attribution = s.attribution;
  r.dataset = fs::absolute(o.subject).lexically_normal().string();
  r.subject = o.id;
  r.template_name = s.tmpl.name;
  r.template_hash = data::template_hash(s.tmpl);
  r.maps = pipeline::head_map_files();
  write_head_folder_atomically(o.out, [&](const fs::path& tmp) {
    io::write_obj(tmp / "mesh.obj", s.mesh);
    pipeline::write_head_maps(tmp, m);
    fs::create_directories(tmp / "masks");
    io::write_image(tmp / "masks" / "beard.png", beard);
    pipeline::write_head_record(tmp, r);
    write_head_views(tmp);
  });
  std::cerr << "headforge: wrote " << o.out << " from subject '" << o.id << "' of " << o.subject << " (" << R
            << "^2 M, H, A; " << texture_res << "^2 C, S, displacement, N"
            << (source_res != texture_res ? " from its " + std::to_string(source_res) + "^2 maps by SR" : "") << ")\n";
}

}  // namespace hf::cli
