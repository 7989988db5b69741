// The reason a folder cannot take a file (see unwritable.h): access(2) for permission and read-only mounts,
// statvfs(3) for the space left to unprivileged writers.
#include "framework/core/unwritable.h"

#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace hf {

namespace {
// Below this, a checkpoint or a map cannot be written: the write that failed most likely met the end of the disk.
constexpr unsigned long long kLowSpaceBytes = 64 * 1024;
}  // namespace

std::string why_unwritable(const std::filesystem::path& folder) {
  const std::filesystem::path dir = folder.empty() ? std::filesystem::path(".") : folder;
  const std::string name = "'" + dir.string() + "'";
  if (::access(dir.c_str(), W_OK) != 0) return name + ": " + std::strerror(errno);
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) == 0) {
    if (s.f_flag & ST_RDONLY) return name + ": " + std::strerror(EROFS);
    const unsigned long long free_bytes = static_cast<unsigned long long>(s.f_bavail) * s.f_frsize;
    if (free_bytes < kLowSpaceBytes)
      return "no space left on device in " + name + " (" + std::to_string(free_bytes) + " bytes free)";
  }
  return "";
}

std::string with_write_reason(const std::string& message, const std::filesystem::path& folder) {
  const std::string why = why_unwritable(folder);
  return why.empty() ? message : message + " (" + why + ")";
}

}  // namespace hf
