// Reader for the PyTorch parity fixtures written by scripts/make_torch_fixtures.py (the format is documented in
// that script's docstring): one file per case, holding named float32 / float64 / int64 tensors.
#pragma once
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "framework/core/tensor.h"
#include "framework/core/dtype.h"

namespace hf::test {

class Fixture {
 public:
  // Reads a whole fixture file; a malformed file throws hf::Error naming the file (and the tensor at fault).
  static Fixture load(const std::filesystem::path& path);
  // tests/fixtures/<name>.hfx in the source tree.
  static Fixture named(const std::string& name);

  const std::filesystem::path& path() const { return path_; }
  std::vector<std::string> names() const;
  bool has(const std::string& name) const { return tensors_.count(name) != 0; }
  // A fresh copy of the tensor as stored; an unknown name throws naming the file, the tensor and what is there.
  Tensor get(const std::string& name) const;
  // A fresh copy cast to `dtype` (float tensors only).
  Tensor get(const std::string& name, DType dtype) const;
  // The values of an int64 tensor, and of a one-element int64 / float tensor.
  std::vector<int64_t> ints(const std::string& name) const;
  int64_t integer(const std::string& name) const;
  double number(const std::string& name) const;

 private:
  const Tensor& find(const std::string& name) const;
  std::filesystem::path path_;
  std::map<std::string, Tensor> tensors_;
};

// <source root>/tests/fixtures.
std::filesystem::path fixtures_dir();

// --- comparing against a fixture -----------------------------------------------------------------------------------

struct Tolerance {
  double rtol, atol;
};
// float32 runs: 1e-4 relative and absolute (our rounding only, the reference being float64); float64: 1e-10.
Tolerance parity_tolerance(DType dtype);

// Expects |got - want| <= atol + rtol * |want| everywhere and equal shapes; a failure names `what`, the number of
// elements off, the worst one with both values, and the largest absolute difference.
void expect_close(const std::string& what, const Tensor& got, const Tensor& want, Tolerance tol);

// The tensors a parity case feeds its op, by fixture name (x, w, b, running_mean...); absent ones are undefined.
class ParityInputs {
 public:
  Tensor operator[](const std::string& name) const;
  void set(const std::string& name, const Tensor& t) { tensors_[name] = t; }

 private:
  std::map<std::string, Tensor> tensors_;
};

// The same values with channels-last strides (N, H, W, C in memory), differentiably (gradients reach x).
Tensor channels_last(const Tensor& x);

// Runs f for float32, then float64.
inline void for_each_float_dtype(const std::function<void(DType)>& f) {
  for (DType t : {DType::f32, DType::f64}) f(t);
}

using ParityFn = std::function<Tensor(const ParityInputs&)>;

// Loads the fixture's `diff` tensors that exist (x, w, b...) in `dtype`, requiring grad, and the `extra` ones
// without grad; runs f; expects its output to match "y" and the gradients for upstream "gy" to match "g<name>".
// Failures are labelled "<case> (<dtype><label>)". Returns the inputs (f may have updated extras in place).
ParityInputs expect_parity(const Fixture& fx, DType dtype, const std::vector<std::string>& diff, const ParityFn& f,
                           const std::vector<std::string>& extra = {}, const std::string& label = "");

}  // namespace hf::test
