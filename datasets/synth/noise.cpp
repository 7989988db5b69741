#include "datasets/synth/noise.h"

#include <algorithm>
#include <cmath>

namespace hf::data::noise {

uint64_t hash64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

uint64_t hash_cell(int64_t ix, int64_t iy, int64_t iz, uint64_t seed) {
  uint64_t h = hash64(seed);
  h = hash64(h ^ static_cast<uint64_t>(ix));
  h = hash64(h ^ static_cast<uint64_t>(iy));
  return hash64(h ^ static_cast<uint64_t>(iz));
}

double cell_uniform(int64_t ix, int64_t iy, int64_t iz, uint64_t seed) {
  return static_cast<double>(hash_cell(ix, iy, iz, seed) >> 11) * (1.0 / 9007199254740992.0);
}

namespace {
inline double fade(double t) { return t * t * (3.0 - 2.0 * t); }
inline double lerp(double a, double b, double t) { return a + (b - a) * t; }
}  // namespace

double value3(double x, double y, double z, uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y), fz = std::floor(z);
  const int64_t ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy), iz = static_cast<int64_t>(fz);
  const double tx = fade(x - fx), ty = fade(y - fy), tz = fade(z - fz);
  double c[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int d = 0; d < 2; ++d) c[a][b][d] = cell_uniform(ix + a, iy + b, iz + d, seed);
  const double x00 = lerp(c[0][0][0], c[1][0][0], tx), x10 = lerp(c[0][1][0], c[1][1][0], tx);
  const double x01 = lerp(c[0][0][1], c[1][0][1], tx), x11 = lerp(c[0][1][1], c[1][1][1], tx);
  return lerp(lerp(x00, x10, ty), lerp(x01, x11, ty), tz);
}

double fbm3(double x, double y, double z, double scale, int octaves, uint64_t seed, double gain) {
  double sum = 0.0, amp = 1.0, norm = 0.0, f = 1.0 / scale;
  for (int o = 0; o < octaves; ++o) {
    sum += amp * (value3(x * f, y * f, z * f, seed + 1000003ull * static_cast<uint64_t>(o)) - 0.5);
    norm += amp;
    amp *= gain;
    f *= 2.0;
  }
  return sum / norm;
}

double dots3(double x, double y, double z, double cell, double density, double radius, uint64_t seed) {
  const double gx = x / cell, gy = y / cell, gz = z / cell;
  const int64_t ix = static_cast<int64_t>(std::floor(gx)), iy = static_cast<int64_t>(std::floor(gy)),
                iz = static_cast<int64_t>(std::floor(gz));
  const double r2 = (radius / cell) * (radius / cell);
  double best = 0.0;
  for (int64_t a = -1; a <= 1; ++a)
    for (int64_t b = -1; b <= 1; ++b)
      for (int64_t d = -1; d <= 1; ++d) {
        const uint64_t h = hash_cell(ix + a, iy + b, iz + d, seed);
        if (static_cast<double>(h >> 11) * (1.0 / 9007199254740992.0) >= density) continue;
        const double ox = cell_uniform(ix + a, iy + b, iz + d, seed ^ 0x51ull);
        const double oy = cell_uniform(ix + a, iy + b, iz + d, seed ^ 0x52ull);
        const double oz = cell_uniform(ix + a, iy + b, iz + d, seed ^ 0x53ull);
        const double dx = gx - (static_cast<double>(ix + a) + ox), dy = gy - (static_cast<double>(iy + b) + oy),
                     dz = gz - (static_cast<double>(iz + d) + oz);
        const double q = (dx * dx + dy * dy + dz * dz) / r2;
        if (q < 1.0) best = std::max(best, (1.0 - q) * (1.0 - q));  // smooth compact profile
      }
  return best;
}

}  // namespace hf::data::noise
