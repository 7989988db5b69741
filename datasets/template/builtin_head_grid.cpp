// The built-in head's ring grid and UV atlas: see builtin_head_grid.h.
#include "datasets/template/builtin_head_grid.h"

#include <algorithm>
#include <cmath>

#include "framework/core/error.h"
#include "framework/core/threads.h"

namespace hf::data::builtin {

namespace {

// Column azimuths: symmetric about 0 (column C/2 looks along +z, column 0 at the back), denser over the face by up
// to 1 + `face` times.
std::vector<double> column_thetas(int C, double face = 1.3) {
  auto weight = [face](double th) { return 1.0 + face * std::exp(-(th / (60 * kDeg)) * (th / (60 * kDeg))); };
  const int n = 4000;
  std::vector<double> cum(n + 1, 0.0);  // cumulative weight over [-pi, 0]
  for (int k = 0; k < n; ++k) cum[k + 1] = cum[k] + weight(-std::numbers::pi + (k + 0.5) * std::numbers::pi / n);
  std::vector<double> th(static_cast<size_t>(C));
  const int half = C / 2;
  for (int i = 0; i <= half; ++i) {
    const double target = cum[n] * i / half;
    const auto it = std::lower_bound(cum.begin(), cum.end(), target);
    const int k = std::clamp(static_cast<int>(it - cum.begin()), 1, n);
    const double frac = (target - cum[k - 1]) / std::max(cum[k] - cum[k - 1], 1e-300);
    th[static_cast<size_t>(i)] = -std::numbers::pi + (k - 1 + frac) * std::numbers::pi / n;
  }
  th[0] = -std::numbers::pi;
  th[static_cast<size_t>(half)] = 0.0;
  for (int i = 1; i < half; ++i) th[static_cast<size_t>(C - i)] = -th[static_cast<size_t>(i)];
  return th;
}

// Vertices of the cap's ring k (1 next to the crown .. K = the grid ring cap_row, which has C): 6 at k = 1, so the
// crown has 6 neighbours, growing to C at k = K, about linearly (6k plus a quadratic share of the rest), so every ring
// vertex keeps about 6 neighbours; even, so that each ring has a vertex at the front and one at the back.
int cap_ring_count(int k, int K, int C) {
  if (k >= K) return C;
  const double t = K > 1 ? static_cast<double>(k - 1) / (K - 1) : 0.0;
  const int n = 2 * static_cast<int>(std::lround((6.0 * k + (C - 6.0 * K) * t * t) / 2));
  return std::clamp(n, 6, C);
}

}  // namespace

int Grid::mirror(int v) const {
  if (v == crown()) return v;
  const int j = static_cast<int>(std::upper_bound(ring_start.begin(), ring_start.end(), v) - ring_start.begin()) - 1;
  const int n = count(j), m = v - ring_start[static_cast<size_t>(j)];
  return ring_start[static_cast<size_t>(j)] + (n - m) % n;
}

// Rings placed at equal steps of a weighted mean meridian length (the face band gets more rings).
Grid make_grid(const BuiltinHeadOptions& o, const HeadShape& s) {
  Grid g;
  g.C = o.columns;
  g.R = o.rows;
  g.theta = column_thetas(g.C);
  std::vector<double> phi_cut(static_cast<size_t>(g.C));
  for (int i = 0; i <= g.C / 2; ++i) phi_cut[static_cast<size_t>(i)] = neck_cut_phi(g.theta[static_cast<size_t>(i)], s);
  for (int i = 1; i < g.C / 2; ++i) phi_cut[static_cast<size_t>(g.C - i)] = phi_cut[static_cast<size_t>(i)];
  // Sample each meridian (s in [0, 1] from the cut to the crown) and average the normalised weighted arc length.
  const int S = 240;
  std::vector<double> mean_len(S + 1, 0.0);
  const int probe = 16;  // meridians sampled for the mean
  for (int k = 0; k < probe; ++k) {
    const double th = -std::numbers::pi + 2 * std::numbers::pi * (k + 0.5) / probe;
    const double pc = neck_cut_phi(th, s);
    std::vector<double> cum(S + 1, 0.0);
    V3 prev = surface_point(th, pc, s);
    for (int q = 1; q <= S; ++q) {
      const double ph = pc + (90 * kDeg - pc) * q / S;
      const V3 cur = surface_point(th, ph, s);
      const V3 mid = (prev + cur) * 0.5;
      // More rings over the face band (y from the chin to the brow), fewer on the neck.
      const double w = 1.0 + 0.8 * std::exp(-((mid.y() + 4.0) / 7.0) * ((mid.y() + 4.0) / 7.0));
      cum[static_cast<size_t>(q)] = cum[static_cast<size_t>(q - 1)] + w * len(cur - prev);
      prev = cur;
    }
    for (int q = 0; q <= S; ++q) mean_len[static_cast<size_t>(q)] += cum[static_cast<size_t>(q)] / cum[S] / probe;
  }
  // Ring j at mean length j / R (the crown vertex is at length 1).
  std::vector<double> ring_s(static_cast<size_t>(g.R));
  for (int j = 0; j < g.R; ++j) {
    const double target = static_cast<double>(j) / g.R;
    const auto it = std::lower_bound(mean_len.begin(), mean_len.end(), target);
    const int q = std::clamp(static_cast<int>(it - mean_len.begin()), 1, S);
    const double frac = (target - mean_len[static_cast<size_t>(q - 1)]) /
                        std::max(mean_len[static_cast<size_t>(q)] - mean_len[static_cast<size_t>(q - 1)], 1e-300);
    ring_s[static_cast<size_t>(j)] = (q - 1 + frac) / S;
  }
  ring_s[0] = 0.0;
  g.phi.assign(static_cast<size_t>(g.C), std::vector<double>(static_cast<size_t>(g.R)));
  for (int i = 0; i < g.C; ++i)
    for (int j = 0; j < g.R; ++j)
      g.phi[static_cast<size_t>(i)][static_cast<size_t>(j)] =
          phi_cut[static_cast<size_t>(i)] + (90 * kDeg - phi_cut[static_cast<size_t>(i)]) * ring_s[static_cast<size_t>(j)];
  // Chart boundaries: the face chart spans |theta| <= 72 deg, from the ring under the chin to the ring at 50 deg.
  g.face_half = 0;
  while (g.face_half + 1 < g.C / 2 && std::abs(g.theta[static_cast<size_t>(g.C / 2 + g.face_half + 1)]) <= 72 * kDeg)
    ++g.face_half;
  const int front = g.C / 2;
  g.jaw_row = 0;
  while (g.jaw_row + 1 < g.R && g.phi[static_cast<size_t>(front)][static_cast<size_t>(g.jaw_row + 1)] < -62 * kDeg)
    ++g.jaw_row;
  g.cap_row = g.jaw_row + 1;
  while (g.cap_row + 1 < g.R && g.phi[static_cast<size_t>(front)][static_cast<size_t>(g.cap_row + 1)] < 50 * kDeg)
    ++g.cap_row;
  HF_CHECK(g.cap_row > g.jaw_row + 2 && g.cap_row < g.R - 2 && g.jaw_row >= 2,
           "builtin head: rows = ", g.R, " is too few for the neck, face and cap charts (use at least 16)");
  // The crown cap (issue 18): above cap_row the rings shrink to 6 vertices around the crown instead of C each, so no
  // vertex has more than 8 neighbours (one crown vertex of C neighbours made a spike in F's heads). A ring's
  // azimuths lose the face's extra density towards the crown; its elevations follow the grid's ring at each azimuth.
  const int K = g.R - g.cap_row;
  g.cap_theta.assign(static_cast<size_t>(g.R), {});
  g.cap_phi.assign(static_cast<size_t>(g.R), {});
  for (int j = g.cap_row + 1; j < g.R; ++j) {
    const int k = g.R - j;
    const int n = std::min(cap_ring_count(k, K, g.C), j > g.cap_row + 1 ? g.count(j - 1) : g.C);
    g.cap_theta[static_cast<size_t>(j)] = column_thetas(n, 1.3 * k / K);
    std::vector<double>& ph = g.cap_phi[static_cast<size_t>(j)];
    ph.resize(static_cast<size_t>(n));
    for (int m = 0; m <= n / 2; ++m) {  // the right half (theta in [-pi, 0]), interpolated between columns; mirrored
      const double th = g.cap_theta[static_cast<size_t>(j)][static_cast<size_t>(m)];
      int i = 0;
      while (i + 1 < g.C / 2 && g.theta[static_cast<size_t>(i + 1)] < th) ++i;
      const double t0 = g.theta[static_cast<size_t>(i)], t1 = g.theta[static_cast<size_t>(i + 1)];
      const double f = std::clamp((th - t0) / (t1 - t0), 0.0, 1.0);
      ph[static_cast<size_t>(m)] = (1 - f) * g.phi[static_cast<size_t>(i)][static_cast<size_t>(j)] +
                                   f * g.phi[static_cast<size_t>(i + 1)][static_cast<size_t>(j)];
    }
    for (int m = 1; m < n / 2; ++m) ph[static_cast<size_t>(n - m)] = ph[static_cast<size_t>(m)];
  }
  g.ring_start.assign(static_cast<size_t>(g.R + 1), 0);
  for (int j = 0; j < g.R; ++j) g.ring_start[static_cast<size_t>(j + 1)] = g.ring_start[static_cast<size_t>(j)] + g.count(j);
  return g;
}

std::vector<V3> grid_positions(const Grid& g, const HeadShape& s, const std::vector<V3>* near) {
  std::vector<V3> pos(static_cast<size_t>(g.num_vertices()));
  auto start = [&](int v) { return near ? std::min(kMaxRay, len((*near)[static_cast<size_t>(v)] - kCentre) + 3.0) : kMaxRay; };
  parallel_for(g.C, [&](int64_t i) {
    for (int j = 0; j <= g.cap_row; ++j) {
      const int v = g.vertex(static_cast<int>(i), j);
      pos[static_cast<size_t>(v)] = surface_point(g.theta[static_cast<size_t>(i)],
                                                  g.phi[static_cast<size_t>(i)][static_cast<size_t>(j)], s, start(v));
    }
  });
  const int cap0 = g.ring_start[static_cast<size_t>(g.cap_row + 1)];
  parallel_for(g.crown() - cap0, [&](int64_t k) {
    const int v = cap0 + static_cast<int>(k);
    const int j = static_cast<int>(std::upper_bound(g.ring_start.begin(), g.ring_start.end(), v) - g.ring_start.begin()) - 1;
    const int m = v - g.ring_start[static_cast<size_t>(j)];
    pos[static_cast<size_t>(v)] = surface_point(g.ring_theta(m, j), g.ring_phi(m, j), s, start(v));
  });
  pos[static_cast<size_t>(g.crown())] = surface_point(0.0, 90 * kDeg, s, start(g.crown()));
  return pos;
}

// Rows stay horizontal (v per ring: the mean 3D distance between rings over the chart's columns); u is the 3D arc
// length along the ring from the chart's centre column. Triangles cannot fold: each has two corners on one ring.
ChartUv unfold_band(const Grid& g, const std::vector<V3>& pos, int q0, int q1, int qc, int j0, int j1) {
  ChartUv c;
  double v = 0;
  for (int j = j0; j <= j1; ++j) {
    if (j > j0) {
      double sum = 0;
      for (int q = q0; q <= q1; ++q)
        sum += len(pos[static_cast<size_t>(g.vertex(q, j))] - pos[static_cast<size_t>(g.vertex(q, j - 1))]);
      v += sum / (q1 - q0 + 1);
    }
    double u = 0;
    c.put(qc, j, 0, v);
    for (int q = qc + 1; q <= q1; ++q) {
      u += len(pos[static_cast<size_t>(g.vertex(q, j))] - pos[static_cast<size_t>(g.vertex(q - 1, j))]);
      c.put(q, j, u, v);
    }
    u = 0;
    for (int q = qc - 1; q >= q0; --q) {
      u -= len(pos[static_cast<size_t>(g.vertex(q, j))] - pos[static_cast<size_t>(g.vertex(q + 1, j))]);
      c.put(q, j, u, v);
    }
  }
  return c;
}

// The crown cap in polar form: angle = azimuth, radius = mean meridian distance to the crown (each ring vertex's
// distance to the ring above at its azimuth, interpolated along that ring).
ChartUv unfold_cap(const Grid& g, const std::vector<V3>& pos) {
  auto above = [&](int j, double th) {  // ring j + 1 at azimuth th
    if (j == g.R - 1) return pos[static_cast<size_t>(g.crown())];
    const int n = g.count(j + 1);
    int m = 0;  // the ring's azimuths increase from -pi with m
    while (m + 1 < n && g.ring_theta(m + 1, j + 1) <= th) ++m;
    const double t0 = g.ring_theta(m, j + 1), t1 = m + 1 < n ? g.ring_theta(m + 1, j + 1) : std::numbers::pi;
    const double f = std::clamp((th - t0) / std::max(t1 - t0, 1e-300), 0.0, 1.0);
    return V3((1 - f) * pos[static_cast<size_t>(g.vertex(m, j + 1))] + f * pos[static_cast<size_t>(g.vertex(m + 1, j + 1))]);
  };
  ChartUv c;
  std::vector<double> rho(static_cast<size_t>(g.R + 1), 0.0);
  for (int j = g.R - 1; j >= g.cap_row; --j) {
    double sum = 0;
    for (int i = 0; i < g.count(j); ++i) sum += len(pos[static_cast<size_t>(g.vertex(i, j))] - above(j, g.ring_theta(i, j)));
    rho[static_cast<size_t>(j)] = rho[static_cast<size_t>(j + 1)] + sum / g.count(j);
  }
  for (int j = g.cap_row; j < g.R; ++j)
    for (int i = 0; i < g.count(j); ++i) {
      const double th = g.ring_theta(i, j), r = rho[static_cast<size_t>(j)];
      c.put(i, j, r * std::sin(th), -r * std::cos(th));  // seen from above: the face at the bottom, not mirrored
    }
  c.put(0, g.R, 0, 0);  // the crown
  return c;
}

// Packs the 4 charts into [0, 1]^2: face top-left at `face_density` times the others' scale, neck band under it,
// back chart (turned upright) top-right, cap under it; the largest common scale found by bisection.
std::array<Placement, kCharts> pack_charts(const std::array<ChartUv, kCharts>& c, double face_density, double gap) {
  auto w = [&](int k) { return c[static_cast<size_t>(k)].u1 - c[static_cast<size_t>(k)].u0; };
  auto h = [&](int k) { return c[static_cast<size_t>(k)].v1 - c[static_cast<size_t>(k)].v0; };
  auto fits = [&](double s) {
    const double fw = face_density * s * w(kFace), fh = face_density * s * h(kFace);
    const double left = std::max(fw, s * w(kNeck)), right = std::max(s * h(kBack), s * w(kCap));
    return gap + left + gap + right + gap <= 1.0 && gap + fh + gap + s * h(kNeck) + gap <= 1.0 &&
           gap + s * w(kBack) + gap + s * h(kCap) + gap <= 1.0;
  };
  double lo = 0, hi = 1;
  for (int it = 0; it < 60; ++it) (fits(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  const double s = lo;
  std::array<Placement, kCharts> p;
  const double left = std::max(face_density * s * w(kFace), s * w(kNeck));
  // Face: top-left, centred in the left column.
  p[kFace] = {face_density * s, gap + 0.5 * (left - face_density * s * w(kFace)) - face_density * s * c[kFace].u0,
              1.0 - gap - face_density * s * c[kFace].v1, false};
  // Neck band: under the face.
  p[kNeck] = {s, gap + 0.5 * (left - s * w(kNeck)) - s * c[kNeck].u0,
              1.0 - gap - face_density * s * h(kFace) - gap - s * c[kNeck].v1, false};
  // Back: turned upright at the top right; after rotation u' = -v, v' = u.
  const double rx = gap + left + gap;
  p[kBack] = {s, rx + s * c[kBack].v1, 1.0 - gap - s * c[kBack].u1, true};
  // Cap: under the back chart.
  p[kCap] = {s, rx - s * c[kCap].u0, 1.0 - gap - s * w(kBack) - gap - s * c[kCap].v1, false};
  return p;
}

std::array<float, 2> place(const Placement& p, const std::array<double, 2>& uv) {
  const double u = p.rotate ? -uv[1] : uv[0], v = p.rotate ? uv[0] : uv[1];
  return {static_cast<float>(std::clamp(u * p.scale + p.du, 0.0, 1.0)),
          static_cast<float>(std::clamp(v * p.scale + p.dv, 0.0, 1.0))};
}

}  // namespace hf::data::builtin
