// The HDF5 cache of a template's mesh hierarchies (design §4): keyed by the template's hash and the factors, with a
// SHA-256 over everything stored so a damaged file is detected rather than trusted.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include "models/mesh_vae/hierarchy/mesh_hierarchy.h"

namespace hf::mesh_vae {

// Writes `h` to `file` atomically (temporary file + rename).
void write_hierarchy_cache(const std::filesystem::path& file, const TemplateHierarchy& h);

// The cached hierarchy when `file` holds one for this hash, these factors and this decimation (mirrored or not; files
// written before the attribute hold plain ones); std::nullopt with `why_not` set when it
// is keyed differently (another template or other factors). Throws hf::Error naming the file when it is not a
// readable, consistent hierarchy cache. The caller checks the parts' vertex lists against the template.
std::optional<TemplateHierarchy> read_hierarchy_cache(const std::filesystem::path& file,
                                                      const std::string& template_hash,
                                                      const std::vector<int64_t>& full_factors,
                                                      const std::vector<int64_t>& part_factors, bool mirrored,
                                                      std::string& why_not);

}  // namespace hf::mesh_vae
