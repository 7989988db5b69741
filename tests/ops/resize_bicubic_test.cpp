// Bicubic resizing (framework/ops/resize_bicubic.h) against torch's interpolate(mode="bicubic", align_corners=False)
// with and without antialias (fixtures from scripts/make_superres_fixtures.py), constants kept, bad inputs.
#include <gtest/gtest.h>

#include "framework/ops/resize_bicubic.h"
#include "tests/support/fixtures.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

void bicubic_case(const char* name) {
  const test::Fixture fx = test::Fixture::named(std::string("superres/") + name);
  const std::vector<int64_t> size = fx.ints("size");
  const bool aa = fx.integer("antialias") != 0;
  test::for_each_float_dtype([&](DType dtype) {
    const Tensor y = resize_bicubic(fx.get("x", dtype), size[0], size[1], aa);
    test::expect_close(std::string(name) + " (" + dtype_name(dtype) + ")", y, fx.get("y"),
                       test::parity_tolerance(dtype));
  });
}

TEST(ResizeBicubic, MatchesTorch) {
  for (const char* n : {"bicubic_up", "bicubic_down", "bicubic_aa_up", "bicubic_aa_down", "bicubic_aa_down4"})
    bicubic_case(n);
}

TEST(ResizeBicubic, KeepsConstants) {
  const Tensor c = Tensor::full({1, 2, 12, 8}, 0.3, DType::f64);
  for (bool aa : {false, true})
    for (const auto& [h, w] : std::vector<std::pair<int64_t, int64_t>>{{3, 2}, {24, 17}, {12, 8}})
      test::expect_values(resize_bicubic(c, h, w, aa), std::vector<double>(static_cast<size_t>(2 * h * w), 0.3), 1e-12);
}

TEST(ResizeBicubic, BadInputs) {
  test::expect_error([] { resize_bicubic(Tensor::zeros({2, 3, 4}), 2, 2); }, {"resize_bicubic", "[N, C, H, W]"});
  test::expect_error([] { resize_bicubic(Tensor::zeros({1, 1, 4, 4}), 0, 2); }, {"resize_bicubic", "positive"});
  test::expect_error([] { resize_bicubic(Tensor::zeros({1, 1, 4, 4}, DType::i64), 2, 2); }, "float32 or float64");
  test::expect_error([] { resize_bicubic(Tensor::zeros({1, 1, 4, 4}).set_requires_grad(), 2, 2); }, "no gradient");
}

}  // namespace
}  // namespace hf
