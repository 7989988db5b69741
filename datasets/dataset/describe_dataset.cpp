#include "datasets/dataset/describe_dataset.h"

#include <sstream>

#include "datasets/dataset/head_dataset.h"
#include "framework/core/error.h"
#include "framework/io/hdf5/h5file.h"

namespace hf::data {

namespace fs = std::filesystem;

bool is_dataset_file(const fs::path& file) {
  try {
    const io::H5File f = io::H5File::open(file);
    return f.has_attr("/", "format") && f.attr_string("/", "format") == kDatasetFormat;
  } catch (const Error&) {
    return false;
  }
}

nlohmann::ordered_json describe_dataset(const fs::path& file) {
  const io::H5File f = io::H5File::open(file);
  HF_CHECK(f.has_attr("/", "format") && f.attr_string("/", "format") == kDatasetFormat, file.string(),
           ": not a headforge dataset");
  nlohmann::ordered_json d;
  d["kind"] = "dataset";
  d["path"] = file.string();
  d["format"] = kDatasetFormat;
  d["version"] = f.attr_int("/", "version");
  HF_CHECK(d["version"] >= 1 && d["version"] <= kDatasetVersion, file.string(), ": dataset format version ",
           d["version"].get<int64_t>(), ", this build reads versions 1 to ", kDatasetVersion);
  d["synthetic"] = f.has_attr("/", "synthetic") && f.attr_int("/", "synthetic") != 0;
  d["source"] = f.has_attr("/", "source") ? f.attr_string("/", "source") : "";
  d["attribution"] = f.has_attr("/", "attribution") ? f.attr_string("/", "attribution") : "";
  const std::vector<int64_t> vshape = f.shape("/vertices");
  d["subjects"] = vshape.empty() ? 0 : vshape[0];
  const std::vector<uint8_t> split = f.read("/split").to_vector<uint8_t>();
  int64_t train = 0, test = 0;
  for (uint8_t s : split) (s == 0 ? train : test) += 1;
  d["split"] = {{"train", train}, {"test", test}};
  nlohmann::ordered_json labels = nlohmann::ordered_json::object();
  if (f.is_group("/labels"))
    for (const std::string& name : f.children("/labels")) {
      const std::vector<std::string> classes = f.attr_strings("/labels/" + name, "classes");
      std::vector<int64_t> counts(classes.size(), 0);
      for (int64_t v : f.read("/labels/" + name).to_vector<int64_t>())
        if (v >= 0 && v < static_cast<int64_t>(counts.size())) ++counts[static_cast<size_t>(v)];
      nlohmann::ordered_json c = nlohmann::ordered_json::object();
      for (size_t i = 0; i < classes.size(); ++i) c[classes[i]] = counts[i];
      labels[name] = c;
    }
  d["labels"] = labels;
  nlohmann::ordered_json maps = nlohmann::ordered_json::object();
  if (f.is_group("/maps"))
    for (const std::string& res : f.children("/maps")) {
      nlohmann::ordered_json m = nlohmann::ordered_json::object();
      for (const std::string& name : f.children("/maps/" + res)) m[name] = f.shape("/maps/" + res + "/" + name);
      maps[res] = m;
    }
  d["maps"] = maps;
  if (f.exists("/alphas")) d["alphas"] = f.read("/alphas").to_double_vector();
  d["template"] = {{"name", f.attr_string("/template", "name")},
                   {"hash", f.attr_string("/template", "hash")},
                   {"vertices", f.shape("/template/positions")[0]},
                   {"faces", f.shape("/template/faces")[0]}};
  return d;
}

std::string format_dataset_description(const nlohmann::ordered_json& d) {
  std::ostringstream os;
  os << "dataset " << d["path"].get<std::string>() << " (" << d["format"].get<std::string>() << " v"
     << d["version"].get<int64_t>() << (d["synthetic"].get<bool>() ? ", SYNTHETIC" : "") << ")\n";
  if (!d["source"].get<std::string>().empty()) os << "  source:      " << d["source"].get<std::string>() << "\n";
  if (!d["attribution"].get<std::string>().empty())
    os << "  attribution: " << d["attribution"].get<std::string>() << "\n";
  os << "  subjects:    " << d["subjects"].get<int64_t>() << " (train " << d["split"]["train"].get<int64_t>()
     << ", test " << d["split"]["test"].get<int64_t>() << ")\n";
  for (const auto& [name, classes] : d["labels"].items()) {
    os << "  label " << name << ":";
    for (const auto& [c, n] : classes.items()) os << " " << c << "=" << n.get<int64_t>();
    os << "\n";
  }
  for (const auto& [res, maps] : d["maps"].items()) {
    os << "  maps at " << res << ":";
    for (const auto& [name, shape] : maps.items()) {
      os << " " << name << "[";
      bool first = true;
      for (const auto& s : shape) {
        os << (first ? "" : ",") << s.get<int64_t>();
        first = false;
      }
      os << "]";
    }
    os << "\n";
  }
  const auto& t = d["template"];
  os << "  template:    " << t["name"].get<std::string>() << ", " << t["vertices"].get<int64_t>() << " vertices, "
     << t["faces"].get<int64_t>() << " faces, hash " << t["hash"].get<std::string>().substr(0, 16) << "\n";
  return os.str();
}

}  // namespace hf::data
