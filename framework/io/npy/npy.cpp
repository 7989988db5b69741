#include "framework/io/npy/npy.h"

#include <zip.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <regex>
#include <sstream>

#include "framework/core/error.h"
#include "framework/io/hdf5/h5_handle.h"

namespace hf::io {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[] = "\x93NUMPY";

DType dtype_of(const std::string& descr, const std::string& what) {
  if (descr == "<f4") return DType::f32;
  if (descr == "<f8") return DType::f64;
  if (descr == "<i8") return DType::i64;
  HF_FAIL(what, ": dtype '", descr, "', expected little-endian float32 '<f4', float64 '<f8' or int64 '<i8'");
}

const char* descr_of(DType t, const std::string& what) {
  switch (t) {
    case DType::f32: return "<f4";
    case DType::f64: return "<f8";
    case DType::i64: return "<i8";
    default: HF_FAIL(what, ": cannot write a ", dtype_name(t), " array as .npy (float32, float64, int64 only)");
  }
}

}  // namespace

Tensor parse_npy(const std::string& b, const std::string& what) {
  HF_CHECK(b.size() >= 10 && b.compare(0, 6, kMagic, 6) == 0, what, ": not a .npy array (no \\x93NUMPY magic)");
  const int major = static_cast<unsigned char>(b[6]);
  size_t header_len = 0, start = 0;
  if (major == 1) {
    header_len = static_cast<unsigned char>(b[8]) | static_cast<size_t>(static_cast<unsigned char>(b[9])) << 8;
    start = 10;
  } else if (major == 2 || major == 3) {
    HF_CHECK(b.size() >= 12, what, ": truncated .npy header");
    for (int i = 0; i < 4; ++i) header_len |= static_cast<size_t>(static_cast<unsigned char>(b[8 + i])) << (8 * i);
    start = 12;
  } else {
    HF_FAIL(what, ": .npy format version ", major, ", expected 1, 2 or 3");
  }
  HF_CHECK(b.size() >= start + header_len, what, ": truncated .npy header");
  const std::string header = b.substr(start, header_len);
  std::smatch m;
  HF_CHECK(std::regex_search(header, m, std::regex("'descr':\\s*'([^']*)'")), what, ": .npy header without 'descr'");
  const DType dt = dtype_of(m[1], what);
  HF_CHECK(std::regex_search(header, m, std::regex("'fortran_order':\\s*(True|False)")), what,
           ": .npy header without 'fortran_order'");
  HF_CHECK(m[1] == "False", what, ": a Fortran-order array; expected C order (np.ascontiguousarray)");
  HF_CHECK(std::regex_search(header, m, std::regex("'shape':\\s*\\(([^)]*)\\)")), what, ": .npy header without 'shape'");
  Shape shape;
  std::stringstream dims(m[1].str());
  for (std::string d; std::getline(dims, d, ',');) {
    const auto first = d.find_first_not_of(" \t\n");
    if (first == std::string::npos) continue;
    size_t used = 0;
    int64_t v = -1;
    try {
      v = std::stoll(d.substr(first), &used);
    } catch (const std::exception&) {
    }
    HF_CHECK(v >= 0, what, ": bad .npy shape (", m[1].str(), ")");
    shape.push_back(v);
  }
  Tensor t = Tensor::zeros(shape, dt);
  const size_t bytes = static_cast<size_t>(t.numel()) * dtype_size(dt);
  HF_CHECK(b.size() - start - header_len == bytes, what, ": holds ", b.size() - start - header_len,
           " data bytes, its shape and dtype need ", bytes, " (truncated?)");
  if (bytes) std::memcpy(t.raw_data(), b.data() + start + header_len, bytes);
  return t;
}

Tensor read_npy(const fs::path& file) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(file, ec), file.string(), ": no such file");
  std::ifstream in(file, std::ios::binary);
  HF_CHECK(in, file.string(), ": cannot open");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return parse_npy(bytes, file.string());
}

void write_npy(const fs::path& file, const Tensor& t) {
  const std::string descr = descr_of(t.dtype(), file.string());
  std::string shape;
  for (int64_t d = 0; d < t.dim(); ++d) shape += std::to_string(t.size(d)) + (t.dim() == 1 ? "," : d + 1 < t.dim() ? ", " : "");
  std::string header = "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" + shape + "), }";
  // Padded with spaces so that the data starts on a 64-byte boundary, ending in a newline (the format's rule).
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  const Tensor c = t.contiguous_copy();
  detail::replace_file_atomically(file, "", [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(kMagic, 6);
    const char version[2] = {1, 0};
    out.write(version, 2);
    const char len[2] = {static_cast<char>(header.size() & 0xff), static_cast<char>(header.size() >> 8)};
    out.write(len, 2);
    out << header;
    out.write(static_cast<const char*>(c.raw_data()), static_cast<std::streamsize>(c.numel() * dtype_size(c.dtype())));
    out.close();
    HF_CHECK(out, file.string(), ": cannot write");
  });
}

std::vector<std::pair<std::string, Tensor>> read_npz(const fs::path& file) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(file, ec), file.string(), ": no such file");
  int err = 0;
  std::unique_ptr<zip_t, decltype(&zip_discard)> z(zip_open(file.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &err), zip_discard);
  if (!z) {
    zip_error_t ze;
    zip_error_init_with_code(&ze, err);
    const std::string why = zip_error_strerror(&ze);
    zip_error_fini(&ze);
    HF_FAIL(file.string(), ": not a readable .npz (zip) archive (", why, ")");
  }
  std::vector<std::pair<std::string, Tensor>> out;
  const zip_int64_t n = zip_get_num_entries(z.get(), 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    HF_CHECK(zip_stat_index(z.get(), i, 0, &st) == 0 && (st.valid & ZIP_STAT_SIZE) && (st.valid & ZIP_STAT_NAME),
             file.string(), ": cannot read member ", i, " of the archive");
    std::string name = st.name;
    const std::string what = file.string() + " member '" + name + "'";
    std::unique_ptr<zip_file_t, decltype(&zip_fclose)> f(zip_fopen_index(z.get(), i, 0), zip_fclose);
    HF_CHECK(f, what, ": cannot open (", zip_strerror(z.get()), ")");
    std::string bytes(static_cast<size_t>(st.size), '\0');
    HF_CHECK(zip_fread(f.get(), bytes.data(), st.size) == static_cast<zip_int64_t>(st.size), what,
             ": cannot decompress (", zip_file_strerror(f.get()), ")");
    if (name.size() > 4 && name.compare(name.size() - 4, 4, ".npy") == 0) name.resize(name.size() - 4);
    out.emplace_back(name, parse_npy(bytes, what));
  }
  return out;
}

}  // namespace hf::io
