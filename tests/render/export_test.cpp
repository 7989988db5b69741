// The head exports (render/export_gltf.h, render/export_obj.h): the .glb read back with tinygltf (metres, flipped v,
// the PBR material with KHR_materials_specular, the embedded images, the attribution), the Khronos glTF-Validator
// (skipped, saying so, without node or the validator that scripts/setup.sh installs into .tools/), the OBJ folder,
// and failed exports leaving nothing.
#include "render/export_gltf.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstdlib>
#include <fstream>
#include <set>

#include "framework/io/image/image.h"
#include "render/export_obj.h"
#include "tests/support/expect_has.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_head.h"

namespace hf::render {
namespace {

namespace fs = std::filesystem;

class HeadExport : public test::TempDirTest {};

tinygltf::Model load_glb(const fs::path& file) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, file.string())) << err;
  return model;
}

const float* accessor_floats(const tinygltf::Model& m, int accessor) {
  const tinygltf::Accessor& a = m.accessors[static_cast<size_t>(accessor)];
  const tinygltf::BufferView& v = m.bufferViews[static_cast<size_t>(a.bufferView)];
  return reinterpret_cast<const float*>(m.buffers[0].data.data() + v.byteOffset + a.byteOffset);
}

TEST_F(HeadExport, GlbHoldsTheMeshInMetresAndThePbrMaterial) {
  test::TestHead th;
  th.attribution = "Lee Perry-Smith, CC BY 3.0";
  test::write_test_head(dir_ / "head", th);
  write_head_glb(dir_ / "head", dir_ / "head.glb");
  const tinygltf::Model m = load_glb(dir_ / "head.glb");
  EXPECT_EQ(m.asset.version, "2.0");
  EXPECT_EQ(m.asset.generator, "headforge");
  EXPECT_EQ(m.asset.copyright, th.attribution);
  ASSERT_EQ(m.meshes.size(), 1u);
  const tinygltf::Primitive& p = m.meshes[0].primitives[0];
  for (const char* a : {"POSITION", "NORMAL", "TEXCOORD_0", "TANGENT"}) EXPECT_TRUE(p.attributes.count(a)) << a;
  // Every (vertex, UV) corner pair once; radius 10 cm = 0.1 m.
  const io::TriMesh sphere = test::uv_sphere(24, 12, 10.f);
  std::set<std::pair<int32_t, int32_t>> pairs;
  for (size_t f = 0; f < sphere.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) pairs.insert({sphere.faces[f][static_cast<size_t>(k)], sphere.face_uvs[f][static_cast<size_t>(k)]});
  const tinygltf::Accessor& pos = m.accessors[static_cast<size_t>(p.attributes.at("POSITION"))];
  EXPECT_EQ(pos.count, pairs.size());
  EXPECT_NEAR(pos.maxValues[1], 0.1, 1e-6);
  EXPECT_NEAR(pos.minValues[1], -0.1, 1e-6);
  EXPECT_EQ(m.accessors[static_cast<size_t>(p.indices)].count, 3 * sphere.faces.size());
  // The first corner is the north pole with UV ((0.5) / 24, 1): glTF's v is 1 - v.
  const float* uv = accessor_floats(m, p.attributes.at("TEXCOORD_0"));
  EXPECT_NEAR(uv[0], 0.5f / 24, 1e-6);
  EXPECT_NEAR(uv[1], 0.f, 1e-6);
  const float* xyz = accessor_floats(m, p.attributes.at("POSITION"));
  EXPECT_NEAR(xyz[1], 0.1f, 1e-6);
  // The material.
  ASSERT_EQ(m.materials.size(), 1u);
  const tinygltf::Material& mat = m.materials[0];
  EXPECT_EQ(mat.pbrMetallicRoughness.metallicFactor, 0.0);
  EXPECT_GT(mat.pbrMetallicRoughness.roughnessFactor, 0.0);
  ASSERT_GE(mat.pbrMetallicRoughness.baseColorTexture.index, 0);
  ASSERT_GE(mat.normalTexture.index, 0);
  ASSERT_TRUE(mat.extensions.count("KHR_materials_specular"));
  const tinygltf::Value& spec = mat.extensions.at("KHR_materials_specular");
  ASSERT_TRUE(spec.Has("specularTexture"));
  EXPECT_EQ(std::count(m.extensionsUsed.begin(), m.extensionsUsed.end(), "KHR_materials_specular"), 1);
  // Images embedded as PNG in the buffer; the base colour decodes to C's own 8-bit values, S's alpha holds S.
  ASSERT_EQ(m.images.size(), 3u);
  for (const tinygltf::Image& img : m.images) {
    EXPECT_EQ(img.mimeType, "image/png");
    EXPECT_GE(img.bufferView, 0);
    EXPECT_TRUE(img.uri.empty());
  }
  const tinygltf::Image& base = m.images[static_cast<size_t>(m.textures[static_cast<size_t>(mat.pbrMetallicRoughness.baseColorTexture.index)].source)];
  ASSERT_EQ(base.width, 32);
  ASSERT_EQ(base.component, 4);  // tinygltf's decoder expands to RGBA
  io::ImageReadOptions r;
  r.file = r.tensor = io::ColorEncoding::srgb;
  const std::vector<double> c = io::read_image(dir_ / "head/maps/reflectance_C.png", r).to_double_vector();
  for (int64_t i = 0; i < 32 * 32; ++i)
    for (int64_t ch = 0; ch < 3; ++ch)
      ASSERT_NEAR(base.image[static_cast<size_t>(i * 4 + ch)] / 255.0, c[static_cast<size_t>(ch * 1024 + i)], 0.5 / 255);
  const int spec_tex = spec.Get("specularTexture").Get("index").GetNumberAsInt();
  const tinygltf::Image& s = m.images[static_cast<size_t>(m.textures[static_cast<size_t>(spec_tex)].source)];
  ASSERT_EQ(s.component, 4);
  const std::vector<double> sv = io::read_image(dir_ / "head/maps/specular_S.png").to_double_vector();
  ASSERT_EQ(s.bits, 16);
  const auto* s16 = reinterpret_cast<const uint16_t*>(s.image.data());
  for (int64_t i = 0; i < 32 * 32; ++i) ASSERT_NEAR(s16[i * 4 + 3] / 65535.0, sv[static_cast<size_t>(i)], 0.5 / 65535);
}

TEST_F(HeadExport, GlbWithoutAttributionOrOptionalMaps) {
  test::TestHead th;
  th.normal = th.specular = false;
  test::write_test_head(dir_ / "head", th);
  write_head_glb(dir_ / "head", dir_ / "head.glb");
  const tinygltf::Model m = load_glb(dir_ / "head.glb");
  EXPECT_TRUE(m.asset.copyright.empty());
  EXPECT_EQ(m.images.size(), 1u);
  EXPECT_FALSE(m.meshes[0].primitives[0].attributes.count("TANGENT"));
  EXPECT_TRUE(m.extensionsUsed.empty());
}

// The Khronos glTF-Validator (npm gltf-validator, installed by scripts/setup.sh into .tools/) reports no error.
TEST_F(HeadExport, KhronosValidatorFindsNoError) {
  const fs::path script = test::source_root() / "scripts/validate_gltf.mjs";
  const fs::path validator = test::source_root() / ".tools/node_modules/gltf-validator";
  if (std::system("command -v node >/dev/null 2>&1") != 0) GTEST_SKIP() << "node is not installed";
  if (!fs::exists(validator)) GTEST_SKIP() << "the glTF validator is not installed (" << validator << "): run scripts/setup.sh";
  test::TestHead th;
  th.attribution = "Test scan, CC BY 4.0";
  test::write_test_head(dir_ / "head", th);
  write_head_glb(dir_ / "head", dir_ / "head.glb");
  const fs::path report = dir_ / "report.txt";
  const std::string cmd = "node '" + script.string() + "' '" + (dir_ / "head.glb").string() + "' >'" + report.string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(report);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(status, 0) << text;
  EXPECT_HAS(text, ": 0 errors,");
}

TEST_F(HeadExport, ObjFolderHoldsMeshMaterialAndMaps) {
  test::TestHead th;
  th.attribution = "Someone, CC BY 4.0";
  test::write_test_head(dir_ / "head", th);
  write_head_obj(dir_ / "head", dir_ / "out");
  for (const char* f : {"head.obj", "head.mtl", "reflectance_C.png", "specular_S.png", "normal_N.png", "ATTRIBUTION.txt"})
    EXPECT_TRUE(fs::is_regular_file(dir_ / "out" / f)) << f;
  const io::TriMesh back = io::read_mesh(dir_ / "out/head.obj"), want = test::uv_sphere(24, 12, 10.f);
  EXPECT_EQ(back.positions, want.positions);  // cm, as the head folder
  EXPECT_EQ(back.faces, want.faces);
  std::ifstream in(dir_ / "out/head.mtl");
  const std::string mtl((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* line : {"map_Kd reflectance_C.png", "map_Ks specular_S.png", "norm normal_N.png", "map_Bump"})
    EXPECT_HAS(mtl, line);
  std::ifstream obj(dir_ / "out/head.obj");
  std::string first;
  std::getline(obj, first);
  const std::string rest((std::istreambuf_iterator<char>(obj)), std::istreambuf_iterator<char>());
  EXPECT_HAS(first + "\n" + rest, "mtllib head.mtl");
  // A second export replaces the first; a folder that is not an export is left alone.
  write_head_obj(dir_ / "head", dir_ / "out");
  EXPECT_TRUE(fs::is_regular_file(dir_ / "out/head.obj"));
  fs::create_directories(dir_ / "precious");
  std::ofstream(dir_ / "precious/notes.txt") << "keep";
  EXPECT_THROW(write_head_obj(dir_ / "head", dir_ / "precious"), Error);
  EXPECT_TRUE(fs::exists(dir_ / "precious/notes.txt"));
}

TEST_F(HeadExport, FailedExportsLeaveNothing) {
  test::write_test_head(dir_ / "head");
  io::write_image(dir_ / "head/maps/normal_N.png", Tensor::full({3, 8, 4}, 0.5));  // not square
  fs::create_directories(dir_ / "out");
  try {
    write_head_glb(dir_ / "head", dir_ / "out/head.glb");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "normal_N.png");
  }
  EXPECT_THROW(write_head_obj(dir_ / "head", dir_ / "out/obj"), Error);
  EXPECT_TRUE(fs::is_empty(dir_ / "out")) << "a failed export left files in " << (dir_ / "out");
  // No folder for the .glb: named.
  test::write_test_head(dir_ / "good");
  try {
    write_head_glb(dir_ / "good", dir_ / "missing/head.glb");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_HAS(e.what(), "missing");
  }
}

}  // namespace
}  // namespace hf::render
