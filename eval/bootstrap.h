// Bootstrap intervals for the tables' figures (issue 15: "each with bootstrap intervals"): the percentile interval
// of a statistic recomputed on resamples drawn with replacement, from a seeded generator so a table is reproducible.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

namespace hf::eval {

struct BootstrapInterval {
  double estimate = 0.0;  // the statistic on the full sample(s)
  double low = 0.0, high = 0.0;  // the (1 - level) / 2 and (1 + level) / 2 percentiles over the resamples
  int64_t samples = 0;
  double level = 0.95;
};

// `statistic(draws)` gets one index vector per sample (sizes[k] indices into sample k, drawn with replacement).
// samples >= 1; each size >= 1. The full-sample estimate uses the identity draws.
BootstrapInterval bootstrap(const std::vector<int64_t>& sizes,
                            const std::function<double(const std::vector<std::vector<int64_t>>&)>& statistic,
                            int64_t samples, uint64_t seed, double level = 0.95);

// The mean of `values`, with its percentile interval.
BootstrapInterval bootstrap_mean(const std::vector<double>& values, int64_t samples, uint64_t seed,
                                 double level = 0.95);

// The standard deviation (ddof 0) of `values`, with its percentile interval.
BootstrapInterval bootstrap_std(const std::vector<double>& values, int64_t samples, uint64_t seed,
                                double level = 0.95);

}  // namespace hf::eval
