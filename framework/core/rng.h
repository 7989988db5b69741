// Seeded random streams (PCG32, O'Neill 2014): one generator per purpose, state saved in checkpoints.
#pragma once
#include <cstdint>

namespace hf {

class Generator {
 public:
  explicit Generator(uint64_t seed = 0, uint64_t stream = 0) { seed_stream(seed, stream); }
  void seed_stream(uint64_t seed, uint64_t stream);

  uint32_t next_u32();
  uint64_t next_u64();
  double uniform();  // [0, 1), 53 random bits
  double normal();   // standard normal (Box-Muller, second value cached)
  // Uniform integer in [0, n).
  uint64_t below(uint64_t n);

  struct State {
    uint64_t state, inc;
    bool has_spare;
    double spare;
  };
  State state() const { return {state_, inc_, has_spare_, spare_}; }
  void set_state(const State& s);

 private:
  uint64_t state_ = 0, inc_ = 1;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// The process-wide default stream, used where an op is not handed a generator.
Generator& default_generator();
void manual_seed(uint64_t seed);

}  // namespace hf
