// Head folders: maps and head.yaml (layout in head_folder.h).
#include "models/pipeline/head_folder.h"

#include <yaml-cpp/yaml.h>

#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/io/yaml/format_file.h"
#include "framework/ops/ops.h"
#include "framework/train/run_dir.h"

namespace hf::pipeline {

namespace fs = std::filesystem;

namespace {

struct MapFile {
  const char* name;
  int64_t channels;
  io::ColorEncoding encoding;
  io::PixelFormat format;
};

const std::vector<MapFile>& map_files() {
  using io::ColorEncoding;
  using io::PixelFormat;
  static const std::vector<MapFile> files{
      {"melanin_M.exr", 3, ColorEncoding::linear, PixelFormat::float32},
      {"detail_H.png", 1, ColorEncoding::linear, PixelFormat::uint16},
      {"color_A.png", 3, ColorEncoding::srgb, PixelFormat::uint16},
      {"reflectance_C.png", 3, ColorEncoding::srgb, PixelFormat::uint16},
      {"specular_S.png", 1, ColorEncoding::linear, PixelFormat::uint16},
      {"displacement.exr", 1, ColorEncoding::linear, PixelFormat::float32},
      {"normal_N.png", 3, ColorEncoding::linear, PixelFormat::uint16},
  };
  return files;
}

// The maps in map_files() order; N stored as (n + 1) / 2.
std::vector<Tensor*> map_slots(HeadMaps& m) {
  return {&m.melanin_M,           &m.detail_H,          &m.derived.color_A,    &m.derived.reflectance_C,
          &m.derived.specular_S, &m.derived.displacement, &m.derived.normal_N};
}

}  // namespace

const std::vector<std::string>& head_map_files() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const MapFile& f : map_files()) n.push_back(f.name);
    return n;
  }();
  return names;
}

namespace {

// Writes map_files()[first, ...) from the matching slots.
void write_maps_from(const fs::path& dir, HeadMaps copy, size_t first) {
  std::error_code ec;
  fs::create_directories(dir / "maps", ec);
  HF_CHECK(fs::is_directory(dir / "maps"), "cannot create the folder '", (dir / "maps").string(), "' (", ec.message(),
           ")");
  const std::vector<Tensor*> slots = map_slots(copy);
  for (size_t i = first; i < slots.size(); ++i) {
    const MapFile& f = map_files()[i];
    HF_CHECK(slots[i]->defined() && slots[i]->dim() == 3 && slots[i]->size(0) == f.channels, "head map ", f.name, ": ",
             slots[i]->describe(), " should be [", f.channels, ", H, W]");
    Tensor v = contiguous(*slots[i]);
    if (std::string(f.name) == "normal_N.png") v = v * 0.5 + 0.5;
    io::write_image(dir / "maps" / f.name, v, {.tensor = f.encoding, .file = f.encoding, .format = f.format});
  }
}

}  // namespace

void write_head_maps(const fs::path& dir, const HeadMaps& maps) { write_maps_from(dir, maps, 0); }

void write_derived_maps(const fs::path& dir, const DerivedMaps& derived) {
  HeadMaps m;
  m.derived = derived;
  write_maps_from(dir, m, 2);  // after M and H
}

HeadMaps read_head_maps(const fs::path& dir) {
  HeadMaps maps;
  const std::vector<Tensor*> slots = map_slots(maps);
  for (size_t i = 0; i < slots.size(); ++i) {
    const MapFile& f = map_files()[i];
    const fs::path file = dir / "maps" / f.name;
    std::error_code ec;
    HF_CHECK(fs::is_regular_file(file, ec), "head '", dir.string(), "': ", file.string(), " is missing");
    *slots[i] = io::read_image(file, {.file = f.encoding, .tensor = f.encoding, .channels = f.channels});
    if (std::string(f.name) == "normal_N.png") *slots[i] = *slots[i] * 2.0 - 1.0;
  }
  return maps;
}

void write_head_record(const fs::path& dir, const HeadRecord& r) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "format" << YAML::Value << kHeadFormat << YAML::Key << "version" << YAML::Value
    << kHeadVersion << YAML::Key << "source" << YAML::Value << r.source;
  e << YAML::Key << "classes" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [k, v] : r.classes) e << YAML::Key << k << YAML::Value << v;
  e << YAML::EndMap;
  if (r.seed) e << YAML::Key << "seed" << YAML::Value << *r.seed;
  if (r.stream) e << YAML::Key << "stream" << YAML::Value << *r.stream;
  e << YAML::Key << "skin_tone_alpha" << YAML::Value << r.skin_tone_alpha << YAML::Key << "texture_res" << YAML::Value
    << r.texture_res << YAML::Key << "pipeline" << YAML::Value << YAML::DoubleQuoted << r.pipeline << YAML::Key
    << "pipeline_sha256" << YAML::Value << r.pipeline_sha256;
  if (!r.derived_from.empty())
    e << YAML::Key << "derived_from" << YAML::Value << YAML::DoubleQuoted << r.derived_from;
  if (!r.attribution.empty())
    e << YAML::Key << "attribution" << YAML::Value << YAML::DoubleQuoted << r.attribution;
  if (!r.dataset.empty()) e << YAML::Key << "dataset" << YAML::Value << YAML::DoubleQuoted << r.dataset;
  if (!r.subject.empty()) e << YAML::Key << "subject" << YAML::Value << YAML::DoubleQuoted << r.subject;
  if (!r.template_name.empty()) e << YAML::Key << "template" << YAML::Value << YAML::DoubleQuoted << r.template_name;
  if (!r.template_hash.empty()) e << YAML::Key << "template_hash" << YAML::Value << r.template_hash;
  if (r.untrained) e << YAML::Key << "untrained" << YAML::Value << true;
  e << YAML::Key << "maps" << YAML::Value << YAML::BeginSeq;
  for (const std::string& m : r.maps) e << ("maps/" + m);
  e << YAML::EndSeq << YAML::EndMap;
  train::write_file_atomic(dir / "head.yaml", "# A headforge head (layout in models/pipeline/head_folder.h)\n" +
                                                  std::string(e.c_str()) + "\n");
}

void check_head_folder(const fs::path& dir) {
  std::error_code ec;
  HF_CHECK(fs::is_directory(dir, ec), "'", dir.string(), "' is not a head folder (no such folder)");
  for (const char* f : {"mesh.obj", "head.yaml"})
    HF_CHECK(fs::is_regular_file(dir / f, ec), "'", dir.string(), "' is not a head folder (no ", f,
             "; heads come from headforge generate --pipeline)");
}

HeadRecord read_head_record(const fs::path& dir) {
  check_head_folder(dir);
  const std::string name = (dir / "head.yaml").string();
  const YAML::Node root = io::load_format_file(dir / "head.yaml", "head file", "head", kHeadFormat, kHeadVersion);
  HeadRecord r;
  try {
    auto str = [&](const char* key) { return root[key] ? root[key].as<std::string>() : std::string(); };
    r.source = str("source");
    if (root["classes"])
      for (const auto& kv : root["classes"]) r.classes.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
    if (root["seed"]) r.seed = root["seed"].as<uint64_t>();
    if (root["stream"]) r.stream = root["stream"].as<uint64_t>();
    HF_CHECK(root["skin_tone_alpha"] && root["texture_res"] && root["pipeline"], "head file '", name,
             "': needs skin_tone_alpha, texture_res and pipeline");
    r.skin_tone_alpha = root["skin_tone_alpha"].as<double>();
    r.texture_res = root["texture_res"].as<int64_t>();
    r.pipeline = str("pipeline");
    r.pipeline_sha256 = str("pipeline_sha256");
    r.derived_from = str("derived_from");
    r.attribution = str("attribution");
    r.dataset = str("dataset");
    r.subject = str("subject");
    r.template_name = str("template");
    r.template_hash = str("template_hash");
    r.untrained = root["untrained"] && root["untrained"].as<bool>();
    if (root["maps"])
      for (const auto& m : root["maps"]) {
        std::string f = m.as<std::string>();
        r.maps.push_back(f.rfind("maps/", 0) == 0 ? f.substr(5) : f);
      }
  } catch (const YAML::Exception& e) {
    HF_FAIL("head file '", name, "': ", e.what());
  }
  return r;
}

}  // namespace hf::pipeline
