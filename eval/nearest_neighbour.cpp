#include "eval/nearest_neighbour.h"

#include <Eigen/Dense>
#include <algorithm>
#include <limits>

#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "framework/io/image/image.h"
#include "framework/io/mesh/mesh.h"
#include "framework/ops/ops.h"

namespace hf::eval {

namespace fs = std::filesystem;

namespace {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

RowMatrix rows_of(const Tensor& t, const std::string& what) {
  HF_CHECK(t.dim() >= 2 && t.size(0) > 0, "nearest neighbour: ", what, " ", t.describe(), ", expected [N, ...]");
  const std::vector<float> v = to_dtype(t, DType::f32).contiguous_copy().to_vector<float>();
  return Eigen::Map<const RowMatrix>(v.data(), t.size(0), t.numel() / t.size(0));
}

}  // namespace

NearestRms nearest_rms_distance(const Tensor& queries, const Tensor& references, bool exclude_same_index,
                                int64_t block) {
  const RowMatrix q = rows_of(queries, "queries"), r = rows_of(references, "references");
  HF_CHECK(q.cols() == r.cols(), "nearest neighbour: queries have ", q.cols(), " values a row, references ", r.cols());
  HF_CHECK(block >= 1, "nearest neighbour: block ", block, ", expected >= 1");
  const int64_t N = q.rows(), M = r.rows(), D = q.cols();
  HF_CHECK(M > (exclude_same_index ? 1 : 0), "nearest neighbour: ", M, " reference(s)",
           exclude_same_index ? "; excluding self-matches needs at least 2" : "");
  HF_CHECK(!exclude_same_index || N == M, "nearest neighbour: excluding self-matches needs queries = references");
  Eigen::VectorXd qn(N), rn(M);
  for (int64_t i = 0; i < N; ++i) qn[i] = q.row(i).cast<double>().squaredNorm();
  for (int64_t j = 0; j < M; ++j) rn[j] = r.row(j).cast<double>().squaredNorm();
  NearestRms out;
  out.distance.assign(static_cast<size_t>(N), std::numeric_limits<double>::infinity());
  out.nearest.assign(static_cast<size_t>(N), -1);
  const int64_t blocks = (N + block - 1) / block;
  parallel_for(blocks, [&](int64_t b) {
    const int64_t i0 = b * block, n = std::min(block, N - i0);
    const Eigen::MatrixXd qb = q.middleRows(i0, n).cast<double>();
    for (int64_t j0 = 0; j0 < M; j0 += block) {
      const int64_t m = std::min(block, M - j0);
      // float64 products: in float32 the cancellation in ||a||^2 + ||b||^2 - 2 a.b would blur near-copies.
      const Eigen::MatrixXd dots = qb * r.middleRows(j0, m).cast<double>().transpose();
      for (int64_t i = 0; i < n; ++i)
        for (int64_t j = 0; j < m; ++j) {
          if (exclude_same_index && i0 + i == j0 + j) continue;
          const double d2 = std::max(0.0, qn[i0 + i] + rn[j0 + j] - 2.0 * dots(i, j));
          const size_t k = static_cast<size_t>(i0 + i);
          if (d2 < out.distance[k]) {
            out.distance[k] = d2;
            out.nearest[k] = j0 + j;
          }
        }
    }
  });
  double s = 0.0;
  for (double& d : out.distance) {
    d = std::sqrt(d / static_cast<double>(D));
    s += d;
  }
  out.mean = s / static_cast<double>(N);
  return out;
}

GeneratedHeads read_generated_heads(const fs::path& dir, int64_t V, int64_t res) {
  std::error_code ec;
  HF_CHECK(fs::is_directory(dir, ec), "--heads '", dir.string(), "': no such folder");
  GeneratedHeads h;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory() && fs::exists(e.path() / "mesh.obj")) h.folders.push_back(e.path().string());
  HF_CHECK(!h.folders.empty(), "--heads '", dir.string(), "': no head folders (DIR/*/mesh.obj, as generate writes)");
  std::sort(h.folders.begin(), h.folders.end());
  const int64_t H = static_cast<int64_t>(h.folders.size());
  h.vertices = Tensor::empty({H, V, 3});
  h.melanin = Tensor::empty({H, 3, res, res});
  float* pv = h.vertices.data<float>();
  float* pm = h.melanin.data<float>();
  for (int64_t i = 0; i < H; ++i) {
    const fs::path folder = h.folders[static_cast<size_t>(i)];
    const io::TriMesh mesh = io::read_mesh(folder / "mesh.obj");
    HF_CHECK(mesh.num_vertices() == V, (folder / "mesh.obj").string(), ": ", mesh.num_vertices(),
             " vertices, the dataset's template has ", V);
    for (int64_t v = 0; v < V; ++v)
      for (int c = 0; c < 3; ++c) pv[(i * V + v) * 3 + c] = mesh.positions[static_cast<size_t>(v)][c];
    const fs::path m = folder / "maps" / "melanin_M.exr";
    HF_CHECK(fs::is_regular_file(m, ec), m.string(), ": missing (generate --texture writes it)");
    const Tensor img = io::read_image(m, {.channels = 3, .width = res, .height = res});
    std::copy_n(img.contiguous_copy().data<float>(), 3 * res * res, pm + i * 3 * res * res);
  }
  return h;
}

}  // namespace hf::eval
