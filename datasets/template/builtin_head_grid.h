// The built-in head's mesh layout (see builtin_head.h): the ring grid placed on the shape, and its UV atlas of four
// charts (face, back and sides, neck band, crown cap). Private to datasets/template.
#pragma once
#include <array>
#include <map>
#include <utility>
#include <vector>

#include "datasets/template/builtin_head.h"
#include "datasets/template/builtin_head_shape.h"

namespace hf::data::builtin {

struct Grid {
  // Rings 0 .. cap_row hold C vertices each, vertex (i, j) = j * C + i; the cap's rings cap_row + 1 .. R - 1 hold
  // fewer (cap_count), numbered after them ring by ring; the crown vertex is the last.
  int C = 0, R = 0;                  // columns, rings
  std::vector<double> theta;         // [C]
  std::vector<std::vector<double>> phi;  // [C][R] elevation of each ring vertex (rings above cap_row: see cap_*)
  int face_half = 0;                 // face chart: columns C/2 - face_half .. C/2 + face_half
  int jaw_row = 0, cap_row = 0;      // neck band rows [0, jaw_row], face/back rows [jaw_row, cap_row], cap above
  std::vector<std::vector<double>> cap_theta, cap_phi;  // [R][n] for the cap's rings (empty for rings <= cap_row)
  std::vector<int> ring_start;       // [R + 1] first vertex of each ring; ring_start[R] is the crown
  int count(int j) const { return j <= cap_row ? C : static_cast<int>(cap_theta[static_cast<size_t>(j)].size()); }
  int vertex(int i, int j) const { return ring_start[static_cast<size_t>(j)] + ((i % count(j)) + count(j)) % count(j); }
  int crown() const { return ring_start[static_cast<size_t>(R)]; }
  int num_vertices() const { return crown() + 1; }
  double ring_theta(int i, int j) const {
    return j <= cap_row ? theta[static_cast<size_t>(i)] : cap_theta[static_cast<size_t>(j)][static_cast<size_t>(i)];
  }
  double ring_phi(int i, int j) const {
    return j <= cap_row ? phi[static_cast<size_t>(i)][static_cast<size_t>(j)]
                        : cap_phi[static_cast<size_t>(j)][static_cast<size_t>(i)];
  }
  // The mirror image (x -> -x) of vertex v.
  int mirror(int v) const;
};

Grid make_grid(const BuiltinHeadOptions& o, const HeadShape& s);
// `near` (optional): positions of a similar shape; each ray then starts 3 cm outside it instead of far away.
std::vector<V3> grid_positions(const Grid& g, const HeadShape& s, const std::vector<V3>* near = nullptr);

enum Chart { kFace = 0, kBack = 1, kNeck = 2, kCap = 3, kCharts = 4 };

// A chart's UV for grid corner (unwrapped column q, row j), before packing, in cm.
struct ChartUv {
  std::map<std::pair<int, int>, std::array<double, 2>> at;  // (q, j) -> (u, v)
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  void put(int q, int j, double u, double v) {
    at[{q, j}] = {u, v};
    u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
  }
};

// A band of rows j0..j1 over unwrapped columns q0..q1, unfolded around its centre column qc.
ChartUv unfold_band(const Grid& g, const std::vector<V3>& pos, int q0, int q1, int qc, int j0, int j1);
// The crown cap in polar form.
ChartUv unfold_cap(const Grid& g, const std::vector<V3>& pos);

struct Placement {
  double scale = 0, du = 0, dv = 0;  // uv = rot(local) * scale + (du, dv)
  bool rotate = false;               // 90 degrees counter-clockwise: (u, v) -> (-v, u)
};

std::array<Placement, kCharts> pack_charts(const std::array<ChartUv, kCharts>& c, double face_density, double gap);
// A chart's UV placed in the atlas, clamped to [0, 1].
std::array<float, 2> place(const Placement& p, const std::array<double, 2>& uv);

}  // namespace hf::data::builtin
