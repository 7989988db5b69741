#include "models/inception/inception_blocks.h"

#include <string>

#include "framework/ops/concat.h"
#include "framework/ops/pool.h"

namespace hf::inception {

namespace {

std::shared_ptr<BasicConv2d> add(Module& m, const std::string& name, std::shared_ptr<BasicConv2d> c) {
  return m.register_module(name, std::move(c));
}

std::shared_ptr<BasicConv2d> conv(Module& m, const std::string& name, int64_t in, int64_t out, int64_t k,
                                  int64_t stride, int64_t pad, DType dt) {
  return add(m, name, std::make_shared<BasicConv2d>(in, out, k, stride, pad, dt));
}

// The factorised kernels: (1, n) with padding (0, n/2), or (n, 1) with (n/2, 0).
std::shared_ptr<BasicConv2d> row(Module& m, const std::string& name, int64_t in, int64_t out, int64_t n, DType dt) {
  return add(m, name, std::make_shared<BasicConv2d>(in, out, std::array<int64_t, 2>{1, n}, 1,
                                                    std::array<int64_t, 2>{0, n / 2}, dt));
}
std::shared_ptr<BasicConv2d> col(Module& m, const std::string& name, int64_t in, int64_t out, int64_t n, DType dt) {
  return add(m, name, std::make_shared<BasicConv2d>(in, out, std::array<int64_t, 2>{n, 1}, 1,
                                                    std::array<int64_t, 2>{n / 2, 0}, dt));
}

// F.avg_pool2d(x, 3, stride 1, padding 1, count_include_pad=False): TensorFlow's average pool.
Tensor tf_avg_pool(const Tensor& x) { return avg_pool2d(x, 3, 1, 1, /*count_include_pad=*/false); }

}  // namespace

InceptionA::InceptionA(int64_t in, int64_t pool_features, DType dt) {
  branch1x1 = conv(*this, "branch1x1", in, 64, 1, 1, 0, dt);
  branch5x5_1 = conv(*this, "branch5x5_1", in, 48, 1, 1, 0, dt);
  branch5x5_2 = conv(*this, "branch5x5_2", 48, 64, 5, 1, 2, dt);
  branch3x3dbl_1 = conv(*this, "branch3x3dbl_1", in, 64, 1, 1, 0, dt);
  branch3x3dbl_2 = conv(*this, "branch3x3dbl_2", 64, 96, 3, 1, 1, dt);
  branch3x3dbl_3 = conv(*this, "branch3x3dbl_3", 96, 96, 3, 1, 1, dt);
  branch_pool = conv(*this, "branch_pool", in, pool_features, 1, 1, 0, dt);
}

Tensor InceptionA::forward(const Tensor& x) const {
  const Tensor b1 = (*branch1x1)(x);
  const Tensor b5 = (*branch5x5_2)((*branch5x5_1)(x));
  const Tensor b3 = (*branch3x3dbl_3)((*branch3x3dbl_2)((*branch3x3dbl_1)(x)));
  const Tensor bp = (*branch_pool)(tf_avg_pool(x));
  return concat({b1, b5, b3, bp}, 1);
}

InceptionB::InceptionB(int64_t in, DType dt) {
  branch3x3 = conv(*this, "branch3x3", in, 384, 3, 2, 0, dt);
  branch3x3dbl_1 = conv(*this, "branch3x3dbl_1", in, 64, 1, 1, 0, dt);
  branch3x3dbl_2 = conv(*this, "branch3x3dbl_2", 64, 96, 3, 1, 1, dt);
  branch3x3dbl_3 = conv(*this, "branch3x3dbl_3", 96, 96, 3, 2, 0, dt);
}

Tensor InceptionB::forward(const Tensor& x) const {
  const Tensor b3 = (*branch3x3)(x);
  const Tensor bd = (*branch3x3dbl_3)((*branch3x3dbl_2)((*branch3x3dbl_1)(x)));
  return concat({b3, bd, max_pool2d(x, 3, 2)}, 1);
}

InceptionC::InceptionC(int64_t in, int64_t c7, DType dt) {
  branch1x1 = conv(*this, "branch1x1", in, 192, 1, 1, 0, dt);
  branch7x7_1 = conv(*this, "branch7x7_1", in, c7, 1, 1, 0, dt);
  branch7x7_2 = row(*this, "branch7x7_2", c7, c7, 7, dt);
  branch7x7_3 = col(*this, "branch7x7_3", c7, 192, 7, dt);
  branch7x7dbl_1 = conv(*this, "branch7x7dbl_1", in, c7, 1, 1, 0, dt);
  branch7x7dbl_2 = col(*this, "branch7x7dbl_2", c7, c7, 7, dt);
  branch7x7dbl_3 = row(*this, "branch7x7dbl_3", c7, c7, 7, dt);
  branch7x7dbl_4 = col(*this, "branch7x7dbl_4", c7, c7, 7, dt);
  branch7x7dbl_5 = row(*this, "branch7x7dbl_5", c7, 192, 7, dt);
  branch_pool = conv(*this, "branch_pool", in, 192, 1, 1, 0, dt);
}

Tensor InceptionC::forward(const Tensor& x) const {
  const Tensor b1 = (*branch1x1)(x);
  const Tensor b7 = (*branch7x7_3)((*branch7x7_2)((*branch7x7_1)(x)));
  Tensor bd = (*branch7x7dbl_1)(x);
  bd = (*branch7x7dbl_5)((*branch7x7dbl_4)((*branch7x7dbl_3)((*branch7x7dbl_2)(bd))));
  const Tensor bp = (*branch_pool)(tf_avg_pool(x));
  return concat({b1, b7, bd, bp}, 1);
}

InceptionD::InceptionD(int64_t in, DType dt) {
  branch3x3_1 = conv(*this, "branch3x3_1", in, 192, 1, 1, 0, dt);
  branch3x3_2 = conv(*this, "branch3x3_2", 192, 320, 3, 2, 0, dt);
  branch7x7x3_1 = conv(*this, "branch7x7x3_1", in, 192, 1, 1, 0, dt);
  branch7x7x3_2 = row(*this, "branch7x7x3_2", 192, 192, 7, dt);
  branch7x7x3_3 = col(*this, "branch7x7x3_3", 192, 192, 7, dt);
  branch7x7x3_4 = conv(*this, "branch7x7x3_4", 192, 192, 3, 2, 0, dt);
}

Tensor InceptionD::forward(const Tensor& x) const {
  const Tensor b3 = (*branch3x3_2)((*branch3x3_1)(x));
  const Tensor b7 = (*branch7x7x3_4)((*branch7x7x3_3)((*branch7x7x3_2)((*branch7x7x3_1)(x))));
  return concat({b3, b7, max_pool2d(x, 3, 2)}, 1);
}

InceptionE::InceptionE(int64_t in, Pool p, DType dt) : pool(p) {
  branch1x1 = conv(*this, "branch1x1", in, 320, 1, 1, 0, dt);
  branch3x3_1 = conv(*this, "branch3x3_1", in, 384, 1, 1, 0, dt);
  branch3x3_2a = row(*this, "branch3x3_2a", 384, 384, 3, dt);
  branch3x3_2b = col(*this, "branch3x3_2b", 384, 384, 3, dt);
  branch3x3dbl_1 = conv(*this, "branch3x3dbl_1", in, 448, 1, 1, 0, dt);
  branch3x3dbl_2 = conv(*this, "branch3x3dbl_2", 448, 384, 3, 1, 1, dt);
  branch3x3dbl_3a = row(*this, "branch3x3dbl_3a", 384, 384, 3, dt);
  branch3x3dbl_3b = col(*this, "branch3x3dbl_3b", 384, 384, 3, dt);
  branch_pool = conv(*this, "branch_pool", in, 192, 1, 1, 0, dt);
}

Tensor InceptionE::forward(const Tensor& x) const {
  const Tensor b1 = (*branch1x1)(x);
  const Tensor t3 = (*branch3x3_1)(x);
  const Tensor b3 = concat({(*branch3x3_2a)(t3), (*branch3x3_2b)(t3)}, 1);
  const Tensor td = (*branch3x3dbl_2)((*branch3x3dbl_1)(x));
  const Tensor bd = concat({(*branch3x3dbl_3a)(td), (*branch3x3dbl_3b)(td)}, 1);
  const Tensor pooled = pool == Pool::average ? tf_avg_pool(x) : max_pool2d(x, 3, 1, 1);
  return concat({b1, b3, bd, (*branch_pool)(pooled)}, 1);
}

}  // namespace hf::inception
