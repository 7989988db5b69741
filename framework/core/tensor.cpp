#include "framework/core/tensor.h"

#include <cmath>
#include <cstring>
#include <sstream>

#include "framework/autograd/engine.h"
#include "framework/autograd/grad_mode.h"
#include "framework/core/iter.h"
#include "framework/core/rng.h"

namespace hf {

namespace {
const std::shared_ptr<Node> kNoNode;
}

TensorImpl& Tensor::impl() const {
  HF_CHECK(impl_ != nullptr, "use of an undefined tensor");
  return *impl_;
}

Tensor Tensor::make_view(std::shared_ptr<Storage> storage, int64_t offset, Shape shape, Shape strides, DType dtype) {
  auto impl = std::make_shared<TensorImpl>();
  impl->storage = std::move(storage);
  impl->offset = offset;
  impl->shape = std::move(shape);
  impl->strides = std::move(strides);
  impl->dtype = dtype;
  return Tensor(std::move(impl));
}

Tensor Tensor::empty(const Shape& shape, DType dtype) {
  for (int64_t d : shape) HF_CHECK(d >= 0, "empty: negative dimension in shape ", shape_str(shape));
  auto storage = std::make_shared<Storage>(static_cast<size_t>(shape_numel(shape)) * dtype_size(dtype));
  return make_view(std::move(storage), 0, shape, contiguous_strides(shape), dtype);
}

Tensor Tensor::zeros(const Shape& shape, DType dtype) {
  Tensor t = empty(shape, dtype);
  std::memset(t.raw_data(), 0, static_cast<size_t>(t.numel()) * dtype_size(dtype));
  return t;
}

Tensor Tensor::full(const Shape& shape, double value, DType dtype) {
  Tensor t = empty(shape, dtype);
  dispatch_all(dtype, [&]<typename T>() {
    T* p = t.data<T>();
    const T v = static_cast<T>(value);
    for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = v;
  });
  return t;
}

Tensor Tensor::ones(const Shape& shape, DType dtype) { return full(shape, 1.0, dtype); }
Tensor Tensor::scalar(double value, DType dtype) { return full({}, value, dtype); }

Tensor Tensor::arange(int64_t n, DType dtype) {
  Tensor t = empty({n}, dtype);
  dispatch_all(dtype, [&]<typename T>() {
    T* p = t.data<T>();
    for (int64_t i = 0; i < n; ++i) p[i] = static_cast<T>(i);
  });
  return t;
}

template <typename T>
Tensor Tensor::from_vector(const std::vector<T>& values, const Shape& shape) {
  HF_CHECK(static_cast<int64_t>(values.size()) == shape_numel(shape), "from_vector: ", values.size(),
           " values do not fill shape ", shape_str(shape));
  Tensor t = empty(shape, dtype_of<T>);
  if (!values.empty()) std::memcpy(t.raw_data(), values.data(), values.size() * sizeof(T));  // data() may be null
  return t;
}
template Tensor Tensor::from_vector<float>(const std::vector<float>&, const Shape&);
template Tensor Tensor::from_vector<double>(const std::vector<double>&, const Shape&);
template Tensor Tensor::from_vector<int64_t>(const std::vector<int64_t>&, const Shape&);
template Tensor Tensor::from_vector<uint8_t>(const std::vector<uint8_t>&, const Shape&);

Tensor Tensor::from_values(std::initializer_list<double> values, const Shape& shape, DType dtype) {
  HF_CHECK(static_cast<int64_t>(values.size()) == shape_numel(shape), "from_values: ", values.size(),
           " values do not fill shape ", shape_str(shape));
  Tensor t = empty(shape, dtype);
  dispatch_all(dtype, [&]<typename T>() {
    T* p = t.data<T>();
    for (double v : values) *p++ = static_cast<T>(v);
  });
  return t;
}

Tensor Tensor::randn(const Shape& shape, Generator& gen, DType dtype) {
  Tensor t = empty(shape, dtype);
  dispatch_float(dtype, "randn", [&]<typename T>() {
    T* p = t.data<T>();
    for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = static_cast<T>(gen.normal());
  });
  return t;
}

Tensor Tensor::rand(const Shape& shape, Generator& gen, DType dtype) {
  Tensor t = empty(shape, dtype);
  dispatch_float(dtype, "rand", [&]<typename T>() {
    T* p = t.data<T>();
    for (int64_t i = 0, n = t.numel(); i < n; ++i) p[i] = static_cast<T>(gen.uniform());
  });
  return t;
}

int64_t Tensor::size(int64_t axis) const { return shape()[wrap_axis(axis, dim(), "size")]; }

bool Tensor::is_contiguous() const {
  int64_t expected = 1;
  const Shape& sh = shape();
  const Shape& st = strides();
  for (size_t i = sh.size(); i-- > 0;) {
    if (sh[i] == 1) continue;
    if (st[i] != expected) return false;
    expected *= sh[i];
  }
  return true;
}

std::string Tensor::describe() const {
  if (!defined()) return "undefined";
  return std::string(dtype_name(dtype())) + shape_str(shape());
}

void* Tensor::raw_data() const {
  return static_cast<char*>(impl().storage->data()) + impl().offset * static_cast<int64_t>(dtype_size(impl().dtype));
}

template <typename T>
T* Tensor::data() const {
  HF_CHECK(impl().dtype == dtype_of<T>, "tensor data requested as ", dtype_name(dtype_of<T>), " but it is ",
           describe());
  return static_cast<T*>(raw_data());
}
template float* Tensor::data<float>() const;
template double* Tensor::data<double>() const;
template int64_t* Tensor::data<int64_t>() const;
template uint8_t* Tensor::data<uint8_t>() const;

double Tensor::item() const {
  HF_CHECK(numel() == 1, "item: expected a one-element tensor, got ", describe());
  return dispatch_all(dtype(), [&]<typename T>() { return static_cast<double>(*data<T>()); });
}

template <typename T>
std::vector<T> Tensor::to_vector() const {
  Tensor c = contiguous_copy();
  const T* p = c.data<T>();
  return std::vector<T>(p, p + c.numel());
}
template std::vector<float> Tensor::to_vector<float>() const;
template std::vector<double> Tensor::to_vector<double>() const;
template std::vector<int64_t> Tensor::to_vector<int64_t>() const;
template std::vector<uint8_t> Tensor::to_vector<uint8_t>() const;

std::vector<double> Tensor::to_double_vector() const {
  Tensor c = contiguous_copy();
  std::vector<double> out(static_cast<size_t>(c.numel()));
  dispatch_all(dtype(), [&]<typename T>() {
    const T* p = c.data<T>();
    for (size_t i = 0; i < out.size(); ++i) out[i] = static_cast<double>(p[i]);
  });
  return out;
}

Tensor Tensor::contiguous_copy() const {
  Tensor out = empty(shape(), dtype());
  GradModeGuard no_grad(false);
  out.copy_(*this);
  return out;
}

Tensor Tensor::detach() const { return make_view(impl().storage, offset(), shape(), strides(), dtype()); }

void Tensor::check_inplace(const char* op) const {
  HF_CHECK(!(requires_grad() && GradMode::enabled()), op, ": in-place write to ", describe(),
           " which requires grad; in-place ops are not recorded by autograd (run them under a no-grad scope)");
}

Tensor& Tensor::zero_() { return fill_(0.0); }

Tensor& Tensor::fill_(double value) {
  check_inplace("fill_");
  dispatch_all(dtype(), [&]<typename T>() {
    T* base = static_cast<T*>(impl().storage->data()) + offset();
    const T v = static_cast<T>(value);
    for_each_run<1>(shape(), {strides()}, [&](const Offsets<1>& o, int64_t n, const Offsets<1>& s) {
      for (int64_t i = 0; i < n; ++i) base[o[0] + i * s[0]] = v;
    });
  });
  bump_version();
  return *this;
}

Tensor& Tensor::copy_(const Tensor& src) {
  check_inplace("copy_");
  HF_CHECK(src.shape() == shape(), "copy_: source ", src.describe(), " does not match destination ", describe());
  dispatch_all(dtype(), [&]<typename D>() {
    D* dst = static_cast<D*>(impl().storage->data()) + offset();
    dispatch_all(src.dtype(), [&]<typename S>() {
      const S* sp = static_cast<const S*>(src.storage()->data()) + src.offset();
      for_each_run<2>(shape(), {strides(), src.strides()}, [&](const Offsets<2>& o, int64_t n, const Offsets<2>& s) {
        for (int64_t i = 0; i < n; ++i) dst[o[0] + i * s[0]] = static_cast<D>(sp[o[1] + i * s[1]]);
      });
    });
  });
  bump_version();
  return *this;
}

Tensor& Tensor::add_(const Tensor& other, double alpha) {
  check_inplace("add_");
  HF_CHECK(other.dtype() == dtype(), "add_: dtype mismatch, ", describe(), " += ", other.describe());
  HF_CHECK(broadcast_shapes(shape(), other.shape(), "add_") == shape(), "add_: ", other.describe(),
           " does not broadcast to ", describe());
  dispatch_float(dtype(), "add_", [&]<typename T>() {
    T* dst = static_cast<T*>(impl().storage->data()) + offset();
    const T* sp = static_cast<const T*>(other.storage()->data()) + other.offset();
    const T a = static_cast<T>(alpha);
    Shape ost = broadcast_strides(other.shape(), other.strides(), shape());
    for_each_run<2>(shape(), {strides(), ost}, [&](const Offsets<2>& o, int64_t n, const Offsets<2>& s) {
      for (int64_t i = 0; i < n; ++i) dst[o[0] + i * s[0]] += a * sp[o[1] + i * s[1]];
    });
  });
  bump_version();
  return *this;
}

Tensor& Tensor::mul_(double value) {
  check_inplace("mul_");
  dispatch_float(dtype(), "mul_", [&]<typename T>() {
    T* base = static_cast<T*>(impl().storage->data()) + offset();
    const T v = static_cast<T>(value);
    for_each_run<1>(shape(), {strides()}, [&](const Offsets<1>& o, int64_t n, const Offsets<1>& s) {
      for (int64_t i = 0; i < n; ++i) base[o[0] + i * s[0]] *= v;
    });
  });
  bump_version();
  return *this;
}

AutogradMeta& Tensor::autograd_meta() const {
  TensorImpl& t = impl();
  if (!t.autograd) t.autograd = std::make_unique<AutogradMeta>();
  return *t.autograd;
}

Tensor& Tensor::set_requires_grad(bool value) {
  HF_CHECK(is_leaf(), "set_requires_grad: only leaf tensors can change requires_grad; ", describe(),
           " was produced by an op (use detach())");
  HF_CHECK(!value || is_floating(dtype()), "set_requires_grad: only floating-point tensors can require grad, got ",
           describe());
  autograd_meta().requires_grad = value;
  return *this;
}

const std::shared_ptr<Node>& Tensor::grad_fn() const {
  return impl_ && impl_->autograd ? impl_->autograd->grad_fn : kNoNode;
}

Tensor Tensor::grad() const {
  if (!impl_ || !impl_->autograd || !impl_->autograd->grad) return Tensor();
  return Tensor(impl_->autograd->grad);
}

void Tensor::set_grad(const Tensor& g) {
  HF_CHECK(!g.defined() || g.shape() == shape(), "set_grad: gradient ", g.describe(), " does not match ", describe());
  autograd_meta().grad = g.impl_;
}

void Tensor::backward(const Tensor& grad_output, bool retain_graph, bool create_graph) const {
  run_backward({*this}, {grad_output}, retain_graph || create_graph, create_graph);
}

}  // namespace hf
