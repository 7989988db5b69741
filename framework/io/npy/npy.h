// NumPy's .npy arrays and .npz archives (a zip of .npy members, as np.savez and np.savez_compressed write them,
// read through libzip): the interchange format of pytorch-fid's statistics (mu, sigma) and of feature matrices.
// Little-endian float32 ('<f4'), float64 ('<f8') and int64 ('<i8') arrays in C order; anything else (big-endian,
// Fortran order, object arrays, a truncated file) is an hf::Error naming the file, the member and what was found.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/tensor.h"

namespace hf::io {

// Reads one .npy file.
Tensor read_npy(const std::filesystem::path& file);
// Writes a contiguous copy of `t` (float32, float64 or int64) as .npy version 1.0, atomically (temp file + rename).
void write_npy(const std::filesystem::path& file, const Tensor& t);
// Every member of an .npz archive, by name without ".npy", in archive order.
std::vector<std::pair<std::string, Tensor>> read_npz(const std::filesystem::path& file);
// The .npy bytes of one array (`what` names it in errors).
Tensor parse_npy(const std::string& bytes, const std::string& what);

}  // namespace hf::io
