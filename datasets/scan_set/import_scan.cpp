// `headforge import` (issue 5): one real scan -> a one-subject scan set (format in scan_set.h). Limits in
// docs/datasets.md: no registration, no part labels or landmarks of the scan's own.
#include "datasets/scan_set/import_scan.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <unordered_map>

#include "datasets/scan_set/scan_set.h"
#include "datasets/template/head_template.h"
#include "datasets/template/uv_raster.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"

namespace hf::data {

namespace fs = std::filesystem;

namespace {

uint32_t bits(float f) {
  f += 0.0f;  // -0 -> +0, so the two zeros weld
  uint32_t b;
  std::memcpy(&b, &f, sizeof b);
  return b;
}

struct Key3Hash {
  size_t operator()(const std::array<uint32_t, 3>& k) const {
    return (static_cast<size_t>(k[0]) * 0x9E3779B97F4A7C15ull) ^ (static_cast<size_t>(k[1]) * 0xC2B2AE3D27D4EB4Full) ^
           static_cast<size_t>(k[2]);
  }
};

std::string lower_ext(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

bool is_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

struct MapInput {
  const char* name;  // the manifest's map name, also the file stem
  const char* flag;  // the command-line flag
  fs::path path;
  std::vector<int64_t> channels;  // accepted channel counts
  const char* what;
};

// The map in the scan set: a PNG (or, for data maps, an EXR) is copied byte for byte; any other format (JPEG, TIFF)
// is decoded and written as a PNG of the same bit depth, so an 8-bit JPEG is re-encoded losslessly. C read from an
// EXR (linear light) is encoded to an 8-bit sRGB PNG.
fs::path store_map(const MapInput& m, const fs::path& root, const fs::path& folder) {
  const std::string ext = lower_ext(m.path);
  const bool colour = std::string(m.name) == "C";
  if (ext == ".png" || (!colour && ext == ".exr")) {
    (void)io::read_image(m.path);  // copied as it is, but decoded first: a truncated file must not be imported
    const fs::path rel = folder / (std::string(m.name) + ext);
    fs::copy_file(m.path, root / rel);
    return rel;
  }
  const fs::path rel = folder / (std::string(m.name) + ".png");
  const io::ImageInfo info = io::probe_image(m.path);
  io::ImageReadOptions ro;
  io::ImageWriteOptions wo;
  if (colour) {
    ro.file = ext == ".exr" ? io::ColorEncoding::linear : io::ColorEncoding::srgb;
    ro.tensor = wo.tensor = wo.file = io::ColorEncoding::srgb;
    wo.format = io::PixelFormat::uint8;
  } else {
    wo.format = info.pixel_type == "uint8" ? io::PixelFormat::uint8 : io::PixelFormat::uint16;
  }
  io::write_image(root / rel, io::read_image(m.path, ro), wo);
  return rel;
}

bool valid_id(const std::string& id) {
  if (id.empty() || id == "." || id == "..") return false;
  return std::all_of(id.begin(), id.end(), [](unsigned char c) { return std::isalnum(c) || c == '_' || c == '-' || c == '.'; });
}

}  // namespace

io::TriMesh weld_exact_positions(const io::TriMesh& mesh) {
  io::TriMesh out;
  std::unordered_map<std::array<uint32_t, 3>, int32_t, Key3Hash> index;
  std::vector<int32_t> remap(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const auto& p = mesh.positions[v];
    const auto [it, fresh] = index.try_emplace({bits(p[0]), bits(p[1]), bits(p[2])}, static_cast<int32_t>(out.positions.size()));
    if (fresh) out.positions.push_back(p);
    remap[v] = it->second;
  }
  out.faces.reserve(mesh.faces.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    std::array<int32_t, 3> tri;
    for (int k = 0; k < 3; ++k) tri[k] = remap[static_cast<size_t>(mesh.faces[f][k])];
    HF_CHECK(tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2], "weld: triangle ", f,
             " collapses (two of its corners have the same position)");
    out.faces.push_back(tri);
  }
  std::unordered_map<uint64_t, int32_t> uv_index;  // bit pattern of (u, v) -> new index, in order of first use
  for (const auto& tri : mesh.face_uvs) {
    std::array<int32_t, 3> t;
    for (int k = 0; k < 3; ++k) {
      const auto& uv = mesh.uvs[static_cast<size_t>(tri[k])];
      uint32_t bu, bv;
      std::memcpy(&bu, &uv[0], 4);
      std::memcpy(&bv, &uv[1], 4);
      const auto [it, fresh] = uv_index.try_emplace((static_cast<uint64_t>(bu) << 32) | bv, static_cast<int32_t>(out.uvs.size()));
      if (fresh) out.uvs.push_back(uv);
      t[k] = it->second;
    }
    out.face_uvs.push_back(t);
  }
  out.source_face = mesh.source_face;
  return out;
}

ImportResult import_scan(const ImportOptions& opt) {
  std::vector<std::string> problems;
  auto problem = [&](auto&&... parts) { problems.push_back(detail::concat(parts...)); };

  // The output folder: new, in an existing folder.
  std::error_code ec;
  const fs::path out = opt.out.has_filename() ? opt.out : opt.out.parent_path();
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (out.empty()) problem("--out: expected the scan-set folder to create");
  else if (fs::exists(out, ec)) problem("--out '", out.string(), "': already exists (expected a new folder; remove it first)");
  else if (!fs::is_directory(parent, ec)) problem("--out '", out.string(), "': its folder '", parent.string(), "' does not exist");

  // --scale: the factor from the mesh's units to cm.
  double scale = 1.0;
  bool scale_ok = true;
  if (!opt.scale.empty()) {
    char* end = nullptr;
    scale = std::strtod(opt.scale.c_str(), &end);
    scale_ok = end && *end == '\0' && std::isfinite(scale) && scale > 0;
    if (!scale_ok) problem("--scale '", opt.scale, "': expected a positive number (the factor from the mesh's units to cm)");
  }

  // The mesh: readable, with one UV atlas in [0, 1], of a head's size in cm.
  io::TriMesh mesh;
  bool mesh_ok = false;
  if (opt.mesh.empty()) {
    problem("--mesh: expected the scan's mesh (an OBJ or PLY with UVs)");
  } else if (!is_file(opt.mesh)) {
    problem("--mesh '", opt.mesh.string(), "': no such file (expected an OBJ or PLY mesh with UVs)");
  } else {
    try {
      mesh = io::read_mesh(opt.mesh);
      mesh_ok = true;
    } catch (const Error& e) {
      problem("--mesh: ", e.what());
    }
  }
  if (mesh_ok && !mesh.has_uvs()) {
    problem("--mesh '", opt.mesh.string(), "': the mesh has no UVs (expected texture coordinates: the maps are looked up by them)");
    mesh_ok = false;
  }
  if (mesh_ok) {
    for (size_t i = 0; i < mesh.uvs.size(); ++i) {
      const auto& uv = mesh.uvs[i];
      if (!(uv[0] >= 0.f && uv[0] <= 1.f && uv[1] >= 0.f && uv[1] <= 1.f)) {
        problem("--mesh '", opt.mesh.string(), "': UV ", i, " = (", uv[0], ", ", uv[1], ") lies outside [0, 1] (expected one UV atlas in the unit square)");
        break;
      }
    }
  }
  if (mesh_ok && scale_ok) {
    std::array<float, 3> lo = mesh.positions[0], hi = mesh.positions[0];
    for (const auto& p : mesh.positions)
      for (int d = 0; d < 3; ++d) lo[d] = std::min(lo[d], p[d]), hi[d] = std::max(hi[d], p[d]);
    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
    const double cm = extent * scale;
    if (!(cm >= kHeadExtentMinCm && cm <= kHeadExtentMaxCm)) {
      if (opt.scale.empty())
        problem("--mesh '", opt.mesh.string(), "': spans ", extent, " units along its largest side; a head in cm spans ",
                kHeadExtentMinCm, " to ", kHeadExtentMaxCm, ", so the mesh is not in cm: give --scale (the factor from its units to cm)");
      else
        problem("--scale ", opt.scale, ": the mesh would span ", cm, " cm along its largest side (", extent,
                " units); expected ", kHeadExtentMinCm, " to ", kHeadExtentMaxCm, " cm for a head");
    }
  }

  // The maps: readable, square (the atlas is the unit square), with the channels each map has.
  std::vector<MapInput> maps = {{"C", "--C", opt.C, {3}, "the reflectance map (sRGB RGB)"},
                                {"S", "--S", opt.S, {1, 3}, "the specular map (1 or 3 channels)"},
                                {"N", "--N", opt.N, {3}, "the tangent-space normal map (RGB)"},
                                {"displacement", "--displacement", opt.displacement, {1, 3}, "the displacement map (1 or 3 channels)"}};
  // The scan-set format (scan_set.h) requires C, S and N for every subject.
  if (opt.C.empty()) problem("--C: expected the reflectance map (sRGB RGB image)");
  if (opt.S.empty()) problem("--S: expected the specular map (a scan set needs C, S and N for every subject)");
  if (opt.N.empty()) problem("--N: expected the tangent-space normal map (a scan set needs C, S and N for every subject)");
  for (const MapInput& m : maps) {
    if (m.path.empty()) continue;
    if (!is_file(m.path)) {
      problem(m.flag, " '", m.path.string(), "': no such file (expected ", m.what, ")");
      continue;
    }
    try {
      const io::ImageInfo info = io::probe_image(m.path);
      if (info.width != info.height)
        problem(m.flag, " '", m.path.string(), "': is ", info.width, "x", info.height,
                "; expected a square map (the template's UV atlas is the unit square)");
      if (std::find(m.channels.begin(), m.channels.end(), info.channels) == m.channels.end())
        problem(m.flag, " '", m.path.string(), "': has ", info.channels, " channels; expected ", m.what);
    } catch (const Error& e) {
      problem(m.flag, ": ", e.what());
    }
  }

  const std::string name = opt.name.empty() ? opt.mesh.stem().string() : opt.name;
  const std::string id = opt.id.empty() ? name : opt.id;
  if (name.empty()) problem("--name: expected a template name");
  if (!valid_id(id))
    problem("--id '", id, "': expected letters, digits, '_', '-' or '.' (it names the subject's folder)");

  if (!problems.empty()) {
    std::string msg = detail::concat("import: ", problems.size(), problems.size() == 1 ? " problem" : " problems", ", nothing written:");
    for (const std::string& p : problems) msg += "\n  " + p;
    HF_FAIL(msg);
  }

  // The template: the welded scan in cm; no parts of its own (rest_of_head), no landmarks, skin = the UV coverage.
  ImportResult result;
  result.file_vertices = mesh.num_vertices();
  result.scale = scale;
  HeadTemplate t;
  t.name = name;
  t.mesh = weld_exact_positions(mesh);
  for (auto& p : t.mesh.positions)
    for (float& c : p) c = static_cast<float>(static_cast<double>(c) * scale);
  result.welded_vertices = t.mesh.num_vertices();
  result.triangles = t.mesh.num_faces();
  const int32_t rest = part_index("rest_of_head");
  t.vertex_part.assign(static_cast<size_t>(t.mesh.num_vertices()), rest);
  const io::ImageInfo c_info = io::probe_image(opt.C);
  const int64_t res = std::clamp<int64_t>(c_info.width, 64, 1024);
  const UvRaster raster = rasterize_uv(t.mesh, res, res);
  result.uv_overlap_texels = raster.overlapping_texels;
  result.mask_res = res;
  t.masks = Tensor::zeros({static_cast<int64_t>(mask_names().size()), res, res}, DType::u8);
  const Tensor skin = coverage_mask(raster);
  std::memcpy(t.masks.data<uint8_t>(), skin.data<uint8_t>(), static_cast<size_t>(res * res));
  t.attribution = opt.attribution;
  validate_template(t, "imported template '" + name + "'");

  // Build beside the target, rename at the end: a failure leaves nothing.
  const fs::path tmp = parent / ("." + out.filename().string() + ".import-" + std::to_string(::getpid()));
  fs::remove_all(tmp, ec);
  try {
    fs::create_directories(tmp);
    ScanSet set;
    set.root = tmp;
    set.name = name;
    set.units = "cm";
    set.synthetic = false;
    set.attribution = opt.attribution;
    set.tmpl = std::move(t);
    write_template_files(tmp, set);
    SubjectRecord s;
    s.id = id;
    const fs::path folder = fs::path("subjects") / id;
    fs::create_directories(tmp / folder);
    s.mesh = folder / "mesh.obj";
    io::write_obj(tmp / s.mesh, set.tmpl.mesh);
    for (const MapInput& m : maps)
      if (!m.path.empty()) s.maps[m.name] = store_map(m, tmp, folder);
    set.subjects.push_back(std::move(s));
    write_manifest(tmp, set);
    fs::rename(tmp, out);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  return result;
}

}  // namespace hf::data
