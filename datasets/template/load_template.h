// One entry for every way a command names a template (`synth --template SPEC`, issue 5): the built-in head, an
// ICT-FaceKit folder (either layout) or a scan-set folder whose manifest carries a template.
#pragma once
#include <cstdint>
#include <string>

#include "datasets/template/head_template.h"

namespace hf::data {

// spec: "builtin" (builtin_head_template) | a folder with ICT-FaceKit's files | a scan-set folder (with
// manifest.yaml). mask_res is the resolution the built-in and ICT masks are made at (a scan set's come as stored). Anything else is an
// hf::Error naming the spec and the three accepted forms.
HeadTemplate load_template(const std::string& spec, int64_t mask_res = 512);

}  // namespace hf::data
