#include "framework/core/storage.h"

#include <cstdlib>
#include <cstring>
#include <new>

#include "framework/core/error.h"

namespace hf {

Storage::Storage(size_t nbytes) : nbytes_(nbytes) {
  // aligned_alloc needs a size that is a multiple of the alignment.
  size_t padded = (nbytes + kAlignment - 1) / kAlignment * kAlignment;
  if (padded == 0) padded = kAlignment;
  data_ = std::aligned_alloc(kAlignment, padded);
  HF_CHECK(data_ != nullptr, "out of memory allocating ", nbytes, " bytes");
}

Storage::~Storage() { std::free(data_); }

}  // namespace hf
