// load_template (datasets/template/load_template.h): an ICT-FaceKit folder, a scan-set folder, and bad specs.
#include "datasets/template/load_template.h"

#include <gtest/gtest.h>

#include <iostream>

#include "datasets/scan_set/import_scan.h"
#include "datasets/scan_set/scan_set.h"
#include "datasets/template/ict_template.h"
#include "datasets/template/template_checks.h"
#include "tests/support/lee_perry_smith.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::data {
namespace {

namespace fs = std::filesystem;
using test::expect_error;

class LoadTemplate : public test::TempDirTest {};

TEST_F(LoadTemplate, IctFolderAndItsScanSetRoundTrip) {
  HF_REQUIRE_SHARED(shared);
  const HeadTemplate ict = load_template((shared / "data/ict-facekit").string(), 128);
  EXPECT_EQ(ict.name, "ict-facekit");
  EXPECT_EQ(ict.num_vertices(), kIctHeadVertices);
  // Stored in a scan-set folder and read back through the same entry: the same template.
  ScanSet set;
  set.root = dir_;
  set.name = "ict-only";
  set.attribution = ict.attribution;
  set.tmpl = ict;
  write_template_files(dir_, set);
  // A scan set lists at least one subject; this one only needs to exist (the template is what is read back).
  SubjectRecord s;
  s.id = "s0";
  s.mesh = set.template_files.mesh;
  for (const char* m : {"C", "S", "N"}) s.maps[m] = set.template_files.masks[0].second;
  set.subjects.push_back(s);
  write_manifest(dir_, set);
  const HeadTemplate back = load_template(dir_.string());
  EXPECT_EQ(template_hash(back), template_hash(ict));
  EXPECT_EQ(back.mesh.positions, ict.mesh.positions);
  EXPECT_EQ(back.landmarks, ict.landmarks);
  EXPECT_EQ(back.masks.to_vector<uint8_t>(), ict.masks.to_vector<uint8_t>());
  EXPECT_EQ(back.identity_basis.to_vector<float>(), ict.identity_basis.to_vector<float>());
  EXPECT_EQ(back.attribution, ict.attribution);
}

TEST_F(LoadTemplate, ImportedScanSet) {
  HF_REQUIRE_SHARED(shared);
  const ImportOptions o =
      test::lee_perry_smith_import(shared, dir_ / "lps", "Infinite, 3D Head Scan by Lee Perry-Smith, CC BY 3.0");
  const ImportResult r = import_scan(o);
  EXPECT_EQ(r.file_vertices, 9279);
  EXPECT_EQ(r.welded_vertices, 8844);
  const HeadTemplate t = load_template(o.out.string());
  EXPECT_EQ(t.name, "LeePerrySmith");
  EXPECT_EQ(t.num_vertices(), 8844);
  EXPECT_EQ(t.attribution, o.attribution);
  // Welded, the scan is a closed 2-manifold (a bust with closed eyes); its own UVs overlap in a few places.
  TemplateCheckOptions c;
  c.require_landmarks = false;
  const TemplateReport rep = check_template(t, c);
  EXPECT_EQ(rep.topology.non_manifold_edges, 0);
  EXPECT_EQ(rep.topology.non_manifold_vertices, 0);
  EXPECT_TRUE(rep.topology.boundary_loops.empty());
  EXPECT_EQ(rep.topology.euler_characteristic, 2);
  std::cout << rep.summary() << "\n";
}

TEST_F(LoadTemplate, Builtin) {
  const HeadTemplate t = load_template("builtin", 64);
  EXPECT_EQ(t.name, "builtin");
  EXPECT_EQ(t.masks.size(1), 64);
  EXPECT_NO_THROW(validate_template(t));
}

TEST_F(LoadTemplate, BadSpecs) {
  expect_error([&] { load_template((dir_ / "nowhere").string()); }, {"nowhere", "builtin", "ICT-FaceKit", "scan-set"});
  expect_error([&] { load_template(dir_.string()); }, {dir_.string(), "manifest.yaml", "head_neutral.obj"});
}

}  // namespace
}  // namespace hf::data
