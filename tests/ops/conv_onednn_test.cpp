// The oneDNN convolution kernels against naive direct-convolution loops (float64 sums), over strides, padding,
// dilation, groups, depthwise, 3-channel inputs, odd sizes and NCHW / channels-last / strided inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "framework/ops/conv_kernels.h"
#include "tests/support/op_check.h"

namespace hf {
namespace {

struct Case {
  const char* name;
  int64_t n, ci, h, w, co, kh, kw;
  Conv2dGeometry g;
};

Conv2dGeometry geo(int64_t sh, int64_t sw, int64_t ph, int64_t pw, int64_t dh = 1, int64_t dw = 1, int64_t groups = 1) {
  Conv2dGeometry g;
  g.stride_h = sh, g.stride_w = sw, g.pad_h = ph, g.pad_w = pw, g.dilation_h = dh, g.dilation_w = dw;
  g.groups = groups;
  return g;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"3x3 s1 p1, 3-channel input", 2, 3, 7, 6, 4, 3, 3, geo(1, 1, 1, 1)},
      {"3x3 s2 p1", 2, 5, 9, 8, 6, 3, 3, geo(2, 2, 1, 1)},
      {"3x2 stride (2,1) pad (0,2)", 1, 4, 7, 5, 3, 3, 2, geo(2, 1, 0, 2)},
      {"3x3 dilation 2 pad 2", 1, 4, 9, 9, 3, 3, 3, geo(1, 1, 2, 2, 2, 2)},
      {"dilation (1,3)", 2, 3, 6, 11, 5, 2, 3, geo(1, 2, 1, 0, 1, 3)},
      {"groups 2", 2, 6, 7, 7, 4, 3, 3, geo(1, 1, 1, 1, 1, 1, 2)},
      {"depthwise s2", 2, 8, 9, 7, 8, 3, 3, geo(2, 2, 1, 1, 1, 1, 8)},
      {"depthwise multiplier 2", 1, 3, 5, 6, 6, 3, 3, geo(1, 1, 1, 1, 1, 1, 3)},
      {"4x4 s2 p1", 1, 5, 8, 8, 6, 4, 4, geo(2, 2, 1, 1)},
      {"1x1 odd sizes", 3, 17, 5, 3, 19, 1, 1, geo(1, 1, 0, 0)},
      {"stride leaves a remainder", 2, 16, 8, 9, 16, 3, 3, geo(2, 3, 0, 0)},
      {"wide channels", 1, 32, 6, 6, 48, 3, 3, geo(1, 1, 1, 1)},
      {"1 channel, dilation 2, stride 2", 2, 1, 9, 8, 5, 3, 3, geo(2, 2, 2, 1, 2, 2)},
      {"4 channels 4x4 s2 p1", 2, 4, 8, 10, 7, 4, 4, geo(2, 2, 1, 1)},
      {"5 channels (oneDNN path) 3x3", 2, 5, 6, 7, 3, 3, 3, geo(1, 1, 1, 1)},
  };
  return c;
}

// x [N,Ci,H,W], w [Co,Ci/g,kh,kw] -> y [N,Co,Ho,Wo]; row-major double vectors.
struct Naive {
  Case c;
  int64_t ho, wo;
  explicit Naive(const Case& cc) : c(cc) {
    ho = conv_out_size(c.h, c.kh, c.g.stride_h, c.g.pad_h, c.g.dilation_h);
    wo = conv_out_size(c.w, c.kw, c.g.stride_w, c.g.pad_w, c.g.dilation_w);
  }
  // Calls f(x index, w index, y index) for every multiply-add of the convolution.
  template <typename F>
  void each(F&& f) const {
    const int64_t cig = c.ci / c.g.groups, cog = c.co / c.g.groups;
    for (int64_t n = 0; n < c.n; ++n)
      for (int64_t o = 0; o < c.co; ++o)
        for (int64_t oy = 0; oy < ho; ++oy)
          for (int64_t ox = 0; ox < wo; ++ox)
            for (int64_t i = 0; i < cig; ++i)
              for (int64_t ky = 0; ky < c.kh; ++ky)
                for (int64_t kx = 0; kx < c.kw; ++kx) {
                  const int64_t iy = oy * c.g.stride_h - c.g.pad_h + ky * c.g.dilation_h;
                  const int64_t ix = ox * c.g.stride_w - c.g.pad_w + kx * c.g.dilation_w;
                  if (iy < 0 || iy >= c.h || ix < 0 || ix >= c.w) continue;
                  const int64_t ic = (o / cog) * cig + i;
                  f(((n * c.ci + ic) * c.h + iy) * c.w + ix, ((o * cig + i) * c.kh + ky) * c.kw + kx,
                    ((n * c.co + o) * ho + oy) * wo + ox);
                }
  }
  Shape xs() const { return {c.n, c.ci, c.h, c.w}; }
  Shape ws() const { return {c.co, c.ci / c.g.groups, c.kh, c.kw}; }
  Shape ys() const { return {c.n, c.co, ho, wo}; }
};

enum class Layout { nchw, nhwc, strided };
const char* layout_name(Layout l) { return l == Layout::nchw ? "nchw" : l == Layout::nhwc ? "nhwc" : "strided"; }

// Values of `v` (float64) as a float32 tensor of shape s in the given memory layout.
Tensor make(const Tensor& v, Layout l, DType dt = DType::f32) {
  const Shape& s = v.shape();
  if (l == Layout::nchw) return Tensor::empty(s, dt).copy_(v);
  if (l == Layout::nhwc) {
    Tensor base = Tensor::empty({shape_numel(s)}, dt);
    Tensor t = Tensor::make_view(base.storage(), 0, s, {s[2] * s[3] * s[1], 1, s[3] * s[1], s[1]}, dt);
    return t.copy_(v);
  }
  // Every other column of a twice-as-wide buffer, at an offset: positive strides, not dense.
  Tensor base = Tensor::zeros({shape_numel(s) * 2 + 3}, dt);
  Tensor t = Tensor::make_view(base.storage(), 3, s, {s[1] * s[2] * s[3] * 2, s[2] * s[3] * 2, s[3] * 2, 2}, dt);
  return t.copy_(v);
}

bool dense_layout(const Tensor& t) {
  const Shape& s = t.shape();
  const Shape nhwc = {s[2] * s[3] * s[1], 1, s[3] * s[1], s[1]};
  bool cl = true;
  for (size_t i = 0; i < 4; ++i) cl = cl && (s[i] == 1 || t.strides()[i] == nhwc[i]);
  return cl || t.is_contiguous();
}

void expect_close(const std::string& what, const Tensor& got, const Shape& shape, const std::vector<double>& ref,
                  double rtol) {
  ASSERT_EQ(got.shape(), shape) << what;
  EXPECT_TRUE(dense_layout(got)) << what << ": output strides not dense";
  const std::vector<double> g = got.to_double_vector();
  double scale = 0;
  for (double r : ref) scale = std::max(scale, std::abs(r));
  int bad = 0;
  for (size_t i = 0; i < ref.size() && bad < 5; ++i)
    if (std::abs(g[i] - ref[i]) > rtol * (scale + 1e-3)) {
      ++bad;
      ADD_FAILURE() << what << ": element " << i << " got " << g[i] << " want " << ref[i];
    }
}

void check_case(const Case& c, Layout l, DType dt, double rtol) {
  const Naive nv(c);
  const ConvKernels& k = conv_onednn_kernels();
  const Tensor x64 = test::uniform64(nv.xs(), 11, -1, 1, false), w64 = test::uniform64(nv.ws(), 12, -1, 1, false),
               gy64 = test::uniform64(nv.ys(), 13, -1, 1, false);
  const std::vector<double> xv = x64.to_double_vector(), wv = w64.to_double_vector(), gv = gy64.to_double_vector();
  std::vector<double> y(shape_numel(nv.ys())), gx(xv.size()), gw(wv.size());
  nv.each([&](int64_t xi, int64_t wi, int64_t yi) {
    y[yi] += xv[xi] * wv[wi];
    gx[xi] += gv[yi] * wv[wi];
    gw[wi] += xv[xi] * gv[yi];
  });
  const Tensor x = make(x64, l, dt), w = make(w64, Layout::nchw, dt), gyt = make(gy64, l, dt);
  const std::string what = std::string(c.name) + " [" + layout_name(l) + ", " + dtype_name(dt) + "]";
  expect_close(what + " forward", k.forward(x, w, c.g), nv.ys(), y, rtol);
  // Inference: the bias and an activation fused into the forward, or the bias alone, or neither.
  const Tensor b64 = test::uniform64({c.co}, 14, -1, 1, false), s64 = test::uniform64({c.co}, 15, 0.1, 0.5, false);
  const std::vector<double> bv = b64.to_double_vector(), sv = s64.to_double_vector();
  std::vector<double> yb(y.size()), ya(y.size()), yp(y.size());
  const int64_t plane = nv.ho * nv.wo;
  for (size_t i = 0; i < y.size(); ++i) {
    const int64_t ch = (static_cast<int64_t>(i) / plane) % c.co;
    yb[i] = y[i] + bv[ch];
    ya[i] = yb[i] > 0 ? yb[i] : 0.2 * yb[i];
    yp[i] = yb[i] > 0 ? yb[i] : sv[ch] * yb[i];
  }
  const Tensor b = Tensor::empty({c.co}, dt).copy_(b64), sl = Tensor::empty({c.co}, dt).copy_(s64);
  expect_close(what + " forward_inference, bias + leaky ReLU",
               k.forward_inference(x, w, b, ConvActivation::leaky_relu(0.2), c.g), nv.ys(), ya, rtol);
  expect_close(what + " forward_inference, bias + PReLU", k.forward_inference(x, w, b, ConvActivation::prelu(sl), c.g),
               nv.ys(), yp, rtol);
  expect_close(what + " forward_inference, bias", k.forward_inference(x, w, b, {}, c.g), nv.ys(), yb, rtol);
  expect_close(what + " forward_inference", k.forward_inference(x, w, Tensor(), {}, c.g), nv.ys(), y, rtol);
  expect_close(what + " backward_input", k.backward_input(gyt, w, nv.xs(), c.g), nv.xs(), gx, rtol);
  const Tensor gwt = k.backward_weight(x, gyt, nv.ws(), c.g);
  EXPECT_TRUE(gwt.is_contiguous()) << what;
  expect_close(what + " backward_weight", gwt, nv.ws(), gw, rtol);
}

TEST(ConvOnednn, KernelsMatchNaiveLoopsFloat32) {
  for (const Case& c : cases())
    for (Layout l : {Layout::nchw, Layout::nhwc, Layout::strided}) check_case(c, l, DType::f32, 1e-4);
}

TEST(ConvOnednn, OutputsAreChannelsLast) {
  const Case& c = cases()[1];
  const Naive nv(c);
  const Tensor x = make(test::uniform64(nv.xs(), 1, -1, 1, false), Layout::nchw);
  const Tensor w = make(test::uniform64(nv.ws(), 2, -1, 1, false), Layout::nchw);
  const Tensor y = conv_onednn_kernels().forward(x, w, c.g);
  const Shape& s = y.shape();
  EXPECT_EQ(y.strides(), (Shape{s[2] * s[3] * s[1], 1, s[3] * s[1], s[1]}));
  EXPECT_EQ(y.storage()->nbytes(), static_cast<size_t>(y.numel()) * 4);
}

TEST(ConvOnednn, BroadcastWeightAndRepeatedCalls) {
  // A stride-0 (expanded) weight goes through a dense copy; a second call reuses the cached primitive.
  Case c{"expanded weight", 1, 8, 5, 5, 3, 3, 3, geo(1, 1, 1, 1)};
  const Naive nv(c);
  const Tensor x64 = test::uniform64(nv.xs(), 5, -1, 1, false);
  Tensor one = Tensor::full({1}, 0.5, DType::f32);
  const Tensor w = Tensor::make_view(one.storage(), 0, nv.ws(), {0, 0, 0, 0}, DType::f32);
  const std::vector<double> xv = x64.to_double_vector();
  std::vector<double> y(shape_numel(nv.ys()));
  nv.each([&](int64_t xi, int64_t, int64_t yi) { y[yi] += 0.5 * xv[xi]; });
  for (int rep = 0; rep < 2; ++rep)
    expect_close("expanded weight", conv_onednn_kernels().forward(make(x64, Layout::nhwc), w, c.g), nv.ys(), y,
                 1e-5);
}

TEST(ConvOnednn, RepeatedCallsSeeWeightUpdates) {
  // The reordered-weight cache must miss after an in-place update of the weight.
  Case c{"cached weight", 1, 16, 5, 5, 16, 3, 3, geo(1, 1, 1, 1)};
  const Naive nv(c);
  const Tensor x = make(test::uniform64(nv.xs(), 7, -1, 1, false), Layout::nhwc);
  Tensor w = make(test::uniform64(nv.ws(), 8, -1, 1, false), Layout::nchw);
  const std::vector<double> y1 = conv_onednn_kernels().forward(x, w, c.g).to_double_vector();
  w.mul_(2.0);
  const std::vector<double> y2 = conv_onednn_kernels().forward(x, w, c.g).to_double_vector();
  for (size_t i = 0; i < y1.size(); ++i) EXPECT_NEAR(y2[i], 2 * y1[i], 1e-4 * (1 + std::abs(y1[i])));
  Tensor fresh = make(test::uniform64(nv.ws(), 9, -1, 1, false), Layout::nchw);
  const std::vector<double> gx1 = conv_onednn_kernels().backward_input(x, fresh, nv.xs(), c.g).to_double_vector();
  const std::vector<double> gx2 =
      conv_onednn_kernels().backward_input(x, fresh.detach(), nv.xs(), c.g).to_double_vector();
  EXPECT_EQ(gx1, gx2);
}

TEST(ConvOnednn, Float64UsesTheReference) {
  for (const Case& c : cases()) check_case(c, Layout::nhwc, DType::f64, 1e-10);
}

template <typename F>
void expect_error(F&& f, std::initializer_list<const char*> parts) {
  try {
    f();
    ADD_FAILURE() << "expected hf::Error";
  } catch (const Error& e) {
    for (const char* p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(ConvOnednn, BadInputs) {
  const ConvKernels& k = conv_onednn_kernels();
  const Tensor x = Tensor::zeros({1, 4, 5, 5}), w = Tensor::zeros({2, 4, 3, 3});
  expect_error([&] { k.forward(Tensor::zeros({4, 5, 5}), w, Conv2dGeometry{}); }, {"conv2d", "4-D"});
  expect_error([&] { k.forward(x, Tensor::zeros({2, 3, 3, 3}), Conv2dGeometry{}); }, {"conv2d", "groups"});
  expect_error([&] { k.forward(x, Tensor::zeros({2, 4, 7, 7}), Conv2dGeometry{}); }, {"conv2d", "kernel larger"});
  expect_error([&] { k.forward(x, Tensor::zeros({2, 4, 3, 3}, DType::f64), Conv2dGeometry{}); },
               {"conv2d", "float32", "float64[2,4,3,3]"});
  expect_error([&] { k.backward_input(Tensor::zeros({1, 2, 4, 4}), w, {1, 4, 5, 5}, Conv2dGeometry{}); },
               {"backward_input", "float32[1,2,4,4]"});
  expect_error([&] { k.backward_weight(x, Tensor::zeros({1, 3, 3, 3}), {2, 4, 3, 3}, Conv2dGeometry{}); },
               {"backward_weight", "float32[1,3,3,3]"});
  Conv2dGeometry bad;
  bad.stride_h = 0;
  expect_error([&] { k.forward(x, w, bad); }, {"conv2d", "stride"});
}

}  // namespace
}  // namespace hf
