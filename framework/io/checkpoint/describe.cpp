#include "framework/io/checkpoint/describe.h"

#include <sstream>

#include "framework/io/checkpoint/checkpoint.h"

namespace hf::io {

nlohmann::json describe_checkpoint(const std::filesystem::path& file) {
  const Checkpoint ck = load_checkpoint(file);
  nlohmann::json d;
  d["kind"] = "checkpoint";
  d["path"] = file.string();
  d["format_version"] = ck.format_version;
  d["model_type"] = ck.model_type;
  d["git_revision"] = ck.git_revision;
  d["step"] = ck.step;
  d["images_seen"] = ck.images_seen;
  d["epoch"] = ck.epoch;
  d["elapsed_s"] = ck.elapsed_s;
  d["params_sha256"] = tensors_sha256(ck.model.parameters);
  nlohmann::json tensors = nlohmann::json::object(), dtypes = nlohmann::json::object();
  for (const auto& [n, t] : stored_tensors(ck)) {
    tensors[n] = t.shape();
    dtypes[n] = dtype_name(t.dtype());
  }
  d["tensors"] = tensors;
  d["dtypes"] = dtypes;
  nlohmann::json optim = nlohmann::json::object();
  for (const auto& [name, s] : ck.optimizers) {
    nlohmann::json c = nlohmann::json::object(), r = nlohmann::json::object();
    for (const auto& [k, v] : s.counters) c[k] = v;
    for (const auto& [k, v] : s.scalars) r[k] = v;
    optim[name] = {{"counters", c}, {"scalars", r}};
  }
  d["optimizers"] = optim;
  nlohmann::json rngs = nlohmann::json::array();
  for (const auto& [n, s] : ck.rngs) rngs.push_back(n);
  d["rngs"] = rngs;
  d["has_ema"] = !ck.ema.empty();
  d["config"] = ck.config_yaml;
  return d;
}

std::string format_checkpoint_description(const nlohmann::json& d) {
  std::ostringstream os;
  os << "checkpoint " << d["path"].get<std::string>() << "\n";
  os << "  format version " << d["format_version"] << ", model type " << d["model_type"].get<std::string>()
     << ", git revision " << d["git_revision"].get<std::string>() << "\n";
  os << "  step " << d["step"] << ", images seen " << d["images_seen"] << ", epoch " << d["epoch"] << ", training time "
     << d["elapsed_s"].get<double>() << " s\n";
  os << "  params_sha256 " << d["params_sha256"].get<std::string>() << "\n";
  os << "  tensors (" << d["tensors"].size() << "):\n";
  for (const auto& [n, shape] : d["tensors"].items())
    os << "    " << n << "  " << d["dtypes"][n].get<std::string>() << shape.dump() << "\n";
  for (const auto& [n, o] : d["optimizers"].items())
    os << "  optimiser " << n << ": " << o["counters"].size() << " counter(s), scalars " << o["scalars"].dump() << "\n";
  os << "  random streams " << d["rngs"].dump() << "\n";
  return os.str();
}

}  // namespace hf::io
