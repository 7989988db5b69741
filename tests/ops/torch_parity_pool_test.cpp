// PyTorch parity of pooling and resampling (fixtures from scripts/make_torch_fixtures.py; upfirdn2d against
// StyleGAN2-ADA's _upfirdn2d_ref written with torch ops), in float32 and float64: forward and input gradient.
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "framework/ops/pool.h"
#include "framework/ops/resample.h"
#include "tests/support/fixtures.h"

namespace hf {
namespace {

using test::Fixture;
using test::ParityInputs;

std::array<int64_t, 2> pair(const Fixture& fx, const std::string& name) {
  const auto v = fx.ints(name);
  return {v.at(0), v.at(1)};
}

// Both dtypes, with x as stored and as a channels-last copy.
void parity(const std::string& name, const std::function<Tensor(const Fixture&, const Tensor&, DType)>& op) {
  Fixture fx = Fixture::named(name);
  test::for_each_float_dtype([&](DType dtype) {
    test::expect_parity(fx, dtype, {"x"}, [&](const ParityInputs& in) { return op(fx, in["x"], dtype); });
    test::expect_parity(fx, dtype, {"x"}, [&](const ParityInputs& in) {
      return op(fx, test::channels_last(in["x"]), dtype);
    }, {}, ", channels-last input");
  });
}

Tensor avg(const Fixture& fx, const Tensor& x, DType) {
  return avg_pool2d(x, pair(fx, "kernel"), pair(fx, "stride"), pair(fx, "padding"),
                    fx.integer("count_include_pad") != 0, fx.integer("ceil_mode") != 0);
}

Tensor maxp(const Fixture& fx, const Tensor& x, DType) {
  return max_pool2d(x, pair(fx, "kernel"), pair(fx, "stride"), pair(fx, "padding"), fx.integer("ceil_mode") != 0);
}

TEST(TorchParityPool, AvgPool2dK2) { parity("avg_pool2d_k2", avg); }
TEST(TorchParityPool, AvgPool2dPadCountIncluded) { parity("avg_pool2d_pad_include", avg); }
TEST(TorchParityPool, AvgPool2dPadCountExcluded) { parity("avg_pool2d_pad_exclude", avg); }
TEST(TorchParityPool, AvgPool2dAsymmetric) { parity("avg_pool2d_asymmetric", avg); }
TEST(TorchParityPool, MaxPool2dK2) { parity("max_pool2d_k2", maxp); }
TEST(TorchParityPool, MaxPool2dPad) { parity("max_pool2d_pad", maxp); }
TEST(TorchParityPool, AvgPool2dCeilModeCountIncluded) { parity("avg_pool2d_ceil_include", avg); }
TEST(TorchParityPool, AvgPool2dCeilModeCountExcluded) { parity("avg_pool2d_ceil_exclude", avg); }
TEST(TorchParityPool, AvgPool2dCeilModeNoPadding) { parity("avg_pool2d_ceil_nopad", avg); }
TEST(TorchParityPool, MaxPool2dCeilMode) { parity("max_pool2d_ceil", maxp); }
// Many equal maxima (integer values, zeros as after a ReLU): the gradient goes to the first in row-major order.
TEST(TorchParityPool, MaxPool2dTiesOverlappingWindows) { parity("max_pool2d_ties_overlap", maxp); }
TEST(TorchParityPool, MaxPool2dTies) { parity("max_pool2d_ties_k2", maxp); }

// The fixture's 2-D filter, or (separable) the normalised 1-D [1, 3, 3, 1] that the 4x4 fixture filter is the
// outer product of.
Tensor fir(const Fixture& fx, const Tensor& x, DType dtype, bool separable) {
  const auto p = fx.ints("padding"), up = fx.ints("up"), down = fx.ints("down");  // (x, y) factors
  Upfirdn2dParams params{up.at(0), up.at(1), down.at(0), down.at(1), p.at(0), p.at(1), p.at(2), p.at(3),
                         fx.integer("flip_filter") != 0, fx.number("gain")};
  Tensor filter = separable ? setup_filter({1, 3, 3, 1}, true, false, 1.0, true, dtype) : fx.get("filter", dtype);
  return upfirdn2d(x, filter, params);
}

Tensor fir2d(const Fixture& fx, const Tensor& x, DType dtype) { return fir(fx, x, dtype, false); }
Tensor fir1d(const Fixture& fx, const Tensor& x, DType dtype) { return fir(fx, x, dtype, true); }

TEST(TorchParityResample, Upfirdn2dUp2) { parity("upfirdn2d_up2", fir2d); }
TEST(TorchParityResample, Upfirdn2dUp2Separable) { parity("upfirdn2d_up2", fir1d); }
TEST(TorchParityResample, Upfirdn2dDown2) { parity("upfirdn2d_down2", fir2d); }
TEST(TorchParityResample, Upfirdn2dDown2Separable) { parity("upfirdn2d_down2", fir1d); }
TEST(TorchParityResample, Upfirdn2dAsymmetricFilterUp2) { parity("upfirdn2d_asym_up2", fir2d); }
TEST(TorchParityResample, Upfirdn2dAsymmetricFilterFlippedDown2) { parity("upfirdn2d_asym_flip_down2", fir2d); }
TEST(TorchParityResample, Upfirdn2dNegativePaddingCrops) { parity("upfirdn2d_crop", fir2d); }
TEST(TorchParityResample, Upfirdn2dPerAxisFactors) { parity("upfirdn2d_per_axis", fir2d); }

// StyleGAN2-ADA's upsample2d / downsample2d wrappers give the same as the explicit padding of the fixtures.
TEST(TorchParityResample, Upsample2dAndDownsample2d) {
  parity("upfirdn2d_up2", [](const Fixture&, const Tensor& x, DType dtype) {
    return upsample2d(x, setup_filter({1, 3, 3, 1}, true, false, 1.0, std::nullopt, dtype), 2);
  });
  parity("upfirdn2d_down2", [](const Fixture&, const Tensor& x, DType dtype) {
    return downsample2d(x, setup_filter({1, 3, 3, 1}, true, false, 1.0, std::nullopt, dtype), 2);
  });
}

Tensor bilinear(const Fixture& fx, const Tensor& x, DType) {
  const auto s = fx.ints("size");
  return resize_bilinear(x, s.at(0), s.at(1));
}

Tensor nearest(const Fixture& fx, const Tensor& x, DType) {
  const auto s = fx.ints("size");
  return resize_nearest(x, s.at(0), s.at(1));
}

TEST(TorchParityResample, BilinearUp) { parity("resize_bilinear_up", bilinear); }
TEST(TorchParityResample, BilinearDown) { parity("resize_bilinear_down", bilinear); }
TEST(TorchParityResample, NearestUp) { parity("resize_nearest_up", nearest); }
TEST(TorchParityResample, NearestDown) { parity("resize_nearest_down", nearest); }
TEST(TorchParityResample, BilinearUp2) { parity("resize_bilinear_up2", bilinear); }
TEST(TorchParityResample, NearestUp2) { parity("resize_nearest_up2", nearest); }
TEST(TorchParityResample, BilinearOddRatios) { parity("resize_bilinear_odd", bilinear); }
TEST(TorchParityResample, NearestOddRatios) { parity("resize_nearest_odd", nearest); }
// 26 -> 22 rows and 39 -> 33 columns: torch's float32 scale (in / out rounded down) makes output row 11 read row 12
// and output columns 11, 22 read columns 12, 25, where the exact ratio gives 13, 13, 26.
TEST(TorchParityResample, NearestFloatScaleRounding) { parity("resize_nearest_odd2", nearest); }

TEST(TorchParityResample, PixelShuffle) {
  parity("pixel_shuffle",
         [](const Fixture& fx, const Tensor& x, DType) { return pixel_shuffle(x, fx.integer("factor")); });
}

TEST(TorchParityResample, PixelUnshuffle) {
  parity("pixel_unshuffle",
         [](const Fixture& fx, const Tensor& x, DType) { return pixel_unshuffle(x, fx.integer("factor")); });
}

}  // namespace
}  // namespace hf
