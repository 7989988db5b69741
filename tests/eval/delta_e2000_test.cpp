// CIEDE2000 (eval/delta_e2000.h) on test pairs of Sharma, Wu & Dalal 2005 (Table 1), symmetric, 0 for equal colours.
#include <gtest/gtest.h>

#include "eval/delta_e2000.h"

namespace hf::eval {
namespace {

TEST(DeltaE2000, SharmaTestPairs) {
  struct Pair {
    data::Lab a, b;
    double de;
  };
  const Pair pairs[] = {
      {{50.0, 2.6772, -79.7751}, {50.0, 0.0, -82.7485}, 2.0425},
      {{50.0, 3.1571, -77.2803}, {50.0, 0.0, -82.7485}, 2.8615},
      {{50.0, 2.8361, -74.0200}, {50.0, 0.0, -82.7485}, 3.4412},
      {{50.0, 0.0, 0.0}, {50.0, -1.0, 2.0}, 2.3669},
      {{50.0, 2.5, 0.0}, {73.0, 25.0, -18.0}, 27.1492},
      {{60.2574, -34.0099, 36.2677}, {60.4626, -34.1751, 39.4387}, 1.2644},
  };
  for (const Pair& p : pairs) {
    EXPECT_NEAR(delta_e2000(p.a, p.b), p.de, 1e-4);
    EXPECT_NEAR(delta_e2000(p.b, p.a), p.de, 1e-4);
  }
  EXPECT_EQ(delta_e2000({40, 10, 20}, {40, 10, 20}), 0.0);
}

}  // namespace
}  // namespace hf::eval
