// The reference convolution kernels: im2col / col2im around Eigen GEMMs, group by group. Work is cut into units
// of a fixed size (a block of output pixels, or a block of input channels), each computed by the same sequence of
// operations whatever the thread count, so results do not depend on how many threads share them. Readable first:
// the fast float32 route is oneDNN; the tests compare both against this.
#include <Eigen/Core>
#include <algorithm>
#include <vector>

#include "framework/core/threads.h"
#include "framework/ops/activation.h"
#include "framework/ops/conv_kernels.h"

namespace hf {

namespace {

template <typename T>
using RowMat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Outer = Eigen::OuterStride<>;

constexpr int64_t kPixels = 256;   // output pixels per im2col block (bounds the column buffer of one unit)
constexpr int64_t kChannels = 16;  // input channels per unit of the gradient kernels
constexpr int64_t kParallelWork = 1 << 16;  // multiply-adds below which threads cost more than they give

// Sizes of one convolution: x [n, c, h, w], weight [oc, c / groups, kh, kw], y [n, oc, ho, wo].
struct Dims {
  int64_t n, c, h, w;
  int64_t oc, kh, kw;
  int64_t ho, wo;
  int64_t groups, cg, og;  // input and output channels per group
  int64_t pixels() const { return ho * wo; }
  int64_t taps() const { return kh * kw; }
  int64_t work() const { return n * oc * cg * taps() * pixels(); }
};

// The ops (ops/conv.cpp) check shapes with messages for users; this guards the kernels' own memory accesses.
Dims dims_of(const Shape& x, const Shape& w, const Conv2dGeometry& g, const char* op) {
  HF_CHECK(x.size() == 4 && w.size() == 4, op, ": expected 4-D input and weight, got ", shape_str(x), " and ",
           shape_str(w));
  HF_CHECK(g.groups >= 1 && g.stride_h >= 1 && g.stride_w >= 1 && g.dilation_h >= 1 && g.dilation_w >= 1 &&
               g.pad_h >= 0 && g.pad_w >= 0,
           op, ": invalid geometry");
  Dims d{x[0], x[1], x[2], x[3], w[0], w[2], w[3], 0, 0, g.groups, x[1] / g.groups, w[0] / g.groups};
  HF_CHECK(d.c % g.groups == 0 && d.oc % g.groups == 0 && w[1] == d.cg && d.kh >= 1 && d.kw >= 1, op,
           ": weight ", shape_str(w), " does not fit input ", shape_str(x), " with ", g.groups, " groups");
  d.ho = conv_out_size(d.h, d.kh, g.stride_h, g.pad_h, g.dilation_h);
  d.wo = conv_out_size(d.w, d.kw, g.stride_w, g.pad_w, g.dilation_w);
  HF_CHECK(d.h + 2 * g.pad_h >= g.dilation_h * (d.kh - 1) + 1 && d.w + 2 * g.pad_w >= g.dilation_w * (d.kw - 1) + 1,
           op, ": kernel larger than the padded input ", shape_str(x));
  return d;
}

// A per-thread scratch buffer of at least n elements, kept between calls: the im2col columns of one unit (fresh
// allocations of this size would cost a page fault per page).
template <typename T>
T* scratch(int64_t n) {
  thread_local std::vector<T> buf;
  if (static_cast<int64_t>(buf.size()) < n) buf.resize(n);
  return buf.data();
}

// Weights and output gradients are read as row-major matrices.
Tensor dense(const Tensor& t) { return t.is_contiguous() ? t : t.contiguous_copy(); }

// Where kernel tap (i, j) of the output pixels [p0, p1) (p = oy * wo + ox) reads the input: calls
// f(p - p0, iy, ix) for each pixel whose tap lands inside the input (the others read padding zeros). Walks one
// output row at a time, so the in-range columns are found by arithmetic rather than tested pixel by pixel.
struct Taps {
  const Dims& d;
  const Conv2dGeometry& g;
  template <typename F>
  void each(int64_t p0, int64_t p1, int64_t i, int64_t j, F&& f) const {
    const int64_t off = j * g.dilation_w - g.pad_w;  // ix = ox * stride_w + off
    const int64_t first = off >= 0 ? 0 : (g.stride_w - 1 - off) / g.stride_w;
    const int64_t last = d.w - 1 - off >= 0 ? (d.w - 1 - off) / g.stride_w + 1 : 0;  // one past
    for (int64_t p = p0; p < p1;) {
      const int64_t oy = p / d.wo, ox0 = p % d.wo, ox1 = std::min(d.wo, ox0 + (p1 - p));
      const int64_t iy = oy * g.stride_h - g.pad_h + i * g.dilation_h;
      if (iy >= 0 && iy < d.h)
        for (int64_t ox = std::max(ox0, first); ox < std::min(ox1, last); ++ox)
          f(p + (ox - ox0) - p0, iy, ox * g.stride_w + off);
      p += ox1 - ox0;
    }
  }
};

// col[(c - c0) * kh * kw + i * kw + j, p - p0] = x[n, c, tap (i, j) of output pixel p] for channels [c0, c1)
// and output pixels [p0, p1); zero in the padding. x is read through its strides xs (any layout).
template <typename T>
void im2col(const T* x, const Shape& xs, const Dims& d, const Conv2dGeometry& g, int64_t n, int64_t c0, int64_t c1,
            int64_t p0, int64_t p1, T* col) {
  const Taps taps{d, g};
  const int64_t np = p1 - p0;
  std::fill(col, col + (c1 - c0) * d.taps() * np, T(0));
  for (int64_t c = c0; c < c1; ++c) {
    const T* xc = x + n * xs[0] + c * xs[1];
    for (int64_t i = 0; i < d.kh; ++i)
      for (int64_t j = 0; j < d.kw; ++j) {
        T* row = col + (((c - c0) * d.kh + i) * d.kw + j) * np;
        taps.each(p0, p1, i, j, [&](int64_t q, int64_t iy, int64_t ix) { row[q] = xc[iy * xs[2] + ix * xs[3]]; });
      }
  }
}

// The adjoint of im2col: gx[n, c, tap (i, j) of p] += col[...] into the contiguous NCHW gradient gx.
template <typename T>
void col2im(const T* col, const Dims& d, const Conv2dGeometry& g, int64_t n, int64_t c0, int64_t c1,
            int64_t p0, int64_t p1, T* gx) {
  const Taps taps{d, g};
  const int64_t np = p1 - p0;
  for (int64_t c = c0; c < c1; ++c) {
    T* gc = gx + (n * d.c + c) * d.h * d.w;
    for (int64_t i = 0; i < d.kh; ++i)
      for (int64_t j = 0; j < d.kw; ++j) {
        const T* row = col + (((c - c0) * d.kh + i) * d.kw + j) * np;
        taps.each(p0, p1, i, j, [&](int64_t q, int64_t iy, int64_t ix) { gc[iy * d.w + ix] += row[q]; });
      }
  }
}

int64_t blocks(int64_t n, int64_t block) { return (n + block - 1) / block; }

// y[n, group rows, pixel block] = W_group [og, cg * kh * kw] * im2col(x); one unit per (n, group, pixel block).
Tensor reference_forward(const Tensor& x, const Tensor& w_in, const Conv2dGeometry& g) {
  HF_CHECK(x.dtype() == w_in.dtype(), "conv2d: dtype mismatch between ", x.describe(), " and ", w_in.describe());
  const Dims d = dims_of(x.shape(), w_in.shape(), g, "conv2d");
  const Tensor w = dense(w_in);
  Tensor y = Tensor::empty({d.n, d.oc, d.ho, d.wo}, x.dtype());
  dispatch_float(x.dtype(), "conv2d", [&]<typename T>() {
    const T* px = x.data<T>();
    T* py = y.data<T>();
    Eigen::Map<const RowMat<T>> W(w.data<T>(), d.oc, d.cg * d.taps());
    const int64_t P = d.pixels(), pb = blocks(P, kPixels);
    parallel_for(d.n * d.groups * pb, [&](int64_t u) {
      const int64_t n = u / (d.groups * pb), grp = (u / pb) % d.groups;
      const int64_t p0 = (u % pb) * kPixels, p1 = std::min(P, p0 + kPixels);
      T* col = scratch<T>(d.cg * d.taps() * (p1 - p0));
      im2col(px, x.strides(), d, g, n, grp * d.cg, (grp + 1) * d.cg, p0, p1, col);
      Eigen::Map<const RowMat<T>> cols(col, d.cg * d.taps(), p1 - p0);
      Eigen::Map<RowMat<T>, 0, Outer> out(py + (n * d.oc + grp * d.og) * P + p0, d.og, p1 - p0, Outer(P));
      out.noalias() = W.middleRows(grp * d.og, d.og) * cols;
    }, d.work() >= kParallelWork);
  });
  return y;
}

// gx = col2im(W_group^T gy); one unit per (n, group, block of input channels), each owning its slice of gx and
// walking the pixel blocks in order.
Tensor reference_backward_input(const Tensor& gy_in, const Tensor& w_in, const Shape& input_shape,
                                const Conv2dGeometry& g) {
  HF_CHECK(gy_in.dtype() == w_in.dtype(), "conv2d_input_grad: dtype mismatch between ", gy_in.describe(), " and ",
           w_in.describe());
  const Dims d = dims_of(input_shape, w_in.shape(), g, "conv2d_input_grad");
  HF_CHECK(gy_in.shape() == Shape({d.n, d.oc, d.ho, d.wo}), "conv2d_input_grad: output gradient ",
           gy_in.describe(), " does not match input ", shape_str(input_shape), " and weight ", w_in.describe());
  const Tensor gy = dense(gy_in), w = dense(w_in);
  Tensor gx = Tensor::zeros(input_shape, gy.dtype());
  dispatch_float(gy.dtype(), "conv2d_input_grad", [&]<typename T>() {
    const T* pgy = gy.data<T>();
    T* pgx = gx.data<T>();
    Eigen::Map<const RowMat<T>> W(w.data<T>(), d.oc, d.cg * d.taps());
    const int64_t P = d.pixels(), pb = blocks(P, kPixels), cb = blocks(d.cg, kChannels);
    parallel_for(d.n * d.groups * cb, [&](int64_t u) {
      const int64_t n = u / (d.groups * cb), grp = (u / cb) % d.groups;
      const int64_t c0 = grp * d.cg + (u % cb) * kChannels, c1 = std::min((grp + 1) * d.cg, c0 + kChannels);
      const auto Wt = W.block(grp * d.og, (c0 - grp * d.cg) * d.taps(), d.og, (c1 - c0) * d.taps()).transpose();
      T* col = scratch<T>((c1 - c0) * d.taps() * std::min(P, kPixels));
      for (int64_t b = 0; b < pb; ++b) {
        const int64_t p0 = b * kPixels, p1 = std::min(P, p0 + kPixels);
        Eigen::Map<const RowMat<T>, 0, Outer> G(pgy + (n * d.oc + grp * d.og) * P + p0, d.og, p1 - p0, Outer(P));
        Eigen::Map<RowMat<T>>(col, (c1 - c0) * d.taps(), p1 - p0).noalias() = Wt * G;
        col2im(col, d, g, n, c0, c1, p0, p1, pgx);
      }
    }, d.work() >= kParallelWork);
  });
  return gx;
}

// gw[group rows, channel block columns] = sum over n and pixel blocks, in that fixed order, of gy im2col(x)^T;
// one unit per (group, block of input channels), each owning its columns of gw.
Tensor reference_backward_weight(const Tensor& x, const Tensor& gy_in, const Shape& weight_shape,
                                 const Conv2dGeometry& g) {
  HF_CHECK(x.dtype() == gy_in.dtype(), "conv2d_weight_grad: dtype mismatch between ", x.describe(), " and ",
           gy_in.describe());
  const Dims d = dims_of(x.shape(), weight_shape, g, "conv2d_weight_grad");
  HF_CHECK(gy_in.shape() == Shape({d.n, d.oc, d.ho, d.wo}), "conv2d_weight_grad: output gradient ",
           gy_in.describe(), " does not match input ", x.describe(), " and weight ", shape_str(weight_shape));
  const Tensor gy = dense(gy_in);
  Tensor gw = Tensor::zeros(weight_shape, x.dtype());
  dispatch_float(x.dtype(), "conv2d_weight_grad", [&]<typename T>() {
    const T* px = x.data<T>();
    const T* pgy = gy.data<T>();
    Eigen::Map<RowMat<T>> GW(gw.data<T>(), d.oc, d.cg * d.taps());
    const int64_t P = d.pixels(), pb = blocks(P, kPixels), cb = blocks(d.cg, kChannels);
    parallel_for(d.groups * cb, [&](int64_t u) {
      const int64_t grp = u / cb;
      const int64_t c0 = grp * d.cg + (u % cb) * kChannels, c1 = std::min((grp + 1) * d.cg, c0 + kChannels);
      auto slab = GW.block(grp * d.og, (c0 - grp * d.cg) * d.taps(), d.og, (c1 - c0) * d.taps());
      T* col = scratch<T>((c1 - c0) * d.taps() * std::min(P, kPixels));
      for (int64_t n = 0; n < d.n; ++n)
        for (int64_t b = 0; b < pb; ++b) {
          const int64_t p0 = b * kPixels, p1 = std::min(P, p0 + kPixels);
          im2col(px, x.strides(), d, g, n, c0, c1, p0, p1, col);
          Eigen::Map<const RowMat<T>, 0, Outer> G(pgy + (n * d.oc + grp * d.og) * P + p0, d.og, p1 - p0, Outer(P));
          slab.noalias() += G * Eigen::Map<const RowMat<T>>(col, (c1 - c0) * d.taps(), p1 - p0).transpose();
        }
    }, d.work() >= kParallelWork);
  });
  return gw;
}

}  // namespace

Tensor conv_epilogue(Tensor y, const Tensor& bias, const ConvActivation& act) {
  if (bias.defined()) {
    HF_CHECK(bias.dim() == 1 && bias.size(0) == y.size(1) && bias.dtype() == y.dtype(), "conv2d: bias ",
             bias.describe(), " should be [", y.size(1), "] of the output's dtype");
    y.add_(Tensor::make_view(bias.storage(), bias.offset(), {1, y.size(1), 1, 1}, {0, bias.strides()[0], 0, 0},
                             bias.dtype()));
  }
  if (act.kind == ConvActivation::Kind::leaky_relu) return leaky_relu(y, act.negative_slope);
  if (act.kind == ConvActivation::Kind::prelu) return prelu(y, act.slopes);
  return y;
}

namespace {

Tensor reference_forward_inference(const Tensor& x, const Tensor& w, const Tensor& bias, const ConvActivation& act,
                                   const Conv2dGeometry& g) {
  return conv_epilogue(reference_forward(x, w, g), bias, act);
}

}  // namespace

const ConvKernels& conv_reference_kernels() {
  static const ConvKernels k{reference_forward, reference_forward_inference, reference_backward_input,
                             reference_backward_weight};
  return k;
}

}  // namespace hf
