// Seals on the HDF5 files headforge writes (checkpoints, datasets, caches): a whole-file SHA-256 kept in the file's
// HDF5 user block, checked before libhdf5 parses anything, because libhdf5 1.10 can crash on a corrupt file (issue
// 17: a mutated byte freed an invalid pointer inside H5Literate). Files without a seal (written before seals, or by
// another program) are first read whole in a forked child, so that a crash of the library becomes an error.
//
// The user block is kSealBytes long; it holds, NUL-padded:
//   headforge-sealed-hdf5\n
//   version 1\n
//   sha256 <64 hex digits of bytes [kSealBytes, end of file)>\n
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace hf::io {

inline constexpr int64_t kSealBytes = 512;  // the HDF5 user block (a power of two of at least 512 bytes)
inline constexpr int64_t kSealVersion = 1;

// Asks HDF5 to leave the user block the seal needs: call on the file-creation property list (an hid_t).
void reserve_seal(int64_t fcpl);

// Writes the seal into the user block of `file`, a closed HDF5 file created with reserve_seal. `label` + `shown`
// start every error message ("checkpoint " + the checkpoint's name, when `file` is its hidden temp file).
void seal_hdf5_file(const std::filesystem::path& file, const std::string& label, const std::filesystem::path& shown);
void seal_hdf5_file(const std::filesystem::path& file);

// Whether `file` starts with a seal; true after checking it, false when it has none. A seal whose checksum does not
// match throws "LABEL FILE is corrupt: its checksum does not match (truncated or altered)".
bool verify_hdf5_seal(const std::filesystem::path& file, const std::string& label);

// Makes `file` safe for libhdf5 to open: a sealed file must match its checksum; an unsealed one is read by
// `read_all` in a forked child first (a file without HDF5's signature is left to the caller, whose own check names
// it; libhdf5 opens no such file). An hf::Error thrown there is rethrown here as it is; a crash or another
// failure of the child throws "LABEL FILE is corrupt (the HDF5 library could not read it: WHY)".
void vet_hdf5_file(const std::filesystem::path& file, const std::string& label, const std::function<void()>& read_all);

// Why an object of `file_bytes` bytes' file cannot hold what it declares, or "" when it can: `elements` elements
// of `element_bytes` bytes in dataset `ds` (an hid_t), or in an attribute when `ds` is negative. Checked before
// anything is allocated, since a corrupt shape or string length would otherwise allocate and read gigabytes. The
// data of an attribute or of a compact or contiguous dataset lies in the file, uncompressed; a chunked one may be
// compressed (deflate packs at most 1032:1); other layouts (virtual, external files) are refused.
std::string declared_size_problem(int64_t ds, uint64_t elements, size_t element_bytes, uint64_t file_bytes);

// The element count of a shape, or nullopt when it does not fit in 64 bits.
std::optional<uint64_t> element_count(const std::vector<unsigned long long>& dims);

// Reads every group, dataset (all of its elements) and attribute of `file`: the child's walk for files whose own
// reader reads them lazily (H5File). Throws hf::Error naming the object HDF5 could not read.
void read_every_hdf5_object(const std::filesystem::path& file, const std::string& label);

}  // namespace hf::io
