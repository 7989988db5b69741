#include "datasets/dataset/head_dataset.h"

#include "datasets/dataset/map_data.h"
#include "datasets/dataset/template_h5.h"
#include "framework/core/error.h"
#include "framework/io/hdf5/h5file.h"

namespace hf::data {

std::vector<int64_t> GeometryData::indices(uint8_t which) const {
  std::vector<int64_t> out;
  for (size_t i = 0; i < split.size(); ++i)
    if (split[i] == which) out.push_back(static_cast<int64_t>(i));
  return out;
}

GeometryData read_geometry_data(const std::filesystem::path& file) {
  const io::H5File f = open_dataset(file);
  const std::string name = file.string();
  GeometryData d;
  d.file = file;
  d.synthetic = f.has_attr("/", "synthetic") && f.attr_int("/", "synthetic") != 0;
  d.attribution = f.has_attr("/", "attribution") ? f.attr_string("/", "attribution") : "";
  d.tmpl = read_template_h5(f, "/template");
  d.vertices = f.read("/vertices");
  const int64_t V = d.tmpl.num_vertices();
  HF_CHECK(d.vertices.dtype() == DType::f32 && d.vertices.dim() == 3 && d.vertices.size(1) == V && d.vertices.size(2) == 3,
           name, ": dataset '/vertices' should be float32 [S, ", V, ", 3] (the template has ", V, " vertices), got ",
           d.vertices.describe());
  const int64_t S = d.vertices.size(0);
  d.ids = f.read_strings("/ids");
  HF_CHECK(static_cast<int64_t>(d.ids.size()) == S, name, ": dataset '/ids' has ", d.ids.size(), " ids for ", S, " subjects");
  const Tensor split = f.read("/split");
  HF_CHECK(split.dtype() == DType::u8 && split.dim() == 1 && split.size(0) == S, name,
           ": dataset '/split' should be uint8 [", S, "], got ", split.describe());
  d.split = split.to_vector<uint8_t>();
  for (size_t i = 0; i < d.split.size(); ++i)
    HF_CHECK(d.split[i] <= 1, name, ": dataset '/split' holds ", int(d.split[i]), " for subject ", d.ids[i],
             " (0 train, 1 test)");
  if (f.is_group("/labels"))
    for (const std::string& label : f.children("/labels")) {
      const std::string ds = "/labels/" + label;
      Label l;
      l.name = label;
      l.classes = f.attr_strings(ds, "classes");
      const Tensor v = f.read(ds);
      HF_CHECK(v.dtype() == DType::i64 && v.dim() == 1 && v.size(0) == S, name, ": dataset '", ds,
               "' should be integers [", S, "], got ", v.describe());
      l.values = v.to_vector<int64_t>();
      for (size_t i = 0; i < l.values.size(); ++i)
        HF_CHECK(l.values[i] >= 0 && l.values[i] < static_cast<int64_t>(l.classes.size()), name, ": dataset '", ds,
                 "' gives subject ", d.ids[i], " the value ", l.values[i], ", outside its ", l.classes.size(), " classes");
      d.labels.push_back(std::move(l));
    }
  return d;
}

}  // namespace hf::data
