// Whole-scan-set validation for `prepare` (issue 5); see validate.h.
#include "datasets/prepare/validate.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "framework/core/error.h"
#include "framework/core/threads.h"

namespace hf::data {

namespace fs = std::filesystem;

std::vector<int64_t> allowed_channels(const std::string& map) {
  if (map == "S" || map == "displacement") return {1, 3};
  return {3};
}

namespace {

std::string subject_name(const SubjectRecord& s, size_t i) {
  return s.id.empty() ? "subjects[" + std::to_string(i) + "]" : "subject " + s.id;
}

// No head in cm, mm or m reaches this far from the origin; beyond it the alignment's sums lose every digit.
constexpr float kMaxMeshCoordinate = 1e6f;

bool is_float_type(const std::string& t) { return t == "half" || t == "float" || t == "double"; }

// Checks one map file; records what it holds in `info`.
void check_map(const fs::path& file, const std::string& key, const std::string& kind, const std::string& who,
               std::vector<std::string>& out, std::map<std::string, io::ImageInfo>& info) {
  const std::string at = who + ": " + (key.rfind("C_alpha", 0) == 0 ? key : "maps." + key) + " (" + file.string() + ")";
  if (!fs::is_regular_file(file)) {
    out.push_back(at + ": file does not exist");
    return;
  }
  io::ImageInfo im;
  try {
    im = io::probe_image(file);
  } catch (const Error& e) {
    out.push_back(at + ": cannot be read: " + e.what());
    return;
  }
  bool good = true;
  if (im.width != im.height) {
    out.push_back(at + ": is " + std::to_string(im.width) + "x" + std::to_string(im.height) +
                  "; maps must be square like the template's UV atlas (aspect ratio 1)");
    good = false;
  }
  const auto allowed = allowed_channels(kind);
  if (std::find(allowed.begin(), allowed.end(), im.channels) == allowed.end()) {
    std::string list;
    for (size_t i = 0; i < allowed.size(); ++i) list += (i ? " or " : "") + std::to_string(allowed[i]);
    out.push_back(at + ": has " + std::to_string(im.channels) + " channels, expected " + list);
    good = false;
  }
  if (is_float_type(im.pixel_type)) {
    try {
      const Tensor t = io::read_image(file);
      const float* p = t.data<float>();
      int64_t bad = 0;
      for (int64_t i = 0; i < t.numel(); ++i)
        if (!std::isfinite(p[i])) ++bad;
      if (bad) {
        out.push_back(at + ": " + std::to_string(bad) + " values are NaN or infinite");
        good = false;
      }
    } catch (const Error& e) {
      out.push_back(at + ": cannot be read: " + e.what());
      good = false;
    }
  }
  if (good) info[key] = im;
}

}  // namespace

ScanSetCheck check_scan_set(const fs::path& dir) {
  ScanSetCheck c;
  c.set = read_scan_set(dir, &c.problems);
  const ScanSet& set = c.set;
  const size_t S = set.subjects.size();
  const bool template_ok = set.tmpl.mesh.num_vertices() > 0;
  std::vector<std::vector<std::string>> per(S);
  c.meshes.resize(S);
  c.maps.resize(S);
  // Each subject checks its own files; problems are joined in subject order afterwards (thread-count independent).
  parallel_for(static_cast<int64_t>(S), [&](int64_t i) {
    const SubjectRecord& s = set.subjects[static_cast<size_t>(i)];
    const std::string who = subject_name(s, static_cast<size_t>(i));
    auto& out = per[static_cast<size_t>(i)];
    try {
      if (!s.mesh.empty()) {
        const fs::path f = set.resolve(s.mesh);
        if (!fs::is_regular_file(f)) {
          out.push_back(who + ": mesh " + f.string() + ": file does not exist");
        } else {
          try {
            io::TriMesh m = io::read_mesh(f);
            bool good = true;
            if (template_ok) {
              const std::string mismatch = io::topology_mismatch(m, set.tmpl.mesh);
              if (!mismatch.empty()) {
                out.push_back(who + ": mesh " + f.string() + " does not match the template's topology: " + mismatch);
                good = false;
              }
            }
            int64_t bad = 0, huge = 0;
            float first_huge = 0;
            for (const auto& p : m.positions)
              for (float x : p) {
                if (!std::isfinite(x)) {
                  ++bad;
                  break;
                }
                if (std::abs(x) > kMaxMeshCoordinate) {
                  if (huge++ == 0) first_huge = x;
                  break;
                }
              }
            if (bad) {
              out.push_back(who + ": mesh " + f.string() + ": " + std::to_string(bad) + " vertices have NaN or infinite coordinates");
              good = false;
            }
            if (huge) {
              std::ostringstream os;
              os << who << ": mesh " << f.string() << ": " << huge << " vertices have coordinates beyond +-"
                 << kMaxMeshCoordinate << " (mesh units), e.g. " << first_huge << "; expected a head of 10 to 100 cm";
              out.push_back(os.str());
              good = false;
            }
            if (good) c.meshes[static_cast<size_t>(i)] = std::move(m);
          } catch (const Error& e) {
            out.push_back(who + ": mesh " + f.string() + ": " + e.what());
          }
        }
      }
      for (const auto& [name, path] : s.maps)
        check_map(set.resolve(path), name, name, who, out, c.maps[static_cast<size_t>(i)]);
      for (const auto& [a, path] : s.C_alpha) {
        std::ostringstream key;
        key << "C_alpha." << a;
        check_map(set.resolve(path), key.str(), "C", who, out, c.maps[static_cast<size_t>(i)]);
      }
    } catch (const std::exception& e) {
      out.push_back(who + ": " + e.what());
    }
  });
  for (auto& v : per) c.problems.insert(c.problems.end(), v.begin(), v.end());

  // The set as a whole.
  size_t with_m = 0, with_split = 0, train = 0;
  for (const auto& s : set.subjects) {
    with_m += s.maps.count("M");
    with_split += !s.split.empty();
    train += s.split == "train";
  }
  const std::string manifest = (dir / "manifest.yaml").string();
  if (with_m != 0 && with_m != S)
    c.problems.push_back(manifest + ": M is given for " + std::to_string(with_m) + " of " + std::to_string(S) +
                         " subjects; give it for all (or none, to estimate it by ICA)");
  if (with_split != 0 && with_split != S)
    c.problems.push_back(manifest + ": split is given for " + std::to_string(with_split) + " of " + std::to_string(S) +
                         " subjects; give it for all (or none, for a seeded split)");
  else if (with_split == S && S > 0 && train == 0)
    c.problems.push_back(manifest + ": no subject has split: train (PCA and the statistics are fitted on the training split)");
  if (!c.problems.empty()) {
    c.meshes.clear();
  }
  return c;
}

std::string ScanSetCheck::summary() const {
  std::ostringstream os;
  os << "scan set " << set.root.string() << " (" << set.name << ")" << (set.synthetic ? ", synthetic" : "") << "\n";
  os << "template: " << set.tmpl.name << ", " << set.tmpl.mesh.num_vertices() << " vertices, "
     << set.tmpl.mesh.num_faces() << " faces\n";
  os << "subjects: " << set.subjects.size() << "\n";
  for (const auto& [label, names] : set.classes) {
    os << "classes " << label << ":";
    for (const auto& n : names) {
      int64_t count = 0;
      for (const auto& s : set.subjects)
        for (const auto& [l, v] : s.labels) count += (l == label && v == n);
      os << " " << n << " (" << count << ")";
    }
    os << "\n";
  }
  std::map<std::string, std::map<std::string, int64_t>> sizes;
  for (const auto& m : maps)
    for (const auto& [name, info] : m) {
      const std::string key = name.rfind("C_alpha", 0) == 0 ? "C_alpha" : name;  // one line for the family
      sizes[key][std::to_string(info.width) + "x" + std::to_string(info.height) + "x" + std::to_string(info.channels) +
                 " " + info.pixel_type]++;
    }
  for (const auto& [name, by] : sizes) {
    os << "maps " << name << ":";
    for (const auto& [k, n] : by) os << " " << k << " (" << n << ")";
    os << "\n";
  }
  if (!set.alphas.empty()) {
    os << "alphas:";
    for (double a : set.alphas) os << " " << a;
    os << "\n";
  }
  if (problems.empty()) {
    os << "valid\n";
  } else {
    os << problems.size() << " problem" << (problems.size() == 1 ? "" : "s") << ":\n";
    for (const auto& p : problems) os << "  - " << p << "\n";
  }
  return os.str();
}

}  // namespace hf::data
