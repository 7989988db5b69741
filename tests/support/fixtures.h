// Reader for the PyTorch parity fixtures written by scripts/make_torch_fixtures.py (the format is documented in
// that script's docstring): one file per case, holding named float32 / float64 / int64 tensors.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "framework/core/tensor.h"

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

}  // namespace hf::test
