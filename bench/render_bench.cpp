// The `render` verb's cost (issue 14): one 512² view of the built-in template head (render/head_render.h, studio
// light, 2 x 2 samples a pixel) with 1024² synthetic maps C, S and N (smooth ramps and a sinusoidal bump; the cost
// does not depend on their content). RenderHeadView: maps in memory; RenderHeadFolder: the verb's whole work, reading
// the head folder's PNGs and writing the PNG. Run with
//   build/headforge-bench --benchmark_filter=RenderHead --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include "datasets/template/builtin_head.h"
#include "framework/io/image/image.h"
#include "render/head_render.h"

namespace hf {
namespace {

namespace fs = std::filesystem;

render::SurfaceMaps synthetic_maps(int64_t n) {
  std::vector<float> c(static_cast<size_t>(3 * n * n)), s(static_cast<size_t>(n * n)), nm(static_cast<size_t>(3 * n * n));
  for (int64_t r = 0; r < n; ++r)
    for (int64_t x = 0; x < n; ++x) {
      const size_t i = static_cast<size_t>(r * n + x), nn = static_cast<size_t>(n * n);
      const float u = static_cast<float>(x) / static_cast<float>(n), v = static_cast<float>(r) / static_cast<float>(n);
      c[i] = 0.55f + 0.2f * u;
      c[nn + i] = 0.35f + 0.1f * v;
      c[2 * nn + i] = 0.3f;
      s[i] = 0.2f + 0.1f * v;
      const float tx = 0.2f * std::sin(60.f * u), len = std::sqrt(tx * tx + 1.f);
      nm[i] = (tx / len + 1.f) / 2.f;
      nm[nn + i] = 0.5f;
      nm[2 * nn + i] = (1.f / len + 1.f) / 2.f;
    }
  render::SurfaceMaps m;
  m.reflectance = Tensor::from_vector(c, {3, n, n});
  m.specular = Tensor::from_vector(s, {1, n, n});
  m.normal = Tensor::from_vector(nm, {3, n, n});
  return m;
}

void RenderHeadView(benchmark::State& st) {
  const io::TriMesh mesh = data::builtin_head_template().mesh;
  const render::SurfaceMaps maps = synthetic_maps(1024);
  for (auto _ : st) benchmark::DoNotOptimize(render::render_head(mesh, maps));
  st.counters["vertices"] = static_cast<double>(mesh.num_vertices());
  st.counters["faces"] = static_cast<double>(mesh.num_faces());
}
BENCHMARK(RenderHeadView)->Unit(benchmark::kMillisecond)->UseRealTime();

void RenderHeadFolder(benchmark::State& st) {
  const fs::path dir = fs::temp_directory_path() / ("hf-render-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir / "maps");
  io::write_obj(dir / "mesh.obj", data::builtin_head_template().mesh);
  const render::SurfaceMaps maps = synthetic_maps(1024);
  io::write_image(dir / "maps/reflectance_C.png", maps.reflectance, {.tensor = io::ColorEncoding::linear, .file = io::ColorEncoding::srgb});
  io::write_image(dir / "maps/specular_S.png", maps.specular);
  io::write_image(dir / "maps/normal_N.png", maps.normal);
  for (auto _ : st) render::write_head_render(dir, dir / "out.png");
  fs::remove_all(dir);
}
BENCHMARK(RenderHeadFolder)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hf
