// Scan-set folders: manifest.yaml (yaml-cpp) and the template's files, read with every problem collected, written
// atomically; NumPy .npy float32 arrays. The format is documented in scan_set.h and docs/datasets.md (issue 5).
#include "datasets/scan_set/scan_set.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <map>
#include <set>
#include <sstream>

#include "framework/core/error.h"
#include "framework/core/scalar_parse.h"
#include "framework/core/strings.h"
#include "framework/io/image/image.h"
#include "framework/train/run_dir.h"

namespace hf::data {

namespace fs = std::filesystem;

const std::vector<std::string>& map_names() {
  static const std::vector<std::string> names = {"C", "S", "N", "M", "displacement"};
  return names;
}

double cm_per_unit(const std::string& units) {
  if (units == "cm") return 1.0;
  if (units == "mm") return 0.1;
  if (units == "m") return 100.0;
  HF_FAIL("unknown mesh units '", units, "' (expected cm, mm or m)");
}

namespace {

// Either throws the first problem or appends every one to the caller's list.
class Problems {
 public:
  Problems(std::string where, std::vector<std::string>* out) : where_(std::move(where)), out_(out) {}
  template <typename... Args>
  void add(Args&&... parts) {
    std::string msg = where_ + ": " + detail::concat(std::forward<Args>(parts)...);
    if (!out_) throw Error(msg);
    out_->push_back(std::move(msg));
    ++count_;
  }
  int count() const { return count_; }

 private:
  std::string where_;
  std::vector<std::string>* out_;
  int count_ = 0;
};

// A scalar as a string, or nullopt (with a problem) when the key is missing or not a scalar.
std::optional<std::string> scalar(const YAML::Node& node, const std::string& key, const std::string& path, Problems& p,
                                  bool required = true) {
  const YAML::Node v = node[key];
  if (!v) {
    if (required) p.add("missing key '", path, "'");
    return std::nullopt;
  }
  if (!v.IsScalar()) {
    p.add("'", path, "' should be a single value");
    return std::nullopt;
  }
  return v.Scalar();
}

// Up to 5 examples then "(and N more)".
std::string examples(const std::vector<std::string>& v) {
  std::vector<std::string> head(v.begin(), v.begin() + std::min<size_t>(v.size(), 5));
  std::string s = join(head);
  if (v.size() > 5) s += " (and " + std::to_string(v.size() - 5) + " more)";
  return s;
}

// Why file `f`, named by the manifest, cannot be read ("" when it exists): a name the system cannot look up (a part
// longer than it allows, found by fuzz_manifest, made std::filesystem throw) is a problem of the manifest too.
std::string why_missing(const fs::path& f) {
  std::error_code ec;
  if (fs::exists(f, ec)) return "";
  return ec ? " cannot be looked up (" + ec.message() + ")" : " does not exist";
}

void read_template(const fs::path& dir, const YAML::Node& t, ScanSet& set, Problems& p) {
  if (!t || !t.IsMap()) {
    p.add(t ? "'template' should be a mapping" : "missing key 'template'");
    return;
  }
  HeadTemplate& tmpl = set.tmpl;
  TemplateFiles& files = set.template_files;
  tmpl.name = scalar(t, "name", "template.name", p, false).value_or("template");
  tmpl.attribution = set.attribution;

  bool mesh_ok = false;
  if (auto m = scalar(t, "mesh", "template.mesh", p)) {
    files.mesh = *m;
    const fs::path f = dir / files.mesh;
    if (const std::string why = why_missing(f); !why.empty()) {
      p.add("template.mesh: file ", f.string(), why);
    } else {
      try {
        tmpl.mesh = io::read_mesh(f);
        mesh_ok = true;
        if (!tmpl.mesh.has_uvs()) p.add("template.mesh: ", f.string(), " has no UVs (a template needs one UV atlas)");
        int outside = 0;
        for (const auto& uv : tmpl.mesh.uvs)
          if (!(uv[0] >= 0.f && uv[0] <= 1.f && uv[1] >= 0.f && uv[1] <= 1.f)) ++outside;
        if (outside) p.add("template.mesh: ", f.string(), ": ", outside, " UVs lie outside [0, 1]");
      } catch (const Error& e) {
        p.add("template.mesh: ", e.what());
      }
    }
  }
  const int64_t V = tmpl.mesh.num_vertices();

  if (auto pp = scalar(t, "parts", "template.parts", p)) {
    files.parts = *pp;
    const fs::path f = dir / files.parts;
    std::ifstream is(f);
    if (const std::string why = why_missing(f); !why.empty() || !is) {
      p.add("template.parts: file ", f.string(), why.empty() ? " cannot be opened" : why);
    } else {
      std::vector<std::string> unknown;
      std::string line;
      int64_t n = 0;
      while (std::getline(is, line)) {
        while (!line.empty() && (line.back() == '\r' || line.back() == ' ' || line.back() == '\t')) line.pop_back();
        if (line.empty()) continue;
        ++n;
        const auto& names = part_names();
        auto it = std::find(names.begin(), names.end(), line);
        if (it == names.end()) {
          unknown.push_back("'" + line + "' (line " + std::to_string(n) + ")");
          tmpl.vertex_part.push_back(-1);
        } else {
          tmpl.vertex_part.push_back(static_cast<int32_t>(it - names.begin()));
        }
      }
      if (!unknown.empty())
        p.add("template.parts: ", f.string(), ": ", unknown.size(), " unknown part names: ", examples(unknown),
              " (known: ", join(part_names()), ")");
      if (mesh_ok && n != V) p.add("template.parts: ", f.string(), " has ", n, " part labels for the mesh's ", V, " vertices");
    }
  }

  if (const YAML::Node lm = t["landmarks"]) {
    if (!lm.IsMap()) {
      p.add("'template.landmarks' should be a mapping name -> vertex index");
    } else {
      for (const auto& kv : lm) {
        const std::string name = kv.first.Scalar();
        auto idx = kv.second.IsScalar() ? parse_int(kv.second.Scalar()) : std::nullopt;
        if (!idx) {
          p.add("template.landmarks.", name, ": expected a vertex index");
        } else if (mesh_ok && (*idx < 0 || *idx >= V)) {
          p.add("template.landmarks.", name, ": vertex ", *idx, " is outside 0..", V - 1);
        } else {
          tmpl.landmarks.emplace_back(name, static_cast<int32_t>(*idx));
        }
      }
    }
  }

  const YAML::Node masks = t["masks"];
  if (!masks || !masks.IsMap()) {
    p.add(masks ? "'template.masks' should be a mapping name -> PNG" : "missing key 'template.masks'");
  } else {
    for (const auto& kv : masks) {
      const std::string n = kv.first.Scalar();
      if (std::find(mask_names().begin(), mask_names().end(), n) == mask_names().end())
        p.add("template.masks.", n, ": unknown mask (expected ", join(mask_names()), ")");
    }
    std::vector<Tensor> planes;
    int64_t R = -1;
    bool all = true;
    for (const auto& n : mask_names()) {
      auto m = scalar(masks, n, "template.masks." + n, p);
      if (!m) {
        all = false;
        continue;
      }
      files.masks.emplace_back(n, *m);
      const fs::path f = dir / *m;
      if (const std::string why = why_missing(f); !why.empty()) {
        p.add("template.masks.", n, ": file ", f.string(), why);
        all = false;
        continue;
      }
      try {
        Tensor img = io::read_image(f);
        const int64_t h = img.size(1), w = img.size(2);
        if (h != w) {
          p.add("template.masks.", n, ": ", f.string(), " is ", w, "x", h, "; masks should be square like the UV atlas");
          all = false;
          continue;
        }
        if (R < 0) R = h;
        if (h != R) {
          p.add("template.masks.", n, ": ", f.string(), " is ", w, "x", h, " but template.masks.", mask_names()[0], " is ",
                R, "x", R, "; all masks should have one size");
          all = false;
          continue;
        }
        planes.push_back(img);
      } catch (const Error& e) {
        p.add("template.masks.", n, ": ", e.what());
        all = false;
      }
    }
    if (all && R > 0) {
      Tensor out = Tensor::zeros({static_cast<int64_t>(planes.size()), R, R}, DType::u8);
      uint8_t* o = out.data<uint8_t>();
      for (size_t c = 0; c < planes.size(); ++c) {
        Tensor img = planes[c].contiguous_copy();
        const float* s = img.data<float>();  // first channel: a grey PNG, or R of an RGB one
        for (int64_t i = 0; i < R * R; ++i) o[c * R * R + i] = s[i] >= 0.5f ? 1 : 0;
      }
      tmpl.masks = out;
    }
  }

  if (auto b = scalar(t, "identity_basis", "template.identity_basis", p, false)) {
    files.identity_basis = *b;
    const fs::path f = dir / files.identity_basis;
    if (const std::string why = why_missing(f); !why.empty()) {
      p.add("template.identity_basis: file ", f.string(), why);
    } else {
      try {
        Tensor basis = read_npy_f32(f);
        if (basis.dim() != 3 || basis.size(2) != 3 || (mesh_ok && basis.size(1) != V))
          p.add("template.identity_basis: ", f.string(), " should be float32 [K, ", V, ", 3], got ", basis.describe());
        else
          tmpl.identity_basis = basis;
      } catch (const Error& e) {
        p.add("template.identity_basis: ", e.what());
      }
    }
  }
}

void read_subject(const YAML::Node& s, size_t i, ScanSet& set, std::map<std::string, size_t>& seen, Problems& p) {
  const std::string at = "subjects[" + std::to_string(i) + "]";
  if (!s.IsMap()) {
    p.add("'", at, "' should be a mapping");
    return;
  }
  SubjectRecord rec;
  rec.id = scalar(s, "id", at + ".id", p).value_or("");
  const std::string who = rec.id.empty() ? at : at + " (" + rec.id + ")";
  if (!rec.id.empty()) {
    auto [it, fresh] = seen.emplace(rec.id, i);
    if (!fresh) p.add(who, ": duplicate id '", rec.id, "' (also subjects[", it->second, "])");
  }

  const YAML::Node labels = s["labels"];
  if (labels && !labels.IsMap()) {
    p.add(who, ": 'labels' should be a mapping label -> class name");
  } else {
    std::set<std::string> given;
    if (labels)
      for (const auto& kv : labels) {
        const std::string label = kv.first.Scalar();
        const std::string cls = kv.second.IsScalar() ? kv.second.Scalar() : "";
        given.insert(label);
        auto it = std::find_if(set.classes.begin(), set.classes.end(), [&](const auto& c) { return c.first == label; });
        if (it == set.classes.end()) {
          p.add(who, ": label '", label, "' is not declared under 'classes'");
        } else if (std::find(it->second.begin(), it->second.end(), cls) == it->second.end()) {
          p.add(who, ": labels.", label, ": unknown class '", cls, "' (classes of ", label, ": ", join(it->second), ")");
        }
        rec.labels.emplace_back(label, cls);
      }
    for (const auto& [label, names] : set.classes)
      if (!given.count(label)) p.add(who, ": missing key 'labels.", label, "'");
  }

  if (auto sp = scalar(s, "split", at + ".split", p, false)) {
    if (*sp != "train" && *sp != "test")
      p.add(who, ": split '", *sp, "' should be train or test");
    else
      rec.split = *sp;
  }
  if (auto m = scalar(s, "mesh", who + ".mesh", p)) rec.mesh = *m;

  const YAML::Node maps = s["maps"];
  if (!maps || !maps.IsMap()) {
    p.add(who, maps ? ": 'maps' should be a mapping map name -> file" : ": missing key 'maps'");
  } else {
    for (const auto& kv : maps) {
      const std::string n = kv.first.Scalar();
      if (std::find(map_names().begin(), map_names().end(), n) == map_names().end()) {
        p.add(who, ": maps.", n, ": unknown map (expected ", join(map_names()), ")");
      } else if (!kv.second.IsScalar()) {
        p.add(who, ": maps.", n, " should be a file path");
      } else {
        rec.maps[n] = kv.second.Scalar();
      }
    }
    for (const char* req : {"C", "S", "N"})
      if (!maps[req]) p.add(who, ": missing key 'maps.", req, "'");
  }

  if (const YAML::Node ca = s["C_alpha"]) {
    if (!ca.IsMap()) {
      p.add(who, ": 'C_alpha' should be a mapping alpha -> file");
    } else {
      for (const auto& kv : ca) {
        auto a = parse_double(kv.first.Scalar());
        if (!a || *a <= 0)
          p.add(who, ": C_alpha key '", kv.first.Scalar(), "' should be a positive number");
        else
          rec.C_alpha.emplace_back(*a, kv.second.Scalar());
      }
      std::sort(rec.C_alpha.begin(), rec.C_alpha.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    }
  }
  if (!set.alphas.empty() || !rec.C_alpha.empty()) {
    std::vector<double> have;
    for (const auto& [a, _] : rec.C_alpha) have.push_back(a);
    auto same = [&] {
      if (have.size() != set.alphas.size()) return false;
      for (size_t k = 0; k < have.size(); ++k)
        if (std::fabs(have[k] - set.alphas[k]) > 1e-9 * std::max(1.0, std::fabs(have[k]))) return false;
      return true;
    };
    if (set.alphas.empty())
      p.add(who, ": has C_alpha maps but the manifest declares no 'alphas'");
    else if (!same()) {
      std::vector<std::string> h, w;
      for (double a : have) h.push_back(detail::concat(a));
      for (double a : set.alphas) w.push_back(detail::concat(a));
      p.add(who, ": C_alpha has alphas [", join(h), "] but the manifest's 'alphas' are [", join(w), "]");
    }
  }
  set.subjects.push_back(std::move(rec));
}

}  // namespace

ScanSet read_scan_set(const fs::path& dir, std::vector<std::string>* problems) {
  const fs::path manifest = dir / "manifest.yaml";
  Problems p(manifest.string(), problems);
  ScanSet set;
  set.root = dir;
  set.name = dir.filename().string();
  if (const std::string why = why_missing(manifest); !why.empty()) {
    if (why == " does not exist") p.add("no manifest.yaml in ", dir.string(), " (is it a scan-set folder?)");
    else p.add(manifest.string(), why);
    return set;
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(manifest.string());
  } catch (const YAML::Exception& e) {
    p.add("not valid YAML: ", e.what());
    return set;
  }
  if (!root.IsMap()) {
    p.add("the manifest should be a YAML mapping");
    return set;
  }

  if (auto f = scalar(root, "format", "format", p); f && *f != kScanSetFormat)
    p.add("format is '", *f, "', expected '", kScanSetFormat, "'");
  if (auto v = scalar(root, "version", "version", p)) {
    auto n = parse_int(*v);
    if (!n || *n != kScanSetVersion) p.add("version is ", *v, ", this build reads version ", kScanSetVersion);
  }
  set.name = scalar(root, "name", "name", p, false).value_or(set.name);
  set.units = scalar(root, "units", "units", p, false).value_or("cm");
  if (set.units != "cm" && set.units != "mm" && set.units != "m") p.add("units '", set.units, "' should be cm, mm or m");
  if (auto s = scalar(root, "synthetic", "synthetic", p, false)) {
    auto b = parse_bool(*s);
    if (!b) p.add("synthetic '", *s, "' should be true or false");
    set.synthetic = b.value_or(false);
  }
  set.attribution = scalar(root, "attribution", "attribution", p, false).value_or("");

  read_template(dir, root["template"], set, p);

  if (const YAML::Node cl = root["classes"]) {
    if (!cl.IsMap()) {
      p.add("'classes' should be a mapping label -> list of class names");
    } else {
      for (const auto& kv : cl) {
        const std::string label = kv.first.Scalar();
        std::vector<std::string> names;
        if (!kv.second.IsSequence()) {
          p.add("classes.", label, " should be a list of class names");
        } else {
          for (const auto& c : kv.second) {
            const std::string n = c.IsScalar() ? c.Scalar() : "";
            if (std::find(names.begin(), names.end(), n) != names.end()) p.add("classes.", label, ": class '", n, "' is listed twice");
            names.push_back(n);
          }
          if (names.empty()) p.add("classes.", label, " is empty");
        }
        set.classes.emplace_back(label, names);
      }
    }
  }

  if (const YAML::Node al = root["alphas"]) {
    if (!al.IsSequence()) {
      p.add("'alphas' should be a list of numbers");
    } else {
      for (const auto& a : al) {
        auto v = a.IsScalar() ? parse_double(a.Scalar()) : std::nullopt;
        if (!v || *v <= 0)
          p.add("alphas: '", a.IsScalar() ? a.Scalar() : "?", "' should be a positive number");
        else
          set.alphas.push_back(*v);
      }
      std::sort(set.alphas.begin(), set.alphas.end());
      for (size_t k = 1; k < set.alphas.size(); ++k)
        if (set.alphas[k] == set.alphas[k - 1]) p.add("alphas: ", set.alphas[k], " is listed twice");
    }
  }

  const YAML::Node subjects = root["subjects"];
  if (!subjects || !subjects.IsSequence()) {
    p.add(subjects ? "'subjects' should be a list" : "missing key 'subjects'");
  } else {
    if (subjects.size() == 0) p.add("'subjects' is empty");
    std::map<std::string, size_t> seen;
    for (size_t i = 0; i < subjects.size(); ++i) read_subject(subjects[i], i, set, seen, p);
  }
  return set;
}

// ---------------------------------------------------------------------------------------------------------------
// Writing

void write_template_files(const fs::path& dir, ScanSet& set) {
  validate_template(set.tmpl, "template '" + set.tmpl.name + "'");
  const fs::path sub = "template";
  fs::create_directories(dir / sub);
  TemplateFiles& files = set.template_files;
  files = TemplateFiles{};
  files.mesh = sub / "mesh.obj";
  io::write_obj(dir / files.mesh, set.tmpl.mesh);

  files.parts = sub / "parts.txt";
  std::string parts;
  for (int32_t v : set.tmpl.vertex_part) parts += part_names()[static_cast<size_t>(v)] + "\n";
  train::write_file_atomic(dir / files.parts, parts);

  const Tensor masks = set.tmpl.masks.contiguous_copy();
  const int64_t R = masks.size(1);
  for (size_t c = 0; c < mask_names().size(); ++c) {
    Tensor plane = Tensor::empty({1, R, R}, DType::f32);
    float* o = plane.data<float>();
    const uint8_t* s = masks.data<uint8_t>() + c * R * R;
    for (int64_t i = 0; i < R * R; ++i) o[i] = s[i] ? 1.f : 0.f;
    const fs::path f = sub / ("mask_" + mask_names()[c] + ".png");
    io::write_image(dir / f, plane, {.format = io::PixelFormat::uint8});
    files.masks.emplace_back(mask_names()[c], f);
  }
  if (set.tmpl.identity_basis.defined()) {
    files.identity_basis = sub / "identity_basis.npy";
    write_npy_f32(dir / files.identity_basis, set.tmpl.identity_basis);
  }
}

namespace {

// A double that reads back exactly, as YAML.
std::string number(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

void write_manifest(const fs::path& dir, const ScanSet& set) {
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << kScanSetFormat;
  e << YAML::Key << "version" << YAML::Value << kScanSetVersion;
  e << YAML::Key << "name" << YAML::Value << set.name;
  e << YAML::Key << "units" << YAML::Value << set.units;
  e << YAML::Key << "synthetic" << YAML::Value << set.synthetic;
  if (!set.attribution.empty()) e << YAML::Key << "attribution" << YAML::Value << YAML::DoubleQuoted << set.attribution;

  const TemplateFiles& f = set.template_files;
  HF_CHECK(!f.mesh.empty() && !f.parts.empty() && f.masks.size() == mask_names().size(), "write_manifest ",
           (dir / "manifest.yaml").string(), ": the template's file paths are not set (call write_template_files first)");
  e << YAML::Key << "template" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "name" << YAML::Value << set.tmpl.name;
  e << YAML::Key << "mesh" << YAML::Value << f.mesh.generic_string();
  e << YAML::Key << "parts" << YAML::Value << f.parts.generic_string();
  e << YAML::Key << "landmarks" << YAML::Value << YAML::Flow << YAML::BeginMap;
  for (const auto& [n, v] : set.tmpl.landmarks) e << YAML::Key << n << YAML::Value << v;
  e << YAML::EndMap;
  e << YAML::Key << "masks" << YAML::Value << YAML::BeginMap;
  for (const auto& [n, p] : f.masks) e << YAML::Key << n << YAML::Value << p.generic_string();
  e << YAML::EndMap;
  if (!f.identity_basis.empty()) e << YAML::Key << "identity_basis" << YAML::Value << f.identity_basis.generic_string();
  e << YAML::EndMap;

  e << YAML::Key << "classes" << YAML::Value << YAML::BeginMap;
  for (const auto& [label, names] : set.classes) {
    e << YAML::Key << label << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const auto& n : names) e << n;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  if (!set.alphas.empty()) {
    e << YAML::Key << "alphas" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double a : set.alphas) e << number(a);
    e << YAML::EndSeq;
  }

  e << YAML::Key << "subjects" << YAML::Value << YAML::BeginSeq;
  for (const SubjectRecord& s : set.subjects) {
    e << YAML::BeginMap;
    e << YAML::Key << "id" << YAML::Value << s.id;
    e << YAML::Key << "labels" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& [l, c] : s.labels) e << YAML::Key << l << YAML::Value << c;
    e << YAML::EndMap;
    if (!s.split.empty()) e << YAML::Key << "split" << YAML::Value << s.split;
    e << YAML::Key << "mesh" << YAML::Value << s.mesh.generic_string();
    e << YAML::Key << "maps" << YAML::Value << YAML::Flow << YAML::BeginMap;
    for (const auto& n : map_names())
      if (auto it = s.maps.find(n); it != s.maps.end()) e << YAML::Key << n << YAML::Value << it->second.generic_string();
    e << YAML::EndMap;
    if (!s.C_alpha.empty()) {
      e << YAML::Key << "C_alpha" << YAML::Value << YAML::Flow << YAML::BeginMap;
      for (const auto& [a, p] : s.C_alpha) e << YAML::Key << number(a) << YAML::Value << p.generic_string();
      e << YAML::EndMap;
    }
    e << YAML::EndMap;
  }
  e << YAML::EndSeq;
  e << YAML::EndMap;
  HF_CHECK(e.good(), "write_manifest ", (dir / "manifest.yaml").string(), ": ", e.GetLastError());
  fs::create_directories(dir);
  train::write_file_atomic(dir / "manifest.yaml", std::string(e.c_str()) + "\n");
}

// ---------------------------------------------------------------------------------------------------------------
// NumPy .npy

namespace {

// The value of `key` in the header dict text, up to the next top-level comma or closing brace.
std::string npy_field(const std::string& header, const std::string& key, const fs::path& path) {
  const std::string k1 = "'" + key + "'";
  size_t pos = header.find(k1);
  HF_CHECK(pos != std::string::npos, path.string(), ": .npy header has no '", key, "': ", header);
  pos = header.find(':', pos + k1.size());
  HF_CHECK(pos != std::string::npos, path.string(), ": malformed .npy header: ", header);
  ++pos;
  while (pos < header.size() && header[pos] == ' ') ++pos;
  if (header[pos] == '(') return header.substr(pos, header.find(')', pos) - pos + 1);
  size_t end = header.find_first_of(",}", pos);
  return header.substr(pos, end - pos);
}

}  // namespace

Tensor read_npy_f32(const fs::path& path) {
  std::ifstream is(path, std::ios::binary);
  HF_CHECK(is, "cannot open ", path.string());
  char magic[8];
  is.read(magic, 8);
  HF_CHECK(is && std::memcmp(magic, "\x93NUMPY", 6) == 0, path.string(), ": not a NumPy .npy file");
  const int major = static_cast<unsigned char>(magic[6]);
  uint32_t hlen = 0;
  if (major == 1) {
    unsigned char b[2];
    is.read(reinterpret_cast<char*>(b), 2);
    hlen = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    unsigned char b[4];
    is.read(reinterpret_cast<char*>(b), 4);
    hlen = b[0] | (b[1] << 8) | (b[2] << 16) | (static_cast<uint32_t>(b[3]) << 24);
  } else {
    HF_FAIL(path.string(), ": .npy version ", major, " is not supported (1, 2 or 3)");
  }
  std::string header(hlen, '\0');
  is.read(header.data(), hlen);
  HF_CHECK(is, path.string(), ": truncated .npy header");
  std::string descr = npy_field(header, "descr", path);
  HF_CHECK(descr == "'<f4'", path.string(), ": .npy dtype ", descr, ", expected '<f4' (float32 little-endian)");
  const std::string fortran = npy_field(header, "fortran_order", path);
  HF_CHECK(fortran == "False", path.string(), ": .npy is in Fortran order; only C order is read");
  const std::string shape_s = npy_field(header, "shape", path);
  std::vector<int64_t> shape;
  {
    std::string inner = shape_s.substr(1, shape_s.size() - 2);
    std::stringstream ss(inner);
    std::string tok;
    while (std::getline(ss, tok, ',')) {
      tok.erase(std::remove(tok.begin(), tok.end(), ' '), tok.end());
      if (tok.empty()) continue;
      auto v = parse_int(tok);
      HF_CHECK(v && *v >= 0, path.string(), ": bad .npy shape ", shape_s);
      shape.push_back(*v);
    }
  }
  Tensor t = Tensor::empty(shape, DType::f32);
  const int64_t n = t.numel();
  is.read(reinterpret_cast<char*>(t.data<float>()), static_cast<std::streamsize>(n * sizeof(float)));
  HF_CHECK(is && is.gcount() == static_cast<std::streamsize>(n * sizeof(float)), path.string(), ": .npy data is shorter than its shape ",
           shape_s, " says (", n, " float32 values)");
  return t;
}

void write_npy_f32(const fs::path& path, const Tensor& t) {
  HF_CHECK(t.defined() && t.dtype() == DType::f32, "write_npy_f32 ", path.string(), ": expected a float32 tensor, got ",
           t.describe());
  Tensor c = t.contiguous_copy();
  std::string shape = "(";
  for (int64_t i = 0; i < c.dim(); ++i) shape += std::to_string(c.size(i)) + (c.dim() == 1 || i + 1 < c.dim() ? "," : "");
  shape += ")";
  std::string header = "{'descr': '<f4', 'fortran_order': False, 'shape': " + shape + ", }";
  // Magic (6) + version (2) + length (2) + header + '\n', padded with spaces to a multiple of 64.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
  bytes += static_cast<char>(header.size() & 0xff);
  bytes += static_cast<char>((header.size() >> 8) & 0xff);
  bytes += header;
  bytes.append(reinterpret_cast<const char*>(c.data<float>()), static_cast<size_t>(c.numel()) * sizeof(float));
  train::write_file_atomic(path, bytes);
}

}  // namespace hf::data
