#include "framework/io/checkpoint/checkpoint.h"

#include "framework/core/sha256.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "framework/autograd/grad_mode.h"
#include "framework/core/error.h"
#include "framework/io/hdf5/h5_handle.h"
#include "framework/io/hdf5/h5_seal.h"

namespace hf::io {

namespace fs = std::filesystem;

namespace {

using detail::silence_hdf5;
using detail::file_type_of;
using detail::mem_type_of;
using H5 = detail::H5Id;

// Every HDF5 access of one file goes through here, so each failure names the file and the object.
struct File {
  fs::path path;
  H5 file;
  mutable int64_t file_bytes = -1;  // the file's size, taken on first use

  [[noreturn]] void fail(const std::string& what) const { HF_FAIL("checkpoint ", path.string(), ": ", what); }

  // A declared size is checked against the file before anything is allocated (declared_size_problem); `ds` is the
  // dataset, or -1 for an attribute.
  void check_declared_size(hid_t ds, uint64_t elements, size_t element_bytes, const std::string& what) const {
    if (file_bytes < 0) {
      std::error_code ec;
      const auto n = fs::file_size(path, ec);
      file_bytes = ec ? 0 : static_cast<int64_t>(n);
    }
    const std::string problem = declared_size_problem(ds, elements, element_bytes, static_cast<uint64_t>(file_bytes));
    if (!problem.empty()) fail(what + " " + problem);
  }
  uint64_t element_count(const std::vector<hsize_t>& dims, const std::string& what) const {
    const std::optional<uint64_t> n = io::element_count(dims);
    if (!n) fail(what + " declares more elements than 64 bits count (corrupt file?)");
    return *n;
  }
  // A scalar (one-element) attribute or dataset, as the writer stores them.
  void check_one_element(hid_t space, const std::string& what) const {
    if (H5Sget_simple_extent_npoints(space) != 1) fail(what + " should hold one value");
  }

  H5 create_group(hid_t parent, const std::string& name, const std::string& where) const {
    H5 gcpl(H5Pcreate(H5P_GROUP_CREATE), H5Pclose);
    // Link creation order tracked, so the state_dict order survives a round trip.
    if (!gcpl.ok() || H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0)
      fail("cannot set up group '" + where + "'");
    H5 g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) fail("cannot create group '" + where + "'");
    return g;
  }
  bool has(hid_t parent, const std::string& name) const {
    return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0;
  }
  H5 open_group(hid_t parent, const std::string& name, const std::string& where) const {
    if (!has(parent, name)) fail("missing group '" + where + "'");
    H5 g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
    if (!g.ok()) fail("cannot open group '" + where + "' (truncated or corrupt file?)");
    return g;
  }
  // Member names of a group in creation order (name order for files written without tracking).
  std::vector<std::string> members(hid_t group, const std::string& where) const {
    std::vector<std::string> names;
    auto collect = [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
      static_cast<std::vector<std::string>*>(data)->emplace_back(name);
      return 0;
    };
    hsize_t idx = 0;
    if (H5Literate(group, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect, &names) < 0) {
      names.clear();
      idx = 0;
      if (H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names) < 0)
        fail("cannot list group '" + where + "' (truncated or corrupt file?)");
    }
    return names;
  }

  // --- attributes ---------------------------------------------------------------------------------
  void write_attr_string(hid_t obj, const char* name, const std::string& value) const {
    H5 type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<size_t>(value.size(), 1));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    H5 space(H5Screate(H5S_SCALAR), H5Sclose);
    H5 attr(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::string buf = value.empty() ? std::string(1, '\0') : value;
    if (!attr.ok() || H5Awrite(attr.get(), type.get(), buf.data()) < 0) fail(std::string("cannot write attribute '") + name + "'");
  }
  template <typename T>
  void write_attr_number(hid_t obj, const char* name, T value, hid_t file_type, hid_t mem_type) const {
    H5 space(H5Screate(H5S_SCALAR), H5Sclose);
    H5 attr(H5Acreate2(obj, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attr.ok() || H5Awrite(attr.get(), mem_type, &value) < 0) fail(std::string("cannot write attribute '") + name + "'");
  }
  H5 open_attr(hid_t obj, const char* name, const std::string& where) const {
    if (H5Aexists(obj, name) <= 0) fail("missing attribute '" + where + "'");
    H5 attr(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
    if (!attr.ok()) fail("cannot open attribute '" + where + "'");
    return attr;
  }
  std::string read_attr_string(hid_t obj, const char* name, const std::string& where) const {
    H5 attr = open_attr(obj, name, where);
    H5 type(H5Aget_type(attr.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) fail("attribute '" + where + "' is not a string");
    H5 space(H5Aget_space(attr.get()), H5Sclose);
    check_one_element(space.get(), "attribute '" + where + "'");
    if (H5Tis_variable_str(type.get()) > 0) {
      H5 mem(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mem.get(), H5T_VARIABLE);
      char* s = nullptr;
      if (H5Aread(attr.get(), mem.get(), &s) < 0) fail("cannot read attribute '" + where + "'");
      std::string out = s ? s : "";
      H5free_memory(s);
      return out;
    }
    size_t n = H5Tget_size(type.get());
    check_declared_size(-1, 1, n, "attribute '" + where + "'");
    std::string buf(n, '\0');
    if (H5Aread(attr.get(), type.get(), buf.data()) < 0) fail("cannot read attribute '" + where + "'");
    buf.resize(std::strlen(buf.c_str()));
    return buf;
  }
  template <typename T>
  T read_attr_number(hid_t obj, const char* name, const std::string& where, hid_t mem_type, H5T_class_t cls) const {
    H5 attr = open_attr(obj, name, where);
    H5 type(H5Aget_type(attr.get()), H5Tclose);
    if (H5Tget_class(type.get()) != cls) fail("attribute '" + where + "' has the wrong type");
    H5 space(H5Aget_space(attr.get()), H5Sclose);
    check_one_element(space.get(), "attribute '" + where + "'");
    T v{};
    if (H5Aread(attr.get(), mem_type, &v) < 0) fail("cannot read attribute '" + where + "'");
    return v;
  }

  // --- datasets -----------------------------------------------------------------------------------
  void write_string_dataset(hid_t parent, const char* name, const std::string& value) const {
    H5 type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<size_t>(value.size(), 1));
    H5Tset_strpad(type.get(), H5T_STR_NULLPAD);
    H5 space(H5Screate(H5S_SCALAR), H5Sclose);
    H5 ds(H5Dcreate2(parent, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    std::string buf = value.empty() ? std::string(1, '\0') : value;
    if (!ds.ok() || H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      fail(std::string("cannot write dataset '") + name + "'");
  }
  std::string read_string_dataset(hid_t parent, const char* name) const {
    if (!has(parent, name)) fail(std::string("missing dataset '") + name + "'");
    H5 ds(H5Dopen2(parent, name, H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) fail(std::string("cannot open dataset '") + name + "'");
    H5 type(H5Dget_type(ds.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) fail(std::string("dataset '") + name + "' is not a string");
    H5 space(H5Dget_space(ds.get()), H5Sclose);
    check_one_element(space.get(), std::string("dataset '") + name + "'");
    if (H5Tis_variable_str(type.get()) > 0) {
      H5 mem(H5Tcopy(H5T_C_S1), H5Tclose);
      H5Tset_size(mem.get(), H5T_VARIABLE);
      char* s = nullptr;
      if (H5Dread(ds.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &s) < 0)
        fail(std::string("cannot read dataset '") + name + "'");
      std::string out = s ? s : "";
      H5free_memory(s);
      return out;
    }
    check_declared_size(ds.get(), 1, H5Tget_size(type.get()), std::string("dataset '") + name + "'");
    std::string buf(H5Tget_size(type.get()), '\0');
    if (H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) < 0)
      fail(std::string("cannot read dataset '") + name + "'");
    buf.resize(std::strlen(buf.c_str()));
    return buf;
  }

  void write_tensor(hid_t parent, const std::string& name, const Tensor& t, const std::string& where) const {
    if (!t.defined()) fail("tensor '" + where + "' is undefined");
    Tensor c = (t.is_contiguous() && t.offset() == 0) ? t : t.contiguous_copy();
    std::vector<hsize_t> dims(c.shape().begin(), c.shape().end());
    H5 space(dims.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
             H5Sclose);
    H5 ds(H5Dcreate2(parent, name.c_str(), file_type_of(c.dtype()), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
          H5Dclose);
    if (!ds.ok()) fail("cannot create dataset '" + where + "'");
    if (c.numel() > 0 && H5Dwrite(ds.get(), mem_type_of(c.dtype()), H5S_ALL, H5S_ALL, H5P_DEFAULT, c.raw_data()) < 0)
      fail("cannot write tensor '" + where + "'");
  }

  Tensor read_tensor(hid_t parent, const std::string& name, const std::string& where) const {
    H5 ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) fail("cannot open tensor '" + where + "' (truncated or corrupt file?)");
    H5 type(H5Dget_type(ds.get()), H5Tclose);
    H5 space(H5Dget_space(ds.get()), H5Sclose);
    if (!type.ok() || !space.ok()) fail("cannot read the type of tensor '" + where + "'");
    const H5T_class_t cls = H5Tget_class(type.get());
    const size_t size = H5Tget_size(type.get());
    DType dt;
    if (cls == H5T_FLOAT && size == 4) {
      dt = DType::f32;
    } else if (cls == H5T_FLOAT && size == 8) {
      dt = DType::f64;
    } else if (cls == H5T_INTEGER && size == 8 && H5Tget_sign(type.get()) == H5T_SGN_2) {
      dt = DType::i64;
    } else if (cls == H5T_INTEGER && size == 1 && H5Tget_sign(type.get()) == H5T_SGN_NONE) {
      dt = DType::u8;
    } else {
      fail("tensor '" + where + "' has an element type headforge does not read (expected float32, float64, int64 or uint8)");
    }
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0) fail("cannot read the shape of tensor '" + where + "'");
    std::vector<hsize_t> dims(static_cast<size_t>(rank));
    if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    check_declared_size(ds.get(), element_count(dims, "tensor '" + where + "'"), size, "tensor '" + where + "'");
    Shape shape(dims.begin(), dims.end());
    Tensor t = Tensor::empty(shape, dt);
    if (t.numel() > 0 && H5Dread(ds.get(), mem_type_of(dt), H5S_ALL, H5S_ALL, H5P_DEFAULT, t.raw_data()) < 0)
      fail("cannot read tensor '" + where + "' (truncated or corrupt file?)");
    return t;
  }

  template <typename T>
  void write_scalar(hid_t parent, const std::string& name, T v, hid_t file_type, hid_t mem_type, const std::string& where) const {
    H5 space(H5Screate(H5S_SCALAR), H5Sclose);
    H5 ds(H5Dcreate2(parent, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
    if (!ds.ok() || H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0)
      fail("cannot write '" + where + "'");
  }
  template <typename T>
  T read_scalar(hid_t parent, const std::string& name, hid_t mem_type, H5T_class_t cls, const std::string& where) const {
    H5 ds(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!ds.ok()) fail("cannot open '" + where + "'");
    H5 type(H5Dget_type(ds.get()), H5Tclose);
    H5 space(H5Dget_space(ds.get()), H5Sclose);
    if (H5Tget_class(type.get()) != cls || H5Sget_simple_extent_npoints(space.get()) != 1)
      fail("'" + where + "' should be one " + (cls == H5T_INTEGER ? "integer" : "real number"));
    T v{};
    if (H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0) fail("cannot read '" + where + "'");
    return v;
  }

  // --- composite parts ------------------------------------------------------------------------------
  void write_named(hid_t parent, const char* name, const NamedTensors& ts, const std::string& where) const {
    H5 g = create_group(parent, name, where);
    std::set<std::string> seen;
    for (const auto& [n, t] : ts) {
      if (n.empty() || n.find('/') != std::string::npos) fail("tensor name '" + n + "' in '" + where + "' is empty or holds '/'");
      if (!seen.insert(n).second) fail("tensor '" + where + "/" + n + "' appears twice");
      write_tensor(g.get(), n, t, where + "/" + n);
    }
  }
  NamedTensors read_named(hid_t parent, const char* name, const std::string& where) const {
    H5 g = open_group(parent, name, where);
    NamedTensors out;
    for (const auto& n : members(g.get(), where)) out.emplace_back(n, read_tensor(g.get(), n, where + "/" + n));
    return out;
  }

  void write_module(hid_t parent, const char* name, const ModuleState& m) const {
    H5 g = create_group(parent, name, name);
    write_named(g.get(), "parameters", m.parameters, std::string(name) + "/parameters");
    write_named(g.get(), "buffers", m.buffers, std::string(name) + "/buffers");
  }
  ModuleState read_module(hid_t parent, const char* name) const {
    H5 g = open_group(parent, name, name);
    return {read_named(g.get(), "parameters", std::string(name) + "/parameters"),
            read_named(g.get(), "buffers", std::string(name) + "/buffers")};
  }

  void write_saved(hid_t parent, const std::string& name, const SavedState& s, const std::string& where) const {
    H5 g = create_group(parent, name, where);
    write_named(g.get(), "tensors", s.tensors, where + "/tensors");
    H5 c = create_group(g.get(), "counters", where + "/counters");
    for (const auto& [k, v] : s.counters) write_scalar<int64_t>(c.get(), k, v, H5T_STD_I64LE, H5T_NATIVE_INT64, where + "/counters/" + k);
    H5 r = create_group(g.get(), "scalars", where + "/scalars");
    for (const auto& [k, v] : s.scalars) write_scalar<double>(r.get(), k, v, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, where + "/scalars/" + k);
  }
  SavedState read_saved(hid_t parent, const std::string& name, const std::string& where) const {
    H5 g = open_group(parent, name, where);
    SavedState s;
    s.tensors = read_named(g.get(), "tensors", where + "/tensors");
    H5 c = open_group(g.get(), "counters", where + "/counters");
    for (const auto& k : members(c.get(), where + "/counters"))
      s.counters.emplace_back(k, read_scalar<int64_t>(c.get(), k, H5T_NATIVE_INT64, H5T_INTEGER, where + "/counters/" + k));
    H5 r = open_group(g.get(), "scalars", where + "/scalars");
    for (const auto& k : members(r.get(), where + "/scalars"))
      s.scalars.emplace_back(k, read_scalar<double>(r.get(), k, H5T_NATIVE_DOUBLE, H5T_FLOAT, where + "/scalars/" + k));
    return s;
  }
};

// The on-disk record of one Generator::State (a compound, so h5dump shows its fields).
struct RngRecord {
  uint64_t state, inc;
  uint8_t has_spare;
  double spare;
};
H5 rng_type() {
  H5 t(H5Tcreate(H5T_COMPOUND, sizeof(RngRecord)), H5Tclose);
  H5Tinsert(t.get(), "state", HOFFSET(RngRecord, state), H5T_NATIVE_UINT64);
  H5Tinsert(t.get(), "inc", HOFFSET(RngRecord, inc), H5T_NATIVE_UINT64);
  H5Tinsert(t.get(), "has_spare", HOFFSET(RngRecord, has_spare), H5T_NATIVE_UINT8);
  H5Tinsert(t.get(), "spare", HOFFSET(RngRecord, spare), H5T_NATIVE_DOUBLE);
  return t;
}


void write_file(const File& f, const Checkpoint& ck) {
  hid_t root = f.file.get();
  f.write_attr_string(root, "format", kCheckpointFormat);
  f.write_attr_number<int64_t>(root, "format_version", ck.format_version, H5T_STD_I64LE, H5T_NATIVE_INT64);
  f.write_attr_string(root, "model_type", ck.model_type);
  f.write_attr_string(root, "git_revision", ck.git_revision);
  f.write_attr_number<int64_t>(root, "step", ck.step, H5T_STD_I64LE, H5T_NATIVE_INT64);
  f.write_attr_number<int64_t>(root, "images_seen", ck.images_seen, H5T_STD_I64LE, H5T_NATIVE_INT64);
  f.write_attr_number<int64_t>(root, "epoch", ck.epoch, H5T_STD_I64LE, H5T_NATIVE_INT64);
  f.write_attr_number<double>(root, "elapsed_s", ck.elapsed_s, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE);
  f.write_string_dataset(root, "config", ck.config_yaml);
  f.write_module(root, "model", ck.model);
  if (!ck.ema.empty()) f.write_module(root, "ema", ck.ema);
  {
    H5 g = f.create_group(root, "optimizers", "optimizers");
    std::set<std::string> seen;
    for (const auto& [name, s] : ck.optimizers) {
      if (!seen.insert(name).second) f.fail("optimiser '" + name + "' appears twice");
      f.write_saved(g.get(), name, s, "optimizers/" + name);
    }
  }
  {
    H5 g = f.create_group(root, "rng", "rng");
    H5 type = rng_type();
    H5 space(H5Screate(H5S_SCALAR), H5Sclose);
    for (const auto& [name, s] : ck.rngs) {
      RngRecord rec{s.state, s.inc, static_cast<uint8_t>(s.has_spare ? 1 : 0), s.spare};
      H5 ds(H5Dcreate2(g.get(), name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
      if (!ds.ok() || H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &rec) < 0)
        f.fail("cannot write random stream 'rng/" + name + "'");
    }
  }
  f.write_saved(root, "data", ck.data_cursor, "data");
}

}  // namespace

StateDict ModuleState::state_dict() const {
  StateDict d = parameters;
  d.insert(d.end(), buffers.begin(), buffers.end());
  return d;
}

ModuleState module_state(const Module& m) { return {m.named_parameters(), m.named_buffers()}; }

void save_checkpoint(const fs::path& file, const Checkpoint& ck) {
  silence_hdf5();
  detail::replace_file_atomically(file, "checkpoint ", [&](const fs::path& tmp) {
    // Messages name the checkpoint being written, not its hidden temp name.
    H5 fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
    reserve_seal(fcpl.get());
    File f{file, H5(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), H5Fclose)};
    if (!f.file.ok()) HF_FAIL("checkpoint ", file.string(), ": cannot create ", tmp.string());
    write_file(f, ck);
    if (!f.file.close()) f.fail("cannot flush the file");
    seal_hdf5_file(tmp, "checkpoint ", file);
  });
}

bool is_checkpoint_file(const fs::path& file) {
  silence_hdf5();
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  auto format_attr = [&] {
    File f{file, H5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose)};
    if (!f.file.ok()) f.fail("HDF5 cannot open it");
    return f.read_attr_string(f.file.get(), "format", "format");
  };
  try {
    vet_hdf5_file(file, "checkpoint ", [&] { (void)format_attr(); });
    return H5Fis_hdf5(file.c_str()) > 0 && format_attr() == kCheckpointFormat;
  } catch (const Error&) {
    return false;
  }
}

namespace {

// load_checkpoint once the file is known to be safe for libhdf5.
Checkpoint read_checkpoint(const fs::path& file) {
  const htri_t is_h5 = H5Fis_hdf5(file.c_str());
  HF_CHECK(is_h5 > 0, "checkpoint ", file.string(), ": not an HDF5 file (garbage, or not a checkpoint)");
  File f{file, H5(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose)};
  HF_CHECK(f.file.ok(), "checkpoint ", file.string(), ": HDF5 cannot open it (truncated or corrupt file)");
  hid_t root = f.file.get();
  if (H5Aexists(root, "format") <= 0 || f.read_attr_string(root, "format", "format") != kCheckpointFormat)
    f.fail(std::string("an HDF5 file but not a headforge checkpoint (no root attribute format = \"") + kCheckpointFormat + "\")");
  Checkpoint ck;
  ck.format_version = f.read_attr_number<int64_t>(root, "format_version", "format_version", H5T_NATIVE_INT64, H5T_INTEGER);
  if (ck.format_version < 1 || ck.format_version > kCheckpointFormatVersion)
    f.fail("format version " + std::to_string(ck.format_version) + ", this build reads versions 1 to " +
           std::to_string(kCheckpointFormatVersion));
  ck.model_type = f.read_attr_string(root, "model_type", "model_type");
  ck.git_revision = f.read_attr_string(root, "git_revision", "git_revision");
  ck.step = f.read_attr_number<int64_t>(root, "step", "step", H5T_NATIVE_INT64, H5T_INTEGER);
  ck.images_seen = f.read_attr_number<int64_t>(root, "images_seen", "images_seen", H5T_NATIVE_INT64, H5T_INTEGER);
  ck.epoch = f.read_attr_number<int64_t>(root, "epoch", "epoch", H5T_NATIVE_INT64, H5T_INTEGER);
  ck.elapsed_s = f.read_attr_number<double>(root, "elapsed_s", "elapsed_s", H5T_NATIVE_DOUBLE, H5T_FLOAT);
  ck.config_yaml = f.read_string_dataset(root, "config");
  ck.model = f.read_module(root, "model");
  if (f.has(root, "ema")) ck.ema = f.read_module(root, "ema");
  {
    H5 g = f.open_group(root, "optimizers", "optimizers");
    for (const auto& name : f.members(g.get(), "optimizers"))
      ck.optimizers.emplace_back(name, f.read_saved(g.get(), name, "optimizers/" + name));
  }
  {
    H5 g = f.open_group(root, "rng", "rng");
    H5 type = rng_type();
    for (const auto& name : f.members(g.get(), "rng")) {
      H5 ds(H5Dopen2(g.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
      RngRecord rec{};
      H5 ftype(ds.ok() ? H5Dget_type(ds.get()) : -1, H5Tclose);
      H5 space(ds.ok() ? H5Dget_space(ds.get()) : -1, H5Sclose);
      if (!ds.ok() || !ftype.ok() || H5Tget_class(ftype.get()) != H5T_COMPOUND || H5Tget_nmembers(ftype.get()) != 4 ||
          !space.ok() || H5Sget_simple_extent_npoints(space.get()) != 1 ||
          H5Dread(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, &rec) < 0)
        f.fail("cannot read random stream 'rng/" + name + "' (expected a compound {state, inc, has_spare, spare})");
      ck.rngs.emplace_back(name, Generator::State{rec.state, rec.inc, rec.has_spare != 0, rec.spare});
    }
  }
  ck.data_cursor = f.read_saved(root, "data", "data");
  return ck;
}

}  // namespace

Checkpoint load_checkpoint(const fs::path& file) {
  silence_hdf5();
  std::error_code ec;
  HF_CHECK(fs::exists(file, ec), "checkpoint ", file.string(), ": no such file");
  HF_CHECK(fs::is_regular_file(file, ec), "checkpoint ", file.string(), ": not a regular file");
  // A checkpoint without a seal (older ones) is loaded once in a child process: a crash there is an error here.
  vet_hdf5_file(file, "checkpoint ", [&] { (void)read_checkpoint(file); });
  return read_checkpoint(file);
}

void restore_module(const fs::path& file, const std::string& what, const ModuleState& stored, Module& m,
                    bool with_buffers) {
  std::vector<std::string> problems;
  auto compare = [&](const char* kind, const NamedTensors& own, const NamedTensors& given) {
    std::map<std::string, const Tensor*> g;
    for (const auto& [n, t] : given) g.emplace(n, &t);
    std::set<std::string> known;
    for (const auto& [n, t] : own) {
      known.insert(n);
      auto it = g.find(n);
      if (it == g.end()) {
        problems.push_back(std::string("missing ") + kind + " '" + n + "' (the model has " + t.describe() + ")");
      } else if (it->second->shape() != t.shape()) {
        problems.push_back(std::string(kind) + " '" + n + "' is " + it->second->describe() + " in the file, " +
                           t.describe() + " in the model");
      } else if (!is_floating(it->second->dtype()) && is_floating(t.dtype())) {
        problems.push_back(std::string(kind) + " '" + n + "' is " + it->second->describe() + " in the file, " +
                           t.describe() + " in the model");
      }
    }
    for (const auto& [n, t] : given)
      if (!known.count(n))
        problems.push_back(std::string("unexpected ") + kind + " '" + n + "' (" + t.describe() + ", not in the model)");
  };
  compare("parameter", m.named_parameters(), stored.parameters);
  if (with_buffers) compare("buffer", m.named_buffers(), stored.buffers);
  if (!problems.empty()) {
    std::ostringstream os;
    os << "checkpoint " << file.string() << ": " << what << " does not match the model (" << problems.size()
       << " problem(s)):";
    for (const auto& p : problems) os << "\n  " << p;
    throw Error(os.str());
  }
  if (with_buffers) {
    m.load_state_dict(stored.state_dict(), true);
  } else {
    m.load_state_dict(stored.parameters, false);
  }
}

void restore_optimizer(const fs::path& file, const Checkpoint& ck, const std::string& name, Optimizer& opt,
                       const std::vector<std::string>& param_names) {
  const SavedState* s = nullptr;
  std::string have;
  for (const auto& [n, st] : ck.optimizers) {
    if (n == name) s = &st;
    have += (have.empty() ? "" : ", ") + n;
  }
  HF_CHECK(s, "checkpoint ", file.string(), ": no optimiser state '", name, "' (it holds: ",
           have.empty() ? "none" : have, ")");
  try {
    opt.load_state(*s);
  } catch (const Error& e) {
    std::string msg = e.what();
    // "<index>.<slot>" keys name parameters by position: add their dotted names.
    for (size_t i = param_names.size(); i-- > 0;) {
      const std::string key = "'" + std::to_string(i) + ".";
      for (size_t pos = msg.find(key); pos != std::string::npos; pos = msg.find(key, pos + 1)) {
        size_t close = msg.find('\'', pos + key.size());
        if (close == std::string::npos) break;
        const std::string label = " (" + param_names[i] + ")";
        msg.insert(close + 1, label);
        pos = close + label.size();
      }
    }
    HF_FAIL("checkpoint ", file.string(), ": optimiser '", name, "': ", msg);
  }
}

Generator::State stored_rng(const fs::path& file, const Checkpoint& ck, const std::string& name) {
  for (const auto& [n, s] : ck.rngs)
    if (n == name) return s;
  std::string have;
  for (const auto& [n, s] : ck.rngs) have += (have.empty() ? "" : ", ") + n;
  HF_FAIL("checkpoint ", file.string(), ": no random stream '", name, "' (it holds: ", have.empty() ? "none" : have, ")");
}

NamedTensors stored_tensors(const Checkpoint& ck) {
  NamedTensors out;
  auto add = [&](const std::string& prefix, const NamedTensors& ts) {
    for (const auto& [n, t] : ts) out.emplace_back(prefix + n, t);
  };
  add("model/parameters/", ck.model.parameters);
  add("model/buffers/", ck.model.buffers);
  add("ema/parameters/", ck.ema.parameters);
  add("ema/buffers/", ck.ema.buffers);
  for (const auto& [name, s] : ck.optimizers) add("optimizers/" + name + "/tensors/", s.tensors);
  add("data/tensors/", ck.data_cursor.tensors);
  return out;
}

std::string tensors_sha256(const NamedTensors& tensors) {
  std::vector<const std::pair<std::string, Tensor>*> order;
  for (const auto& e : tensors) order.push_back(&e);
  std::sort(order.begin(), order.end(), [](auto* a, auto* b) { return a->first < b->first; });
  Sha256 h;
  for (const auto* e : order) {
    const Tensor& t = e->second;
    Tensor c = (t.is_contiguous() && t.offset() == 0) ? t : t.contiguous_copy();
    h.add(c.raw_data(), static_cast<size_t>(c.numel()) * dtype_size(c.dtype()));
  }
  return h.hex();
}

}  // namespace hf::io
