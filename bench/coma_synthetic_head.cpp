// bench_coma.py's mesh and hierarchy, step by step as the script computes them (see the header).
// numpy rounds every float32 operation on its own; no fused multiply-adds here, or ties would break differently.
#pragma GCC optimize("fp-contract=off")
#include "bench/coma_synthetic_head.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "framework/core/error.h"

namespace hf::bench {
namespace {

using Edge = std::pair<int64_t, int64_t>;  // (smaller, larger) vertex index

// numpy 1.24's argsort(kind='quicksort') (npysort/quicksort.cpp aquicksort_ / heapsort.cpp aheapsort_): introsort
// with median-of-3 pivots, insertion sort below 17 elements and heapsort past depth 2 log2(n). Not stable, so ties
// come out in its order, which the script's results depend on.
void heap_argsort(const float* v, int64_t* tosort, int64_t n) {
  int64_t* a = tosort - 1;  // 1-based heap
  auto sift = [&](int64_t i, int64_t size, int64_t tmp) {
    for (int64_t j = i << 1; j <= size;) {
      if (j < size && v[a[j]] < v[a[j + 1]]) ++j;
      if (!(v[tmp] < v[a[j]])) break;
      a[i] = a[j];
      i = j;
      j += j;
    }
    a[i] = tmp;
  };
  for (int64_t l = n >> 1; l > 0; --l) sift(l, n, a[l]);
  for (; n > 1;) {
    const int64_t tmp = a[n];
    a[n] = a[1];
    n -= 1;
    sift(1, n, tmp);
  }
}

std::vector<int64_t> numpy_argsort(const float* v, int64_t num) {
  std::vector<int64_t> idx(static_cast<size_t>(num));
  for (int64_t i = 0; i < num; ++i) idx[static_cast<size_t>(i)] = i;
  if (num < 2) return idx;
  int64_t* pl = idx.data();
  int64_t* pr = pl + num - 1;
  std::vector<int64_t*> stack;
  std::vector<int> depth;
  int cdepth = 0;
  for (int64_t t = num; t > 1; t >>= 1) ++cdepth;  // npy_get_msb
  cdepth *= 2;
  auto less = [&](int64_t a, int64_t b) { return v[a] < v[b]; };
  for (;;) {
    if (cdepth < 0) {
      heap_argsort(v, pl, pr - pl + 1);
    } else {
      while (pr - pl > 16) {
        int64_t* pm = pl + ((pr - pl) >> 1);
        if (less(*pm, *pl)) std::swap(*pm, *pl);
        if (less(*pr, *pm)) std::swap(*pr, *pm);
        if (less(*pm, *pl)) std::swap(*pm, *pl);
        const float vp = v[*pm];
        int64_t* pi = pl;
        int64_t* pj = pr - 1;
        std::swap(*pm, *pj);
        for (;;) {
          do ++pi; while (v[*pi] < vp);
          do --pj; while (vp < v[*pj]);
          if (pi >= pj) break;
          std::swap(*pi, *pj);
        }
        std::swap(*pi, *(pr - 1));
        if (pi - pl < pr - pi) {  // push the larger partition
          stack.push_back(pi + 1);
          stack.push_back(pr);
          pr = pi - 1;
        } else {
          stack.push_back(pl);
          stack.push_back(pi - 1);
          pl = pi + 1;
        }
        depth.push_back(--cdepth);
      }
      for (int64_t* pi = pl + 1; pi <= pr; ++pi) {  // insertion sort
        const int64_t vi = *pi;
        const float vpi = v[vi];
        int64_t* pj = pi;
        int64_t* pk = pi - 1;
        while (pj > pl && vpi < v[*pk]) *pj-- = *pk--;
        *pj = vi;
      }
    }
    if (stack.empty()) break;
    pr = stack.back();
    stack.pop_back();
    pl = stack.back();
    stack.pop_back();
    cdepth = depth.back();
    depth.pop_back();
  }
  return idx;
}

// icosphere(levels): the 12 icosahedron vertices and 20 faces, each face split in 4 per level, midpoints on the
// unit sphere (float64, as the script), then float32.
void icosphere(int levels, std::vector<float>& pos, std::vector<std::array<int64_t, 3>>& faces) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
           {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
           {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  auto normalised = [](std::array<double, 3> p) {
    const double n = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{p[0] / n, p[1] / n, p[2] / n};
  };
  for (auto& p : v) p = normalised(p);
  for (int l = 0; l < levels; ++l) {
    std::map<Edge, int64_t> cache;
    auto mid = [&](int64_t a, int64_t b) {
      const Edge key{std::min(a, b), std::max(a, b)};
      auto it = cache.find(key);
      if (it != cache.end()) return it->second;
      const auto& pa = v[static_cast<size_t>(a)];
      const auto& pb = v[static_cast<size_t>(b)];
      v.push_back(normalised({pa[0] + pb[0], pa[1] + pb[1], pa[2] + pb[2]}));
      return cache[key] = static_cast<int64_t>(v.size()) - 1;
    };
    std::vector<std::array<int64_t, 3>> next;
    for (const auto& [a, b, c] : faces) {
      const int64_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
      next.push_back({a, ab, ca});
      next.push_back({b, bc, ab});
      next.push_back({c, ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  pos.clear();
  for (const auto& p : v)
    for (double c : p) pos.push_back(static_cast<float>(c));
}

// np.unique of the sorted face edges.
std::vector<Edge> edges_from_faces(const std::vector<std::array<int64_t, 3>>& faces) {
  std::set<Edge> e;
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      const int64_t a = f[static_cast<size_t>(k)], b = f[static_cast<size_t>((k + 1) % 3)];
      e.insert({std::min(a, b), std::max(a, b)});
    }
  return {e.begin(), e.end()};
}

SparseMatrixPtr scaled_laplacian(int64_t n, const std::vector<Edge>& edges) {
  std::vector<double> deg(static_cast<size_t>(n), 0.0);
  for (const auto& [a, b] : edges) {
    deg[static_cast<size_t>(a)] += 1;
    deg[static_cast<size_t>(b)] += 1;
  }
  std::vector<double> dinv(deg.size());
  for (size_t i = 0; i < deg.size(); ++i) dinv[i] = deg[i] > 0 ? 1.0 / std::sqrt(deg[i]) : 0.0;
  std::vector<int64_t> r, c;
  std::vector<double> val;
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& [a, b] : edges) {
      const int64_t i = pass == 0 ? a : b, j = pass == 0 ? b : a;
      r.push_back(i);
      c.push_back(j);
      val.push_back(static_cast<float>(-(dinv[static_cast<size_t>(i)] * dinv[static_cast<size_t>(j)])));
    }
  return SparseMatrix::from_triplets(n, n, r, c, val);
}

float norm3(const float* a, const float* b) {
  const float x = a[0] - b[0], y = a[1] - b[1], z = a[2] - b[2];
  const float xx = x * x, yy = y * y, zz = z * z;
  return std::sqrt(xx + yy + zz);
}

struct Level {
  std::vector<float> pos;
  std::vector<Edge> edges;
  SparseMatrixPtr down, up;
};

// coarsen(pos, edges, factor=4, seed): `first` is the script's first centre, np.random.default_rng(seed).integers(n).
Level coarsen(const std::vector<float>& pos, const std::vector<Edge>& edges, int64_t first) {
  const int64_t n = static_cast<int64_t>(pos.size() / 3), m = (n + 3) / 4;
  std::vector<int64_t> centres{first};
  std::vector<float> d(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) d[static_cast<size_t>(i)] = norm3(&pos[3 * i], &pos[3 * first]);
  for (int64_t k = 1; k < m; ++k) {  // farthest point sampling; np.argmax takes the first maximum
    const int64_t c = std::max_element(d.begin(), d.end()) - d.begin();
    centres.push_back(c);
    for (int64_t i = 0; i < n; ++i) d[static_cast<size_t>(i)] = std::min(d[static_cast<size_t>(i)], norm3(&pos[3 * i], &pos[3 * c]));
  }
  auto sq = [](const float* p) {
    const float xx = p[0] * p[0], yy = p[1] * p[1], zz = p[2] * p[2];
    return xx + yy + zz;
  };
  // |p|^2 + |c|^2 - 2 p.c in float32 (the script's n x m matrix; the dot as OpenBLAS's FMA chain), then sqrt.
  std::vector<float> dist(static_cast<size_t>(n * m));
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = 0; j < m; ++j) {
      const float* p = &pos[3 * i];
      const float* c = &pos[3 * centres[static_cast<size_t>(j)]];
      const float dot = std::fma(p[2], c[2], std::fma(p[1], c[1], p[0] * c[0]));
      const float s = sq(p) + sq(c);
      const float two_dot = 2.0f * dot;
      dist[static_cast<size_t>(i * m + j)] = std::sqrt(std::max(s - two_dot, 0.0f));
    }
  std::vector<int64_t> assign(static_cast<size_t>(n));
  std::vector<float> counts(static_cast<size_t>(m), 0.0f);
  for (int64_t i = 0; i < n; ++i) {
    const float* row = &dist[static_cast<size_t>(i * m)];
    assign[static_cast<size_t>(i)] = std::min_element(row, row + m) - row;  // np.argmin: the first minimum
    counts[static_cast<size_t>(assign[static_cast<size_t>(i)])] += 1.0f;
  }
  Level out;
  std::vector<int64_t> r, c;
  std::vector<double> val;
  for (int64_t i = 0; i < n; ++i) {
    r.push_back(assign[static_cast<size_t>(i)]);
    c.push_back(i);
    val.push_back(1.0f / counts[static_cast<size_t>(assign[static_cast<size_t>(i)])]);
  }
  out.down = SparseMatrix::from_triplets(m, n, r, c, val);
  r.clear(), c.clear(), val.clear();
  for (int64_t i = 0; i < n; ++i) {
    const float* row = &dist[static_cast<size_t>(i * m)];
    const std::vector<int64_t> order = numpy_argsort(row, m);
    std::array<float, 3> w{};
    for (int k = 0; k < 3; ++k) w[static_cast<size_t>(k)] = 1.0f / (row[order[static_cast<size_t>(k)]] + 1e-6f);
    const float total = (w[0] + w[1]) + w[2];
    for (int k = 0; k < 3; ++k) {
      r.push_back(i);
      c.push_back(order[static_cast<size_t>(k)]);
      val.push_back(w[static_cast<size_t>(k)] / total);
    }
  }
  out.up = SparseMatrix::from_triplets(n, m, r, c, val);
  std::set<Edge> ce;
  for (const auto& [a, b] : edges) {
    const int64_t ca = assign[static_cast<size_t>(a)], cb = assign[static_cast<size_t>(b)];
    if (ca != cb) ce.insert({std::min(ca, cb), std::max(ca, cb)});
  }
  out.edges.assign(ce.begin(), ce.end());
  out.pos.assign(static_cast<size_t>(3 * m), 0.0f);
  for (int64_t i = 0; i < n; ++i)  // np.add.at, in vertex order
    for (int k = 0; k < 3; ++k) out.pos[static_cast<size_t>(3 * assign[static_cast<size_t>(i)] + k)] += pos[static_cast<size_t>(3 * i + k)];
  for (int64_t j = 0; j < m; ++j)
    for (int k = 0; k < 3; ++k) out.pos[static_cast<size_t>(3 * j + k)] /= counts[static_cast<size_t>(j)];
  return out;
}

}  // namespace

SyntheticHead synthetic_head() {
  constexpr int64_t kVertices = 5023;
  std::vector<float> sphere;
  std::vector<std::array<int64_t, 3>> sphere_faces;
  icosphere(5, sphere, sphere_faces);
  const int64_t total = static_cast<int64_t>(sphere.size() / 3);
  std::vector<float> minus_y(static_cast<size_t>(total));
  for (int64_t i = 0; i < total; ++i) minus_y[static_cast<size_t>(i)] = -sphere[static_cast<size_t>(3 * i + 1)];
  const std::vector<int64_t> order = numpy_argsort(minus_y.data(), total);
  std::vector<int64_t> remap(static_cast<size_t>(total), -1);
  SyntheticHead head;
  for (int64_t k = 0; k < kVertices; ++k) {
    const int64_t v = order[static_cast<size_t>(k)];
    remap[static_cast<size_t>(v)] = k;
    for (int c = 0; c < 3; ++c) head.positions.push_back(sphere[static_cast<size_t>(3 * v + c)]);
  }
  std::vector<std::array<int64_t, 3>> faces;
  for (const auto& f : sphere_faces) {
    const std::array<int64_t, 3> g{remap[static_cast<size_t>(f[0])], remap[static_cast<size_t>(f[1])],
                                   remap[static_cast<size_t>(f[2])]};
    if (g[0] >= 0 && g[1] >= 0 && g[2] >= 0) faces.push_back(g);
  }
  std::vector<Edge> edges = edges_from_faces(faces);
  head.num_vertices.push_back(kVertices);
  head.laplacians.push_back(scaled_laplacian(kVertices, edges));
  // The script's first farthest-point centre of level l: np.random.default_rng(l).integers(V_l), V = 5023, 1256,
  // 314, 79 (numpy 1.24's PCG64; evaluated once with numpy rather than porting its generator).
  const std::array<int64_t, 4> first_centre{4272, 594, 262, 64};
  std::vector<float> pos = head.positions;
  for (size_t l = 0; l < first_centre.size(); ++l) {
    Level next = coarsen(pos, edges, first_centre[l]);
    head.down.push_back(next.down);
    head.up.push_back(next.up);
    head.num_vertices.push_back(static_cast<int64_t>(next.pos.size() / 3));
    head.laplacians.push_back(scaled_laplacian(head.num_vertices.back(), next.edges));
    pos = std::move(next.pos);
    edges = std::move(next.edges);
  }
  return head;
}

}  // namespace hf::bench
