// Mesh-hierarchy cache files (spec §2.1–2.2, design §4): per hierarchy, the vertex counts, faces, kept vertices and
// up-sampling entries of every level; down-sampling matrices and Laplacians are rebuilt from them on reading.
//
// Layout: / attrs format = "headforge-mesh-hierarchy", version = 1, template_hash, full_factors and part_factors
// ("4,4"), mirrored (1 for mirror-symmetric decimation; absent in files written before it: 0), content_sha256 (io::tensors_sha256 over every dataset below, by path); groups /full and
// /parts/<name> (part_names() order, with dataset `vertices`), each holding num_vertices [L+1], faces/<l> [F,3]
// (int32), kept/<l> [V_{l+1}], up/<l>/rows, up/<l>/cols (int64) and up/<l>/values (float64).
#include "models/mesh_vae/hierarchy/hierarchy_cache.h"

#include <sstream>

#include "datasets/template/head_template.h"
#include "framework/core/error.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/hdf5/h5file.h"

namespace hf::mesh_vae {
namespace {

constexpr const char* kFormat = "headforge-mesh-hierarchy";
constexpr int64_t kVersion = 1;

std::string factors_str(const std::vector<int64_t>& f) {
  std::ostringstream os;
  for (size_t i = 0; i < f.size(); ++i) os << (i ? "," : "") << f[i];
  return os.str();
}

Tensor vec_tensor(const std::vector<int64_t>& v) {
  return Tensor::from_vector<int64_t>(v, {static_cast<int64_t>(v.size())});
}

Tensor faces_tensor(const std::vector<std::array<int32_t, 3>>& faces) {
  std::vector<int64_t> flat;
  flat.reserve(3 * faces.size());
  for (const auto& f : faces) flat.insert(flat.end(), f.begin(), f.end());
  return Tensor::from_vector<int64_t>(flat, {static_cast<int64_t>(faces.size()), 3});
}

// Every dataset of hierarchy `h` under `group`, with how it is stored.
void collect(const std::string& group, const MeshHierarchy& h, NamedTensors& out) {
  out.emplace_back(group + "/num_vertices", vec_tensor(h.num_vertices));
  for (size_t l = 0; l < h.faces.size(); ++l) out.emplace_back(group + "/faces/" + std::to_string(l), faces_tensor(h.faces[l]));
  for (int64_t l = 0; l < h.levels(); ++l) {
    const std::string s = std::to_string(l);
    out.emplace_back(group + "/kept/" + s, vec_tensor(h.kept[l]));
    const SparseMatrix::Triplets t = h.up[l]->to_triplets();
    const int64_t n = static_cast<int64_t>(t.values.size());
    out.emplace_back(group + "/up/" + s + "/rows", Tensor::from_vector<int64_t>(t.rows, {n}));
    out.emplace_back(group + "/up/" + s + "/cols", Tensor::from_vector<int64_t>(t.cols, {n}));
    out.emplace_back(group + "/up/" + s + "/values", Tensor::from_vector<double>(t.values, {n}));
  }
}

// Reads back what collect() wrote, checking every size and index; errors name the file and the dataset.
MeshHierarchy read_hierarchy(const io::H5File& f, const std::string& group, size_t levels, NamedTensors& seen) {
  const std::string file = f.path().string();
  auto get = [&](const std::string& name) {
    HF_CHECK(f.exists(name), file, ": dataset '", name, "' is missing");
    Tensor t = f.read(name);
    seen.emplace_back(name, t);
    return t;
  };
  MeshHierarchy h;
  h.num_vertices = get(group + "/num_vertices").to_vector<int64_t>();
  HF_CHECK(h.num_vertices.size() == levels + 1, file, ": '", group, "/num_vertices' has ", h.num_vertices.size(),
           " entries, expected ", levels + 1);
  for (size_t l = 0; l <= levels; ++l) {
    const std::string name = group + "/faces/" + std::to_string(l);
    const Tensor t = get(name);
    HF_CHECK(t.dim() == 2 && t.shape()[1] == 3, file, ": '", name, "' has shape ", shape_str(t.shape()),
             ", expected [F, 3]");
    const std::vector<int64_t> flat = t.to_vector<int64_t>();
    std::vector<std::array<int32_t, 3>> faces(flat.size() / 3);
    for (size_t i = 0; i < flat.size(); ++i) {
      HF_CHECK(flat[i] >= 0 && flat[i] < h.num_vertices[l], file, ": '", name, "' holds vertex index ", flat[i],
               " outside [0, ", h.num_vertices[l], ")");
      faces[i / 3][i % 3] = static_cast<int32_t>(flat[i]);
    }
    h.laplacians.push_back(chebyshev_laplacian(h.num_vertices[l], faces));
    h.faces.push_back(std::move(faces));
  }
  for (size_t l = 0; l < levels; ++l) {
    const std::string s = std::to_string(l), kname = group + "/kept/" + s;
    std::vector<int64_t> kept = get(kname).to_vector<int64_t>();
    HF_CHECK(static_cast<int64_t>(kept.size()) == h.num_vertices[l + 1], file, ": '", kname, "' has ", kept.size(),
             " entries, expected ", h.num_vertices[l + 1]);
    for (size_t i = 0; i < kept.size(); ++i)
      HF_CHECK(kept[i] >= 0 && kept[i] < h.num_vertices[l] && (i == 0 || kept[i] > kept[i - 1]), file, ": '", kname,
               "' is not an increasing list of level-", l, " vertices at entry ", i);
    h.down.push_back(selection_matrix(h.num_vertices[l], kept));
    const std::vector<int64_t> r = get(group + "/up/" + s + "/rows").to_vector<int64_t>();
    const std::vector<int64_t> c = get(group + "/up/" + s + "/cols").to_vector<int64_t>();
    const std::vector<double> v = get(group + "/up/" + s + "/values").to_vector<double>();
    try {
      h.up.push_back(SparseMatrix::from_triplets(h.num_vertices[l], h.num_vertices[l + 1], r, c, v));
    } catch (const Error& e) {
      HF_FAIL(file, ": '", group, "/up/", s, "': ", e.what());
    }
    h.kept.push_back(std::move(kept));
  }
  return h;
}

}  // namespace

void write_hierarchy_cache(const std::filesystem::path& file, const TemplateHierarchy& h) {
  NamedTensors all;
  collect("/full", h.full, all);
  std::vector<std::string> names;
  for (const PartMesh& p : h.parts) {
    names.push_back(p.name);
    all.emplace_back("/parts/" + p.name + "/vertices", vec_tensor(p.vertices));
    collect("/parts/" + p.name, p.hierarchy, all);
  }
  const std::string digest = io::tensors_sha256(all);
  io::write_hdf5_atomically(file, [&](io::H5File& f) {
    f.set_attr("/", "format", kFormat);
    f.set_attr("/", "version", kVersion);
    f.set_attr("/", "template_hash", h.template_hash);
    f.set_attr("/", "full_factors", factors_str(h.full_factors));
    f.set_attr("/", "part_factors", factors_str(h.part_factors));
    f.set_attr("/", "mirrored", static_cast<int64_t>(h.mirrored));
    f.set_attr("/", "parts", names);
    f.set_attr("/", "content_sha256", digest);
    for (const auto& [name, t] : all) {
      const bool indices = name.find("/faces/") != std::string::npos;
      f.write(name, t, indices ? io::H5File::Stored::int32 : io::H5File::Stored::same);
    }
  });
}

std::optional<TemplateHierarchy> read_hierarchy_cache(const std::filesystem::path& file,
                                                      const std::string& template_hash,
                                                      const std::vector<int64_t>& full_factors,
                                                      const std::vector<int64_t>& part_factors, bool mirrored,
                                                      std::string& why_not) {
  why_not.clear();
  const io::H5File f = io::H5File::open(file);
  const std::string fname = file.string();
  for (const char* a : {"format", "version", "template_hash", "full_factors", "part_factors", "parts",
                        "content_sha256"})
    HF_CHECK(f.has_attr("/", a), fname, ": attribute '", a, "' is missing (not a headforge mesh-hierarchy cache)");
  HF_CHECK(f.attr_string("/", "format") == kFormat, fname, ": format is '", f.attr_string("/", "format"),
           "', expected '", kFormat, "'");
  HF_CHECK(f.attr_int("/", "version") == kVersion, fname, ": version ", f.attr_int("/", "version"), ", expected ",
           kVersion);
  if (f.attr_string("/", "template_hash") != template_hash) {
    why_not = "it was built for another template (hash " + f.attr_string("/", "template_hash") + ")";
    return std::nullopt;
  }
  const std::string ff = f.attr_string("/", "full_factors"), pf = f.attr_string("/", "part_factors");
  if (ff != factors_str(full_factors) || pf != factors_str(part_factors)) {
    why_not = "it was built with factors [" + ff + "] / parts [" + pf + "]";
    return std::nullopt;
  }
  const bool file_mirrored = f.has_attr("/", "mirrored") && f.attr_int("/", "mirrored") != 0;
  if (file_mirrored != mirrored) {
    why_not = file_mirrored ? "it was decimated mirror-symmetrically" : "it was not decimated mirror-symmetrically";
    return std::nullopt;
  }
  const std::vector<std::string> names = f.attr_strings("/", "parts");
  HF_CHECK(names == data::part_names(), fname, ": attribute 'parts' does not list the ", data::part_names().size(),
           " part names in order");

  TemplateHierarchy h;
  h.template_hash = template_hash;
  h.full_factors = full_factors;
  h.part_factors = part_factors;
  h.mirrored = mirrored;
  NamedTensors seen;
  h.full = read_hierarchy(f, "/full", full_factors.size(), seen);
  for (const std::string& name : names) {
    PartMesh p;
    p.name = name;
    const std::string vname = "/parts/" + name + "/vertices";
    HF_CHECK(f.exists(vname), fname, ": dataset '", vname, "' is missing");
    const Tensor vt = f.read(vname);
    seen.emplace_back(vname, vt);
    p.vertices = vt.to_vector<int64_t>();
    p.hierarchy = read_hierarchy(f, "/parts/" + name, part_factors.size(), seen);
    HF_CHECK(static_cast<int64_t>(p.vertices.size()) == p.hierarchy.num_vertices[0], fname, ": '", vname, "' has ",
             p.vertices.size(), " entries but the part's level 0 has ", p.hierarchy.num_vertices[0], " vertices");
    h.parts.push_back(std::move(p));
  }
  const std::string digest = io::tensors_sha256(seen);
  HF_CHECK(digest == f.attr_string("/", "content_sha256"), fname,
           ": content checksum mismatch (the stored data was altered or damaged)");
  return h;
}

}  // namespace hf::mesh_vae
