#include "framework/io/hdf5/h5_seal.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <optional>
#include <type_traits>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/sha256.h"
#include "framework/io/hdf5/h5_handle.h"

// Present only in sanitizer builds: the child clears the death callback, so that libFuzzer does not take a crash of
// the child for one of its own (it would save the input and stop).
extern "C" void __sanitizer_set_death_callback(void (*callback)(void)) __attribute__((weak));

namespace hf::io {

namespace fs = std::filesystem;
using detail::H5Id;

static_assert(std::is_same_v<hid_t, int64_t>, "reserve_seal takes an hid_t as int64_t");
static_assert(std::is_same_v<hsize_t, unsigned long long>, "element_count takes HDF5 dimensions");

namespace {

constexpr char kSignature[] = "headforge-sealed-hdf5\n";
constexpr char kHdf5Signature[] = "\x89HDF\r\n\x1a\n";

// A file descriptor closed on scope exit.
struct Fd {
  int fd;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// Reads up to `n` bytes at `offset`; the count read (short at the end of the file), or -1 on an error.
ssize_t read_at(int fd, char* buf, size_t n, off_t offset) {
  size_t got = 0;
  while (got < n) {
    const ssize_t r = ::pread(fd, buf + got, n - got, offset + static_cast<off_t>(got));
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) return -1;
    if (r == 0) break;
    got += static_cast<size_t>(r);
  }
  return static_cast<ssize_t>(got);
}

// SHA-256 (hex) of the bytes from kSealBytes to the end of the file; "" when reading fails.
std::string payload_sha256(int fd) {
  Sha256 h;
  // 64 KiB at a time: as fast as larger reads, and no fresh mapping (and its page faults) per file.
  std::vector<char> buf(1 << 16);
  for (off_t at = kSealBytes;;) {
    const ssize_t r = read_at(fd, buf.data(), buf.size(), at);
    if (r < 0) return "";
    if (r == 0) break;
    h.add(buf.data(), static_cast<size_t>(r));
    at += r;
  }
  return h.hex();
}

std::string seal_block(const std::string& sha256) {
  std::string block = kSignature;
  block += "version " + std::to_string(kSealVersion) + "\n";
  block += "sha256 " + sha256 + "\n";
  block.resize(static_cast<size_t>(kSealBytes), '\0');
  return block;
}

bool is_hex64(const std::string& s) {
  return s.size() == 64 && std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

std::string describe_exit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    return "reading it crashed with signal " + std::to_string(sig) + ", " + std::string(strsignal(sig));
  }
  if (WIFEXITED(status)) return "the reading process exited with status " + std::to_string(WEXITSTATUS(status));
  return "the reading process stopped (wait status " + std::to_string(status) + ")";
}

constexpr int kChildError = 3;  // the child's reader threw hf::Error; its message follows on the pipe
constexpr int kChildOther = 4;  // another exception (std::bad_alloc of a huge declared shape, ...)

[[noreturn]] void child_main(int out, const std::function<void()>& read_all) {
  for (int sig : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  // libhdf5's and glibc's own complaints ("free(): invalid pointer") would come on top of our one message.
  const int null = ::open("/dev/null", O_WRONLY);
  if (null >= 0) ::dup2(null, 2);
  auto send = [&](const char* what, int code) {
    size_t n = std::strlen(what), done = 0;
    while (done < n) {
      const ssize_t w = ::write(out, what + done, n - done);
      if (w <= 0 && errno != EINTR) break;
      if (w > 0) done += static_cast<size_t>(w);
    }
    ::_exit(code);
  };
  try {
    read_all();
  } catch (const Error& e) {
    send(e.what(), kChildError);
  } catch (const std::exception& e) {
    send(e.what(), kChildOther);
  } catch (...) {
    send("an unknown exception", kChildOther);
  }
  ::_exit(0);
}

}  // namespace

std::string declared_size_problem(int64_t ds, uint64_t elements, size_t element_bytes, uint64_t file_bytes) {
  bool chunked = false;
  if (ds >= 0) {
    H5Id dcpl(H5Dget_create_plist(static_cast<hid_t>(ds)), H5Pclose);
    const H5D_layout_t layout = dcpl.ok() ? H5Pget_layout(dcpl.get()) : H5D_LAYOUT_ERROR;
    if (layout != H5D_COMPACT && layout != H5D_CONTIGUOUS && layout != H5D_CHUNKED)
      return "has a storage layout headforge does not read (expected compact, contiguous or chunked)";
    if (H5Pget_external_count(dcpl.get()) != 0) return "keeps its data in other files";
    chunked = layout == H5D_CHUNKED;
  }
  constexpr uint64_t kMaxDeflateRatio = 1032;
  const uint64_t limit = file_bytes > UINT64_MAX / kMaxDeflateRatio ? UINT64_MAX : file_bytes * (chunked ? kMaxDeflateRatio : 1);
  if (element_bytes == 0 || elements <= limit / element_bytes) return "";
  return "declares " + std::to_string(elements) + " element(s) of " + std::to_string(element_bytes) +
         " byte(s), more than a file of " + std::to_string(file_bytes) + " bytes holds" +
         (chunked ? " even compressed" : "") + " (corrupt file?)";
}

std::optional<uint64_t> element_count(const std::vector<unsigned long long>& dims) {
  if (std::find(dims.begin(), dims.end(), 0ULL) != dims.end()) return 0;
  uint64_t n = 1;
  for (const unsigned long long d : dims) {
    if (n > UINT64_MAX / d) return std::nullopt;
    n *= d;
  }
  return n;
}

void reserve_seal(int64_t fcpl) {
  HF_CHECK(H5Pset_userblock(static_cast<hid_t>(fcpl), static_cast<hsize_t>(kSealBytes)) >= 0,
           "HDF5 refused a user block of ", kSealBytes, " bytes");
}

void seal_hdf5_file(const fs::path& file, const std::string& label, const fs::path& shown) {
  const std::string who = label + shown.string();
  Fd fd(::open(file.c_str(), O_RDWR | O_CLOEXEC));
  if (fd.fd < 0) HF_FAIL(who, ": cannot open it to write its checksum (", std::strerror(errno), ")");
  char head[8];
  if (read_at(fd.fd, head, sizeof head, kSealBytes) != static_cast<ssize_t>(sizeof head) ||
      std::memcmp(head, kHdf5Signature, sizeof head) != 0)
    HF_FAIL(who, ": cannot write its checksum: the file has no HDF5 user block of ", kSealBytes, " bytes");
  const std::string sha = payload_sha256(fd.fd);
  if (sha.empty()) HF_FAIL(who, ": cannot read it back to take its checksum (", std::strerror(errno), ")");
  const std::string block = seal_block(sha);
  size_t done = 0;
  while (done < block.size()) {
    const ssize_t w = ::pwrite(fd.fd, block.data() + done, block.size() - done, static_cast<off_t>(done));
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) HF_FAIL(who, ": cannot write its checksum (", std::strerror(errno), ")");
    done += static_cast<size_t>(w);
  }
  const int closed = ::close(fd.fd);
  fd.fd = -1;
  if (closed != 0) HF_FAIL(who, ": cannot write its checksum (", std::strerror(errno), ")");
}

void seal_hdf5_file(const fs::path& file) { seal_hdf5_file(file, "", file); }

bool verify_hdf5_seal(const fs::path& file, const std::string& label) {
  Fd fd(::open(file.c_str(), O_RDONLY | O_CLOEXEC));
  if (fd.fd < 0) HF_FAIL(label, file.string(), ": cannot open it (", std::strerror(errno), ")");
  std::string block(static_cast<size_t>(kSealBytes), '\0');
  const ssize_t got = read_at(fd.fd, block.data(), block.size(), 0);
  if (got < 0) HF_FAIL(label, file.string(), ": cannot read it (", std::strerror(errno), ")");
  const size_t sig = std::strlen(kSignature);
  if (static_cast<size_t>(got) < sig || block.compare(0, sig, kSignature) != 0) return false;
  const std::string corrupt = label + file.string() + " is corrupt: its checksum does not match (truncated or altered)";
  if (got < kSealBytes) throw Error(corrupt);
  // "version N\n"
  size_t at = sig;
  const size_t version_end = block.find('\n', at);
  if (block.compare(at, 8, "version ") != 0 || version_end == std::string::npos) throw Error(corrupt);
  const std::string version = block.substr(at + 8, version_end - at - 8);
  if (version.empty() || version.size() > 9 || !std::all_of(version.begin(), version.end(), ::isdigit))
    throw Error(corrupt);
  if (std::stoll(version) != kSealVersion)
    HF_FAIL(label, file.string(), ": its checksum block is version ", version, "; this build reads version ",
            kSealVersion, " (written by a newer headforge?)");
  // "sha256 <hex>\n", then NUL to the end of the block
  at = version_end + 1;
  if (block.compare(at, 7, "sha256 ") != 0 || at + 7 + 64 >= block.size() || block[at + 7 + 64] != '\n')
    throw Error(corrupt);
  const std::string stored = block.substr(at + 7, 64);
  if (!is_hex64(stored) || block.find_first_not_of('\0', at + 7 + 64 + 1) != std::string::npos) throw Error(corrupt);
  const std::string actual = payload_sha256(fd.fd);
  if (actual.empty()) HF_FAIL(label, file.string(), ": cannot read it (", std::strerror(errno), ")");
  if (actual != stored) throw Error(corrupt);
  return true;
}

void vet_hdf5_file(const fs::path& file, const std::string& label, const std::function<void()>& read_all) {
  if (verify_hdf5_seal(file, label)) return;
  detail::silence_hdf5();
  if (H5Fis_hdf5(file.c_str()) <= 0) return;  // no HDF5 signature: the caller's own check names it
  const std::string who = label + file.string();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    HF_FAIL(who, ": cannot check it in a child process before reading it (pipe: ", std::strerror(errno), ")");
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    HF_FAIL(who, ": cannot check it in a child process before reading it (fork: ", std::strerror(err), ")");
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], read_all);
  }
  ::close(fds[1]);
  std::string message;
  char buf[4096];
  for (;;) {
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    message.append(buf, static_cast<size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) HF_FAIL(who, ": lost the child process that checked it (", std::strerror(errno), ")");
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  if (WIFEXITED(status) && WEXITSTATUS(status) == kChildError) throw Error(message);
  const std::string why = (WIFEXITED(status) && WEXITSTATUS(status) == kChildOther) ? message : describe_exit(status);
  HF_FAIL(who, " is corrupt (the HDF5 library could not read it: ", why, ")");
}

namespace {

// The walk of read_every_hdf5_object: each failure names the object.
struct Walk {
  std::string who;
  hid_t file;
  uint64_t file_bytes;

  [[noreturn]] void fail(const std::string& what) const {
    HF_FAIL(who, " is corrupt (the HDF5 library could not read it: ", what, ")");
  }

  // Reads `n` elements of `type` through `read`, in its native form; variable-length data is released again.
  template <typename ReadFn>
  void read_elements(hid_t type, hid_t mem_space, hsize_t n, const std::string& what, ReadFn read) const {
    H5Id native(H5Tget_native_type(type, H5T_DIR_DEFAULT), H5Tclose);
    if (!native.ok()) fail("the element type of " + what);
    const size_t size = H5Tget_size(native.get());
    if (size == 0 || n > (size_t{1} << 40) / size) fail(what + " declares more elements than it can hold");
    std::vector<unsigned char> buf(static_cast<size_t>(n) * size);
    if (n > 0 && read(native.get(), buf.data()) < 0) fail(what);
    const bool has_vlen = H5Tdetect_class(native.get(), H5T_VLEN) > 0 || H5Tis_variable_str(native.get()) > 0 ||
                          H5Tget_class(native.get()) == H5T_COMPOUND;
    if (n > 0 && has_vlen) H5Dvlen_reclaim(native.get(), mem_space, H5P_DEFAULT, buf.data());
  }

  void read_attributes(hid_t object, const std::string& where) const {
    H5O_info_t info;
    if (H5Oget_info2(object, &info, H5O_INFO_NUM_ATTRS) < 0) fail("the header of '" + where + "'");
    for (hsize_t i = 0; i < info.num_attrs; ++i) {
      H5Id a(H5Aopen_by_idx(object, ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
      if (!a.ok()) fail("attribute " + std::to_string(i) + " of '" + where + "'");
      H5Id type(H5Aget_type(a.get()), H5Tclose);
      H5Id space(H5Aget_space(a.get()), H5Sclose);
      const hssize_t n = space.ok() ? H5Sget_simple_extent_npoints(space.get()) : -1;
      if (!type.ok() || n < 0) fail("attribute " + std::to_string(i) + " of '" + where + "'");
      const std::string p = declared_size_problem(-1, static_cast<uint64_t>(n), H5Tget_size(type.get()), file_bytes);
      if (!p.empty()) fail("attribute " + std::to_string(i) + " of '" + where + "' " + p);
      read_elements(type.get(), space.get(), static_cast<hsize_t>(n), "an attribute of '" + where + "'",
                    [&](hid_t mem, void* buf) { return H5Aread(a.get(), mem, buf); });
    }
  }

  // Every element of a dataset, at most 64 MiB of rows at a time.
  void read_dataset(hid_t ds, const std::string& where) const {
    H5Id type(H5Dget_type(ds), H5Tclose);
    H5Id space(H5Dget_space(ds), H5Sclose);
    if (!type.ok() || !space.ok()) fail("the type or shape of dataset '" + where + "'");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) fail("the shape of dataset '" + where + "'");
    std::vector<hsize_t> dims(static_cast<size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    const std::optional<uint64_t> n = element_count(dims);
    const size_t element_bytes = std::max<size_t>(1, H5Tget_size(type.get()));
    const std::string problem = n ? declared_size_problem(ds, *n, element_bytes, file_bytes)
                                  : "declares more elements than 64 bits count";
    if (!problem.empty()) fail("dataset '" + where + "' " + problem);
    if (rank == 0) {
      read_elements(type.get(), space.get(), 1, "dataset '" + where + "'",
                    [&](hid_t mem, void* buf) { return H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
      return;
    }
    hsize_t row = 1;
    for (int d = 1; d < rank; ++d) {
      if (dims[static_cast<size_t>(d)] != 0 && row > (hsize_t{1} << 40) / dims[static_cast<size_t>(d)])
        fail("dataset '" + where + "' declares more elements than it can hold");
      row *= dims[static_cast<size_t>(d)];
    }
    const hsize_t rows_per_read = std::max<hsize_t>(1, (hsize_t{64} << 20) / std::max<hsize_t>(1, row * element_bytes));
    for (hsize_t first = 0; first < dims[0]; first += rows_per_read) {
      std::vector<hsize_t> start(dims.size(), 0), count = dims;
      start[0] = first;
      count[0] = std::min(rows_per_read, dims[0] - first);
      H5Id fspace(H5Scopy(space.get()), H5Sclose);
      H5Id mspace(H5Screate_simple(rank, count.data(), nullptr), H5Sclose);
      if (!fspace.ok() || !mspace.ok() ||
          H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr) < 0)
        fail("rows of dataset '" + where + "'");
      read_elements(type.get(), mspace.get(), count[0] * row, "dataset '" + where + "'", [&](hid_t mem, void* buf) {
        return H5Dread(ds, mem, mspace.get(), fspace.get(), H5P_DEFAULT, buf);
      });
    }
  }

  void read_object(const std::string& where) const {
    H5Id o(H5Oopen(file, where.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o.ok()) fail("object '" + where + "'");
    read_attributes(o.get(), where);
    if (H5Iget_type(o.get()) == H5I_DATASET) read_dataset(o.get(), where);
  }
};

}  // namespace

void read_every_hdf5_object(const fs::path& file, const std::string& label) {
  detail::silence_hdf5();
  std::error_code ec;
  const uintmax_t bytes = fs::file_size(file, ec);
  Walk w{label + file.string(), -1, ec ? 0 : static_cast<uint64_t>(bytes)};
  H5Id f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.ok()) HF_FAIL(w.who, ": HDF5 cannot open it (truncated or corrupt file)");
  w.file = f.get();
  w.read_attributes(f.get(), "/");
  // Every link below the root, by name; the readers list groups in creation order, so that index is walked too.
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t* info, void* data) -> herr_t {
    if (info->type == H5L_TYPE_HARD) static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  if (H5Lvisit(f.get(), H5_INDEX_NAME, H5_ITER_INC, collect, &names) < 0) w.fail("the links of its groups");
  std::vector<std::string> by_creation;
  (void)H5Lvisit(f.get(), H5_INDEX_CRT_ORDER, H5_ITER_INC, collect, &by_creation);  // not every group tracks it
  for (const auto& name : names) w.read_object("/" + name);
}

}  // namespace hf::io
