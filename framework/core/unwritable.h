// Why a folder cannot take a file: read-only, no permission, or no space left. Write errors of every atomic writer
// (checkpoints, datasets, run files) add this reason, because HDF5 and iostreams report only that a write failed.
#pragma once
#include <filesystem>
#include <string>

namespace hf {

// "" when `folder` looks writable with free space; otherwise a reason naming the folder, for example
// "no space left on device in 'runs/x/checkpoints' (0 bytes free)" or "'out': Read-only file system".
std::string why_unwritable(const std::filesystem::path& folder);

// `message`, followed by " (" + why_unwritable(folder) + ")" when there is a reason.
std::string with_write_reason(const std::string& message, const std::filesystem::path& folder);

}  // namespace hf
