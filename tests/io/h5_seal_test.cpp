// Seals of HDF5 files (issue 17): every checkpoint and H5File headforge writes carries a SHA-256 in its user block,
// checked before libhdf5 parses the file; a flipped byte or a truncation is refused by name, libhdf5's crash on
// fuzz_checkpoint's input becomes an error, and unsealed files (older checkpoints) still load.
#include "framework/io/hdf5/h5_seal.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <fstream>

#include "framework/core/sha256.h"
#include "framework/io/checkpoint/checkpoint.h"
#include "framework/io/hdf5/h5file.h"
#include "tests/support/op_check.h"
#include "tests/support/source_root.h"
#include "tests/support/temp_dir.h"

namespace hf::io {
namespace {

namespace fs = std::filesystem;
using test::expect_error;

class H5SealTest : public test::TempDirTest {
 protected:
  fs::path checkpoint(const std::string& name) {
    Checkpoint ck;
    ck.model_type = "mlp";
    ck.config_yaml = "stage: regression\n";
    ck.step = 7;
    ck.model.parameters = {{"w", Tensor::from_values({1, 2, 3, 4}, {2, 2})}};
    ck.optimizers = {{"adam", SavedState{}}};
    ck.rngs = {{"init", Generator(3).state()}};
    const fs::path file = dir_ / name;
    save_checkpoint(file, ck);
    return file;
  }
  static std::string bytes(const fs::path& file) {
    std::ifstream is(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(is), {});
  }
  static void put(const fs::path& file, const std::string& s) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << s;
  }
};

TEST_F(H5SealTest, CheckpointsAndH5FilesCarryTheSha256OfTheirBytesAfterTheUserBlock) {
  const fs::path ck = checkpoint("ck.h5");
  fs::path ds = dir_ / "d.h5";
  write_hdf5_atomically(ds, [](H5File& f) { f.write("/x", Tensor::from_values({1, 2, 3}, {3})); });
  for (const fs::path& file : {ck, ds}) {
    const std::string s = bytes(file);
    ASSERT_GT(s.size(), static_cast<size_t>(kSealBytes));
    const std::string expect = "headforge-sealed-hdf5\nversion 1\nsha256 " + sha256_hex(s.substr(kSealBytes)) + "\n";
    EXPECT_EQ(s.substr(0, expect.size()), expect) << file;
    EXPECT_EQ(s.substr(expect.size(), kSealBytes - expect.size()), std::string(kSealBytes - expect.size(), '\0'));
    EXPECT_EQ(s.substr(kSealBytes, 8), std::string("\x89HDF\r\n\x1a\n", 8)) << "the HDF5 superblock follows the user block";
    EXPECT_TRUE(verify_hdf5_seal(file, ""));
  }
  EXPECT_EQ(load_checkpoint(ck).step, 7);
  EXPECT_TRUE(is_checkpoint_file(ck));
  EXPECT_EQ(H5File::open(ds).read("/x").to_vector<float>(), (std::vector<float>{1, 2, 3}));
  // A file sealed again after an edit (what the bad-input corpus does) verifies again.
  seal_hdf5_file(ds);
  EXPECT_TRUE(verify_hdf5_seal(ds, ""));
}

TEST_F(H5SealTest, AFlippedByteOrATruncationIsRefusedBeforeHdf5OpensTheFile) {
  const fs::path good = checkpoint("good.h5");
  const std::string s = bytes(good);
  const std::string message = " is corrupt: its checksum does not match (truncated or altered)";
  for (size_t at : {s.size() / 2, s.size() - 1, static_cast<size_t>(kSealBytes), static_cast<size_t>(kSealBytes) + 9}) {
    const fs::path bad = dir_ / ("flipped-" + std::to_string(at) + ".h5");
    std::string b = s;
    b[at] = static_cast<char>(b[at] ^ 0x10);
    put(bad, b);
    expect_error([&] { load_checkpoint(bad); }, {"checkpoint " + bad.string() + message});
    EXPECT_FALSE(is_checkpoint_file(bad));
    expect_error([&] { H5File::open(bad); }, {bad.string() + message});
  }
  for (size_t keep : {s.size() / 2, s.size() - 1, static_cast<size_t>(kSealBytes) + 4, size_t{100}}) {
    const fs::path cut = dir_ / ("cut-" + std::to_string(keep) + ".h5");
    put(cut, s.substr(0, keep));
    expect_error([&] { load_checkpoint(cut); }, {"checkpoint " + cut.string() + message});
  }
  // The seal itself: a digit of the hash, the version line, a byte of the padding.
  std::string b = s;
  b[45] = b[45] == '0' ? '1' : '0';
  put(dir_ / "hash.h5", b);
  expect_error([&] { load_checkpoint(dir_ / "hash.h5"); }, {"hash.h5" + message});
  b = s;
  b[300] = 'x';
  put(dir_ / "padding.h5", b);
  expect_error([&] { load_checkpoint(dir_ / "padding.h5"); }, {"padding.h5" + message});
  b = s;
  b.replace(b.find("version 1"), 9, "version 7");
  put(dir_ / "newer.h5", b);
  expect_error([&] { load_checkpoint(dir_ / "newer.h5"); }, {"newer.h5: its checksum block is version 7", "reads version 1"});
}

TEST_F(H5SealTest, LibHdf5sCrashOnFuzzCheckpointsInputIsRefusedWithoutACrash) {
  const fs::path crash = dir_ / "crash.h5";
  fs::copy_file(test::source_root() / "fuzz/corpus/checkpoint/hdf5_free_in_link_table.h5", crash);
  EXPECT_FALSE(verify_hdf5_seal(crash, "")) << "written before seals";
  expect_error([&] { load_checkpoint(crash); },
               {"checkpoint " + crash.string() + " is corrupt (the HDF5 library could not read it: "});
  expect_error([&] { H5File::open(crash); }, {crash.string() + " is corrupt (the HDF5 library could not read it: "});
  // Its root attributes are intact (the corrupt header is a group's): is_checkpoint_file reads only those, in a child.
  EXPECT_TRUE(is_checkpoint_file(crash));
}

TEST_F(H5SealTest, ADeclaredSizeBeyondTheFileIsRefusedBeforeAnythingIsAllocated) {
  // fuzz_checkpoint's slow input: a mutated byte made the config string's declared length 4294967010 bytes (a
  // 16 KB file); the loader allocated and zeroed 4 GiB before HDF5 failed to read it (30 s in the child).
  const fs::path slow = dir_ / "slow.h5";
  fs::copy_file(test::source_root() / "fuzz/corpus/checkpoint/unsealed_config_string_4gib.h5", slow);
  const std::string size = std::to_string(fs::file_size(slow));
  expect_error([&] { load_checkpoint(slow); },
               {"checkpoint " + slow.string() + ": dataset 'config' declares 1 element(s) of 4294967010 byte(s), "
                "more than a file of " + size + " bytes holds"});
  expect_error([&] { H5File::open(slow); },
               {slow.string() + " is corrupt (the HDF5 library could not read it: dataset '/config' declares",
                "more than a file of " + size + " bytes holds"});
  // A tensor whose declared shape (2^30 floats, 4 GiB) has no storage in a small file: HDF5 would read fill values.
  const fs::path big = checkpoint("big.h5");
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    const hid_t f = H5Fopen(big.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/model/parameters/w", H5P_DEFAULT), 0);
    const hsize_t dims[2] = {hsize_t{1} << 15, hsize_t{1} << 15};
    const hid_t space = H5Screate_simple(2, dims, nullptr);
    const hid_t ds = H5Dcreate2(f, "/model/parameters/w", H5T_IEEE_F32LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    ASSERT_GE(ds, 0);
    H5Dclose(ds);
    H5Sclose(space);
    H5Fclose(f);
  }
  seal_hdf5_file(big);  // so that the in-process reader's own check is the one tested
  expect_error([&] { load_checkpoint(big); },
               {"checkpoint " + big.string() + ": tensor 'model/parameters/w' declares 1073741824 element(s) of 4 "
                "byte(s), more than a file of " + std::to_string(fs::file_size(big)) + " bytes holds (corrupt file?)"});
}

TEST_F(H5SealTest, UnsealedFilesAreReadInAChildFirstAndStillLoad) {
  // The issue-10 checkpoint, written before seals.
  const fs::path old = dir_ / "geometry_d9cf066.h5";
  fs::copy_file(test::source_root() / "tests/fixtures/geometry_d9cf066.h5", old);
  EXPECT_FALSE(verify_hdf5_seal(old, ""));
  const Checkpoint ck = load_checkpoint(old);
  EXPECT_FALSE(ck.model.parameters.empty());
  EXPECT_TRUE(is_checkpoint_file(old));
  EXPECT_NO_THROW(read_every_hdf5_object(old, ""));
  // The child's own errors come back as they are: a truncated old file names the file, as before.
  const std::string s = bytes(old);
  put(dir_ / "old-cut.h5", s.substr(0, s.size() / 2));
  expect_error([&] { load_checkpoint(dir_ / "old-cut.h5"); }, {"checkpoint " + (dir_ / "old-cut.h5").string()});
  // An HDF5 file without a user block (another program's), opened by H5File.
  const fs::path plain = dir_ / "plain.h5";
  {
    const hid_t f = H5Fcreate(plain.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t n = 3;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t d = H5Dcreate2(f, "x", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const double v[3] = {1, 2, 3};
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v);
    H5Dclose(d), H5Sclose(space), H5Fclose(f);
  }
  EXPECT_FALSE(verify_hdf5_seal(plain, ""));
  EXPECT_EQ(H5File::open(plain).read("/x").to_vector<double>(), (std::vector<double>{1, 2, 3}));
  expect_error([&] { seal_hdf5_file(plain); }, {"plain.h5", "no HDF5 user block of 512 bytes"});
}

}  // namespace
}  // namespace hf::io
