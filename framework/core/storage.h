// Storage: a 64-byte-aligned buffer shared by a tensor and its views, with the version counter autograd
// uses to detect in-place writes to tensors saved for backward.
#pragma once
#include <cstddef>
#include <cstdint>

namespace hf {

class Storage {
 public:
  explicit Storage(size_t nbytes);
  ~Storage();
  Storage(const Storage&) = delete;
  Storage& operator=(const Storage&) = delete;

  void* data() const { return data_; }
  size_t nbytes() const { return nbytes_; }
  uint64_t version() const { return version_; }
  void bump_version() { ++version_; }

  static constexpr size_t kAlignment = 64;

 private:
  void* data_ = nullptr;
  size_t nbytes_ = 0;
  uint64_t version_ = 0;
};

}  // namespace hf
