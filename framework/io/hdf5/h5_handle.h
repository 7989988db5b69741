// Internal to framework/io: the RAII handle for HDF5 identifiers and the switch that silences HDF5's own error
// stack (our messages name the file instead). Shared by the checkpoint format and H5File.
#pragma once
#include <hdf5.h>

#include <filesystem>
#include <functional>
#include <string>

#include "framework/core/dtype.h"

namespace hf::io::detail {

// HDF5 prints its own error stack on every failed call; ours names the file and object instead.
// HDF5's exit handler closes files left open; one whose close failed (a full disk) would crash it, so there is none:
// every file is closed by its H5Id, and a failed close has already been reported as an error.
inline void silence_hdf5() {
  static const bool done = [] {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

// An HDF5 identifier closed by the matching H5?close on scope exit.
class H5Id {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Id() = default;
  H5Id(hid_t id, Closer close) : id_(id), close_(close) {}
  H5Id(const H5Id&) = delete;
  H5Id& operator=(const H5Id&) = delete;
  H5Id(H5Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  H5Id& operator=(H5Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  ~H5Id() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  // Closes now and reports whether HDF5 managed to (a file's close flushes it).
  bool close() {
    const herr_t r = (id_ >= 0 && close_) ? close_(id_) : 0;
    id_ = -1;
    return r >= 0;
  }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

// A dtype's HDF5 types: little-endian in the file, native in memory.
inline hid_t file_type_of(DType t) {
  switch (t) {
    case DType::f32: return H5T_IEEE_F32LE;
    case DType::f64: return H5T_IEEE_F64LE;
    case DType::i64: return H5T_STD_I64LE;
    case DType::u8: return H5T_STD_U8LE;
  }
  return H5T_IEEE_F32LE;
}
inline hid_t mem_type_of(DType t) {
  switch (t) {
    case DType::f32: return H5T_NATIVE_FLOAT;
    case DType::f64: return H5T_NATIVE_DOUBLE;
    case DType::i64: return H5T_NATIVE_INT64;
    case DType::u8: return H5T_NATIVE_UINT8;
  }
  return H5T_NATIVE_FLOAT;
}

// Writes `file` atomically: `write_tmp(tmp)` writes a complete file at a hidden temporary name in the same folder
// (an HDF5 file it creates and closes), which is then fsync'd and renamed over `file`, and the folder fsync'd. When
// write_tmp throws, the temporary file is removed and `file` is untouched. Errors start with `label` + the file.
void replace_file_atomically(const std::filesystem::path& file, const std::string& label,
                             const std::function<void(const std::filesystem::path& tmp)>& write_tmp);

}  // namespace hf::io::detail
