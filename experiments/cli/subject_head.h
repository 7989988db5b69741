// generate --pipeline PIPE --subject DATA.h5 --id ID --out DIR: a head folder from a prepared dataset's subject instead
// of the generators (issue 14; the paper's own use case, §5.3: a real scan edited and its maps re-derived), so that
// retone, edit, render and export work on real scans as on generated heads.
#pragma once

#include <cstdint>
#include <string>

namespace hf::cli {

struct SubjectHeadOptions {
  std::string pipeline, subject, id, out;
  int64_t texture_res = 0;  // 0: the pipeline's highest (as for a generated head)
};

// Writes DIR: mesh.obj (the dataset's template, any topology, with the subject's aligned vertices), maps/ (M, H, A
// at G's resolution when the dataset has it, else at the dataset's; C, S and the displacement from the dataset's
// highest resolution at or below the texture resolution, brought to it by the pipeline's SR chain as a generated
// head's maps are, and N then recomputed from the upscaled displacement; where the dataset holds the texture
// resolution, its maps as prepared), masks/beard.png, head.yaml (source subject, the dataset, the id, the template and
// the dataset's attribution), preview.png and head.glb. Bad input exits 1 naming it before anything is written.
void write_subject_head(const SubjectHeadOptions& o);

}  // namespace hf::cli
