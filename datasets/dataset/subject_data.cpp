// One subject of a prepared dataset (subject_data.h).
#include "datasets/dataset/subject_data.h"

#include <algorithm>

#include "datasets/dataset/head_dataset.h"
#include "datasets/dataset/map_data.h"
#include "framework/core/error.h"
#include "framework/core/strings.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/ops/shape.h"

namespace hf::data {

namespace fs = std::filesystem;

namespace {

void check_resolution(const SubjectData& s, int64_t res) {
  std::vector<std::string> have;
  for (int64_t r : s.resolutions) have.push_back(std::to_string(r));
  HF_CHECK(std::find(s.resolutions.begin(), s.resolutions.end(), res) != s.resolutions.end(), s.file.string(),
           ": the dataset has no maps at ", res, "^2 (it has ", join(have, ", "), "; prepare it with --res ", res, ")");
}

}  // namespace

SubjectData read_subject(const fs::path& file, const std::string& id) {
  SubjectData s;
  s.file = file;
  s.id = id;
  {
    const io::H5File f = open_dataset(file);  // names the file when it is not a dataset
    s.resolutions = map_resolutions(f);
  }
  HF_CHECK(!s.resolutions.empty(), file.string(), ": the dataset has no maps (no /maps/<R>; headforge prepare "
           "writes them with --res R)");
  const GeometryData g = read_geometry_data(file);
  const auto it = std::find(g.ids.begin(), g.ids.end(), id);
  if (it == g.ids.end()) {
    std::vector<std::string> some(g.ids.begin(), g.ids.begin() + std::min<std::ptrdiff_t>(8, std::ssize(g.ids)));
    HF_FAIL(file.string(), ": no subject '", id, "' (its ", g.ids.size(), " ids: ", join(some, ", "),
            g.ids.size() > some.size() ? ", ..." : "", ")");
  }
  s.index = it - g.ids.begin();
  s.tmpl = g.tmpl;
  s.mesh = g.tmpl.mesh;
  const int64_t V = s.mesh.num_vertices();
  const std::vector<float> v = contiguous(select(g.vertices, 0, s.index)).to_vector<float>();
  HF_CHECK(static_cast<int64_t>(v.size()) == V * 3, file.string(), ": '/vertices' row ", s.index, " holds ", v.size(),
           " numbers, the template has ", V, " vertices");
  for (int64_t i = 0; i < V; ++i)
    s.mesh.positions[static_cast<size_t>(i)] = {v[static_cast<size_t>(3 * i)], v[static_cast<size_t>(3 * i + 1)],
                                                v[static_cast<size_t>(3 * i + 2)]};
  for (const Label& l : g.labels) {
    const int64_t value = l.values[static_cast<size_t>(s.index)];
    s.classes.emplace_back(l.name, value >= 0 && value < std::ssize(l.classes) ? l.classes[static_cast<size_t>(value)]
                                                                                 : std::to_string(value));
  }
  s.attribution = g.attribution;
  s.synthetic = g.synthetic;
  return s;
}

Tensor read_subject_map(const SubjectData& s, int64_t res, const std::string& name) {
  check_resolution(s, res);
  const io::H5File f = io::H5File::open(s.file);
  const std::string ds = "/maps/" + std::to_string(res) + "/" + name;
  HF_CHECK(f.exists(ds), s.file.string(), ": dataset '", ds, "' is missing");
  const Tensor row = f.read_rows(ds, s.index, 1);  // [1, R, R, C]
  HF_CHECK(row.dtype() == DType::f32 && row.dim() == 4 && row.size(1) == res && row.size(2) == res, s.file.string(),
           ": dataset '", ds, "' should be float32 [S, ", res, ", ", res, ", C], got rows ", row.describe());
  return contiguous(permute(select(row, 0, 0), {2, 0, 1}));  // stored channels last
}

double read_subject_texel_cm(const SubjectData& s, int64_t res) {
  check_resolution(s, res);
  const io::H5File f = io::H5File::open(s.file);
  const std::string norm = "/normalisation/" + std::to_string(res);
  return f.exists(norm) && f.has_attr(norm, "texel_cm") ? f.attr_double(norm, "texel_cm") : 0.0;
}

Tensor read_subject_mask(const SubjectData& s, int64_t res, const std::string& name) {
  check_resolution(s, res);
  const io::H5File f = io::H5File::open(s.file);
  const std::string ds = "/masks/" + std::to_string(res) + "/" + name;
  HF_CHECK(f.exists(ds), s.file.string(), ": dataset '", ds, "' is missing");
  const Tensor m = f.read(ds);
  HF_CHECK(m.dtype() == DType::u8 && m.shape() == (Shape{res, res}), s.file.string(), ": dataset '", ds,
           "' should be uint8 [", res, ", ", res, "], got ", m.describe());
  return m;
}

}  // namespace hf::data
