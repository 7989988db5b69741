// The real scan's M (issue 5; spec §1.4, Tsumura, Haneishi & Miyake 1999): the Lee Perry-Smith scan (CC BY 3.0,
// ../shared) imported, prepared at 256^2, its ICA melanin/hemoglobin map checked against face regions located from
// the welded mesh's 3D positions, and (with HF_FIGURE_DIR set) drawn with the attribution to real_scan_ica_M.png:
//   HF_FIGURE_DIR=docs/figures ./build/headforge-tests --gtest_filter='RealScanIca.*'
#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "datasets/prepare/prepare.h"
#include "datasets/scan_set/import_scan.h"
#include "datasets/scan_set/scan_set.h"
#include "datasets/template/uv_raster.h"
#include "framework/io/hdf5/h5file.h"
#include "framework/io/image/image.h"
#include "tests/support/cli_run.h"
#include "tests/support/lee_perry_smith.h"
#include "tests/support/op_check.h"
#include "tests/support/temp_dir.h"

namespace hf::data {
namespace {

namespace fs = std::filesystem;

// Face regions, by vertex: what the spatial check compares.
enum Region : int { kNotFace = 0, kLips = 1, kCheeks = 2, kBeard = 3, kOtherFace = 4, kRegions = 5 };


// Regions from positions in cm relative to the nose tip (the most forward vertex; +y up, +z forward): the mouth
// below it, cheeks lateral of the nose, the beard on chin and jaw below the mouth. Extents are typical adult face
// proportions (nose tip to mouth corner ~3.5 cm down, mouth ~5 cm wide).
std::vector<int> vertex_regions(const io::TriMesh& mesh) {
  const auto& P = mesh.positions;
  size_t tip = 0;
  for (size_t v = 1; v < P.size(); ++v)
    if (P[v][2] > P[tip][2]) tip = v;
  std::vector<int> r(P.size(), kNotFace);
  for (size_t v = 0; v < P.size(); ++v) {
    const double dx = std::abs(P[v][0] - P[tip][0]), dy = P[v][1] - P[tip][1], dz = P[v][2] - P[tip][2];
    if (dx < 2.6 && dy < -2.3 && dy > -5.0 && dz > -4.0)
      r[v] = kLips;
    else if (dx > 2.8 && dx < 6.0 && dy > -3.5 && dy < 1.5 && dz > -6.0)
      r[v] = kCheeks;
    else if (dx < 6.0 && dy <= -5.0 && dy > -11.0 && dz > -10.0)
      r[v] = kBeard;
    else if (dx < 7.0 && dy > -11.0 && dy < 9.0 && dz > -7.0)
      r[v] = kOtherFace;
  }
  return r;
}

// Per-texel region: the one-hot vertex labels interpolated over the UV raster, then the largest.
std::vector<int> texel_regions(const io::TriMesh& mesh, const std::vector<int>& vr, int64_t R) {
  const int64_t V = static_cast<int64_t>(vr.size());
  Tensor onehot = Tensor::zeros({V, kRegions});
  for (int64_t v = 0; v < V; ++v) onehot.data<float>()[v * kRegions + vr[static_cast<size_t>(v)]] = 1.f;
  const Tensor map = vertex_attribute_map(rasterize_uv(mesh, R, R), mesh, onehot, 0.f);
  const float* m = map.data<float>();
  std::vector<int> out(static_cast<size_t>(R * R), kNotFace);
  for (int64_t i = 0; i < R * R; ++i) {
    int best = kNotFace;
    for (int k = 1; k < kRegions; ++k)
      if (m[k * R * R + i] > m[best * R * R + i]) best = k;
    out[static_cast<size_t>(i)] = best;
  }
  return out;
}

struct Mean {
  double sum = 0;
  int64_t n = 0;
  void add(double v) { sum += v, ++n; }
  double value() const { return n ? sum / static_cast<double>(n) : std::nan(""); }
};

// The figure: C | melanin | hemoglobin | regions, labels above, greyscale ramps below, the attribution under all.
void write_figure(const fs::path& path, const std::vector<float>& C, const std::vector<float>& M,
                  const std::vector<int>& regions, int R, const std::string& attribution) {
  const std::string font = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  const int gap = 12, top = 26, ramp = 30, panels = 4;
  std::vector<std::string> lines;
  for (size_t a = 0, b; a <= attribution.size(); a = b + 1) {
    b = attribution.find('\n', a);
    if (b == std::string::npos) b = attribution.size();
    lines.push_back(attribution.substr(a, b - a));
  }
  lines.push_back("Changed: glb converted to OBJ (../shared), welded, scaled x3.5 to cm, C resampled to 256^2, M estimated by Tsumura ICA (headforge prepare).");
  const int line_h = 15, W = panels * R + (panels + 1) * gap;
  const int H = top + R + ramp + gap + static_cast<int>(lines.size()) * line_h + gap;
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  const float white[3] = {1, 1, 1};
  OIIO::ImageBufAlgo::fill(img, white);
  // Region colours over the grey C: lips red, cheeks orange, beard blue, other face green.
  const std::array<std::array<float, 3>, kRegions> rc = {{{0, 0, 0}, {0.9f, 0.1f, 0.2f}, {1.f, 0.6f, 0.1f},
                                                         {0.2f, 0.4f, 1.f}, {0.2f, 0.8f, 0.3f}}};
  for (int y = 0; y < R; ++y)
    for (int x = 0; x < R; ++x) {
      const size_t i = static_cast<size_t>(y * R + x);
      float px[3];
      for (int c = 0; c < 3; ++c) px[c] = C[i * 3 + c];
      img.setpixel(gap + x, top + y, px);
      for (int p = 1; p <= 2; ++p) {
        const float g = static_cast<float>(io::linear_to_srgb(M[i * 3 + static_cast<size_t>(p - 1)]));
        const float grey[3] = {g, g, g};
        img.setpixel(gap + p * (R + gap) + x, top + y, grey);
      }
      const float l = 0.2126f * px[0] + 0.7152f * px[1] + 0.0722f * px[2];
      float o[3];
      for (int c = 0; c < 3; ++c) o[c] = regions[i] == kNotFace ? l : 0.45f * l + 0.55f * rc[static_cast<size_t>(regions[i])][c];
      img.setpixel(gap + 3 * (R + gap) + x, top + y, o);
    }
  // Ramps 0 -> 1 under the two M panels (the panels show sqrt-like sRGB encoding of the linear value, as the ramp).
  for (int p = 1; p <= 2; ++p)
    for (int x = 0; x < R; ++x)
      for (int y = 0; y < 10; ++y) {
        const float g = static_cast<float>(io::linear_to_srgb(static_cast<double>(x) / (R - 1)));
        const float grey[3] = {g, g, g};
        img.setpixel(gap + p * (R + gap) + x, top + R + 4 + y, grey);
      }
  const float black[3] = {0, 0, 0};
  auto text = [&](int x, int y, const std::string& s, int size) {
    if (!OIIO::ImageBufAlgo::render_text(img, x, y, s, size, font, black))
      HF_FAIL("render_text failed for '", s, "' with font ", font, ": ", img.geterror());
  };
  const char* labels[panels] = {"C (reflectance, sRGB)", "melanin (M channel 0)", "hemoglobin (M channel 1)",
                                "regions: lips cheeks beard face"};
  for (int p = 0; p < panels; ++p) text(gap + p * (R + gap), top - 8, labels[p], 13);
  for (int p = 1; p <= 2; ++p) {
    text(gap + p * (R + gap), top + R + 27, "0", 11);
    text(gap + p * (R + gap) + R - 8, top + R + 27, "1", 11);
  }
  for (size_t k = 0; k < lines.size(); ++k)
    text(gap, top + R + ramp + gap + static_cast<int>(k + 1) * line_h - 3, lines[k], 12);
  // ImageBuf (HWC) -> [C, H, W] tensor, already sRGB-encoded.
  Tensor t = Tensor::empty({3, H, W});
  std::vector<float> hwc(static_cast<size_t>(W * H * 3));
  img.get_pixels(OIIO::ROI(0, W, 0, H, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, hwc.data());
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < W * H; ++i) t.data<float>()[c * W * H + i] = hwc[static_cast<size_t>(i) * 3 + static_cast<size_t>(c)];
  io::ImageWriteOptions wo;
  wo.tensor = wo.file = io::ColorEncoding::srgb;
  io::write_image(path, t, wo);
}

class RealScanIca : public test::TempDirTest {};

TEST_F(RealScanIca, MelaninAndHemoglobinFollowTheFace) {
  HF_REQUIRE_SHARED(shared);
  const ImportOptions o = test::lee_perry_smith_import(shared, dir_ / "lps", test::lee_perry_smith_licence(shared));
  import_scan(o);
  PrepareOptions po;
  po.resolutions = {256};
  prepare_dataset(o.out, dir_ / "lps.h5", po);

  const io::H5File f = io::H5File::open(dir_ / "lps.h5");
  EXPECT_EQ(f.attr_string("/", "attribution"), o.attribution);
  const int R = 256;
  const Tensor Mt = f.read("/maps/256/M"), Ct = f.read("/maps/256/C"), skin_t = f.read("/masks/256/skin");
  ASSERT_EQ(Mt.shape(), (std::vector<int64_t>{1, R, R, 3}));
  ASSERT_EQ(Ct.shape(), (std::vector<int64_t>{1, R, R, 3}));
  const std::vector<float> M = Mt.to_vector<float>(), C = Ct.to_vector<float>();
  const std::vector<uint8_t> skin = skin_t.to_vector<uint8_t>();
  for (float v : M) {
    ASSERT_TRUE(std::isfinite(v));
    ASSERT_GE(v, 0.f);
    ASSERT_LE(v, 1.f);
  }

  const ScanSet set = read_scan_set(o.out);
  const std::vector<int> vr = vertex_regions(set.tmpl.mesh);
  const std::vector<int> tr = texel_regions(set.tmpl.mesh, vr, R);
  std::array<int64_t, kRegions> vcount{};
  for (int r : vr) ++vcount[static_cast<size_t>(r)];
  Mean hemo_lc, hemo_rest, mel_beard, mel_rest;
  std::array<Mean, kRegions> mel, hemo;
  for (size_t i = 0; i < tr.size(); ++i) {
    if (!skin[i] || tr[i] == kNotFace) continue;
    const double m = M[i * 3 + 0], h = M[i * 3 + 1];
    mel[static_cast<size_t>(tr[i])].add(m);
    hemo[static_cast<size_t>(tr[i])].add(h);
    (tr[i] == kLips || tr[i] == kCheeks ? hemo_lc : hemo_rest).add(h);
    (tr[i] == kBeard ? mel_beard : mel_rest).add(m);
  }
  const char* names[kRegions] = {"not face", "lips", "cheeks", "beard", "other face"};
  for (int k = 1; k < kRegions; ++k)
    std::printf("%-10s vertices %5lld texels %6lld  melanin %.3f  hemoglobin %.3f\n", names[k],
                static_cast<long long>(vcount[static_cast<size_t>(k)]), static_cast<long long>(mel[static_cast<size_t>(k)].n),
                mel[static_cast<size_t>(k)].value(), hemo[static_cast<size_t>(k)].value());
  std::printf("hemoglobin: lips+cheeks %.3f vs rest of face %.3f; melanin: beard %.3f vs rest of face %.3f\n",
              hemo_lc.value(), hemo_rest.value(), mel_beard.value(), mel_rest.value());
  // Every region was found on the atlas.
  for (int k = 1; k < kRegions; ++k) EXPECT_GT(mel[static_cast<size_t>(k)].n, 200) << names[k];
  // The physiology ICA should recover (issue 5's figure): blood-rich lips and cheeks, melanin-dark beard shadow.
  // Measured at this commit: 0.540 vs 0.407 and 0.555 vs 0.453; the margins leave room for resampling changes.
  EXPECT_GT(hemo_lc.value(), hemo_rest.value() + 0.05);
  EXPECT_GT(mel_beard.value(), mel_rest.value() + 0.05);

  if (const char* dir = std::getenv("HF_FIGURE_DIR")) {
    const fs::path out = fs::path(dir) / "real_scan_ica_M.png";
    write_figure(out, C, M, tr, R, o.attribution);  // /maps/R/C is stored sRGB-encoded
    EXPECT_LE(fs::file_size(out), 400u * 1024u);
    std::cout << "wrote " << out << " (" << fs::file_size(out) << " bytes)\n";
  }
}

}  // namespace
}  // namespace hf::data
