#include "models/inception/random_weights.h"

#include <cmath>
#include <vector>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"

namespace hf::inception {

namespace {

constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ull;

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

uint64_t fnv1a64(const std::string& s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h;
}

uint64_t splitmix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void fill_random_weights(Module& m, uint64_t seed) {
  NoGradGuard ng;
  for (auto& [name, t] : m.state_dict()) {
    Tensor target = t;
    if (ends_with(name, "num_batches_tracked")) {
      target.zero_();
      continue;
    }
    // value = 0.5 + u (shifted), else (2u - 1) * a: the fixture script's numpy does the same operations.
    bool shifted = false;
    double a = 0.0;
    if (ends_with(name, ".conv.weight")) {
      HF_CHECK(t.dim() == 4, "fill_random_weights: '", name, "' is ", t.describe(), ", expected 4-D");
      a = std::sqrt(6.0 / static_cast<double>(t.size(1) * t.size(2) * t.size(3)));
    } else if (ends_with(name, ".bn.weight") || ends_with(name, ".bn.running_var")) {
      shifted = true;
    } else if (ends_with(name, ".bn.bias") || ends_with(name, ".bn.running_mean")) {
      a = 0.1;
    } else if (name == "fc.weight" || name == "fc.bias") {
      a = 1.0 / std::sqrt(2048.0);
    } else {
      HF_FAIL("fill_random_weights: no rule for tensor '", name, "'");
    }
    const uint64_t key = fnv1a64(name) ^ (seed * kGolden);
    std::vector<double> v(static_cast<size_t>(t.numel()));
    for (size_t i = 0; i < v.size(); ++i) {
      const double u = static_cast<double>(splitmix64(key + (i + 1) * kGolden) >> 11) * 0x1.0p-53;
      v[i] = shifted ? 0.5 + u : (2.0 * u - 1.0) * a;
    }
    target.copy_(Tensor::from_vector<double>(v, t.shape()));
  }
}

}  // namespace hf::inception
