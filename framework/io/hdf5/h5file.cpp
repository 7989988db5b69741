#include "framework/io/hdf5/h5file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <limits>

#include "framework/core/error.h"
#include "framework/core/unwritable.h"
#include "framework/io/hdf5/h5_handle.h"
#include "framework/io/hdf5/h5_seal.h"

namespace hf::io {

namespace fs = std::filesystem;

namespace {

using detail::silence_hdf5;
using Id = detail::H5Id;

using detail::file_type_of;
using detail::mem_type_of;

// "/a/b/c" -> {"a", "b", "c"}
std::vector<std::string> split_path(const std::string& p) {
  std::vector<std::string> parts;
  size_t i = 0;
  while (i < p.size()) {
    size_t j = p.find('/', i);
    if (j == std::string::npos) j = p.size();
    if (j > i) parts.push_back(p.substr(i, j - i));
    i = j + 1;
  }
  return parts;
}

void fsync_path(const fs::path& p, bool directory) {
  int fd = ::open(p.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

struct H5File::Impl {
  fs::path path;
  Id file;
  bool created = false;  // a file this process writes: sealed once closed

  // Closes the file (and seals one being written); whether HDF5 managed to flush it.
  bool close() {
    if (!file.close()) return false;
    if (created) seal_hdf5_file(path);
    created = false;
    return true;
  }
  ~Impl() {
    try {
      if (file.ok()) close();
    } catch (...) {  // destruction reports nothing; close() does
    }
  }

  [[noreturn]] void fail(const std::string& what) const { HF_FAIL(path.string(), ": ", what); }

  bool exists(const std::string& object) const {
    // H5Lexists needs every intermediate link to exist, so walk the path.
    std::string sofar;
    for (const auto& part : split_path(object)) {
      sofar += "/" + part;
      if (H5Lexists(file.get(), sofar.c_str(), H5P_DEFAULT) <= 0) return false;
    }
    return true;
  }

  Id open_object(const std::string& object, const char* kind) const {
    if (object != "/" && !exists(object)) fail(std::string("no ") + kind + " '" + object + "'");
    Id o(H5Oopen(file.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
    if (!o.ok()) fail(std::string("cannot open ") + kind + " '" + object + "' (truncated or corrupt file?)");
    return o;
  }

  Id open_dataset(const std::string& ds) const {
    if (!exists(ds)) fail("no dataset '" + ds + "'");
    Id d(H5Dopen2(file.get(), ds.c_str(), H5P_DEFAULT), H5Dclose);
    if (!d.ok()) fail("cannot open dataset '" + ds + "' (not a dataset, or a truncated or corrupt file)");
    return d;
  }

  void make_group(const std::string& group) const {
    std::string sofar;
    for (const auto& part : split_path(group)) {
      sofar += "/" + part;
      if (H5Lexists(file.get(), sofar.c_str(), H5P_DEFAULT) > 0) continue;
      Id gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
      // Link creation order tracked, so children() lists members in the order they were written.
      if (!gcpl.ok() || H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0)
        fail("cannot set up group '" + sofar + "'");
      Id g(H5Gcreate2(file.get(), sofar.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
      if (!g.ok()) fail("cannot create group '" + sofar + "'");
    }
  }

  void make_parent(const std::string& object) const {
    const size_t slash = object.find_last_of('/');
    if (slash != std::string::npos && slash > 0) make_group(object.substr(0, slash));
  }

  static Id string_type(size_t n) {
    Id type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<size_t>(n, 1));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    return type;
  }

  // Reads a string-typed attribute or dataset (fixed or variable length, scalar or array) as a list of strings.
  template <typename ReadFn>
  std::vector<std::string> read_strings(hid_t type, hid_t space, const std::string& where, ReadFn read) const {
    if (H5Tget_class(type) != H5T_STRING) fail("'" + where + "' is not a string");
    const hssize_t n = std::max<hssize_t>(1, H5Sget_simple_extent_npoints(space));
    std::vector<std::string> out;
    if (H5Tis_variable_str(type) > 0) {
      Id mem(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mem.get(), H5T_VARIABLE);
      std::vector<char*> ptrs(static_cast<size_t>(n), nullptr);
      if (read(mem.get(), ptrs.data()) < 0) fail("cannot read '" + where + "'");
      for (char* s : ptrs) {
        out.emplace_back(s ? s : "");
        H5free_memory(s);
      }
      return out;
    }
    const size_t len = H5Tget_size(type);
    std::string buf(len * static_cast<size_t>(n), '\0');
    if (read(type, buf.data()) < 0) fail("cannot read '" + where + "'");
    for (hssize_t i = 0; i < n; ++i) {
      std::string s = buf.substr(static_cast<size_t>(i) * len, len);
      s.resize(std::strlen(s.c_str()));
      out.push_back(s);
    }
    return out;
  }

  Id open_attr(const std::string& object, const std::string& name) const {
    Id o = open_object(object, "object");
    if (H5Aexists(o.get(), name.c_str()) <= 0) fail("'" + object + "' has no attribute '" + name + "'");
    Id a(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT), H5Aclose);
    if (!a.ok()) fail("cannot open attribute '" + name + "' of '" + object + "'");
    return a;
  }

  void write_attr(const std::string& object, const std::string& name, hid_t type, hid_t space, const void* buf,
                  hid_t mem_type) const {
    Id o = open_object(object, "object");
    if (H5Aexists(o.get(), name.c_str()) > 0) H5Adelete(o.get(), name.c_str());
    Id a(H5Acreate2(o.get(), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!a.ok() || H5Awrite(a.get(), mem_type, buf) < 0)
      fail("cannot write attribute '" + name + "' of '" + object + "'");
  }
};

H5File::H5File(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
H5File::H5File(H5File&&) noexcept = default;
H5File& H5File::operator=(H5File&&) noexcept = default;
H5File::~H5File() = default;

H5File H5File::create(const fs::path& path) {
  silence_hdf5();
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  reserve_seal(fcpl.get());
  impl->file = Id(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose);
  if (!impl->file.ok()) HF_FAIL(path.string(), ": cannot create an HDF5 file there");
  impl->created = true;
  return H5File(std::move(impl));
}

H5File H5File::open(const fs::path& path) {
  silence_hdf5();
  std::error_code ec;
  HF_CHECK(fs::exists(path, ec), path.string(), ": no such file");
  HF_CHECK(fs::is_regular_file(path, ec), path.string(), ": not a regular file");
  // Reads are lazy (rows on demand), so an unsealed file is read whole in the child.
  vet_hdf5_file(path, "", [&] { read_every_hdf5_object(path, ""); });
  HF_CHECK(H5Fis_hdf5(path.c_str()) > 0, path.string(), ": not an HDF5 file");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->file = Id(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!impl->file.ok()) HF_FAIL(path.string(), ": HDF5 cannot open it (truncated or corrupt file)");
  return H5File(std::move(impl));
}

const fs::path& H5File::path() const { return impl_->path; }

void H5File::close() {
  if (impl_ && impl_->file.ok() && !impl_->close()) impl_->fail("cannot flush and close the file (disk full?)");
}

bool H5File::exists(const std::string& object) const { return object == "/" || impl_->exists(object); }

bool H5File::is_group(const std::string& object) const {
  if (!exists(object)) return false;
  if (object == "/") return true;
  Id o(H5Oopen(impl_->file.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
  return o.ok() && H5Iget_type(o.get()) == H5I_GROUP;
}

std::vector<std::string> H5File::children(const std::string& group) const {
  if (!is_group(group)) impl_->fail("no group '" + group + "'");
  Id g(H5Gopen2(impl_->file.get(), group.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.ok()) impl_->fail("cannot open group '" + group + "'");
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(name);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Literate(g.get(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect, &names) < 0) {
    names.clear();
    idx = 0;
    if (H5Literate(g.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names) < 0)
      impl_->fail("cannot list group '" + group + "' (truncated or corrupt file?)");
  }
  return names;
}

void H5File::create_group(const std::string& group) { impl_->make_group(group); }

void H5File::write(const std::string& dataset, const Tensor& t, Stored stored, bool compress) {
  HF_CHECK(t.defined(), impl_->path.string(), ": dataset '", dataset, "': the tensor is undefined");
  if (impl_->exists(dataset)) impl_->fail("dataset '" + dataset + "' is written twice");
  impl_->make_parent(dataset);
  Tensor c = (t.is_contiguous() && t.offset() == 0) ? t : t.contiguous_copy();
  hid_t ftype = file_type_of(c.dtype());
  if (stored == Stored::int32) {
    HF_CHECK(c.dtype() == DType::i64, impl_->path.string(), ": dataset '", dataset,
             "': int32 storage needs an int64 tensor, got ", c.describe());
    for (int64_t v : c.to_vector<int64_t>())
      HF_CHECK(v >= std::numeric_limits<int32_t>::min() && v <= std::numeric_limits<int32_t>::max(), impl_->path.string(),
               ": dataset '", dataset, "': value ", v, " does not fit in int32");
    ftype = H5T_STD_I32LE;
  }
  std::vector<hsize_t> dims(c.shape().begin(), c.shape().end());
  Id space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
           H5Sclose);
  Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (compress && !dims.empty() && c.numel() > 0) {
    std::vector<hsize_t> chunk = dims;
    chunk[0] = 1;  // one chunk per index of dim 0: a subject's maps are read together
    H5Pset_chunk(dcpl.get(), static_cast<int>(chunk.size()), chunk.data());
    H5Pset_deflate(dcpl.get(), 4);
  }
  Id ds(H5Dcreate2(impl_->file.get(), dataset.c_str(), ftype, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT), H5Dclose);
  if (!ds.ok()) impl_->fail("cannot create dataset '" + dataset + "'");
  if (c.numel() > 0 && H5Dwrite(ds.get(), mem_type_of(c.dtype()), H5S_ALL, H5S_ALL, H5P_DEFAULT, c.raw_data()) < 0)
    impl_->fail("cannot write dataset '" + dataset + "'");
}

namespace {

DType dtype_for(hid_t type, const std::string& file, const std::string& ds) {
  const H5T_class_t cls = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  if (cls == H5T_FLOAT && size == 4) return DType::f32;
  if (cls == H5T_FLOAT && size == 8) return DType::f64;
  if (cls == H5T_INTEGER && size == 1 && H5Tget_sign(type) == H5T_SGN_NONE) return DType::u8;
  if (cls == H5T_INTEGER && size <= 8) return DType::i64;
  HF_FAIL(file, ": dataset '", ds, "' has an element type headforge does not read (expected float32, float64 or integers)");
}

}  // namespace

std::vector<int64_t> H5File::shape(const std::string& dataset) const {
  Id ds = impl_->open_dataset(dataset);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) impl_->fail("cannot read the shape of dataset '" + dataset + "'");
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return std::vector<int64_t>(dims.begin(), dims.end());
}

Tensor H5File::read(const std::string& dataset) const {
  Id ds = impl_->open_dataset(dataset);
  Id type(H5Dget_type(ds.get()), H5Tclose);
  const DType dt = dtype_for(type.get(), impl_->path.string(), dataset);
  const std::vector<int64_t> dims = shape(dataset);
  Tensor t = Tensor::empty(Shape(dims.begin(), dims.end()), dt);
  if (t.numel() > 0 && H5Dread(ds.get(), mem_type_of(dt), H5S_ALL, H5S_ALL, H5P_DEFAULT, t.raw_data()) < 0)
    impl_->fail("cannot read dataset '" + dataset + "' (truncated or corrupt file?)");
  return t;
}

Tensor H5File::read_rows(const std::string& dataset, int64_t first, int64_t count) const {
  std::vector<int64_t> dims = shape(dataset);
  if (dims.empty()) impl_->fail("dataset '" + dataset + "' is a scalar; it has no rows");
  HF_CHECK(first >= 0 && count >= 0 && first + count <= dims[0], impl_->path.string(), ": dataset '", dataset,
           "': rows [", first, ", ", first + count, ") outside its ", dims[0], " rows");
  Id ds = impl_->open_dataset(dataset);
  Id type(H5Dget_type(ds.get()), H5Tclose);
  const DType dt = dtype_for(type.get(), impl_->path.string(), dataset);
  dims[0] = count;
  Tensor t = Tensor::empty(Shape(dims.begin(), dims.end()), dt);
  if (t.numel() == 0) return t;
  Id fspace(H5Dget_space(ds.get()), H5Sclose);
  std::vector<hsize_t> start(dims.size(), 0), cnt(dims.begin(), dims.end());
  start[0] = static_cast<hsize_t>(first);
  H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start.data(), nullptr, cnt.data(), nullptr);
  Id mspace(H5Screate_simple(static_cast<int>(cnt.size()), cnt.data(), nullptr), H5Sclose);
  if (H5Dread(ds.get(), mem_type_of(dt), mspace.get(), fspace.get(), H5P_DEFAULT, t.raw_data()) < 0)
    impl_->fail("cannot read rows of dataset '" + dataset + "' (truncated or corrupt file?)");
  return t;
}

void H5File::write_string(const std::string& dataset, const std::string& value) {
  if (impl_->exists(dataset)) impl_->fail("dataset '" + dataset + "' is written twice");
  impl_->make_parent(dataset);
  Id type = Impl::string_type(value.size());
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  Id ds(H5Dcreate2(impl_->file.get(), dataset.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
  std::string buf = value.empty() ? std::string(1, '\0') : value;
  if (!ds.ok() || H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
    impl_->fail("cannot write dataset '" + dataset + "'");
}

std::string H5File::read_string(const std::string& dataset) const {
  Id ds = impl_->open_dataset(dataset);
  Id type(H5Dget_type(ds.get()), H5Tclose);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  auto v = impl_->read_strings(type.get(), space.get(), "dataset " + dataset,
                               [&](hid_t mem, void* buf) { return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
  if (v.size() != 1) impl_->fail("dataset '" + dataset + "' holds " + std::to_string(v.size()) + " strings, expected one");
  return v[0];
}

void H5File::write_strings(const std::string& dataset, const std::vector<std::string>& values) {
  if (impl_->exists(dataset)) impl_->fail("dataset '" + dataset + "' is written twice");
  impl_->make_parent(dataset);
  size_t len = 1;
  for (const auto& v : values) len = std::max(len, v.size());
  Id type = Impl::string_type(len);
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  Id ds(H5Dcreate2(impl_->file.get(), dataset.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
        H5Dclose);
  std::string buf(len * std::max<size_t>(values.size(), 1), '\0');
  for (size_t i = 0; i < values.size(); ++i) std::memcpy(buf.data() + i * len, values[i].data(), values[i].size());
  if (!ds.ok() || (n > 0 && H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0))
    impl_->fail("cannot write dataset '" + dataset + "'");
}

std::vector<std::string> H5File::read_strings(const std::string& dataset) const {
  Id ds = impl_->open_dataset(dataset);
  Id type(H5Dget_type(ds.get()), H5Tclose);
  Id space(H5Dget_space(ds.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) == 0) return {};
  return impl_->read_strings(type.get(), space.get(), "dataset " + dataset,
                             [&](hid_t mem, void* buf) { return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf); });
}

bool H5File::has_attr(const std::string& object, const std::string& name) const {
  if (!exists(object)) return false;
  Id o(H5Oopen(impl_->file.get(), object.c_str(), H5P_DEFAULT), H5Oclose);
  return o.ok() && H5Aexists(o.get(), name.c_str()) > 0;
}

void H5File::set_attr(const std::string& object, const std::string& name, const std::string& value) {
  Id type = Impl::string_type(value.size());
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  std::string buf = value.empty() ? std::string(1, '\0') : value;
  impl_->write_attr(object, name, type.get(), space.get(), buf.data(), type.get());
}
void H5File::set_attr(const std::string& object, const std::string& name, const char* value) {
  set_attr(object, name, std::string(value));
}
void H5File::set_attr(const std::string& object, const std::string& name, double value) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  impl_->write_attr(object, name, H5T_IEEE_F64LE, space.get(), &value, H5T_NATIVE_DOUBLE);
}
void H5File::set_attr(const std::string& object, const std::string& name, int64_t value) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose);
  impl_->write_attr(object, name, H5T_STD_I64LE, space.get(), &value, H5T_NATIVE_INT64);
}
void H5File::set_attr(const std::string& object, const std::string& name, const std::vector<std::string>& values) {
  size_t len = 1;
  for (const auto& v : values) len = std::max(len, v.size());
  Id type = Impl::string_type(len);
  const hsize_t n = values.size();
  Id space(H5Screate_simple(1, &n, nullptr), H5Sclose);
  std::string buf(len * std::max<size_t>(values.size(), 1), '\0');
  for (size_t i = 0; i < values.size(); ++i) std::memcpy(buf.data() + i * len, values[i].data(), values[i].size());
  impl_->write_attr(object, name, type.get(), space.get(), buf.data(), type.get());
}

std::string H5File::attr_string(const std::string& object, const std::string& name) const {
  Id a = impl_->open_attr(object, name);
  Id type(H5Aget_type(a.get()), H5Tclose);
  Id space(H5Aget_space(a.get()), H5Sclose);
  auto v = impl_->read_strings(type.get(), space.get(), "attribute " + name + " of " + object,
                               [&](hid_t mem, void* buf) { return H5Aread(a.get(), mem, buf); });
  if (v.size() != 1)
    impl_->fail("attribute '" + name + "' of '" + object + "' holds " + std::to_string(v.size()) + " strings, expected one");
  return v[0];
}

std::vector<std::string> H5File::attr_strings(const std::string& object, const std::string& name) const {
  Id a = impl_->open_attr(object, name);
  Id type(H5Aget_type(a.get()), H5Tclose);
  Id space(H5Aget_space(a.get()), H5Sclose);
  if (H5Sget_simple_extent_npoints(space.get()) == 0) return {};
  return impl_->read_strings(type.get(), space.get(), "attribute " + name + " of " + object,
                             [&](hid_t mem, void* buf) { return H5Aread(a.get(), mem, buf); });
}

double H5File::attr_double(const std::string& object, const std::string& name) const {
  Id a = impl_->open_attr(object, name);
  Id type(H5Aget_type(a.get()), H5Tclose);
  Id space(H5Aget_space(a.get()), H5Sclose);
  const H5T_class_t cls = H5Tget_class(type.get());
  if ((cls != H5T_FLOAT && cls != H5T_INTEGER) || H5Sget_simple_extent_npoints(space.get()) != 1)
    impl_->fail("attribute '" + name + "' of '" + object + "' should be one number");
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0) impl_->fail("cannot read attribute '" + name + "' of '" + object + "'");
  return v;
}

int64_t H5File::attr_int(const std::string& object, const std::string& name) const {
  Id a = impl_->open_attr(object, name);
  Id type(H5Aget_type(a.get()), H5Tclose);
  Id space(H5Aget_space(a.get()), H5Sclose);
  if (H5Tget_class(type.get()) != H5T_INTEGER || H5Sget_simple_extent_npoints(space.get()) != 1)
    impl_->fail("attribute '" + name + "' of '" + object + "' should be one integer");
  int64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_INT64, &v) < 0) impl_->fail("cannot read attribute '" + name + "' of '" + object + "'");
  return v;
}

namespace detail {

void replace_file_atomically(const fs::path& file, const std::string& label,
                             const std::function<void(const fs::path& tmp)>& write_tmp) {
  const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
  std::error_code ec;
  fs::create_directories(dir, ec);
  HF_CHECK(!ec, label, file.string(), ": cannot create folder ", dir.string(), " (", ec.message(), ")");
  HF_CHECK(::access(dir.c_str(), W_OK) == 0, label, file.string(), ": cannot write in folder '", dir.string(), "' (",
           std::strerror(errno), ")");
  // A hidden temp name in the same folder: rename() is then atomic, and nothing picks up the partial file.
  std::string tmp_name = ".";  // built by appends: GCC 12 warns falsely (-Wrestrict) on "." + std::string
  tmp_name += file.filename().string();
  tmp_name += ".tmp.";
  tmp_name += std::to_string(::getpid());
  const fs::path tmp = dir / tmp_name;
  try {
    write_tmp(tmp);
  } catch (const Error& e) {
    const std::string message = with_write_reason(e.what(), dir);  // asked before the temp file frees its space
    fs::remove(tmp, ec);
    throw Error(message);
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
  fsync_path(tmp, false);
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    HF_FAIL(label, file.string(), ": cannot rename ", tmp.string(), " into place (", ec.message(), ")");
  }
  fsync_path(dir, true);
}

}  // namespace detail

void write_hdf5_atomically(const fs::path& file, const std::function<void(H5File&)>& fill) {
  detail::replace_file_atomically(file, "", [&](const fs::path& tmp) {
    H5File f = H5File::create(tmp);
    fill(f);
    f.close();
  });
}

}  // namespace hf::io
