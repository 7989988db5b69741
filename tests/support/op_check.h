// The one harness every op test uses: float64 inputs away from kinks, first- and second-gradient checks
// against central differences, and the location of ../shared.
#pragma once
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "framework/autograd/gradcheck.h"
#include "framework/core/rng.h"
#include "framework/core/threads.h"
#include "framework/core/tensor.h"

namespace hf::test {

// Uniform float64 values in [lo, hi), requiring grad unless told otherwise.
Tensor uniform64(const Shape& shape, uint64_t seed, double lo = -1.0, double hi = 1.0, bool requires_grad = true);
// Like uniform64, but |value| >= margin (kinks of abs, relu, clamp... at 0 are avoided).
Tensor away_from_zero64(const Shape& shape, uint64_t seed, double margin = 0.1, double hi = 1.0);

// gradcheck and gradgradcheck of f at inputs; a failure names `what`.
void expect_gradients(const std::string& what, const DiffFunction& f, const Tensors& inputs,
                      const GradcheckOptions& opt = {});

// A float64 tensor of `shape` holding `values` (row-major).
Tensor t64(const std::vector<double>& values, const Shape& shape);

// Elementwise |got - want| <= tol (exact matches, infinities included, always pass); names the first bad element.
void expect_values(const Tensor& got, const std::vector<double>& want, double tol = 1e-12);
void expect_near(const std::vector<double>& got, const std::vector<double>& want, double tol = 1e-12);

// Runs f and expects an hf::Error whose message contains every one of `parts`.
void expect_error(const std::function<void()>& f, std::initializer_list<std::string_view> parts);
inline void expect_error(const std::function<void()>& f, const std::string& part) { expect_error(f, {part}); }
// The message of the hf::Error that f throws ("" when it throws none).
std::string error_message(const std::function<void()>& f);

// Runs `run` with 1 and with 4 threads (restoring the pool size) and expects identical results.
template <typename F>
void expect_same_for_1_and_4_threads(F&& run) {
  const int saved = num_threads();
  set_num_threads(1);
  auto one = run();
  set_num_threads(4);
  auto many = run();
  set_num_threads(saved);
  EXPECT_EQ(one, many);
}

// <source root>/../shared, or $HEADFORGE_SHARED; nullopt when absent.
std::optional<std::filesystem::path> shared_dir();

}  // namespace hf::test

// Skips the current test with a message when ../shared is not there (a user's fresh clone).
#define HF_REQUIRE_SHARED(var)                                                                   \
  auto var##_opt = ::hf::test::shared_dir();                                                     \
  if (!var##_opt) GTEST_SKIP() << "shared data not found (set HEADFORGE_SHARED or place it at "  \
                                  "<source root>/../shared)";                                     \
  const std::filesystem::path var = *var##_opt
