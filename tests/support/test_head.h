// A small head folder for the render and export tests: a UV sphere (radius 10 cm, centred at the origin, +y up, the
// front at +z, its UV seam at the back, UVs per corner, u growing towards +x at the front and v upwards) with
// synthetic maps: C a checker of two skin tones (8-bit sRGB), S a ramp in u (16-bit), N a sinusoidal bump in u
// (16-bit, (n + 1) / 2), written as `generate --pipeline` lays a head folder out.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>

#include "framework/core/tensor.h"
#include "framework/io/mesh/mesh.h"

namespace hf::test {

io::TriMesh uv_sphere(int64_t nlon, int64_t nlat, float radius);

struct TestHead {
  int64_t map_size = 32;    // C, S and N are map_size^2
  bool specular = true;     // write maps/specular_S.png
  bool normal = true;       // write maps/normal_N.png
  std::string attribution;  // written to head.yaml when not empty
};

// The synthetic maps: C [3, n, n] sRGB-encoded, S [1, n, n], N [3, n, n] encoded.
Tensor test_reflectance(int64_t n);
Tensor test_specular(int64_t n);
Tensor test_normal(int64_t n);

// Writes DIR/mesh.obj, DIR/maps/{reflectance_C,specular_S,normal_N}.png and DIR/head.yaml.
void write_test_head(const std::filesystem::path& dir, const TestHead& head = {});

}  // namespace hf::test
