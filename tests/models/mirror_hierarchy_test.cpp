// The mirror-symmetric mesh hierarchy (issue 18, "the soft ridge along the midline of F's heads"): on the built-in
// head every level's kept vertices and faces are mirror-closed, up-sampling commutes with the mirror, and the midline
// keeps no less of its vertices than the rest; plain QSlim stays as it was, an asymmetric template is refused
// (on) or decimated plainly (auto), and the cache tells the two apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "datasets/template/builtin_head.h"
#include "models/mesh_vae/hierarchy/mesh_hierarchy.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::mesh_vae {
namespace {

const data::HeadTemplate& small_head() {
  static const data::HeadTemplate t = [] {
    data::BuiltinHeadOptions o;
    o.columns = 48;
    o.rows = 24;
    o.mask_resolution = 16;
    o.random_modes_per_part = 0;
    return data::builtin_head_template(o);
  }();
  return t;
}

std::array<int32_t, 3> canonical(std::array<int32_t, 3> t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

struct Shares {
  double midline = 0, rest = 0;  // kept share of each, summed over levels
};

// Checks every level of `h` (on `positions`) for mirror symmetry; returns the midline's and the rest's kept shares.
Shares expect_mirror_symmetric(const MeshHierarchy& h, std::vector<std::array<float, 3>> positions,
                               const std::string& what) {
  Shares s;
  for (int64_t l = 0; l < h.levels(); ++l) {
    const auto mirror = mirror_vertices(positions, 1e-4);
    EXPECT_TRUE(mirror.has_value()) << what << ", level " << l;
    if (!mirror) return s;
    const std::vector<int64_t>& kept = h.kept[static_cast<size_t>(l)];
    std::vector<int32_t> coarse(positions.size(), -1);
    for (size_t i = 0; i < kept.size(); ++i) coarse[static_cast<size_t>(kept[i])] = static_cast<int32_t>(i);
    int64_t mid = 0, mid_kept = 0, rest = 0, rest_kept = 0;
    for (size_t v = 0; v < positions.size(); ++v) {
      EXPECT_EQ(coarse[v] >= 0, coarse[static_cast<size_t>((*mirror)[v])] >= 0) << what << ", level " << l << ": vertex " << v;
      const bool on_mid = (*mirror)[v] == static_cast<int32_t>(v);
      (on_mid ? mid : rest) += 1;
      (on_mid ? mid_kept : rest_kept) += coarse[v] >= 0;
    }
    s.midline += static_cast<double>(mid_kept) / std::max<int64_t>(mid, 1);
    s.rest += static_cast<double>(rest_kept) / rest;
    std::vector<int32_t> cm(kept.size());
    for (size_t i = 0; i < kept.size(); ++i) cm[i] = coarse[static_cast<size_t>((*mirror)[static_cast<size_t>(kept[i])])];
    std::set<std::array<int32_t, 3>> faces;
    for (const auto& f : h.faces[static_cast<size_t>(l + 1)]) faces.insert(canonical(f));
    for (const auto& f : h.faces[static_cast<size_t>(l + 1)])
      EXPECT_TRUE(faces.count(canonical({cm[static_cast<size_t>(f[0])], cm[static_cast<size_t>(f[2])],
                                         cm[static_cast<size_t>(f[1])]})))
          << what << ", level " << l + 1 << ": a face without its mirror image";
    // Up-sampling commutes with the mirror: U[m(r), m(c)] == U[r, c].
    const SparseMatrix::Triplets t = h.up[static_cast<size_t>(l)]->to_triplets();
    std::map<std::pair<int64_t, int64_t>, double> up;
    for (size_t e = 0; e < t.values.size(); ++e) up[{t.rows[e], t.cols[e]}] = t.values[e];
    for (const auto& [rc, w] : up) {
      const auto it = up.find({(*mirror)[static_cast<size_t>(rc.first)], cm[static_cast<size_t>(rc.second)]});
      EXPECT_TRUE(it != up.end()) << what << ", level " << l << ": up-sampling row " << rc.first;
      if (it != up.end()) EXPECT_NEAR(it->second, w, 1e-12) << what << ", level " << l << ": up-sampling row " << rc.first;
    }
    std::vector<std::array<float, 3>> next;
    for (int64_t k : kept) next.push_back(positions[static_cast<size_t>(k)]);
    positions = std::move(next);
  }
  return s;
}

TEST(MirrorHierarchy, BuiltinHeadLevelsAreMirrorSymmetric) {
  const data::HeadTemplate& t = small_head();
  const TemplateHierarchy h = build_template_hierarchy(t, {2, 2}, {2}, {}, MirrorHierarchy::on);
  EXPECT_TRUE(h.mirrored);
  for (int64_t l = 0; l < h.full.levels(); ++l) {  // ceil(V / 2), or one more
    const int64_t target = (h.full.num_vertices[l] + 1) / 2;
    EXPECT_GE(h.full.num_vertices[l + 1], target);
    EXPECT_LE(h.full.num_vertices[l + 1], target + 1);
  }
  const Shares full = expect_mirror_symmetric(h.full, t.mesh.positions, "full");
  // The midline is decimated as QSlim chooses, keeping no less than the rest (its profile bends most): thinning it to
  // the rest's share made F's centre line rougher (docs/results.md).
  EXPECT_GE(full.midline / h.full.levels(), full.rest / h.full.levels() - 0.02);
  for (const PartMesh& p : h.parts) {
    std::vector<std::array<float, 3>> pos;
    for (int64_t v : p.vertices) pos.push_back(t.mesh.positions[static_cast<size_t>(v)]);
    expect_mirror_symmetric(p.hierarchy, pos, p.name);
  }
}

TEST(MirrorHierarchy, OffIsPlainQslimAndAutoFallsBack) {
  const data::HeadTemplate& t = small_head();
  const TemplateHierarchy plain = build_template_hierarchy(t, {2}, {2}, {});
  EXPECT_FALSE(plain.mirrored);
  EXPECT_EQ(plain.full.num_vertices[1], (t.num_vertices() + 1) / 2);
  EXPECT_TRUE(build_template_hierarchy(t, {2}, {2}, {}, MirrorHierarchy::automatic).mirrored);
  // One vertex moved off its mirror image: no longer symmetric.
  data::HeadTemplate bent = t;
  bent.mesh.positions[static_cast<size_t>(bent.landmark("mouth_right"))][1] += 0.05f;
  EXPECT_FALSE(build_template_hierarchy(bent, {2}, {2}, {}, MirrorHierarchy::automatic).mirrored);
  test::expect_error([&] { build_template_hierarchy(bent, {2}, {2}, {}, MirrorHierarchy::on); },
                     {"mirror_hierarchy is on", "not mirror-symmetric", "no mirror image"});
  test::expect_error([&] { parse_mirror_hierarchy("yes"); }, {"mirror_hierarchy", "'yes'", "off, on or auto"});
}

class MirrorHierarchyCache : public test::TempDirTest {};

TEST_F(MirrorHierarchyCache, MirroredAndPlainAreKeyedApart) {
  const data::HeadTemplate& t = small_head();
  const auto file = dir_ / "hierarchy.h5";
  EXPECT_FALSE(build_template_hierarchy(t, {2}, {2}, file, MirrorHierarchy::on).from_cache);
  const TemplateHierarchy read = build_template_hierarchy(t, {2}, {2}, file, MirrorHierarchy::on);
  EXPECT_TRUE(read.from_cache);
  EXPECT_TRUE(read.mirrored);
  const TemplateHierarchy plain = build_template_hierarchy(t, {2}, {2}, file);
  EXPECT_FALSE(plain.from_cache);
  EXPECT_FALSE(plain.mirrored);
  EXPECT_TRUE(build_template_hierarchy(t, {2}, {2}, file).from_cache);
}

}  // namespace
}  // namespace hf::mesh_vae
