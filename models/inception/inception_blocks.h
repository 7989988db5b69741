// The mixed blocks of the FID Inception-v3 (spec §9.1), as pytorch-fid's inception.py builds them on torchvision's
// Inception3: FIDInceptionA (Mixed_5b-5d), torchvision's InceptionB (Mixed_6a), FIDInceptionC (Mixed_6b-6e),
// torchvision's InceptionD (Mixed_7a), FIDInceptionE_1 (Mixed_7b) and FIDInceptionE_2 (Mixed_7c). The FID variants
// differ from torchvision's in their branch_pool: a 3x3 average pool that leaves the padding out of the divisor
// (TensorFlow's behaviour), and in Mixed_7c a 3x3 max pool. Branch and parameter names are torchvision's.
#pragma once
#include <cstdint>
#include <memory>

#include "framework/nn/module.h"
#include "models/inception/basic_conv2d.h"

namespace hf::inception {

// FIDInceptionA(in, pool_features): 64 + 64 + 96 + pool_features channels out.
class InceptionA : public Module {
 public:
  InceptionA(int64_t in, int64_t pool_features, DType dtype = DType::f32);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<BasicConv2d> branch1x1, branch5x5_1, branch5x5_2, branch3x3dbl_1, branch3x3dbl_2, branch3x3dbl_3,
      branch_pool;
};

// InceptionB(in): the grid reduction 35 -> 17; 384 + 96 + in channels out.
class InceptionB : public Module {
 public:
  explicit InceptionB(int64_t in, DType dtype = DType::f32);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<BasicConv2d> branch3x3, branch3x3dbl_1, branch3x3dbl_2, branch3x3dbl_3;
};

// FIDInceptionC(in, channels_7x7): the factorised 7x7 block; 4 x 192 channels out.
class InceptionC : public Module {
 public:
  InceptionC(int64_t in, int64_t channels_7x7, DType dtype = DType::f32);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<BasicConv2d> branch1x1, branch7x7_1, branch7x7_2, branch7x7_3, branch7x7dbl_1, branch7x7dbl_2,
      branch7x7dbl_3, branch7x7dbl_4, branch7x7dbl_5, branch_pool;
};

// InceptionD(in): the grid reduction 17 -> 8; 320 + 192 + in channels out.
class InceptionD : public Module {
 public:
  explicit InceptionD(int64_t in, DType dtype = DType::f32);
  Tensor forward(const Tensor& x) const;
  std::shared_ptr<BasicConv2d> branch3x3_1, branch3x3_2, branch7x7x3_1, branch7x7x3_2, branch7x7x3_3, branch7x7x3_4;
};

// FIDInceptionE_1 (pool = average, padding left out) or FIDInceptionE_2 (pool = max); 2048 channels out.
class InceptionE : public Module {
 public:
  enum class Pool { average, max };
  InceptionE(int64_t in, Pool pool, DType dtype = DType::f32);
  Tensor forward(const Tensor& x) const;
  Pool pool;
  std::shared_ptr<BasicConv2d> branch1x1, branch3x3_1, branch3x3_2a, branch3x3_2b, branch3x3dbl_1, branch3x3dbl_2,
      branch3x3dbl_3a, branch3x3dbl_3b, branch_pool;
};

}  // namespace hf::inception
