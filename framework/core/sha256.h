// SHA-256 digests (OpenSSL's libcrypto): the parameter hashes of checkpoints, template hashes, pipeline files.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

namespace hf {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;
  void add(const void* data, size_t bytes);
  // The digest of everything added, 64 lowercase hex digits; the object is spent afterwards.
  std::string hex();

 private:
  struct Ctx;
  std::unique_ptr<Ctx> ctx_;
};

// The digest of one byte string.
std::string sha256_hex(const std::string& bytes);

}  // namespace hf
