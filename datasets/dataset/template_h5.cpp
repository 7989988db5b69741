#include "datasets/dataset/template_h5.h"

#include "framework/core/error.h"

namespace hf::data {

namespace {

template <typename T, size_t N>
Tensor rows_tensor(const std::vector<std::array<T, N>>& rows, DType dtype) {
  Tensor t = Tensor::empty({static_cast<int64_t>(rows.size()), static_cast<int64_t>(N)}, dtype);
  if (dtype == DType::f32) {
    float* p = t.data<float>();
    for (size_t i = 0; i < rows.size(); ++i)
      for (size_t k = 0; k < N; ++k) p[i * N + k] = static_cast<float>(rows[i][k]);
  } else {
    int64_t* p = t.data<int64_t>();
    for (size_t i = 0; i < rows.size(); ++i)
      for (size_t k = 0; k < N; ++k) p[i * N + k] = static_cast<int64_t>(rows[i][k]);
  }
  return t;
}

template <typename T, size_t N>
std::vector<std::array<T, N>> tensor_rows(const io::H5File& f, const std::string& ds) {
  Tensor t = f.read(ds);
  HF_CHECK(t.dim() == 2 && t.size(1) == static_cast<int64_t>(N), f.path().string(), ": dataset '", ds,
           "' should be [n, ", N, "], got ", t.describe());
  std::vector<std::array<T, N>> rows(static_cast<size_t>(t.size(0)));
  const std::vector<double> v = t.to_double_vector();
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t k = 0; k < N; ++k) rows[i][k] = static_cast<T>(v[i * N + k]);
  return rows;
}

Tensor int_tensor(const std::vector<int32_t>& v) {
  std::vector<int64_t> w(v.begin(), v.end());
  return Tensor::from_vector<int64_t>(w, {static_cast<int64_t>(w.size())});
}

}  // namespace

void write_template_h5(io::H5File& f, const std::string& group, const HeadTemplate& t) {
  validate_template(t, "template '" + t.name + "'");
  using S = io::H5File::Stored;
  f.create_group(group);
  f.write(group + "/positions", rows_tensor(t.mesh.positions, DType::f32));
  f.write(group + "/faces", rows_tensor(t.mesh.faces, DType::i64), S::int32);
  f.write(group + "/uvs", rows_tensor(t.mesh.uvs, DType::f32));
  f.write(group + "/face_uvs", rows_tensor(t.mesh.face_uvs, DType::i64), S::int32);
  f.write(group + "/vertex_part", int_tensor(t.vertex_part), S::int32);
  f.set_attr(group + "/vertex_part", "names", part_names());
  f.write(group + "/masks", t.masks, S::same, true);
  f.set_attr(group + "/masks", "names", mask_names());
  std::vector<int32_t> lm;
  std::vector<std::string> lm_names;
  for (const auto& [n, v] : t.landmarks) {
    lm_names.push_back(n);
    lm.push_back(v);
  }
  f.write(group + "/landmarks", int_tensor(lm), S::int32);
  f.set_attr(group + "/landmarks", "names", lm_names);
  if (t.identity_basis.defined()) f.write(group + "/identity_basis", t.identity_basis);
  f.set_attr(group, "name", t.name);
  f.set_attr(group, "hash", template_hash(t));
  f.set_attr(group, "attribution", t.attribution);
}

HeadTemplate read_template_h5(const io::H5File& f, const std::string& group) {
  const std::string file = f.path().string();
  HF_CHECK(f.is_group(group), file, ": no template group '", group, "'");
  HeadTemplate t;
  t.name = f.attr_string(group, "name");
  t.attribution = f.has_attr(group, "attribution") ? f.attr_string(group, "attribution") : "";
  t.mesh.positions = tensor_rows<float, 3>(f, group + "/positions");
  t.mesh.faces = tensor_rows<int32_t, 3>(f, group + "/faces");
  t.mesh.uvs = tensor_rows<float, 2>(f, group + "/uvs");
  t.mesh.face_uvs = tensor_rows<int32_t, 3>(f, group + "/face_uvs");
  {
    const std::vector<std::string> names = f.attr_strings(group + "/vertex_part", "names");
    HF_CHECK(names == part_names(), file, ": '", group, "/vertex_part' names other parts than this build's");
    for (int64_t v : f.read(group + "/vertex_part").to_vector<int64_t>()) t.vertex_part.push_back(static_cast<int32_t>(v));
  }
  t.masks = f.read(group + "/masks");
  HF_CHECK(f.attr_strings(group + "/masks", "names") == mask_names(), file, ": '", group,
           "/masks' holds other masks than this build's");
  {
    const std::vector<std::string> names = f.attr_strings(group + "/landmarks", "names");
    const std::vector<int64_t> idx = f.read(group + "/landmarks").to_vector<int64_t>();
    HF_CHECK(names.size() == idx.size(), file, ": '", group, "/landmarks' has ", idx.size(), " indices for ",
             names.size(), " names");
    for (size_t i = 0; i < idx.size(); ++i) t.landmarks.emplace_back(names[i], static_cast<int32_t>(idx[i]));
  }
  if (f.exists(group + "/identity_basis")) t.identity_basis = f.read(group + "/identity_basis");
  validate_template(t, file + ": template '" + group + "'");
  const std::string stored = f.attr_string(group, "hash");
  const std::string actual = template_hash(t);
  HF_CHECK(stored == actual, file, ": template '", group, "' has hash ", actual, " but the file records ", stored,
           " (modified or corrupt)");
  return t;
}

}  // namespace hf::data
