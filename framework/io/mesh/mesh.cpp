// Mesh I/O: OpenMesh reads OBJ/PLY (topology, per-halfedge UVs); we flatten, check and write. Rules in mesh.h.
#include "framework/io/mesh/mesh.h"

#include <unistd.h>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <atomic>
#include <bit>
#include <cctype>
#include <charconv>
#include <cstring>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <system_error>
#include <unordered_map>

#include "framework/core/error.h"
#include "framework/core/unwritable.h"

namespace hf::io {
namespace fs = std::filesystem;

namespace {

using OMesh = OpenMesh::PolyMesh_ArrayKernelT<>;

std::string quoted(const fs::path& p) { return detail::concat("'", p.string(), "'"); }

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

// OpenMesh's omerr/omlog/omout go to one process-wide router: into the active capture while read_mesh runs, to
// std::cerr / std::cout otherwise, as OpenMesh would. The router is installed once, because mostream::disconnect
// does not free its target (connecting and disconnecting per read would leak).
class LogRouter : public std::streambuf {
 public:
  explicit LogRouter(std::ostream* fallback) : fallback_(fallback) {}  // nullptr: drop
  void capture_into(std::string* text) { capture_ = text; }  // under openmesh_mutex()

 protected:
  int_type overflow(int_type ch) override {
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      const char c = traits_type::to_char_type(ch);
      xsputn(&c, 1);
    }
    return traits_type::not_eof(ch);
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (capture_) capture_->append(s, static_cast<size_t>(n));
    else if (fallback_) fallback_->write(s, n);
    return n;
  }

 private:
  std::ostream* fallback_;
  std::string* capture_ = nullptr;
};

struct LogRouters {
  LogRouter* bufs[3];
  std::ostream* streams[3];
};

OpenMesh::mostream& openmesh_stream(int i) { return i == 0 ? omerr() : i == 1 ? omlog() : omout(); }

// Installed on first use; never destroyed (OpenMesh's static streams may flush into them at exit).
LogRouters& log_routers() {
  static LogRouters* r = [] {
    auto* routers = new LogRouters;
    for (int i = 0; i < 3; ++i) {
      OpenMesh::mostream& s = openmesh_stream(i);
      const bool to_cerr = s.disconnect(std::cerr);
      const bool to_cout = s.disconnect(std::cout);
      routers->bufs[i] = new LogRouter(to_cerr ? &std::cerr : to_cout ? &std::cout : nullptr);
      routers->streams[i] = new std::ostream(routers->bufs[i]);
      s.connect(*routers->streams[i]);
    }
    return routers;
  }();
  return *r;
}

// Collects what OpenMesh logs for the guard's lifetime; hold openmesh_mutex() around it.
class CaptureOpenMeshLog {
 public:
  CaptureOpenMeshLog() : routers_(log_routers()) {
    for (int i = 0; i < 3; ++i) {
      enabled_[i] = openmesh_stream(i).is_enabled();
      openmesh_stream(i).enable();
      routers_.bufs[i]->capture_into(&text_);
    }
  }
  ~CaptureOpenMeshLog() {
    for (int i = 0; i < 3; ++i) {
      openmesh_stream(i).flush();
      routers_.bufs[i]->capture_into(nullptr);
      if (!enabled_[i]) openmesh_stream(i).disable();
    }
  }
  // The captured lines joined into one, or "" when OpenMesh said nothing.
  std::string text() {
    for (int i = 0; i < 3; ++i) openmesh_stream(i).flush();
    std::string out;
    std::istringstream lines(text_);
    for (std::string line; std::getline(lines, line);) {
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      if (line.empty()) continue;
      if (!out.empty()) out += "; ";
      out += line;
      if (out.size() > 400) return out.substr(0, 400) + "...";
    }
    return out;
  }

 private:
  LogRouters& routers_;
  std::string text_;
  bool enabled_[3] = {};
};

// OpenMesh's streams and readers are process-wide; one reader at a time.
std::mutex& openmesh_mutex() {
  static std::mutex m;
  return m;
}

constexpr int kMaxPlyHeaderLines = 1000;

struct ElementCounts {
  int64_t vertices = 0, faces = 0;
};

// OpenMesh's OBJ reader sets a face corner's UV on the vertex it names before checking that the vertex exists: an
// index beyond the vertices read so far wrote out of bounds (found by fuzz_mesh). Each corner's vertex index
// (v, v/vt, v/vt/vn, v//vn) must name one of the `vertices` parsed before the line (of `vertex_lines` vertex lines).
// A negative index counts back from the vertex lines, as OpenMesh counts it, not from the vertices it parsed: -1
// after a line it dropped named a vertex beyond the last one (fuzz_mesh, second round).
void check_obj_face(const fs::path& path, const std::string& corners, int64_t number, int64_t vertices,
                    int64_t vertex_lines) {
  std::istringstream ls(corners);
  std::string corner;
  while (ls >> corner) {
    const std::string index = corner.substr(0, corner.find('/'));
    int64_t v = 0;
    const auto [end, ec] = std::from_chars(index.data(), index.data() + index.size(), v);
    const bool number_ok = ec == std::errc() && end == index.data() + index.size() && !index.empty();
    if (number_ok && v < 0) v += vertex_lines + 1;
    if (number_ok && v >= 1 && v <= vertices) continue;
    const std::string unparsed =
        vertex_lines > vertices
            ? detail::concat(" (OpenMesh could not parse ", vertex_lines - vertices, " vertex lines before it: a "
                             "coordinate that is not a finite number (nan, inf, text) or missing)")
            : std::string();
    HF_FAIL("read_mesh: ", quoted(path), ": line ", number, ": face corner '", corner, "' does not name one of the ",
            vertices, " vertices read before it", unparsed);
  }
}

// OpenMesh's PLY reader loops for ever on a header line it cannot parse (an element count that is not a number, found
// by fuzz_mesh): each line must be one of PLY's, with counts and types it reads.
void check_ply_header_line(const fs::path& path, const std::string& line, int number) {
  static const std::set<std::string> types = {"char",  "uchar",  "short",   "ushort",  "int",     "uint",
                                              "float", "double", "int8",    "uint8",   "int16",   "uint16",
                                              "int32", "uint32", "float32", "float64"};
  std::istringstream ls(line);
  std::string word, a, b, c, rest;
  ls >> word;
  bool ok = word == "comment" || word == "obj_info";
  if (word == "format") {  // a format OpenMesh does not know made it loop for ever too
    ok = ls >> a >> b && (a == "ascii" || a == "binary_little_endian" || a == "binary_big_endian") && b == "1.0" &&
         !(ls >> rest);
  } else if (word == "element") {
    int64_t count = -1;
    ok = ls >> a >> count && count >= 0 && !(ls >> rest);
  } else if (word == "property") {
    ok = static_cast<bool>(ls >> a >> b);
    if (ok && a == "list") ok = ls >> c >> rest && types.count(b) && types.count(c) && !(ls >> rest);
    else ok = ok && types.count(a) && !(ls >> rest);
  }
  HF_CHECK(ok, "read_mesh: ", quoted(path), ": line ", number, " of the PLY header is not 'element NAME COUNT', "
           "'property TYPE NAME', 'property list TYPE TYPE NAME', "
           "'format ascii|binary_little_endian|binary_big_endian 1.0', 'comment' or 'end_header'");
}

// How many vertices and faces the file declares, to catch what OpenMesh did silently (duplicated or dropped).
ElementCounts count_elements(const fs::path& path, bool obj) {
  std::ifstream in(path, std::ios::binary);
  HF_CHECK(in, "read_mesh: ", quoted(path), ": cannot open it");
  ElementCounts n;
  std::string line;
  if (obj) {
    int64_t parsed = 0;  // vertex lines OpenMesh reads (three numbers); face indices count these
    for (int64_t number = 1; std::getline(in, line); ++number) {
      // The keyword as OpenMesh reads it: the first word, after any white space (form feeds and \r included).
      std::istringstream ls(line);
      std::string key;
      if (!(ls >> key)) continue;
      if (key == "v") {
        ++n.vertices;
        float x, y, z;
        if (ls >> x >> y >> z) ++parsed;
      } else if (key == "f") {
        ++n.faces;
        std::string corners;
        std::getline(ls, corners);
        check_obj_face(path, corners, number, parsed, n.vertices);
      }
    }
    return n;
  }
  // PLY: the ASCII header lists "element vertex N" and "element face N".
  bool ended = false, magic = false, element = false;
  for (int lines = 0; std::getline(in, line) && lines < kMaxPlyHeaderLines; ++lines) {
    std::istringstream ls(line);
    std::string word, name;
    int64_t count = 0;
    ls >> word;
    if (lines == 0) {
      magic = word == "ply" || word == "PLY";  // OpenMesh takes both (fuzz_mesh: a spoilt header after "PLY", SEGV)
      if (!magic) break;  // OpenMesh refuses it
      continue;
    }
    if (word == "end_header") {
      ended = true;
      break;
    }
    check_ply_header_line(path, line, lines + 1);
    // OpenMesh's PLY reader wrote through a null element for a property before any element (fuzz_mesh: SEGV).
    HF_CHECK(word != "property" || element, "read_mesh: ", quoted(path), ": line ", lines + 1,
             " of the PLY header is a property before any 'element' line");
    element = element || word == "element";
    if (word == "element" && ls >> name >> count) {
      if (name == "vertex") n.vertices = count;
      else if (name == "face") n.faces = count;
    }
  }
  // OpenMesh's PLY reader loops for ever on a header without its end (found by fuzz_mesh); without the "ply" magic
  // it refuses the file itself.
  HF_CHECK(ended || !magic, "read_mesh: ", quoted(path), ": the PLY header has no 'end_header' line in its first ",
           kMaxPlyHeaderLines, " lines");
  return n;
}

fs::path temp_sibling(const fs::path& target) {
  static std::atomic<uint64_t> counter{0};
  const std::string name =
      detail::concat(".", target.filename().string(), ".tmp-", ::getpid(), "-", counter.fetch_add(1));
  return target.parent_path() / name;
}

// Writes `bytes` to a temporary sibling of `path` and renames it over `path`.
void write_atomically(const fs::path& path, const std::string& bytes, const char* op) {
  std::error_code ec;
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  HF_CHECK(fs::is_directory(folder, ec), op, ": ", quoted(path), ": the folder ", quoted(folder), " does not exist");
  const fs::path tmp = temp_sibling(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      const std::string message =
          with_write_reason(detail::concat(op, ": ", quoted(path), ": cannot write the temporary file ", quoted(tmp)), folder);
      fs::remove(tmp, ec);
      HF_FAIL(message);
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    HF_FAIL(op, ": ", quoted(path), ": cannot rename the temporary file over it (", ec.message(), ")");
  }
}

// Shortest text that reads back as the same float.
void append_float(std::string& s, float v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

template <typename T>
void append_bytes(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  s.append(b, sizeof(T));
}

bool uvs_per_vertex(const TriMesh& m) {
  return m.has_uvs() && m.uvs.size() == m.positions.size() && m.face_uvs == m.faces;
}

}  // namespace

TriMesh read_mesh(const fs::path& path) {
  std::error_code ec;
  HF_CHECK(fs::exists(path, ec), "read_mesh: ", quoted(path), ": no such file");
  HF_CHECK(fs::is_regular_file(path, ec), "read_mesh: ", quoted(path), ": not a regular file");
  const std::string ext = lower_extension(path);
  HF_CHECK(ext == ".obj" || ext == ".ply", "read_mesh: ", quoted(path),
           ": unsupported extension (expected .obj or .ply)");
  const ElementCounts declared = count_elements(path, ext == ".obj");

  OMesh m;
  m.request_halfedge_texcoords2D();  // OBJ `f v/vt`: one UV per face corner, seams included
  m.request_vertex_texcoords2D();    // PLY vertex UVs
  OpenMesh::IO::Options opt;
  opt += OpenMesh::IO::Options::FaceTexCoord;
  opt += OpenMesh::IO::Options::VertexTexCoord;
  std::string log;
  bool ok = false;
  {
    std::lock_guard<std::mutex> lock(openmesh_mutex());
    CaptureOpenMeshLog capture;
    ok = OpenMesh::IO::read_mesh(m, path.string(), opt);
    log = capture.text();
  }
  const std::string note = log.empty() ? std::string() : detail::concat(" (OpenMesh: ", log, ")");
  HF_CHECK(ok, "read_mesh: ", quoted(path), ": cannot read it as a mesh", note);
  const int64_t built_v = static_cast<int64_t>(m.n_vertices()), built_f = static_cast<int64_t>(m.n_faces());
  if (built_v != declared.vertices || built_f != declared.faces) {
    // Which of OpenMesh's silent repairs happened, in the file's terms.
    const char* why = built_v > declared.vertices
                          ? "non-manifold faces, which OpenMesh adds on duplicated vertices"
                      : built_v < declared.vertices
                          ? "vertex lines OpenMesh could not parse: a coordinate that is not a finite number (nan, inf, "
                            "text) or missing"
                      : built_f < declared.faces
                          ? "faces OpenMesh dropped: a non-manifold edge or vertex, a repeated or invalid vertex index"
                          : "element lines OpenMesh could not parse";
    HF_FAIL("read_mesh: ", quoted(path), ": the file declares ", declared.vertices, " vertices and ", declared.faces,
            " faces, OpenMesh built ", built_v, " and ", built_f, " (", why, ")", note);
  }
  HF_CHECK(m.n_faces() > 0, "read_mesh: ", quoted(path), ": expected a mesh with faces, found ", m.n_vertices(),
           " vertices and no faces", note);

  TriMesh out;
  out.positions.reserve(m.n_vertices());
  for (auto vh : m.vertices()) {
    const auto& p = m.point(vh);
    out.positions.push_back({p[0], p[1], p[2]});
  }
  const bool corner_uvs = opt.face_has_texcoord();
  const bool vertex_uvs = !corner_uvs && opt.vertex_has_texcoord();
  if (vertex_uvs) {
    out.uvs.reserve(m.n_vertices());
    for (auto vh : m.vertices()) {
      const auto& t = m.texcoord2D(vh);
      out.uvs.push_back({t[0], t[1]});
    }
  }
  std::unordered_map<uint64_t, int32_t> uv_index;  // bit pattern of (u, v) -> index in out.uvs
  std::vector<int32_t> vs, ts;
  for (auto fh : m.faces()) {
    vs.clear();
    ts.clear();
    // halfedge_handle(f) ends at the face's first corner as the file lists it; the loop keeps the file's order.
    const auto first = m.halfedge_handle(fh);
    auto he = first;
    do {
      vs.push_back(m.to_vertex_handle(he).idx());
      if (corner_uvs) {
        const auto& t = m.texcoord2D(he);
        const uint64_t key = (static_cast<uint64_t>(std::bit_cast<uint32_t>(t[0])) << 32) |
                             std::bit_cast<uint32_t>(t[1]);
        auto [it, fresh] = uv_index.try_emplace(key, static_cast<int32_t>(out.uvs.size()));
        if (fresh) out.uvs.push_back({t[0], t[1]});
        ts.push_back(it->second);
      }
      he = m.next_halfedge_handle(he);
    } while (he != first);
    for (size_t k = 1; k + 1 < vs.size(); ++k) {
      out.faces.push_back({vs[0], vs[k], vs[k + 1]});
      if (corner_uvs) out.face_uvs.push_back({ts[0], ts[k], ts[k + 1]});
      out.source_face.push_back(fh.idx());
    }
  }
  if (vertex_uvs) out.face_uvs = out.faces;
  if (corner_uvs) {
    // No seams (every vertex used, each with one UV): store the UVs per vertex, as a PLY would.
    std::vector<int32_t> uv_of(out.positions.size(), -1);
    bool per_vertex = true;
    for (size_t f = 0; f < out.faces.size() && per_vertex; ++f)
      for (int k = 0; k < 3; ++k) {
        int32_t& u = uv_of[static_cast<size_t>(out.faces[f][k])];
        per_vertex = per_vertex && (u < 0 || u == out.face_uvs[f][k]);
        u = out.face_uvs[f][k];
      }
    for (int32_t u : uv_of) per_vertex = per_vertex && u >= 0;
    if (per_vertex) {
      std::vector<std::array<float, 2>> uvs(out.positions.size());
      for (size_t v = 0; v < uvs.size(); ++v) uvs[v] = out.uvs[static_cast<size_t>(uv_of[v])];
      out.uvs = std::move(uvs);
      out.face_uvs = out.faces;
    }
  }
  return out;
}

void validate_mesh(const TriMesh& mesh, const std::string& what) {
  const int64_t v = mesh.num_vertices(), t = static_cast<int64_t>(mesh.uvs.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int32_t i : mesh.faces[f])
      HF_CHECK(i >= 0 && i < v, what, ": face ", f, " names vertex ", i, ", expected an index in [0, ", v, ")");
  HF_CHECK(mesh.face_uvs.empty() || mesh.face_uvs.size() == mesh.faces.size(), what, ": face_uvs has ",
           mesh.face_uvs.size(), " triangles, expected ", mesh.faces.size(), " (one per face) or none");
  for (size_t f = 0; f < mesh.face_uvs.size(); ++f)
    for (int32_t i : mesh.face_uvs[f])
      HF_CHECK(i >= 0 && i < t, what, ": face ", f, " names UV ", i, ", expected an index in [0, ", t, ")");
}

void write_obj(const fs::path& path, const TriMesh& mesh, const std::string& mtllib) {
  validate_mesh(mesh, detail::concat("write_obj: ", quoted(path)));
  std::string s;
  s.reserve(static_cast<size_t>(mesh.num_vertices()) * 40 + mesh.uvs.size() * 28 + mesh.faces.size() * 40);
  s += "# written by headforge: ";
  s += detail::concat(mesh.num_vertices(), " vertices, ", mesh.uvs.size(), " UVs, ", mesh.num_faces(), " triangles\n");
  if (!mtllib.empty()) s += detail::concat("mtllib ", mtllib, "\n");
  for (const auto& p : mesh.positions) {
    s += "v ";
    append_float(s, p[0]);
    s += ' ';
    append_float(s, p[1]);
    s += ' ';
    append_float(s, p[2]);
    s += '\n';
  }
  for (const auto& t : mesh.uvs) {
    s += "vt ";
    append_float(s, t[0]);
    s += ' ';
    append_float(s, t[1]);
    s += '\n';
  }
  if (!mtllib.empty()) s += "usemtl material\n";
  const bool uv = mesh.has_uvs();
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    s += 'f';
    for (int k = 0; k < 3; ++k) {
      s += ' ';
      s += std::to_string(mesh.faces[f][k] + 1);
      if (uv) {
        s += '/';
        s += std::to_string(mesh.face_uvs[f][k] + 1);
      }
    }
    s += '\n';
  }
  write_atomically(path, s, "write_obj");
}

void write_ply(const fs::path& path, const TriMesh& mesh) {
  static_assert(std::endian::native == std::endian::little, "write_ply writes host-order floats as little-endian");
  validate_mesh(mesh, detail::concat("write_ply: ", quoted(path)));
  const bool uv = uvs_per_vertex(mesh);
  HF_CHECK(!mesh.has_uvs() || uv, "write_ply: ", quoted(path), ": the mesh has ", mesh.uvs.size(), " UVs for ",
           mesh.num_vertices(), " vertices (UV seams); PLY stores one UV per vertex, write an OBJ instead");
  std::string s = detail::concat("ply\nformat binary_little_endian 1.0\ncomment written by headforge\nelement vertex ",
                                 mesh.num_vertices(), "\nproperty float x\nproperty float y\nproperty float z\n");
  if (uv) s += "property float u\nproperty float v\n";
  s += detail::concat("element face ", mesh.num_faces(), "\nproperty list uchar int vertex_indices\nend_header\n");
  for (size_t i = 0; i < mesh.positions.size(); ++i) {
    for (float c : mesh.positions[i]) append_bytes(s, c);
    if (uv) {
      append_bytes(s, mesh.uvs[i][0]);
      append_bytes(s, mesh.uvs[i][1]);
    }
  }
  for (const auto& f : mesh.faces) {
    append_bytes(s, static_cast<uint8_t>(3));
    for (int32_t i : f) append_bytes(s, i);
  }
  write_atomically(path, s, "write_ply");
}

std::string topology_mismatch(const TriMesh& mesh, const TriMesh& tmpl) {
  std::ostringstream os;
  if (mesh.num_vertices() != tmpl.num_vertices()) {
    os << "vertex count differs: the mesh has " << mesh.num_vertices() << ", the template " << tmpl.num_vertices();
    return os.str();
  }
  if (mesh.num_faces() != tmpl.num_faces()) {
    os << "face count differs: the mesh has " << mesh.num_faces() << ", the template " << tmpl.num_faces();
    return os.str();
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& a = mesh.faces[f];
    const auto& b = tmpl.faces[f];
    if (a != b) {
      os << "face " << f << " differs: the mesh has vertices (" << a[0] << ", " << a[1] << ", " << a[2]
         << "), the template (" << b[0] << ", " << b[1] << ", " << b[2] << ")";
      return os.str();
    }
  }
  return "";
}

void check_same_topology(const TriMesh& mesh, const TriMesh& tmpl, const std::string& what) {
  const std::string m = topology_mismatch(mesh, tmpl);
  HF_CHECK(m.empty(), what, " does not match the template's topology: ", m);
}

Tensor positions_tensor(const TriMesh& mesh) {
  std::vector<float> v;
  v.reserve(mesh.positions.size() * 3);
  for (const auto& p : mesh.positions) v.insert(v.end(), p.begin(), p.end());
  return Tensor::from_vector(v, {mesh.num_vertices(), 3});
}

Tensor uvs_tensor(const TriMesh& mesh) {
  std::vector<float> v;
  v.reserve(mesh.uvs.size() * 2);
  for (const auto& t : mesh.uvs) v.insert(v.end(), t.begin(), t.end());
  return Tensor::from_vector(v, {static_cast<int64_t>(mesh.uvs.size()), 2});
}

namespace {
Tensor index_triples(const std::vector<std::array<int32_t, 3>>& tri) {
  std::vector<int64_t> v;
  v.reserve(tri.size() * 3);
  for (const auto& t : tri) v.insert(v.end(), t.begin(), t.end());
  return Tensor::from_vector(v, {static_cast<int64_t>(tri.size()), 3});
}
}  // namespace

Tensor faces_tensor(const TriMesh& mesh) { return index_triples(mesh.faces); }
Tensor face_uvs_tensor(const TriMesh& mesh) { return index_triples(mesh.face_uvs); }

}  // namespace hf::io
