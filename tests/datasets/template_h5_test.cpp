#include "datasets/dataset/template_h5.h"

#include <gtest/gtest.h>

#include "datasets/dataset/head_dataset.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::data {
namespace {

using test::expect_error;

// A unit square of two triangles: enough to carry every field of a template.
HeadTemplate tiny_template() {
  HeadTemplate t;
  t.name = "tiny";
  t.mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  t.mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  t.mesh.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  t.mesh.face_uvs = t.mesh.faces;
  t.vertex_part = {0, 1, 2, 7};
  t.landmarks = {{"nose_tip", 2}, {"chin", 0}};
  t.masks = Tensor::zeros({5, 8, 8}, DType::u8);
  t.masks.data<uint8_t>()[3] = 1;
  t.attribution = "made by hand";
  return t;
}

class TemplateH5Test : public test::TempDirTest {};

TEST_F(TemplateH5Test, RoundTripKeepsEveryFieldAndTheHash) {
  const HeadTemplate t = tiny_template();
  io::write_hdf5_atomically(dir_ / "t.h5", [&](io::H5File& f) { write_template_h5(f, "/template", t); });
  const io::H5File f = io::H5File::open(dir_ / "t.h5");
  const HeadTemplate r = read_template_h5(f, "/template");
  EXPECT_EQ(r.name, "tiny");
  EXPECT_EQ(r.attribution, "made by hand");
  EXPECT_EQ(r.mesh.positions, t.mesh.positions);
  EXPECT_EQ(r.mesh.faces, t.mesh.faces);
  EXPECT_EQ(r.mesh.uvs, t.mesh.uvs);
  EXPECT_EQ(r.vertex_part, t.vertex_part);
  EXPECT_EQ(r.landmarks, t.landmarks);
  EXPECT_EQ(r.masks.to_vector<uint8_t>(), t.masks.to_vector<uint8_t>());
  EXPECT_EQ(template_hash(r), template_hash(t));
  EXPECT_EQ(f.attr_string("/template", "hash"), template_hash(t));
}

TEST_F(TemplateH5Test, HashChangesWithTopologyAndPartsNotPositions) {
  HeadTemplate a = tiny_template(), b = tiny_template();
  b.mesh.positions[0][0] = 5;
  EXPECT_EQ(template_hash(a), template_hash(b));
  b.vertex_part[0] = 3;
  EXPECT_NE(template_hash(a), template_hash(b));
  HeadTemplate c = tiny_template();
  c.mesh.faces[1] = {0, 3, 2};
  EXPECT_NE(template_hash(a), template_hash(c));
}

TEST_F(TemplateH5Test, InvalidTemplatesAreRefusedWithTheirProblem) {
  HeadTemplate t = tiny_template();
  t.vertex_part.pop_back();
  expect_error([&] { validate_template(t, "tmpl"); }, {"tmpl", "3 part labels for 4 vertices"});
  t = tiny_template();
  t.mesh.uvs[1] = {1.5f, 0};
  expect_error([&] { validate_template(t, "tmpl"); }, {"UV 1", "outside [0, 1]"});
  t = tiny_template();
  t.landmarks.emplace_back("ear_top_left", 9);
  expect_error([&] { validate_template(t, "tmpl"); }, {"landmark 'ear_top_left'", "outside 0..3"});
  expect_error([&] { tiny_template().landmark("mouth_left"); }, {"no landmark 'mouth_left'", "nose_tip, chin"});
}

TEST_F(TemplateH5Test, MasksResampleByAreaCoverage) {
  HeadTemplate t = tiny_template();
  t.masks = Tensor::zeros({5, 4, 4}, DType::u8);
  uint8_t* m = t.masks.data<uint8_t>();
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) m[y * 4 + x] = 1;  // top half of the skin mask
  const Tensor half = masks_at(t, 2);
  EXPECT_EQ(half.size(1), 2);
  const auto v = half.to_vector<uint8_t>();
  EXPECT_EQ(std::vector<uint8_t>(v.begin(), v.begin() + 4), (std::vector<uint8_t>{1, 1, 0, 0}));
  const auto up = masks_at(t, 8).to_vector<uint8_t>();
  EXPECT_EQ(up[0], 1);
  EXPECT_EQ(up[7 * 8], 0);
}

TEST_F(TemplateH5Test, GeometryDataReadsAndChecksAPreparedLayout) {
  const HeadTemplate t = tiny_template();
  auto write = [&](const std::string& name, int64_t bad_label) {
    io::write_hdf5_atomically(dir_ / name, [&](io::H5File& f) {
      f.set_attr("/", "format", kDatasetFormat);
      f.set_attr("/", "version", kDatasetVersion);
      f.set_attr("/", "synthetic", int64_t{1});
      write_template_h5(f, "/template", t);
      f.write("/vertices", Tensor::zeros({3, 4, 3}));
      f.write_strings("/ids", {"a", "b", "c"});
      f.write("/split", Tensor::from_vector<uint8_t>({0, 0, 1}, {3}));
      f.write("/labels/gender", Tensor::from_vector<int64_t>({0, 1, bad_label}, {3}), io::H5File::Stored::int32);
      f.set_attr("/labels/gender", "classes", std::vector<std::string>{"female", "male"});
    });
  };
  write("ok.h5", 1);
  const GeometryData d = read_geometry_data(dir_ / "ok.h5");
  EXPECT_EQ(d.num_subjects(), 3);
  EXPECT_TRUE(d.synthetic);
  EXPECT_EQ(d.indices(0), (std::vector<int64_t>{0, 1}));
  ASSERT_EQ(d.labels.size(), 1u);
  EXPECT_EQ(d.labels[0].classes[1], "male");
  write("bad.h5", 2);
  expect_error([&] { read_geometry_data(dir_ / "bad.h5"); }, {"bad.h5", "/labels/gender", "subject c", "value 2"});
}

}  // namespace
}  // namespace hf::data
