// Mesh I/O: OBJ with UV seams, vertex order kept on write, PLY, topology checks, bad input, the shared meshes.
#include "framework/io/mesh/mesh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <unistd.h>

#include "framework/core/error.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::io {
namespace {
namespace fs = std::filesystem;

class MeshIO : public test::TempDirTest {
 protected:
  fs::path write_text(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
};

void expect_error(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected an hf::Error containing '" << parts.front() << "'";
  } catch (const Error& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << "\n  lacks: " << p;
  }
}

// The unit cube, 8 corners, unfolded into a cross: 14 UVs, so corners on the cut carry two or three UVs.
// Quads are (vertex, vt) pairs, 0-based, counter-clockwise seen from outside.
const float kCubeV[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
const int kCubeQuads[6][4][2] = {
    {{0, 0}, {1, 1}, {5, 6}, {4, 5}},     // front: strip columns 0-1
    {{1, 1}, {2, 2}, {6, 7}, {5, 6}},     // right
    {{2, 2}, {3, 3}, {7, 8}, {6, 7}},     // back
    {{0, 4}, {4, 9}, {7, 8}, {3, 3}},     // left: closes the strip at column 4 (the seam)
    {{4, 5}, {5, 6}, {6, 10}, {7, 11}},   // top, above the front
    {{0, 0}, {3, 12}, {2, 13}, {1, 1}}};  // bottom, below the front
std::array<float, 2> cube_vt(int i) {
  if (i < 5) return {static_cast<float>(i) / 4, 1.0f / 3};
  if (i < 10) return {static_cast<float>(i - 5) / 4, 2.0f / 3};
  const float extra[4][2] = {{0.25f, 1}, {0, 1}, {0, 0}, {0.25f, 0}};
  return {extra[i - 10][0], extra[i - 10][1]};
}

std::string cube_obj() {
  std::ostringstream os;
  os.precision(9);  // floats read back exactly
  os << "# cube with seams\n";
  for (const auto& v : kCubeV) os << "v " << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (int i = 0; i < 14; ++i) os << "vt " << cube_vt(i)[0] << " " << cube_vt(i)[1] << "\n";
  for (const auto& q : kCubeQuads) {
    os << "f";
    for (const auto& c : q) os << " " << c[0] + 1 << "/" << c[1] + 1;
    os << "\n";
  }
  return os.str();
}

TriMesh two_triangles() {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

TEST_F(MeshIO, ObjWithUvSeamsKeepsOneVertexPerPosition) {
  const TriMesh m = read_mesh(write_text("cube.obj", cube_obj()));
  EXPECT_EQ(m.num_vertices(), 8);
  EXPECT_EQ(m.num_faces(), 12);  // 6 quads, fan-triangulated
  ASSERT_EQ(m.uvs.size(), 14u);
  ASSERT_EQ(m.face_uvs.size(), 12u);
  ASSERT_EQ(m.source_face.size(), 12u);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.positions[i][k], kCubeV[i][k]);
  // Quad (a, b, c, d) -> (a, b, c), (a, c, d), each corner with the UV its vt line gave.
  for (int q = 0; q < 6; ++q) {
    const int fan[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (int t = 0; t < 2; ++t) {
      const int tri = 2 * q + t;
      EXPECT_EQ(m.source_face[tri], q);
      for (int k = 0; k < 3; ++k) {
        const auto& corner = kCubeQuads[q][fan[t][k]];
        EXPECT_EQ(m.faces[tri][k], corner[0]) << "triangle " << tri;
        EXPECT_EQ(m.uvs[m.face_uvs[tri][k]], cube_vt(corner[1])) << "triangle " << tri << " corner " << k;
      }
    }
  }
  std::set<int32_t> uvs_of_vertex0;
  for (int t = 0; t < 12; ++t)
    for (int k = 0; k < 3; ++k)
      if (m.faces[t][k] == 0) uvs_of_vertex0.insert(m.face_uvs[t][k]);
  EXPECT_EQ(uvs_of_vertex0.size(), 2u);  // vertex 0 sits on the seam
  EXPECT_EQ(positions_tensor(m).shape(), (Shape{8, 3}));
  EXPECT_EQ(faces_tensor(m).dtype(), DType::i64);
  EXPECT_EQ(face_uvs_tensor(m).shape(), (Shape{12, 3}));
  EXPECT_EQ(uvs_tensor(m).shape(), (Shape{14, 2}));
  EXPECT_EQ(faces_tensor(m).to_vector<int64_t>()[5], m.faces[1][2]);
}

TEST_F(MeshIO, ObjWriteKeepsVertexOrderAndReadsBackEqual) {
  const TriMesh cube = read_mesh(write_text("cube.obj", cube_obj()));
  write_obj(dir_ / "out.obj", cube);
  const TriMesh back = read_mesh(dir_ / "out.obj");
  EXPECT_EQ(back.positions, cube.positions);
  EXPECT_EQ(back.faces, cube.faces);
  EXPECT_EQ(back.uvs, cube.uvs);
  EXPECT_EQ(back.face_uvs, cube.face_uvs);
  EXPECT_EQ(topology_mismatch(back, cube), "");

  // Vertices in an order no face traversal would produce, one of them unused, values needing full float precision.
  TriMesh odd;
  odd.positions = {{0.1f, -2.5e-7f, 3.3333333f}, {7, 8, 9}, {1e6f, 0.7f, -0.3f}, {0, 0, 1}, {2, 2, 2}};
  odd.faces = {{3, 0, 2}, {2, 0, 4}};
  odd.uvs = {{0.5f, 0.25f}, {0.1f, 0.9f}, {1, 1}};
  odd.face_uvs = {{2, 1, 0}, {0, 1, 2}};
  write_obj(dir_ / "odd.obj", odd, "odd.mtl");
  const TriMesh got = read_mesh(dir_ / "odd.obj");
  EXPECT_EQ(got.positions, odd.positions);
  EXPECT_EQ(got.faces, odd.faces);
  for (size_t t = 0; t < odd.faces.size(); ++t)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(got.uvs[got.face_uvs[t][k]], odd.uvs[odd.face_uvs[t][k]]);
  // Seamless OBJ with vt lines in another order than v: UVs come back per vertex.
  const TriMesh flat = read_mesh(write_text("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.5 0.5\nvt 0 0\nvt 1 0\n"
                                                       "f 1/2 2/3 3/1\n"));
  EXPECT_EQ(flat.uvs, (std::vector<std::array<float, 2>>{{0, 0}, {1, 0}, {0.5f, 0.5f}}));
  EXPECT_EQ(flat.face_uvs, flat.faces);
  // Without UVs: plain `f v v v`.
  write_obj(dir_ / "plain.obj", two_triangles());
  const TriMesh plain = read_mesh(dir_ / "plain.obj");
  EXPECT_EQ(plain.faces, two_triangles().faces);
  EXPECT_FALSE(plain.has_uvs());
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
  EXPECT_EQ(names.size(), 5u);  // cube, out, odd, flat, plain: no temporaries left
  expect_error([&] { write_obj(dir_ / "no" / "x.obj", odd); }, {"write_obj", "x.obj", "does not exist"});
  TriMesh broken = odd;
  broken.faces[1][2] = 5;
  expect_error([&] { write_obj(dir_ / "b.obj", broken); }, {"write_obj", "b.obj", "face 1 names vertex 5", "[0, 5)"});
  broken = odd;
  broken.face_uvs.pop_back();
  expect_error([&] { write_obj(dir_ / "b.obj", broken); }, {"face_uvs has 1 triangles, expected 2"});
}

TEST_F(MeshIO, PlyReadAndWrite) {
  const fs::path p = write_text("quad.ply",
                                "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                "property float z\nproperty float u\nproperty float v\nelement face 1\n"
                                "property list uchar int vertex_indices\nend_header\n"
                                "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n4 0 1 2 3\n");
  const TriMesh m = read_mesh(p);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.faces, (std::vector<std::array<int32_t, 3>>{{0, 1, 2}, {0, 2, 3}}));
  ASSERT_EQ(m.uvs.size(), 4u);
  EXPECT_EQ(m.uvs[2], (std::array<float, 2>{1, 1}));
  EXPECT_EQ(m.face_uvs, m.faces);

  write_ply(dir_ / "out.ply", m);
  const TriMesh back = read_mesh(dir_ / "out.ply");
  EXPECT_EQ(back.positions, m.positions);
  EXPECT_EQ(back.faces, m.faces);
  EXPECT_EQ(back.uvs, m.uvs);
  write_ply(dir_ / "plain.ply", two_triangles());
  EXPECT_FALSE(read_mesh(dir_ / "plain.ply").has_uvs());
  const TriMesh cube = read_mesh(write_text("cube.obj", cube_obj()));
  expect_error([&] { write_ply(dir_ / "cube.ply", cube); }, {"write_ply", "cube.ply", "14 UVs for 8 vertices", "OBJ"});
}

TEST_F(MeshIO, TopologyCheckNamesTheFirstMismatch) {
  const TriMesh a = two_triangles();
  TriMesh b = a;
  b.positions[1] = {5, 5, 5};  // moved vertices are the same topology
  EXPECT_EQ(topology_mismatch(b, a), "");
  EXPECT_NO_THROW(check_same_topology(b, a));
  b.positions.push_back({0, 0, 0});
  expect_error([&] { check_same_topology(b, a, "scan.obj"); },
               {"scan.obj does not match the template's topology",
                "vertex count differs: the mesh has 5, the template 4"});
  b = a;
  b.faces.pop_back();
  EXPECT_EQ(topology_mismatch(b, a), "face count differs: the mesh has 1, the template 2");
  b = a;
  b.faces[1] = {0, 3, 2};
  EXPECT_EQ(topology_mismatch(b, a), "face 1 differs: the mesh has vertices (0, 3, 2), the template (0, 2, 3)");
}

TEST_F(MeshIO, BadInputsNameTheFile) {
  expect_error([&] { read_mesh(dir_ / "missing.obj"); }, {"read_mesh", "missing.obj", "no such file"});
  expect_error([&] { read_mesh(write_text("m.stl", "solid x\n")); }, {"m.stl", "unsupported extension"});
  expect_error([&] { read_mesh(write_text("g.ply", "\x7f\x45garbage bytes \x01\x02\x03\n")); },
               {"g.ply", "cannot read it as a mesh"});
  expect_error([&] { read_mesh(write_text("g.obj", "\x01\x02 nothing here\n")); }, {"g.obj", "no faces"});
  // fuzz_mesh's first finding: OpenMesh looped for ever on a PLY header without its end_header line.
  expect_error([&] {
    read_mesh(write_text("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"));
  }, {"noend.ply", "no 'end_header' line"});
  expect_error([&] {
    read_mesh(write_text("spoilt.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                                       "\xff\xff" "d_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  }, {"spoilt.ply", "line 5 of the PLY header is not"});
  // ... and on an element count that is not a number.
  expect_error([&] {
    read_mesh(write_text("count.ply", "ply\nformat ascii 1.0\nelement vertex t uchar int vertex_indices\nend_header\n"
                                      "0 0 0\n"));
  }, {"count.ply", "line 3 of the PLY header is not 'element NAME COUNT'"});
  expect_error([&] {
    read_mesh(write_text("format.ply",
                         "ply\nformat asc\x01ii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"));
  }, {"format.ply", "line 2 of the PLY header"});
  // OpenMesh reads "PLY" as the magic too: the header after it was not checked (fuzz_mesh: SEGV in can_u_read).
  expect_error([&] {
    read_mesh(write_text("upper.ply", "PLY\nform.t ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n"));
  }, {"upper.ply", "line 2 of the PLY header is not"});
  expect_error([&] {
    read_mesh(write_text("prop.ply", "ply\nformat ascii 1.0\nproperty float y\nelement vertex 1\nend_header\n0\n"));
  }, {"prop.ply", "line 3 of the PLY header is a property before any 'element' line"});
  expect_error([&] { read_mesh(write_text("v.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 2\nf 1 2 3\n")); },
               {"v.obj", "declares 4 vertices and 1 faces, OpenMesh built 3 and 1", "could not parse"});
  // Three triangles on one edge: OpenMesh would duplicate vertices to add the third.
  const std::string fan = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  expect_error([&] { read_mesh(write_text("nm.obj", fan)); },
               {"nm.obj", "declares 5 vertices and 3 faces, OpenMesh built 8 and 3", "non-manifold", "complex edge"});
  expect_error([&] { read_mesh(write_text("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")); },
               {"bad.obj", "line 4: face corner '9' does not name one of the 3 vertices read before it"});
  // fuzz_mesh found OpenMesh writing a corner's UV out of bounds for a vertex that does not exist (ASan: heap overflow,
  // or SEGV); the face is refused before OpenMesh reads the file.
  expect_error(
      [&] { read_mesh(write_text("uvbad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nf 1/1 2/2 9/1\n")); },
               {"uvbad.obj", "line 6: face corner '9/1' does not name one of the 3 vertices"});
  expect_error([&] { read_mesh(write_text("uvnone.obj", "v 0 0\nvt 0 0\nvt 1 0\nf 1/1 2/2 -1/1\n")); },
               {"uvnone.obj", "line 4: face corner '1/1' does not name one of the 0 vertices",
                "OpenMesh could not parse 1 vertex lines before it"});
  // A negative index counts back from the vertex lines, dropped ones included (OpenMesh wrote the UV of vertex 5 of 4).
  expect_error([&] { read_mesh(write_text("neg.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nv 1 0\nf 1/1 -1/1 4/1\n")); },
               {"neg.obj", "line 7: face corner '-1/1' does not name one of the 4 vertices",
                "OpenMesh could not parse 1 vertex lines before it"});
  EXPECT_NO_THROW(read_mesh(write_text("negok.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf -3/1 -2/1 -1/1\n")));
  // A form feed after the keyword is white space to OpenMesh too.
  expect_error([&] { read_mesh(write_text("ff.obj", "v 0 0 0\nv 1 0 0\nvt 0 0\n  f\f1/1 2/1 3/1\n")); },
               {"ff.obj", "line 4: face corner '3/1' does not name one of the 2 vertices"});
  expect_error([&] { read_mesh(write_text("rep.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\nf 1 2 3\n")); }, {"rep.obj"});
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "") << "OpenMesh's log leaked";
  EXPECT_EQ(out, "") << "OpenMesh's log leaked";
  fs::create_directories(dir_ / "dir.obj");
  expect_error([&] { read_mesh(dir_ / "dir.obj"); }, {"dir.obj", "not a regular file"});
}

TEST_F(MeshIO, ReadsTheSharedMeshes) {
  HF_REQUIRE_SHARED(shared);
  const fs::path data = shared / "data";
  const fs::path lps = data / "lee-perry-smith" / "LeePerrySmith.obj";
  if (fs::exists(lps)) {  // README: 9,279 vertices split at UV seams, 17,684 triangles, vt in the same order as v
    const TriMesh m = read_mesh(lps);
    EXPECT_EQ(m.num_vertices(), 9279);
    EXPECT_EQ(m.num_faces(), 17684);
    ASSERT_TRUE(m.has_uvs());
    EXPECT_EQ(m.uvs.size(), 9279u);  // no seams left: one UV per vertex, in vertex order
    EXPECT_EQ(m.face_uvs, m.faces);
  }
  const fs::path ict = data / "ict-facekit" / "head_neutral.obj";
  if (fs::exists(ict)) {  // README: 11,248 vertices, 11,144 quads, 11,657 texture coordinates
    const TriMesh m = read_mesh(ict);
    EXPECT_EQ(m.num_vertices(), 11248);
    EXPECT_EQ(m.num_faces(), 2 * 11144);
    ASSERT_TRUE(m.has_uvs());
    EXPECT_GT(m.uvs.size(), 11248u);  // the head has seams: more UVs than vertices
    EXPECT_LE(m.uvs.size(), 11657u);
    write_obj(dir_ / "ict.obj", m);
    const TriMesh back = read_mesh(dir_ / "ict.obj");
    EXPECT_EQ(back.positions, m.positions);
    EXPECT_NO_THROW(check_same_topology(back, m));
  }
  const fs::path mp = data / "mediapipe-canonical-face" / "canonical_face_model.obj";
  if (fs::exists(mp)) {
    EXPECT_EQ(read_mesh(mp).num_vertices(), 468);
  }
}

}  // namespace
}  // namespace hf::io
