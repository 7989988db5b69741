// HDF5 files of tensors, strings and attributes, through HDF5's C API: the one home for HDF5 access outside the
// checkpoint format (datasets made by `prepare`, mesh-hierarchy caches, ...).
//
// Objects are named by absolute paths ("/maps/256/C"); writing a dataset or group creates the missing parent groups.
// Groups track link creation order, so children() lists them in the order they were written.
// Every error is an hf::Error naming the file and the object: "FILE: dataset '/maps/256/C': ...". HDF5's own error
// stack is silenced.
// Element types: float32, float64, int64 and uint8 tensors are stored as such; `Stored::int32` stores an int64
// tensor as 32-bit integers (range-checked). Reading gives float32/float64/uint8 as stored and every integer type
// of 8 to 64 bits (signed or not, other than uint8) as int64.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::io {

class H5File {
 public:
  enum class Stored { same, int32 };

  // Creates (truncating) `path` for writing, sealed with its checksum when closed (h5_seal.h). Prefer
  // write_hdf5_atomically for files users keep.
  static H5File create(const std::filesystem::path& path);
  // Opens an existing file read-only: a missing file, a non-HDF5 file or a truncated one is an error naming it. A
  // sealed file must match its checksum; an unsealed one is read whole in a child process first (vet_hdf5_file).
  static H5File open(const std::filesystem::path& path);

  H5File(H5File&&) noexcept;
  H5File& operator=(H5File&&) noexcept;
  ~H5File();

  const std::filesystem::path& path() const;
  // Flushes and closes; an error if HDF5 cannot (a full disk). Destruction closes without reporting.
  void close();

  bool exists(const std::string& object) const;          // group or dataset
  bool is_group(const std::string& object) const;
  std::vector<std::string> children(const std::string& group) const;  // member names, creation order
  void create_group(const std::string& group);            // with parents; no-op when it exists

  // Datasets. `compress` stores it chunked (one chunk per index of dim 0) with deflate level 4.
  void write(const std::string& dataset, const Tensor& t, Stored stored = Stored::same, bool compress = false);
  Tensor read(const std::string& dataset) const;
  std::vector<int64_t> shape(const std::string& dataset) const;
  // Rows [first, first + count) along dim 0.
  Tensor read_rows(const std::string& dataset, int64_t first, int64_t count) const;

  void write_string(const std::string& dataset, const std::string& value);
  std::string read_string(const std::string& dataset) const;
  // A 1-D dataset of fixed-length strings (subject ids, class names).
  void write_strings(const std::string& dataset, const std::vector<std::string>& values);
  std::vector<std::string> read_strings(const std::string& dataset) const;

  // Attributes of a group or dataset ("/" for the root).
  bool has_attr(const std::string& object, const std::string& name) const;
  void set_attr(const std::string& object, const std::string& name, const std::string& value);
  void set_attr(const std::string& object, const std::string& name, const char* value);
  void set_attr(const std::string& object, const std::string& name, double value);
  void set_attr(const std::string& object, const std::string& name, int64_t value);
  void set_attr(const std::string& object, const std::string& name, const std::vector<std::string>& values);
  std::string attr_string(const std::string& object, const std::string& name) const;
  double attr_double(const std::string& object, const std::string& name) const;   // any numeric attribute
  int64_t attr_int(const std::string& object, const std::string& name) const;     // an integer attribute
  std::vector<std::string> attr_strings(const std::string& object, const std::string& name) const;

  struct Impl;

 private:
  explicit H5File(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Writes `file` by calling `fill` on a new HDF5 file at a hidden temporary name in the same folder, then closes,
// fsyncs and renames it over `file`. When `fill` throws (or the close fails) the temporary file is removed and
// `file` is untouched; the exception propagates.
void write_hdf5_atomically(const std::filesystem::path& file, const std::function<void(H5File&)>& fill);

}  // namespace hf::io
