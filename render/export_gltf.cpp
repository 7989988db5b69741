#include "render/export_gltf.h"

#include <tiny_gltf.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/train/run_dir.h"
#include "render/export_images.h"
#include "render/head_folder.h"
#include "render/rasterizer.h"
#include "render/tangents.h"

namespace hf::render {

namespace fs = std::filesystem;

namespace {

// The binary buffer and its views, each view 4-byte aligned (glTF's rule for accessors).
struct BufferBuilder {
  tinygltf::Model& model;
  int add_view(const void* bytes, size_t n, int target) {
    auto& data = model.buffers[0].data;
    while (data.size() % 4) data.push_back(0);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = data.size();
    v.byteLength = n;
    v.target = target;
    const auto* p = static_cast<const unsigned char*>(bytes);
    data.insert(data.end(), p, p + n);
    model.bufferViews.push_back(v);
    return static_cast<int>(model.bufferViews.size() - 1);
  }
  template <typename T>
  int add_accessor(const std::vector<T>& values, int components, int component_type, int type, int target,
                   bool min_max = false) {
    tinygltf::Accessor a;
    a.bufferView = add_view(values.data(), values.size() * sizeof(T), target);
    a.componentType = component_type;
    a.count = values.size() / static_cast<size_t>(components);
    a.type = type;
    if (min_max) {
      a.minValues.assign(static_cast<size_t>(components), std::numeric_limits<double>::infinity());
      a.maxValues.assign(static_cast<size_t>(components), -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < values.size(); ++i) {
        const size_t c = i % static_cast<size_t>(components);
        a.minValues[c] = std::min(a.minValues[c], static_cast<double>(values[i]));
        a.maxValues[c] = std::max(a.maxValues[c], static_cast<double>(values[i]));
      }
    }
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  }
  // An embedded PNG image and a texture using sampler 0; returns the texture's index.
  int add_texture(const std::string& name, const std::string& png) {
    tinygltf::Image img;
    img.name = name;
    img.mimeType = "image/png";
    img.bufferView = add_view(png.data(), png.size(), 0);
    model.images.push_back(img);
    tinygltf::Texture t;
    t.source = static_cast<int>(model.images.size() - 1);
    t.sampler = 0;
    model.textures.push_back(t);
    return static_cast<int>(model.textures.size() - 1);
  }
};

}  // namespace

void write_head_glb(const fs::path& head_dir, const fs::path& glb) {
  const HeadFolder head = open_head_folder(head_dir);
  const fs::path parent = glb.has_parent_path() ? glb.parent_path() : fs::path(".");
  HF_CHECK(fs::is_directory(parent), "export: cannot write ", glb.string(), ": no folder ", parent.string());
  const ExportImages images = export_images(head);
  const io::TriMesh& mesh = head.mesh;
  const std::vector<Vec3> vn = vertex_normals(mesh);
  const bool with_normal_map = !images.normal_png.empty();
  const std::vector<Tangent> tangents = with_normal_map ? uv_tangents(mesh, vn) : std::vector<Tangent>{};

  // A glTF vertex per distinct (vertex, UV index) corner pair, in order of first use.
  const int64_t T = static_cast<int64_t>(mesh.uvs.size());
  std::unordered_map<int64_t, uint32_t> index_of;
  std::vector<float> position, normal, texcoord, tangent;
  std::vector<uint32_t> indices;
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int32_t v = mesh.faces[f][static_cast<size_t>(k)], t = mesh.face_uvs[f][static_cast<size_t>(k)];
      const auto [it, fresh] = index_of.emplace(int64_t{v} * T + t, static_cast<uint32_t>(index_of.size()));
      indices.push_back(it->second);
      if (!fresh) continue;
      const auto& p = mesh.positions[static_cast<size_t>(v)];
      for (int d = 0; d < 3; ++d) position.push_back(p[static_cast<size_t>(d)] * 0.01f);  // cm -> m
      Vec3 n = vn[static_cast<size_t>(v)];
      if (!(dot(n, n) > 0.f)) n = {0.f, 0.f, 1.f};  // a vertex only in zero-area faces
      normal.insert(normal.end(), n.begin(), n.end());
      const auto& uv = mesh.uvs[static_cast<size_t>(t)];
      texcoord.push_back(uv[0]);
      texcoord.push_back(1.f - uv[1]);  // glTF's v runs down the image
      if (with_normal_map) {
        // Re-orthogonalised against this vertex's normal (a UV index's tangent was made against its first vertex).
        const Tangent& tg = tangents[static_cast<size_t>(t)];
        const Vec3 o = orthogonal_to({tg[0], tg[1], tg[2]}, n);
        tangent.insert(tangent.end(), {o[0], o[1], o[2], tg[3]});
      }
    }

  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "headforge";
  model.asset.copyright = head.attribution;
  model.buffers.emplace_back();
  BufferBuilder b{model};
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = b.add_accessor(position, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3,
                                               TINYGLTF_TARGET_ARRAY_BUFFER, /*min_max=*/true);
  prim.attributes["NORMAL"] =
      b.add_accessor(normal, 3, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.attributes["TEXCOORD_0"] =
      b.add_accessor(texcoord, 2, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER);
  if (with_normal_map)
    prim.attributes["TANGENT"] =
        b.add_accessor(tangent, 4, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.indices = b.add_accessor(indices, 1, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                                TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  prim.material = 0;

  tinygltf::Sampler sampler;
  sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
  sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
  sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE;  // a UV atlas: no wrap across its edges
  model.samplers.push_back(sampler);

  tinygltf::Material mat;
  mat.name = "head";
  mat.doubleSided = true;
  mat.pbrMetallicRoughness.baseColorTexture.index = b.add_texture("reflectance_C", images.reflectance_png);
  mat.pbrMetallicRoughness.metallicFactor = 0.0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.5;
  if (with_normal_map) mat.normalTexture.index = b.add_texture("normal_N", images.normal_png);
  if (!images.specular_png.empty()) {
    tinygltf::Value::Object texture_info{{"index", tinygltf::Value(b.add_texture("specular_S", images.specular_png))}};
    tinygltf::Value::Object specular{{"specularFactor", tinygltf::Value(1.0)},
                                     {"specularTexture", tinygltf::Value(texture_info)}};
    mat.extensions["KHR_materials_specular"] = tinygltf::Value(specular);
    model.extensionsUsed.push_back("KHR_materials_specular");
  }
  model.materials.push_back(mat);

  tinygltf::Mesh gmesh;
  gmesh.name = "head";
  gmesh.primitives.push_back(prim);
  model.meshes.push_back(gmesh);
  tinygltf::Node node;
  node.name = "head";
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes = {0};
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream os;
  tinygltf::TinyGLTF writer;
  HF_CHECK(writer.WriteGltfSceneToStream(&model, os, /*prettyPrint=*/false, /*writeBinary=*/true),
           "export: tinygltf could not serialise ", glb.string());
  train::write_file_atomic(glb, os.str());
}

}  // namespace hf::render
