// oneDNN (2.x API) convolution kernels, float32. Activations are handed to oneDNN as channels-last (NHWC), the
// layout its fastest CPU implementations (brgconv / jit avx512) read and write without reorders: a channels-last
// tensor is passed as is, any other layout is reordered into a channels-last copy once, and every output
// activation comes back channels-last, so a network stays channels-last from layer to layer. Weights are given to
// the primitive as format_tag::any and reordered into its blocked layout, the copy kept while the weight is
// unchanged. Primitive descriptors and primitives are cached by shape and geometry (creating them costs
// milliseconds). Inputs with at most 4 channels (the RGB stem) take an im2col + GEMM path instead.
#include <Eigen/Core>
#include <oneapi/dnnl/dnnl.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <unordered_map>
#include <vector>

#include <sys/mman.h>

#include "framework/core/threads.h"
#include "framework/ops/conv_kernels.h"

namespace hf {

namespace {

using dnnl::memory;
using tag = memory::format_tag;
using dt = memory::data_type;

dnnl::engine& cpu_engine() {
  static dnnl::engine eng(dnnl::engine::kind::cpu, 0);
  return eng;
}

// A stream per calling thread: oneDNN CPU streams are cheap and this keeps concurrent calls independent.
dnnl::stream& cpu_stream() {
  thread_local dnnl::stream s(cpu_engine());
  return s;
}

// A buffer of at least `bytes`, 64-byte aligned; 4 MiB and more on transparent huge pages, since first-touch
// page faults of 4 KiB pages cost more than the convolution itself on this kind of VM (see core/storage.cpp).
void* alloc_buffer(size_t bytes) {
  const size_t align = bytes >= (size_t{4} << 20) ? (size_t{2} << 20) : 64;
  const size_t padded = std::max(align, (bytes + align - 1) / align * align);
  void* p = std::aligned_alloc(align, padded);
  HF_CHECK(p != nullptr, "conv (onednn): out of memory for a ", bytes, "-byte buffer");
  if (align > 64) madvise(p, padded, MADV_HUGEPAGE);
  return p;
}

// A per-thread buffer that only grows: oneDNN scratchpads and the blocked weight gradient, reused from call to
// call so their pages are touched once.
struct GrowingBuffer {
  void* p = nullptr;
  size_t n = 0;
  ~GrowingBuffer() { std::free(p); }
  void* get(size_t need) {
    if (need > n) {
      std::free(p);
      p = alloc_buffer(need);
      n = need;
    }
    return p;
  }
};

// Scratchpads are user-managed (one growing buffer per thread), so one cached primitive may run on several
// threads at once.
dnnl::memory scratchpad(const memory::desc& md) {
  thread_local GrowingBuffer buf;
  return memory(md, cpu_engine(), buf.get(md.get_size()));
}

dnnl::primitive_attr user_scratchpad() {
  dnnl::primitive_attr a;
  a.set_scratchpad_mode(dnnl::scratchpad_mode::user);
  return a;
}

// Geometry of one call, normalised to oneDNN's conventions; also the primitive-cache key.
struct Geo {
  int64_t n, ci, h, w, co, kh, kw, ho, wo;
  Conv2dGeometry g;
  std::vector<int64_t> key(int kind) const {
    return {kind,       n,          ci,       h,        w,         co,           kh,          kw,
            g.stride_h, g.stride_w, g.pad_h,  g.pad_w,  g.dilation_h, g.dilation_w, g.groups};
  }
  memory::dims src() const { return {n, ci, h, w}; }
  memory::dims dst() const { return {n, co, ho, wo}; }
  memory::dims wei() const {
    if (g.groups == 1) return {co, ci, kh, kw};
    return {g.groups, co / g.groups, ci / g.groups, kh, kw};
  }
  memory::dims strides() const { return {g.stride_h, g.stride_w}; }
  memory::dims dilates() const { return {g.dilation_h - 1, g.dilation_w - 1}; }
  memory::dims pad() const { return {g.pad_h, g.pad_w}; }
};

Geo make_geo(const char* op, const Shape& xs, const Shape& ws, const Conv2dGeometry& g) {
  HF_CHECK(xs.size() == 4 && ws.size() == 4, op, ": expected 4-D input and weight, got ", xs.size(), "-D and ",
           ws.size(), "-D");
  HF_CHECK(g.groups >= 1 && xs[1] % g.groups == 0 && ws[0] % g.groups == 0 && ws[1] * g.groups == xs[1], op,
           ": channels do not match groups=", g.groups, " (input channels ", xs[1], ", weight [", ws[0], ",", ws[1],
           ",..])");
  HF_CHECK(g.stride_h >= 1 && g.stride_w >= 1 && g.dilation_h >= 1 && g.dilation_w >= 1 && g.pad_h >= 0 &&
               g.pad_w >= 0,
           op, ": stride and dilation must be >= 1 and padding >= 0");
  Geo r{xs[0], xs[1], xs[2], xs[3], ws[0], ws[2], ws[3], 0, 0, g};
  r.ho = conv_out_size(r.h, r.kh, g.stride_h, g.pad_h, g.dilation_h);
  r.wo = conv_out_size(r.w, r.kw, g.stride_w, g.pad_w, g.dilation_w);
  HF_CHECK(r.ho >= 1 && r.wo >= 1, op, ": kernel larger than the padded input (input ", r.h, "x", r.w, ", kernel ",
           r.kh, "x", r.kw, ")");
  return r;
}

bool dims_match(const Shape& a, const memory::dims& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != b[i]) return false;
  return true;
}

// Channels-last strides (H·W·C, 1, W·C, C) of an NCHW shape.
Shape nhwc_strides(const Shape& s) { return {s[2] * s[3] * s[1], 1, s[3] * s[1], s[1]}; }

// Whether the strides equal `want` on every axis of size > 1 (the stride of a size-1 axis is irrelevant).
bool same_layout(const Tensor& t, const Shape& want) {
  for (size_t i = 0; i < want.size(); ++i)
    if (t.shape()[i] > 1 && t.strides()[i] != want[i]) return false;
  return true;
}

// A fresh dense channels-last tensor of an NCHW shape.
Tensor empty_nhwc(const Shape& s) {
  Tensor base = Tensor::empty({shape_numel(s)}, DType::f32);
  return Tensor::make_view(base.storage(), 0, s, nhwc_strides(s), DType::f32);
}

// The activation `t` as channels-last memory: the tensor itself when it already is, else a reordered copy
// (kept alive by `keep`).
memory nhwc_memory(const Tensor& t, Tensor& keep) {
  const memory::dims d(t.shape().begin(), t.shape().end());
  const memory::desc want(d, dt::f32, tag::nhwc);
  if (same_layout(t, nhwc_strides(t.shape()))) return memory(want, cpu_engine(), t.data<float>());
  keep = empty_nhwc(t.shape());
  memory dst(want, cpu_engine(), keep.data<float>());
  bool positive = true;
  for (size_t i = 0; i < t.shape().size(); ++i) positive = positive && (t.shape()[i] == 1 || t.strides()[i] > 0);
  if (!positive) {  // broadcast (stride-0) views: oneDNN descriptors cannot describe them
    keep.copy_(t);
    return dst;
  }
  memory::dims st(t.strides().begin(), t.strides().end());
  for (size_t i = 0; i < st.size(); ++i)
    if (t.shape()[i] == 1) st[i] = 1;
  memory src(memory::desc(d, dt::f32, st), cpu_engine(), t.data<float>());
  dnnl::reorder(src, dst).execute(cpu_stream(), src, dst);
  cpu_stream().wait();
  return dst;
}

// Weight memory in the tensor's own layout ([Cout, Cin/g, kh, kw], grouped as goihw), any positive strides.
memory weight_user_memory(const Tensor& w, const Geo& geo, Tensor& keep) {
  const Tensor* src = &w;
  bool positive = true;
  for (size_t i = 0; i < 4; ++i) positive = positive && (w.shape()[i] == 1 || w.strides()[i] > 0);
  if (!positive) {
    keep = w.contiguous_copy();
    src = &keep;
  }
  Shape s = src->strides();
  for (size_t i = 0; i < 4; ++i)
    if (src->shape()[i] == 1) s[i] = 1;
  memory::dims st;
  if (geo.g.groups == 1) {
    st = {s[0], s[1], s[2], s[3]};
  } else {
    st = {s[0] * (geo.co / geo.g.groups), s[0], s[1], s[2], s[3]};
  }
  return memory(memory::desc(geo.wei(), dt::f32, st), cpu_engine(), src->data<float>());
}


// Weights reordered into a primitive's layout, kept for the next call on the same unchanged weight (forward and
// input gradient of one step, or repeated forwards): keyed by storage (held weakly), offset, strides and
// version, so an in-place update or a freed storage misses.
struct ReorderedWeight {
  std::weak_ptr<Storage> storage;
  int64_t offset;
  Shape strides;
  uint64_t version;
  memory::desc desc;
  std::shared_ptr<char> buf;
  size_t bytes;
};
std::mutex weight_mutex;
std::vector<ReorderedWeight>& weight_cache() {
  static std::vector<ReorderedWeight> v;
  return v;
}
// Entries: one per conv of the largest network run forward repeatedly (RRDBNet's 23 blocks hold 351 convs; with
// 64 every tile of an upscale reordered every weight again, 17 % of its time).
constexpr size_t kWeightCacheEntries = 1024;
constexpr size_t kWeightCacheBytes = size_t{256} << 20;

// The weight `w` in layout `want`, from the cache or reordered now; `hold` keeps the buffer alive.
memory weight_as(const Tensor& w, const Geo& geo, const memory::desc& want, std::shared_ptr<char>& hold) {
  Tensor keep;
  memory user = weight_user_memory(w, geo, keep);
  if (user.get_desc() == want) {
    if (keep.defined()) {  // a dense copy of a broadcast weight: keep it with the call
      auto impl = keep.impl_shared();
      hold = std::shared_ptr<char>(static_cast<char*>(keep.raw_data()), [impl](char*) {});
    }
    return user;
  }
  const bool cacheable = !keep.defined();
  if (cacheable) {
    std::lock_guard<std::mutex> lock(weight_mutex);
    for (const ReorderedWeight& r : weight_cache()) {
      if (r.version == w.version() && r.offset == w.offset() && r.strides == w.strides() && r.desc == want &&
          r.storage.lock() == w.storage()) {
        hold = r.buf;
        return memory(want, cpu_engine(), hold.get());
      }
    }
  }
  hold = std::shared_ptr<char>(static_cast<char*>(alloc_buffer(want.get_size())), std::free);
  memory m(want, cpu_engine(), hold.get());
  dnnl::reorder(user, m).execute(cpu_stream(), user, m);
  cpu_stream().wait();
  if (cacheable) {
    std::lock_guard<std::mutex> lock(weight_mutex);
    auto& c = weight_cache();
    // Drop copies of freed weights and older versions of this one, then the oldest beyond the budget.
    std::erase_if(c, [&](const ReorderedWeight& r) {
      auto st = r.storage.lock();
      return !st || (st == w.storage() && r.offset == w.offset() && r.strides == w.strides() && r.desc == want);
    });
    c.push_back({w.storage(), w.offset(), w.strides(), w.version(), want, hold, want.get_size()});
    size_t total = 0;
    for (const ReorderedWeight& r : c) total += r.bytes;
    while (c.size() > 1 && (c.size() > kWeightCacheEntries || total > kWeightCacheBytes)) {
      total -= c.front().bytes;
      c.erase(c.begin());
    }
  }
  return m;
}

// Cached primitives, one entry per (kind, shape, geometry).
struct Entry {
  dnnl::convolution_forward::primitive_desc fwd_pd;
  dnnl::primitive prim;
  memory::desc wei_desc;  // the weights (or weight-gradient) layout the primitive uses
  memory::desc scratch;
  bool activation_fused = true;  // inference: false when the activation runs after the primitive
};

std::mutex cache_mutex;
std::map<std::vector<int64_t>, std::shared_ptr<const Entry>>& cache() {
  static std::map<std::vector<int64_t>, std::shared_ptr<const Entry>> m;
  return m;
}

enum Kind { kFwd = 0, kBwdData = 1, kBwdWeights = 2, kFwdInference = 3 };

dnnl::convolution_forward::primitive_desc forward_pd(const Geo& geo) {
  const memory::desc src(geo.src(), dt::f32, tag::nhwc), dst(geo.dst(), dt::f32, tag::nhwc),
      wei(geo.wei(), dt::f32, tag::any);
  dnnl::convolution_forward::desc d(dnnl::prop_kind::forward_training, dnnl::algorithm::convolution_direct, src, wei,
                                    dst, geo.strides(), geo.dilates(), geo.pad(), geo.pad());
  return dnnl::convolution_forward::primitive_desc(d, user_scratchpad(), cpu_engine());
}

std::shared_ptr<const Entry> make_entry(Kind kind, const Geo& geo) {
  auto e = std::make_shared<Entry>();
  e->fwd_pd = forward_pd(geo);
  const memory::desc src(geo.src(), dt::f32, tag::nhwc), dst(geo.dst(), dt::f32, tag::nhwc),
      wei(geo.wei(), dt::f32, tag::any);
  if (kind == kFwd) {
    e->prim = dnnl::convolution_forward(e->fwd_pd);
    e->wei_desc = e->fwd_pd.weights_desc();
    e->scratch = e->fwd_pd.scratchpad_desc();
  } else if (kind == kBwdData) {
    dnnl::convolution_backward_data::desc d(dnnl::algorithm::convolution_direct, src, wei, dst, geo.strides(),
                                            geo.dilates(), geo.pad(), geo.pad());
    dnnl::convolution_backward_data::primitive_desc pd(d, user_scratchpad(), cpu_engine(), e->fwd_pd);
    e->prim = dnnl::convolution_backward_data(pd);
    e->wei_desc = pd.weights_desc();
    e->scratch = pd.scratchpad_desc();
  } else {
    dnnl::convolution_backward_weights::desc d(dnnl::algorithm::convolution_direct, src, wei, dst, geo.strides(),
                                               geo.dilates(), geo.pad(), geo.pad());
    dnnl::convolution_backward_weights::primitive_desc pd(d, user_scratchpad(), cpu_engine(), e->fwd_pd);
    e->prim = dnnl::convolution_backward_weights(pd);
    e->wei_desc = pd.diff_weights_desc();
    e->scratch = pd.scratchpad_desc();
  }
  return e;
}

// The cached primitive of `key`, made by make() on a miss (outside the lock: creation is slow and idempotent).
template <typename Make>
std::shared_ptr<const Entry> cached(const std::vector<int64_t>& key, Make&& make) {
  {
    std::lock_guard<std::mutex> lock(cache_mutex);
    auto it = cache().find(key);
    if (it != cache().end()) return it->second;
  }
  std::shared_ptr<const Entry> e = make();
  std::lock_guard<std::mutex> lock(cache_mutex);
  return cache().emplace(key, std::move(e)).first->second;
}

std::shared_ptr<const Entry> entry(Kind kind, const Geo& geo) {
  return cached(geo.key(kind), [&] { return make_entry(kind, geo); });
}

// --- few input channels (the RGB stem): im2col tiles + Eigen GEMM on channels-last data --------------------
// oneDNN vectorises over channels, so with Cin <= 4 its kernels run at a fraction of peak (the input gradient
// worst). Here the K = kh·kw·Cin columns of a tile of output pixels are gathered from the NHWC input and one
// GEMM against the [K, Cout] weight matrix gives the tile's NHWC output rows directly.
constexpr int64_t kSmallCin = 4;
constexpr int64_t kTile = 256;  // output pixels per tile

bool small_cin(const Geo& geo) { return geo.g.groups == 1 && geo.ci <= kSmallCin; }

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A float buffer per thread for tile columns, grown on demand.
float* tile_buffer(size_t n) {
  thread_local std::vector<float> b;
  if (b.size() < n) b.resize(n);
  return b.data();
}

// Columns [rows, K] (K ordered ky, kx, c) of output pixels r0..r0+rows of NHWC input x.
void im2col_tile(const float* x, const Geo& geo, int64_t r0, int64_t rows, float* cols) {
  const int64_t K = geo.kh * geo.kw * geo.ci, hw = geo.ho * geo.wo;
  for (int64_t r = 0; r < rows; ++r) {
    const int64_t p = r0 + r, n = p / hw, oy = (p % hw) / geo.wo, ox = p % geo.wo;
    float* c = cols + r * K;
    for (int64_t ky = 0; ky < geo.kh; ++ky) {
      const int64_t iy = oy * geo.g.stride_h - geo.g.pad_h + ky * geo.g.dilation_h;
      for (int64_t kx = 0; kx < geo.kw; ++kx, c += geo.ci) {
        const int64_t ix = ox * geo.g.stride_w - geo.g.pad_w + kx * geo.g.dilation_w;
        if (iy < 0 || iy >= geo.h || ix < 0 || ix >= geo.w) {
          std::fill(c, c + geo.ci, 0.0f);
        } else {
          const float* src = x + ((n * geo.h + iy) * geo.w + ix) * geo.ci;
          for (int64_t i = 0; i < geo.ci; ++i) c[i] = src[i];
        }
      }
    }
  }
}

// The weight as the [K, Cout] GEMM operand (row k = (ky, kx, c)).
RowMat weight_matrix(const Tensor& w, const Geo& geo) {
  const std::vector<float> v = w.to_vector<float>();  // [Cout, Cin, kh, kw] row-major
  RowMat m(geo.kh * geo.kw * geo.ci, geo.co);
  for (int64_t o = 0; o < geo.co; ++o)
    for (int64_t c = 0; c < geo.ci; ++c)
      for (int64_t ky = 0; ky < geo.kh; ++ky)
        for (int64_t kx = 0; kx < geo.kw; ++kx)
          m((ky * geo.kw + kx) * geo.ci + c, o) = v[((o * geo.ci + c) * geo.kh + ky) * geo.kw + kx];
  return m;
}

std::shared_ptr<const Entry> make_inference_entry(const Geo& geo, bool bias, const ConvActivation& act, float slope,
                                                  int prelu_mask) {
  const memory::desc src(geo.src(), dt::f32, tag::nhwc), dst(geo.dst(), dt::f32, tag::nhwc),
      wei(geo.wei(), dt::f32, tag::any), bia(memory::dims{geo.co}, dt::f32, tag::a);
  auto e = std::make_shared<Entry>();
  using Desc = dnnl::convolution_forward::desc;
  const Desc d = bias ? Desc(dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct, src, wei, bia,
                             dst, geo.strides(), geo.dilates(), geo.pad(), geo.pad())
                      : Desc(dnnl::prop_kind::forward_inference, dnnl::algorithm::convolution_direct, src, wei, dst,
                             geo.strides(), geo.dilates(), geo.pad(), geo.pad());
  if (act.kind != ConvActivation::Kind::none) {
    dnnl::primitive_attr attr = user_scratchpad();
    dnnl::post_ops po;
    if (act.kind == ConvActivation::Kind::leaky_relu)
      po.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, slope, 0.0f);
    else
      po.append_prelu(prelu_mask);
    attr.set_post_ops(po);
    e->fwd_pd = dnnl::convolution_forward::primitive_desc(d, attr, cpu_engine());
    // oneDNN 2.6's jit kernels take the eltwise post-op but not PReLU on AVX2: the reference kernel it falls back
    // to ran SRVGGNetCompact 50x slower, so then the activation runs after a fast primitive instead.
    e->activation_fused = std::strncmp(e->fwd_pd.impl_info_str(), "ref", 3) != 0;
  }
  if (!e->activation_fused || act.kind == ConvActivation::Kind::none)
    e->fwd_pd = dnnl::convolution_forward::primitive_desc(d, user_scratchpad(), cpu_engine());
  e->prim = dnnl::convolution_forward(e->fwd_pd);
  e->wei_desc = e->fwd_pd.weights_desc();
  e->scratch = e->fwd_pd.scratchpad_desc();
  return e;
}

// The inference primitive: the bias, and the activation as a post-op (leaky ReLU as oneDNN's relu with a negative
// slope, PReLU as its prelu), in the convolution's own pass over the output instead of passes and temporaries after.
std::shared_ptr<const Entry> inference_entry(const Geo& geo, bool bias, const ConvActivation& act) {
  std::vector<int64_t> key = geo.key(kFwdInference);
  const float slope = static_cast<float>(act.negative_slope);
  int32_t slope_bits = 0;
  std::memcpy(&slope_bits, &slope, sizeof slope);
  const int prelu_mask = act.kind == ConvActivation::Kind::prelu && act.slopes.numel() > 1 ? 1 << 1 : 0;
  key.insert(key.end(), {bias ? 1 : 0, static_cast<int64_t>(act.kind), slope_bits, prelu_mask});
  return cached(key, [&] { return make_inference_entry(geo, bias, act, slope, prelu_mask); });
}

// A dense channels-last view of activation t: t itself or a (oneDNN-reordered) copy held in keep.
const float* nhwc_ptr(const Tensor& t, Tensor& keep) {
  return static_cast<const float*>(nhwc_memory(t, keep).get_data_handle());
}

int64_t tile_count(const Geo& geo) { return (geo.n * geo.ho * geo.wo + kTile - 1) / kTile; }

Tensor small_forward(const Tensor& x, const Tensor& w, const Geo& geo) {
  Tensor xk;
  const float* xp = nhwc_ptr(x, xk);
  const RowMat wm = weight_matrix(w, geo);
  const int64_t K = wm.rows(), R = geo.n * geo.ho * geo.wo;
  Tensor y = empty_nhwc({geo.n, geo.co, geo.ho, geo.wo});
  float* yp = y.data<float>();
  parallel_for(tile_count(geo), [&](int64_t t) {
    const int64_t r0 = t * kTile, rows = std::min(kTile, R - r0);
    float* cols = tile_buffer(static_cast<size_t>(kTile * K));
    im2col_tile(xp, geo, r0, rows, cols);
    Eigen::Map<RowMat> out(yp + r0 * geo.co, rows, geo.co);
    out.noalias() = Eigen::Map<const RowMat>(cols, rows, K) * wm;
  });
  return y;
}

Tensor small_backward_input(const Tensor& gy, const Tensor& w, const Geo& geo) {
  Tensor gk;
  const float* gp = nhwc_ptr(gy, gk);
  const RowMat wt = weight_matrix(w, geo).transpose();  // [Cout, K]
  const int64_t K = wt.cols(), R = geo.n * geo.ho * geo.wo;
  // Column gradients of every output pixel, then each input pixel gathers its (at most kh·kw) contributions:
  // no scatter races, and a fixed summation order.
  Tensor cgbuf = Tensor::empty({R * K}, DType::f32);  // a Storage: large ones come on huge pages
  float* cg = cgbuf.data<float>();
  parallel_for(tile_count(geo), [&](int64_t t) {
    const int64_t r0 = t * kTile, rows = std::min(kTile, R - r0);
    Eigen::Map<RowMat> out(cg + r0 * K, rows, K);
    out.noalias() = Eigen::Map<const RowMat>(gp + r0 * geo.co, rows, geo.co) * wt;
  });
  Tensor gx = empty_nhwc({geo.n, geo.ci, geo.h, geo.w});
  float* xp = gx.data<float>();
  const Conv2dGeometry& g = geo.g;
  parallel_for(geo.n * geo.h, [&](int64_t row) {
    const int64_t n = row / geo.h, iy = row % geo.h;
    for (int64_t ix = 0; ix < geo.w; ++ix) {
      float acc[kSmallCin] = {0, 0, 0, 0};
      for (int64_t ky = 0; ky < geo.kh; ++ky) {
        const int64_t ty = iy + g.pad_h - ky * g.dilation_h;
        if (ty < 0 || ty % g.stride_h != 0 || ty / g.stride_h >= geo.ho) continue;
        const int64_t oy = ty / g.stride_h;
        for (int64_t kx = 0; kx < geo.kw; ++kx) {
          const int64_t tx = ix + g.pad_w - kx * g.dilation_w;
          if (tx < 0 || tx % g.stride_w != 0 || tx / g.stride_w >= geo.wo) continue;
          const float* c = cg + ((n * geo.ho + oy) * geo.wo + tx / g.stride_w) * K + (ky * geo.kw + kx) * geo.ci;
          for (int64_t i = 0; i < geo.ci; ++i) acc[i] += c[i];
        }
      }
      float* dst = xp + ((n * geo.h + iy) * geo.w + ix) * geo.ci;
      for (int64_t i = 0; i < geo.ci; ++i) dst[i] = acc[i];
    }
  });
  return gx;
}

Tensor small_backward_weight(const Tensor& x, const Tensor& gy, const Geo& geo) {
  Tensor xk, gk;
  const float* xp = nhwc_ptr(x, xk);
  const float* gp = nhwc_ptr(gy, gk);
  const int64_t K = geo.kh * geo.kw * geo.ci, R = geo.n * geo.ho * geo.wo, tiles = tile_count(geo);
  // Fixed blocks of tiles (not one per thread), summed in block order: the result does not depend on threads.
  const int64_t blocks = std::min<int64_t>(64, tiles), per = (tiles + blocks - 1) / blocks;
  std::vector<RowMat> part(static_cast<size_t>(blocks));
  parallel_for(blocks, [&](int64_t b) {
    RowMat& p = part[static_cast<size_t>(b)];
    p = RowMat::Zero(K, geo.co);
    float* cols = tile_buffer(static_cast<size_t>(kTile * K));
    for (int64_t t = b * per; t < std::min(tiles, (b + 1) * per); ++t) {
      const int64_t r0 = t * kTile, rows = std::min(kTile, R - r0);
      im2col_tile(xp, geo, r0, rows, cols);
      p.noalias() += Eigen::Map<const RowMat>(cols, rows, K).transpose() *
                     Eigen::Map<const RowMat>(gp + r0 * geo.co, rows, geo.co);
    }
  });
  for (int64_t b = 1; b < blocks; ++b) part[0] += part[static_cast<size_t>(b)];
  Tensor gw = Tensor::empty({geo.co, geo.ci, geo.kh, geo.kw}, DType::f32);
  float* wp = gw.data<float>();
  for (int64_t o = 0; o < geo.co; ++o)
    for (int64_t c = 0; c < geo.ci; ++c)
      for (int64_t ky = 0; ky < geo.kh; ++ky)
        for (int64_t kx = 0; kx < geo.kw; ++kx)
          wp[((o * geo.ci + c) * geo.kh + ky) * geo.kw + kx] = part[0]((ky * geo.kw + kx) * geo.ci + c, o);
  return gw;
}

// Runs `body`, turning oneDNN's exceptions into hf::Error naming the op and shapes.
template <typename F>
auto guarded(const char* op, const Geo& geo, F&& body) {
  try {
    return body();
  } catch (const dnnl::error& e) {
    HF_FAIL(op, " (onednn): ", e.what(), " for input [", geo.n, ",", geo.ci, ",", geo.h, ",", geo.w, "], weight [",
            geo.co, ",", geo.ci / geo.g.groups, ",", geo.kh, ",", geo.kw, "]");
  }
}

void check_f32(const char* op, const Tensor& a, const Tensor& b) {
  HF_CHECK(a.dtype() == DType::f32 && b.dtype() == DType::f32, op, " (onednn): expected float32 tensors, got ",
           a.describe(), " and ", b.describe());
}

const ConvKernels& reference() { return conv_reference_kernels(); }

// Runs forward primitive e on x and w into a fresh channels-last output; `args` holds any bias or post-op operand.
Tensor execute_forward(const Entry& e, const Tensor& x, const Tensor& w, const Geo& geo,
                       std::unordered_map<int, memory> args) {
  Tensor xk;
  args.emplace(DNNL_ARG_SRC, nhwc_memory(x, xk));
  std::shared_ptr<char> wh;
  args.emplace(DNNL_ARG_WEIGHTS, weight_as(w, geo, e.wei_desc, wh));
  Tensor y = empty_nhwc({geo.n, geo.co, geo.ho, geo.wo});
  args.emplace(DNNL_ARG_DST, memory(memory::desc(geo.dst(), dt::f32, tag::nhwc), cpu_engine(), y.data<float>()));
  args.emplace(DNNL_ARG_SCRATCHPAD, scratchpad(e.scratch));
  e.prim.execute(cpu_stream(), args);
  cpu_stream().wait();
  return y;
}

Tensor forward(const Tensor& x, const Tensor& w, const Conv2dGeometry& g) {
  if (x.dtype() == DType::f64 && w.dtype() == DType::f64) return reference().forward(x, w, g);
  check_f32("conv2d", x, w);
  const Geo geo = make_geo("conv2d", x.shape(), w.shape(), g);
  if (small_cin(geo)) return guarded("conv2d", geo, [&] { return small_forward(x, w, geo); });
  return guarded("conv2d", geo, [&] { return execute_forward(*entry(kFwd, geo), x, w, geo, {}); });
}

// A float32 [n] tensor as dense memory of `dims` (a copy in keep when it is not dense).
memory vector_memory(const Tensor& t, const memory::dims& dims, Tensor& keep) {
  keep = t.is_contiguous() ? t : t.contiguous_copy();
  return memory(memory::desc(dims, dt::f32, dims.size() == 1 ? tag::a : tag::abcd), cpu_engine(), keep.data<float>());
}

Tensor forward_inference(const Tensor& x, const Tensor& w, const Tensor& bias, const ConvActivation& act,
                         const Conv2dGeometry& g) {
  if (x.dtype() == DType::f64 && w.dtype() == DType::f64) return reference().forward_inference(x, w, bias, act, g);
  check_f32("conv2d", x, w);
  const Geo geo = make_geo("conv2d", x.shape(), w.shape(), g);
  if (small_cin(geo)) return conv_epilogue(forward(x, w, g), bias, act);
  HF_CHECK(!bias.defined() || (bias.dtype() == DType::f32 && bias.dim() == 1 && bias.size(0) == geo.co),
           "conv2d: bias ", bias.describe(), " should be float32 [", geo.co, "]");
  const bool prelu = act.kind == ConvActivation::Kind::prelu;
  HF_CHECK(!prelu || (act.slopes.dtype() == DType::f32 && act.slopes.dim() == 1 &&
                      (act.slopes.size(0) == 1 || act.slopes.size(0) == geo.co)),
           "conv2d: prelu slopes ", act.slopes.describe(), " should be float32 [1] or [", geo.co, "]");
  return guarded("conv2d", geo, [&] {
    std::unordered_map<int, memory> args;
    Tensor bk, sk;
    if (bias.defined()) args.emplace(DNNL_ARG_BIAS, vector_memory(bias, {geo.co}, bk));
    const auto e = inference_entry(geo, bias.defined(), act);
    if (!e->activation_fused) return conv_epilogue(execute_forward(*e, x, w, geo, std::move(args)), Tensor(), act);
    if (prelu)
      args.emplace(DNNL_ARG_ATTR_MULTIPLE_POST_OP(0) | DNNL_ARG_WEIGHTS,
                   vector_memory(act.slopes, {1, act.slopes.size(0), 1, 1}, sk));
    return execute_forward(*e, x, w, geo, std::move(args));
  });
}

Tensor backward_input(const Tensor& gy, const Tensor& w, const Shape& input_shape, const Conv2dGeometry& g) {
  if (gy.dtype() == DType::f64 && w.dtype() == DType::f64) return reference().backward_input(gy, w, input_shape, g);
  check_f32("conv2d backward_input", gy, w);
  const Geo geo = make_geo("conv2d backward_input", input_shape, w.shape(), g);
  HF_CHECK(gy.dim() == 4 && dims_match(gy.shape(), geo.dst()), "conv2d backward_input: grad_output ",
           gy.describe(), " does not match the output of input ", Tensor::empty(input_shape).describe());
  if (small_cin(geo))
    return guarded("conv2d backward_input", geo, [&] { return small_backward_input(gy, w, geo); });
  return guarded("conv2d backward_input", geo, [&] {
    auto e = entry(kBwdData, geo);
    Tensor gk;
    memory ddst = nhwc_memory(gy, gk);
    std::shared_ptr<char> wh;
    memory wei = weight_as(w, geo, e->wei_desc, wh);
    Tensor gx = empty_nhwc(input_shape);
    memory dsrc(memory::desc(geo.src(), dt::f32, tag::nhwc), cpu_engine(), gx.data<float>());
    e->prim.execute(cpu_stream(), {{DNNL_ARG_DIFF_DST, ddst},
                                   {DNNL_ARG_WEIGHTS, wei},
                                   {DNNL_ARG_DIFF_SRC, dsrc},
                                   {DNNL_ARG_SCRATCHPAD, scratchpad(e->scratch)}});
    cpu_stream().wait();
    return gx;
  });
}

Tensor backward_weight(const Tensor& x, const Tensor& gy, const Shape& weight_shape, const Conv2dGeometry& g) {
  if (x.dtype() == DType::f64 && gy.dtype() == DType::f64) return reference().backward_weight(x, gy, weight_shape, g);
  check_f32("conv2d backward_weight", x, gy);
  const Geo geo = make_geo("conv2d backward_weight", x.shape(), weight_shape, g);
  HF_CHECK(gy.dim() == 4 && dims_match(gy.shape(), geo.dst()), "conv2d backward_weight: grad_output ",
           gy.describe(), " does not match the output of input ", x.describe());
  if (small_cin(geo))
    return guarded("conv2d backward_weight", geo, [&] { return small_backward_weight(x, gy, geo); });
  return guarded("conv2d backward_weight", geo, [&] {
    auto e = entry(kBwdWeights, geo);
    Tensor xk, gk;
    memory src = nhwc_memory(x, xk);
    memory ddst = nhwc_memory(gy, gk);
    Tensor gw = Tensor::empty(weight_shape, DType::f32);
    Tensor unused;
    memory user = weight_user_memory(gw, geo, unused);
    const bool direct = user.get_desc() == e->wei_desc;
    thread_local GrowingBuffer blocked;
    memory dwei = direct ? user : memory(e->wei_desc, cpu_engine(), blocked.get(e->wei_desc.get_size()));
    e->prim.execute(cpu_stream(), {{DNNL_ARG_SRC, src},
                                   {DNNL_ARG_DIFF_DST, ddst},
                                   {DNNL_ARG_DIFF_WEIGHTS, dwei},
                                   {DNNL_ARG_SCRATCHPAD, scratchpad(e->scratch)}});
    if (!direct) dnnl::reorder(dwei, user).execute(cpu_stream(), dwei, user);
    cpu_stream().wait();
    return gw;
  });
}

}  // namespace

const ConvKernels& conv_onednn_kernels() {
  static const ConvKernels k{forward, forward_inference, backward_input, backward_weight};
  return k;
}

}  // namespace hf
