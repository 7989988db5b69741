// latent.yaml reading and writing (layout in latent_file.h).
#include "models/mesh_vae/latent_file.h"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <charconv>
#include <fstream>
#include <sstream>

#include "framework/core/error.h"
#include "framework/io/yaml/format_file.h"

namespace hf::mesh_vae {

namespace fs = std::filesystem;

namespace {

std::string shortest(float v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// A YAML scalar that reads back as this exact string (names and paths may hold ':' or spaces).
std::string quoted(const std::string& s) {
  YAML::Emitter e;
  e << YAML::DoubleQuoted << s;
  return e.c_str();
}

void write_text_atomically(const fs::path& path, const std::string& text) {
  static std::atomic<uint64_t> counter{0};
  std::error_code ec;
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  HF_CHECK(fs::is_directory(folder, ec), "latent file '", path.string(), "': the folder '", folder.string(),
           "' does not exist");
  const fs::path tmp = folder / detail::concat(".", path.filename().string(), ".tmp-", ::getpid(), "-", counter++);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) out << text;
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      HF_FAIL("latent file '", path.string(), "': cannot write the temporary file '", tmp.string(), "'");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    HF_FAIL("latent file '", path.string(), "': cannot rename the temporary file over it (", ec.message(), ")");
  }
}

}  // namespace

std::vector<float> LatentFile::z() const {
  std::vector<float> out;
  for (const auto& [name, block] : z_g) out.insert(out.end(), block.begin(), block.end());
  return out;
}

void LatentFile::set_z(const std::vector<std::string>& part_names, const std::vector<float>& z) {
  HF_CHECK(!part_names.empty() && z.size() % part_names.size() == 0, "latent z_g of ", z.size(),
           " numbers cannot be split into ", part_names.size(), " equal part blocks");
  const size_t d = z.size() / part_names.size();
  z_g.clear();
  for (size_t p = 0; p < part_names.size(); ++p)
    z_g.emplace_back(part_names[p], std::vector<float>(z.begin() + p * d, z.begin() + (p + 1) * d));
}

void write_latent_file(const fs::path& path, const LatentFile& l) {
  std::ostringstream os;
  os << "# The geometry latent z_g of one head (headforge; layout in models/mesh_vae/latent_file.h)\n";
  os << "format: " << kLatentFormat << "\nversion: " << kLatentVersion << "\n";
  os << "source: " << quoted(l.source) << "\n";
  os << "checkpoint: " << quoted(l.checkpoint) << "\n";
  os << "params_sha256: " << quoted(l.params_sha256) << "\n";
  os << "template_hash: " << quoted(l.template_hash) << "\n";
  os << "classes: {";
  for (size_t i = 0; i < l.classes.size(); ++i)
    os << (i ? ", " : "") << quoted(l.classes[i].first) << ": " << quoted(l.classes[i].second);
  os << "}\n";
  if (l.seed) os << "seed: " << *l.seed << "\n";
  if (l.stream) os << "stream: " << *l.stream << "\n";
  os << "truncation: " << shortest(l.truncation) << "\n";
  if (!l.resampled_part.empty()) os << "resampled_part: " << quoted(l.resampled_part) << "\n";
  if (!l.mesh.empty()) os << "mesh: " << quoted(l.mesh) << "\n";
  os << "z_g:\n";
  for (const auto& [name, block] : l.z_g) {
    os << "  " << name << ": [";
    for (size_t i = 0; i < block.size(); ++i) os << (i ? ", " : "") << shortest(block[i]);
    os << "]\n";
  }
  if (!l.z_t.empty()) {
    os << "texture_checkpoint: " << quoted(l.texture_checkpoint) << "\n";
    os << "texture_params_sha256: " << quoted(l.texture_params_sha256) << "\n";
    os << "texture_truncation: " << shortest(l.texture_truncation) << "\n";
    os << "z_t: [";
    for (size_t i = 0; i < l.z_t.size(); ++i) os << (i ? ", " : "") << shortest(l.z_t[i]);
    os << "]\n";
  }
  write_text_atomically(path, os.str());
}

LatentFile read_latent_file(const fs::path& path) {
  const std::string name = path.string();
  const YAML::Node root = io::load_format_file(path, "latent file", "latent", kLatentFormat, kLatentVersion);
  LatentFile l;
  try {
    auto str = [&](const char* key) { return root[key] ? root[key].as<std::string>() : std::string(); };
    l.source = str("source");
    l.checkpoint = str("checkpoint");
    l.params_sha256 = str("params_sha256");
    l.template_hash = str("template_hash");
    l.resampled_part = str("resampled_part");
    l.mesh = str("mesh");
    if (root["classes"])
      for (const auto& kv : root["classes"]) l.classes.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    if (root["seed"]) l.seed = root["seed"].as<uint64_t>();
    if (root["stream"]) l.stream = root["stream"].as<uint64_t>();
    if (root["truncation"]) l.truncation = root["truncation"].as<double>();
    HF_CHECK(root["z_g"] && root["z_g"].IsMap() && root["z_g"].size() > 0, "latent file '", name,
             "': no z_g map of part blocks");
    for (const auto& kv : root["z_g"]) {
      const std::string part = kv.first.as<std::string>();
      HF_CHECK(kv.second.IsSequence(), "latent file '", name, "': z_g.", part, " should be a list of numbers");
      l.z_g.emplace_back(part, kv.second.as<std::vector<float>>());
    }
    if (root["z_t"]) {
      HF_CHECK(root["z_t"].IsSequence() && root["z_t"].size() > 0, "latent file '", name,
               "': z_t should be a non-empty list of numbers");
      l.z_t = root["z_t"].as<std::vector<float>>();
      l.texture_checkpoint = str("texture_checkpoint");
      l.texture_params_sha256 = str("texture_params_sha256");
      if (root["texture_truncation"]) l.texture_truncation = root["texture_truncation"].as<double>();
    }
  } catch (const YAML::Exception& e) {
    HF_FAIL("latent file '", name, "': ", e.what());
  }
  for (const auto& [part, block] : l.z_g)
    HF_CHECK(block.size() == l.z_g.front().second.size() && !block.empty(), "latent file '", name, "': z_g.", part,
             " has ", block.size(), " numbers, z_g.", l.z_g.front().first, " has ", l.z_g.front().second.size());
  return l;
}

}  // namespace hf::mesh_vae
