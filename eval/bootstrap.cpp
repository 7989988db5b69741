#include "eval/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "framework/core/error.h"
#include "framework/core/rng.h"

namespace hf::eval {

namespace {

// Linear interpolation between order statistics (numpy's default percentile).
double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double mean_of(const std::vector<double>& v, const std::vector<int64_t>& idx) {
  double s = 0.0;
  for (int64_t i : idx) s += v[static_cast<size_t>(i)];
  return s / static_cast<double>(idx.size());
}

}  // namespace

BootstrapInterval bootstrap(const std::vector<int64_t>& sizes,
                            const std::function<double(const std::vector<std::vector<int64_t>>&)>& statistic,
                            int64_t samples, uint64_t seed, double level) {
  HF_CHECK(samples >= 1, "bootstrap: samples must be at least 1, got ", samples);
  HF_CHECK(level > 0.0 && level < 1.0, "bootstrap: level must be in (0, 1), got ", level);
  std::vector<std::vector<int64_t>> draws(sizes.size());
  for (size_t k = 0; k < sizes.size(); ++k) {
    HF_CHECK(sizes[k] >= 1, "bootstrap: sample ", k, " is empty");
    draws[k].resize(static_cast<size_t>(sizes[k]));
    std::iota(draws[k].begin(), draws[k].end(), int64_t{0});
  }
  BootstrapInterval r;
  r.estimate = statistic(draws);
  r.samples = samples;
  r.level = level;
  Generator gen(seed);
  std::vector<double> stats;
  stats.reserve(static_cast<size_t>(samples));
  for (int64_t b = 0; b < samples; ++b) {
    for (size_t k = 0; k < sizes.size(); ++k)
      for (int64_t& i : draws[k]) i = static_cast<int64_t>(gen.below(static_cast<uint64_t>(sizes[k])));
    stats.push_back(statistic(draws));
  }
  r.low = percentile(stats, (1.0 - level) / 2.0);
  r.high = percentile(stats, (1.0 + level) / 2.0);
  return r;
}

BootstrapInterval bootstrap_mean(const std::vector<double>& values, int64_t samples, uint64_t seed, double level) {
  return bootstrap({static_cast<int64_t>(values.size())},
                   [&](const auto& d) { return mean_of(values, d[0]); }, samples, seed, level);
}

BootstrapInterval bootstrap_std(const std::vector<double>& values, int64_t samples, uint64_t seed, double level) {
  return bootstrap({static_cast<int64_t>(values.size())},
                   [&](const auto& d) {
                     const double m = mean_of(values, d[0]);
                     double s = 0.0;
                     for (int64_t i : d[0]) {
                       const double e = values[static_cast<size_t>(i)] - m;
                       s += e * e;
                     }
                     return std::sqrt(s / static_cast<double>(d[0].size()));
                   },
                   samples, seed, level);
}

}  // namespace hf::eval
