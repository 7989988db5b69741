// torchvision's BasicConv2d as the FID Inception-v3 uses it (spec §9.1): a convolution without bias, BatchNorm2d
// with eps 1e-3, ReLU; state-dict names "conv.weight" and "bn.*" as in torchvision. Inference only: the network
// is a fixed feature extractor, so the batch norm always uses its running statistics.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "framework/nn/batch_norm2d.h"
#include "framework/nn/module.h"
#include "framework/ops/conv_kernels.h"

namespace hf::inception {

// A bias-free convolution weight under the name "weight", with per-axis kernel, stride and padding (the
// factorised 1x7 / 7x1 and 1x3 / 3x1 kernels of Inception-v3 need them).
class KernelConv : public Module {
 public:
  KernelConv(int64_t in, int64_t out, std::array<int64_t, 2> kernel, int64_t stride, std::array<int64_t, 2> padding,
             DType dtype);
  Tensor forward(const Tensor& x) const;
  std::string describe() const;

  int64_t in_channels, out_channels;
  std::array<int64_t, 2> kernel;
  Tensor weight;  // [out, in, kh, kw]
  Conv2dGeometry geometry;
};

class BasicConv2d : public Module {
 public:
  // Zero weights, BatchNorm2d's reset statistics: the values come from a checkpoint or random_weights().
  BasicConv2d(int64_t in, int64_t out, std::array<int64_t, 2> kernel, int64_t stride = 1,
              std::array<int64_t, 2> padding = {0, 0}, DType dtype = DType::f32);
  BasicConv2d(int64_t in, int64_t out, int64_t kernel, int64_t stride = 1, int64_t padding = 0,
              DType dtype = DType::f32)
      : BasicConv2d(in, out, {kernel, kernel}, stride, {padding, padding}, dtype) {}

  // x [N, in, H, W] -> relu(bn(conv(x))) [N, out, Ho, Wo]. The eval-mode batch norm is folded into the
  // convolution's weight and bias (w * g / sqrt(v + eps), b - m * g / sqrt(v + eps)): one pass over the output
  // instead of three; the fold costs one pass over the weights per call.
  Tensor forward(const Tensor& x) const;
  Tensor operator()(const Tensor& x) const { return forward(x); }

  std::shared_ptr<KernelConv> conv;
  std::shared_ptr<BatchNorm2d> bn;
};

}  // namespace hf::inception
