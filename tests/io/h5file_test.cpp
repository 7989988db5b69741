#include "framework/io/hdf5/h5file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::io {
namespace {

using test::expect_error;

class H5FileTest : public test::TempDirTest {};

TEST_F(H5FileTest, RoundTripsTensorsStringsAndAttributes) {
  const auto file = dir_ / "a.h5";
  write_hdf5_atomically(file, [](H5File& f) {
    f.write("/maps/256/C", Tensor::from_values({1, 2, 3, 4, 5, 6}, {2, 3}), H5File::Stored::same, true);
    f.write("/labels/age", Tensor::from_vector<int64_t>({0, 2, 1}, {3}), H5File::Stored::int32);
    f.write("/split", Tensor::from_vector<uint8_t>({0, 1, 0}, {3}));
    f.write("/x64", Tensor::from_values({0.125}, {1}, DType::f64));
    f.write_string("/note", "hello");
    f.write_strings("/ids", {"s0", "subject-1", ""});
    f.set_attr("/labels/age", "classes", std::vector<std::string>{"young", "adult", "old"});
    f.set_attr("/", "format", "headforge-dataset");
    f.set_attr("/", "version", int64_t{3});
    f.set_attr("/maps", "scale", 0.5);
  });
  const H5File f = H5File::open(file);
  EXPECT_TRUE(f.is_group("/maps/256"));
  EXPECT_FALSE(f.is_group("/maps/256/C"));
  EXPECT_TRUE(f.exists("/maps/256/C"));
  EXPECT_FALSE(f.exists("/maps/512/C"));
  EXPECT_EQ(f.children("/"), (std::vector<std::string>{"maps", "labels", "split", "x64", "note", "ids"}));
  EXPECT_EQ(f.read("/maps/256/C").to_vector<float>(), (std::vector<float>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(f.read_rows("/maps/256/C", 1, 1).to_vector<float>(), (std::vector<float>{4, 5, 6}));
  const Tensor age = f.read("/labels/age");
  EXPECT_EQ(age.dtype(), DType::i64);
  EXPECT_EQ(age.to_vector<int64_t>(), (std::vector<int64_t>{0, 2, 1}));
  EXPECT_EQ(f.read("/split").dtype(), DType::u8);
  EXPECT_EQ(f.read("/x64").dtype(), DType::f64);
  EXPECT_EQ(f.read_string("/note"), "hello");
  EXPECT_EQ(f.read_strings("/ids"), (std::vector<std::string>{"s0", "subject-1", ""}));
  EXPECT_EQ(f.attr_strings("/labels/age", "classes"), (std::vector<std::string>{"young", "adult", "old"}));
  EXPECT_EQ(f.attr_string("/", "format"), "headforge-dataset");
  EXPECT_EQ(f.attr_int("/", "version"), 3);
  EXPECT_EQ(f.attr_double("/maps", "scale"), 0.5);
  EXPECT_TRUE(f.has_attr("/", "version"));
  EXPECT_FALSE(f.has_attr("/", "nope"));
  EXPECT_EQ(f.shape("/maps/256/C"), (std::vector<int64_t>{2, 3}));
}

TEST_F(H5FileTest, ErrorsNameTheFileAndObject) {
  const auto file = dir_ / "b.h5";
  write_hdf5_atomically(file, [](H5File& f) { f.write("/a", Tensor::zeros({2})); });
  const H5File f = H5File::open(file);
  expect_error([&] { f.read("/missing"); }, {"b.h5", "no dataset '/missing'"});
  expect_error([&] { f.attr_string("/a", "x"); }, {"b.h5", "'/a' has no attribute 'x'"});
  expect_error([&] { f.read_rows("/a", 1, 5); }, {"b.h5", "rows [1, 6)"});
  expect_error([&] { f.attr_int("/", "none"); }, {"no attribute 'none'"});
  expect_error([&] { H5File::open(dir_ / "nope.h5"); }, {"nope.h5", "no such file"});
  std::ofstream(dir_ / "garbage.h5") << "not hdf5 at all";
  expect_error([&] { H5File::open(dir_ / "garbage.h5"); }, {"garbage.h5", "not an HDF5 file"});
  expect_error([&] {
    write_hdf5_atomically(dir_ / "c.h5", [](H5File& g) {
      g.write("/big", Tensor::from_vector<int64_t>({int64_t{1} << 40}, {1}), H5File::Stored::int32);
    });
  }, {"does not fit in int32"});
}

TEST_F(H5FileTest, AFailedFillLeavesNothingBehindAndKeepsTheOldFile) {
  const auto file = dir_ / "keep.h5";
  write_hdf5_atomically(file, [](H5File& f) { f.write("/v", Tensor::full({1}, 7.0)); });
  EXPECT_THROW(write_hdf5_atomically(file, [](H5File& f) {
                 f.write("/v", Tensor::full({1}, 8.0));
                 HF_FAIL("interrupted");
               }),
               Error);
  EXPECT_EQ(H5File::open(file).read("/v").item(), 7.0);
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir_)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 1);  // no temporary file left
}

TEST_F(H5FileTest, TruncatedFileIsAnError) {
  const auto file = dir_ / "t.h5";
  write_hdf5_atomically(file, [](H5File& f) { f.write("/v", Tensor::zeros({4096})); });
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  const std::string msg = test::error_message([&] {
    const H5File f = H5File::open(file);
    f.read("/v");
  });
  EXPECT_NE(msg.find("t.h5"), std::string::npos) << msg;
}

}  // namespace
}  // namespace hf::io
