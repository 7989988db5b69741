#include "framework/core/storage.h"

#include <cstdlib>
#include <cstring>
#include <new>

#include <sys/mman.h>

#include "framework/core/error.h"

namespace hf {

// Large buffers are backed by transparent huge pages: on this kind of VM a first touch costs ~30 us per 4 KiB
// page (a fresh 64 MiB activation took 0.5 s to fault in, 10 ms with 2 MiB pages), and glibc hands out fresh
// mmap'd pages for every allocation above its 32 MiB threshold.
constexpr size_t kHugePage = size_t{2} << 20;
constexpr size_t kHugeThreshold = size_t{4} << 20;

Storage::Storage(size_t nbytes) : nbytes_(nbytes) {
  const size_t align = nbytes >= kHugeThreshold ? kHugePage : kAlignment;
  // aligned_alloc needs a size that is a multiple of the alignment.
  size_t padded = (nbytes + align - 1) / align * align;
  if (padded == 0) padded = align;
  data_ = std::aligned_alloc(align, padded);
  HF_CHECK(data_ != nullptr, "out of memory allocating ", nbytes, " bytes");
  if (align == kHugePage) madvise(data_, padded, MADV_HUGEPAGE);  // advisory: failure just keeps 4 KiB pages
}

Storage::~Storage() { std::free(data_); }

}  // namespace hf
