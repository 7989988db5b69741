// Matrix products on Eigen: matmul with torch.matmul's rules (1-D operands, broadcast batch dimensions)
// and linear (x W^T + b).
#pragma once
#include "framework/core/tensor.h"

namespace hf {

Tensor matmul(const Tensor& a, const Tensor& b);
// x: [..., in], weight: [out, in], bias: [out] or undefined.
Tensor linear(const Tensor& x, const Tensor& weight, const Tensor& bias = Tensor());

}  // namespace hf
