// The geometry generator's figures (issue 6; spec §10.20): see geometry_metrics.h.
#include "eval/geometry_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "datasets/template/uv_raster.h"
#include "framework/core/error.h"
#include "framework/core/threads.h"
#include "framework/ops/ops.h"

namespace hf::eval {

using mesh_vae::GeometryGenerator;
using mesh_vae::SamplingDistribution;

namespace {

void check_vertices(const Tensor& v, int64_t V, const char* what) {
  HF_CHECK(v.defined() && v.dim() == 3 && v.size(2) == 3 && (V < 0 || v.size(1) == V), what, " should be [N, ",
           V < 0 ? std::string("V") : std::to_string(V), ", 3] vertices, got ",
           v.describe());
}

// Mean per-vertex distance between mesh a (V x 3 floats) and mesh b.
double mesh_distance(const float* a, const float* b, int64_t V) {
  double s = 0.0;
  for (int64_t i = 0; i < V; ++i) {
    const double dx = a[i * 3] - b[i * 3], dy = a[i * 3 + 1] - b[i * 3 + 1], dz = a[i * 3 + 2] - b[i * 3 + 2];
    s += std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return s / static_cast<double>(V);
}

std::vector<float> as_floats(const Tensor& t) { return to_dtype(t, DType::f32).to_vector<float>(); }

}  // namespace

Tensor vertex_distances(const Tensor& a, const Tensor& b) {
  check_vertices(a, -1, "vertex_distances: a");
  HF_CHECK(a.shape() == b.shape(), "vertex_distances: shapes differ, ", a.describe(), " and ", b.describe());
  const int64_t N = a.size(0), V = a.size(1);
  const std::vector<float> x = as_floats(a), y = as_floats(b);
  std::vector<double> d(static_cast<size_t>(N * V));
  for (int64_t i = 0; i < N * V; ++i) {
    const double dx = x[i * 3] - y[i * 3], dy = x[i * 3 + 1] - y[i * 3 + 1], dz = x[i * 3 + 2] - y[i * 3 + 2];
    d[i] = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
  return Tensor::from_vector<double>(d, {N, V});
}

std::vector<double> nearest_neighbour_distances(const Tensor& queries, const Tensor& references,
                                                bool exclude_same_index) {
  check_vertices(queries, -1, "nearest neighbour: queries");
  check_vertices(references, queries.size(1), "nearest neighbour: references");
  const int64_t N = queries.size(0), M = references.size(0), V = queries.size(1);
  HF_CHECK(N > 0 && M > (exclude_same_index ? 1 : 0), "nearest neighbour: ", N, " queries and ", M,
           " references; need at least one of each", exclude_same_index ? " (two references without self-matches)" : "");
  const std::vector<float> q = as_floats(queries), r = as_floats(references);
  std::vector<double> best(static_cast<size_t>(N), std::numeric_limits<double>::infinity());
  parallel_for(N, [&](int64_t i) {
    for (int64_t j = 0; j < M; ++j)
      if (!(exclude_same_index && i == j)) best[i] = std::min(best[i], mesh_distance(&q[i * V * 3], &r[j * V * 3], V));
  });
  return best;
}

double nearest_neighbour_distance(const Tensor& queries, const Tensor& references, bool exclude_same_index) {
  const std::vector<double> best = nearest_neighbour_distances(queries, references, exclude_same_index);
  double s = 0.0;
  for (double b : best) s += b;  // summed in index order: independent of the thread count
  return s / static_cast<double>(best.size());
}

ReconstructionReport reconstruction_error(const GeometryGenerator& g, const data::HeadTemplate& t, const Tensor& vertices,
                                          const Tensor& references) {
  const int64_t V = t.num_vertices();
  check_vertices(vertices, V, "reconstruction: subjects");
  HF_CHECK(vertices.size(0) > 0, "reconstruction: no subjects to evaluate");
  const Tensor recon = g.decode_vertices(to_dtype(g.encode_means(vertices), DType::f32));
  const std::vector<double> d = vertex_distances(vertices, recon).to_vector<double>();
  const int64_t N = vertices.size(0);
  const size_t P = data::part_names().size();
  ReconstructionReport r;
  r.subjects = N;
  r.vertex_mean_cm.assign(static_cast<size_t>(V), 0.0);
  std::vector<double> part_sum(P, 0.0);
  std::vector<int64_t> part_count(P, 0);
  double total = 0.0;
  for (int64_t n = 0; n < N; ++n)
    for (int64_t v = 0; v < V; ++v) r.vertex_mean_cm[v] += d[n * V + v];
  for (int64_t v = 0; v < V; ++v) {
    r.vertex_mean_cm[v] /= static_cast<double>(N);
    total += r.vertex_mean_cm[v];
    part_sum[static_cast<size_t>(t.vertex_part[v])] += r.vertex_mean_cm[v];
    ++part_count[static_cast<size_t>(t.vertex_part[v])];
  }
  r.mean_cm = total / static_cast<double>(V);
  r.part_mean_cm.resize(P);
  for (size_t p = 0; p < P; ++p)
    r.part_mean_cm[p] = part_count[p] ? part_sum[p] / static_cast<double>(part_count[p]) : 0.0;
  if (references.defined()) r.nearest_neighbour_cm = nearest_neighbour_distance(vertices, references);
  return r;
}

Tensor error_heat_map(const data::HeadTemplate& t, const std::vector<double>& vertex_error, double max_value, int64_t res) {
  const int64_t V = t.num_vertices();
  HF_CHECK(static_cast<int64_t>(vertex_error.size()) == V, "error heat map: ", vertex_error.size(), " values for ", V,
           " vertices");
  HF_CHECK(max_value > 0.0 && res >= 8, "error heat map: needs a positive scale and res >= 8 (got ", max_value, ", ", res, ")");
  std::vector<float> e(vertex_error.begin(), vertex_error.end());
  const data::UvRaster raster = data::rasterize_uv(t.mesh, res, res);
  const std::vector<float> m = data::vertex_attribute_map(raster, t.mesh, Tensor::from_vector<float>(e, {V, 1}), -1.f)
                                   .to_vector<float>();
  // Stops of the ramp (sRGB-encoded), evenly spaced over [0, max_value].
  static constexpr float kStops[5][3] = {{0.f, 0.f, 0.f}, {0.35f, 0.05f, 0.5f}, {0.85f, 0.25f, 0.3f},
                                         {0.98f, 0.6f, 0.1f}, {0.99f, 1.f, 0.65f}};
  std::vector<float> img(static_cast<size_t>(3 * res * res));
  for (int64_t i = 0; i < res * res; ++i) {
    float rgb[3] = {0.5f, 0.5f, 0.5f};
    if (raster.face[i] >= 0) {
      const double x = std::clamp(m[i] / max_value, 0.0, 1.0) * 4.0;
      const int k = std::min(3, static_cast<int>(x));
      const float f = static_cast<float>(x - k);
      for (int c = 0; c < 3; ++c) rgb[c] = kStops[k][c] * (1.f - f) + kStops[k + 1][c] * f;
    }
    for (int c = 0; c < 3; ++c) img[c * res * res + i] = rgb[c];
  }
  return Tensor::from_vector<float>(img, {3, res, res});
}

std::vector<PartControlRow> part_control(const GeometryGenerator& g, const Tensor& base, const SamplingDistribution& dist,
                                         Generator& gen) {
  const int64_t D = g.latent_dim(), d = g.part_latent(), P = g.vae().num_parts();
  HF_CHECK(base.dim() == 2 && base.size(1) == D && base.size(0) > 0, "part control: base latents should be [N, ", D,
           "], got ", base.describe());
  const data::HeadTemplate& t = g.head_template();
  const int64_t N = base.size(0), V = t.num_vertices();
  const std::vector<float> z = as_floats(base);
  // Every edited latent: base-major, part-minor.
  std::vector<float> edited;
  edited.reserve(static_cast<size_t>(N * P * D));
  for (int64_t n = 0; n < N; ++n) {
    const std::vector<float> zn(z.begin() + n * D, z.begin() + (n + 1) * D);
    for (int64_t p = 0; p < P; ++p) {
      const std::vector<float> e = mesh_vae::resample_part(zn, p, d, dist, 1.0, gen);
      edited.insert(edited.end(), e.begin(), e.end());
    }
  }
  const std::vector<float> out0 = as_floats(g.decode_vertices(base));
  const std::vector<float> out1 = as_floats(g.decode_vertices(Tensor::from_vector<float>(edited, {N * P, D})));
  std::vector<PartControlRow> rows(static_cast<size_t>(P));
  for (int64_t p = 0; p < P; ++p) {
    rows[p].part = data::part_names()[static_cast<size_t>(p)];
    double in = 0.0, out = 0.0;
    int64_t n_in = 0, n_out = 0;
    for (int64_t n = 0; n < N; ++n) {
      const float* a = &out0[n * V * 3];
      const float* b = &out1[(n * P + p) * V * 3];
      for (int64_t v = 0; v < V; ++v) {
        const double dx = a[v * 3] - b[v * 3], dy = a[v * 3 + 1] - b[v * 3 + 1], dz = a[v * 3 + 2] - b[v * 3 + 2];
        const double m = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (t.vertex_part[v] == p) {
          in += m;
          ++n_in;
        } else {
          out += m;
          ++n_out;
        }
      }
    }
    rows[p].inside_cm = n_in ? in / static_cast<double>(n_in) : 0.0;
    rows[p].outside_cm = n_out ? out / static_cast<double>(n_out) : 0.0;
  }
  return rows;
}

std::vector<ClassSampleRow> class_samples(const GeometryGenerator& g, const data::GeometryData& data,
                                          const std::vector<int64_t>& subjects, int64_t samples, Generator& gen) {
  HF_CHECK(samples >= 1, "class samples: --samples must be >= 1, got ", samples);
  const int64_t V = g.head_template().num_vertices(), D = g.latent_dim();
  check_vertices(data.vertices, V, "class samples: the data's vertices");
  const std::vector<float> verts = as_floats(data.vertices);
  const mesh_vae::ClassSampler sampler = g.class_sampler();
  std::vector<ClassSampleRow> rows;
  for (const mesh_vae::LabelClasses& label : sampler.labels()) {
    const data::Label* dl = nullptr;
    for (const data::Label& l : data.labels)
      if (l.name == label.name) dl = &l;
    if (!dl) continue;
    // The data mean of every value of this label among `subjects`.
    std::vector<std::vector<double>> means;
    std::vector<int64_t> counts;
    std::vector<std::string> names;
    for (size_t c = 0; c < dl->classes.size(); ++c) {
      std::vector<double> m(static_cast<size_t>(V * 3), 0.0);
      int64_t k = 0;
      for (int64_t s : subjects)
        if (dl->values[s] == static_cast<int64_t>(c)) {
          for (int64_t i = 0; i < V * 3; ++i) m[i] += verts[s * V * 3 + i];
          ++k;
        }
      if (k == 0) continue;
      for (double& x : m) x /= static_cast<double>(k);
      means.push_back(std::move(m));
      counts.push_back(k);
      names.push_back(dl->classes[c]);
    }
    auto dist = [&](const std::vector<double>& a, const std::vector<double>& b) {
      double s = 0.0;
      for (int64_t v = 0; v < V; ++v) {
        const double dx = a[v * 3] - b[v * 3], dy = a[v * 3 + 1] - b[v * 3 + 1], dz = a[v * 3 + 2] - b[v * 3 + 2];
        s += std::sqrt(dx * dx + dy * dy + dz * dz);
      }
      return s / static_cast<double>(V);
    };
    for (size_t c = 0; c < names.size(); ++c) {
      if (!sampler.find({{label.name, names[c]}})) continue;  // no training subject of this value
      const SamplingDistribution lg = sampler.resolve({{label.name, names[c]}});
      std::vector<float> z;
      z.reserve(static_cast<size_t>(samples * D));
      for (int64_t s = 0; s < samples; ++s) {
        const std::vector<float> zs = mesh_vae::sample_latent(lg, 1.0, gen);
        z.insert(z.end(), zs.begin(), zs.end());
      }
      const std::vector<float> out = as_floats(g.decode_vertices(Tensor::from_vector<float>(z, {samples, D})));
      std::vector<double> sample_mean(static_cast<size_t>(V * 3), 0.0);
      for (int64_t s = 0; s < samples; ++s)
        for (int64_t i = 0; i < V * 3; ++i) sample_mean[i] += out[s * V * 3 + i];
      for (double& x : sample_mean) x /= static_cast<double>(samples);
      ClassSampleRow row;
      row.label = label.name;
      row.value = names[c];
      row.data_subjects = counts[c];
      row.to_own_mean_cm = dist(sample_mean, means[c]);
      for (size_t o = 0; o < names.size(); ++o) {
        if (o == c) continue;
        const double to_other = dist(sample_mean, means[o]);
        if (row.to_nearest_other_cm < 0.0 || to_other < row.to_nearest_other_cm) {
          row.to_nearest_other_cm = to_other;
          row.nearest_other = names[o];
          row.own_to_nearest_other_cm = dist(means[c], means[o]);
        }
      }
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace hf::eval
