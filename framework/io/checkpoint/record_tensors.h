// Values a checkpoint records as buffers beside the weights (architecture options, a template's names): UTF-8 text
// as uint8 [n] and integer lists as int64 [n], the checkpoint format holding only tensors.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/tensor.h"
#include "framework/nn/module.h"

namespace hf::io {

inline Tensor text_tensor(const std::string& s) {
  return Tensor::from_vector<uint8_t>(std::vector<uint8_t>(s.begin(), s.end()), {static_cast<int64_t>(s.size())});
}

// The bytes of a uint8 tensor as a string (text_tensor's inverse).
inline std::string tensor_text(const Tensor& t) {
  const auto b = t.to_vector<uint8_t>();
  return std::string(b.begin(), b.end());
}

inline Tensor int64_tensor(const std::vector<int64_t>& v) {
  return Tensor::from_vector<int64_t>(v, {static_cast<int64_t>(v.size())});
}

// The buffer `name` of a loaded checkpoint's `buffers`; missing, an error naming the file, the buffer and `what`
// checkpoint it should have been (a checkpoint of another stage, or a damaged one).
inline const Tensor& recorded_buffer(const std::filesystem::path& file, const NamedTensors& buffers,
                                     const std::string& name, const std::string& what) {
  for (const auto& [n, t] : buffers)
    if (n == name) return t;
  throw Error("checkpoint " + file.string() + ": no buffer '" + name + "' (not a complete " + what + " checkpoint)");
}

}  // namespace hf::io
