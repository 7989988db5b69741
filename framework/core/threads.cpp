#include "framework/core/threads.h"

#include <omp.h>

#include <cstdlib>
#include <string>

namespace hf {
namespace {

int threads_from_env() {
  const char* env = std::getenv("HEADFORGE_THREADS");
  if (env && *env) {
    char* end = nullptr;
    long v = std::strtol(env, &end, 10);
    if (end && *end == '\0' && v > 0) return static_cast<int>(v);
  }
  return omp_get_num_procs();
}

int& pool_size() {
  static int n = [] {
    int t = threads_from_env();
    omp_set_num_threads(t);
    return t;
  }();
  return n;
}

// Size the pool at program start so that every OpenMP region (Eigen's included) uses it.
const int kInitialised = pool_size();

}  // namespace

int num_threads() { return pool_size(); }

void set_num_threads(int n) {
  if (n < 1) n = 1;
  pool_size() = n;
  omp_set_num_threads(n);
}

}  // namespace hf
