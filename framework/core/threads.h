// The one OpenMP pool: sized by HEADFORGE_THREADS (default: all cores) when the program starts.
#pragma once
#include <cstdint>

namespace hf {

int num_threads();
void set_num_threads(int n);

// Runs body(i) for i in [0, n) across the pool (static schedule) when `parallel` and n > 1.
template <typename Body>
void parallel_for(int64_t n, Body&& body, bool parallel = true) {
  if (!parallel || n < 2 || num_threads() < 2) {
    for (int64_t i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (int64_t i = 0; i < n; ++i) body(i);
}

}  // namespace hf
