// headforge edit DIR --detail-map EDITED.png [--color-map EDITED_A.png] [--erase-mask MASK.png] --out DIR2 (paper
// §5.3, Fig. 6): an artist's edit of the detail map H (or of the colour map A), painted in any image editor at any
// square size, resampled to the networks' resolution and propagated through G_C, G_Es and G_En: every derived map
// changes by its network's difference (C' = C + G_C(A', H') - G_C(A, H), likewise S and the displacement; N from the
// new displacement), so what the edit did not touch keeps its texels. --erase-mask (grey, white = erase) sets H
// inside the mask to the level of the skin around it, as an artist removing a beard would.
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "experiments/cli/head_output.h"
#include "experiments/cli/verbs.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"

namespace hf::cli {

namespace fs = std::filesystem;

namespace {

struct EditOptions {
  std::string dir, out, detail_map, color_map, erase_mask;
};

// A square image read whole and brought to R x R: channels averaged to one for grey maps (alpha dropped).
Tensor read_square(const std::string& file, const char* flag, int64_t channels, int64_t R, io::ColorEncoding enc) {
  std::error_code ec;
  HF_CHECK(fs::is_regular_file(file, ec), flag, " '", file, "': file not found");
  Tensor img = io::read_image(file, {.file = enc, .tensor = enc, .aspect = 1.0});
  const int64_t c = img.size(0);
  const int64_t colour = c == 2 || c == 4 ? c - 1 : c;  // without alpha
  HF_CHECK(channels == 1 || colour == 3, flag, " '", file, "': ", c, " channels, expected RGB (or RGBA)");
  img = slice(img, 0, 0, colour);
  if (channels == 1 && colour > 1) img = mean(img, {0}, true);
  if (img.size(1) != R || img.size(2) != R) img = io::resize_image(contiguous(img), R, R, "lanczos3", enc);
  return clamp(contiguous(img), 0.0, 1.0);
}

// H inside the mask (soft: m in [0, 1]) set to the mean H of a ring of skin around it.
Tensor erase_detail(const Tensor& detail_map, const Tensor& mask) {
  const int64_t R = detail_map.size(1);
  const std::vector<float> h = detail_map.contiguous_copy().to_vector<float>();
  const std::vector<float> m = mask.contiguous_copy().to_vector<float>();
  const int64_t r = std::max<int64_t>(2, R / 32);
  double sum = 0, n = 0, all = 0, n_all = 0;
  for (int64_t y = 0; y < R; ++y)
    for (int64_t x = 0; x < R; ++x) {
      if (m[y * R + x] > 0.5f) continue;
      all += h[y * R + x], ++n_all;
      bool near = false;
      for (int64_t dy = -r; dy <= r && !near; ++dy)
        for (int64_t dx = -r; dx <= r && !near; ++dx) {
          const int64_t yy = y + dy, xx = x + dx;
          near = yy >= 0 && yy < R && xx >= 0 && xx < R && m[yy * R + xx] > 0.5f;
        }
      if (near) sum += h[y * R + x], ++n;
    }
  HF_CHECK(n_all > 0, "--erase-mask: it covers the whole map (no skin left to take the level from)");
  const double level = n > 0 ? sum / n : all / n_all;
  std::vector<float> out(h.size());
  for (size_t i = 0; i < h.size(); ++i) out[i] = static_cast<float>(h[i] * (1.0 - m[i]) + level * m[i]);
  return Tensor::from_vector<float>(out, {1, R, R});
}

void run_edit(const EditOptions& o) {
  SourceHead src = open_head(o.dir);
  const int64_t R = src.maps.detail_H.size(1);
  const Tensor& A = src.maps.derived.color_A;
  const Tensor& H = src.maps.detail_H;
  Tensor H_edit = o.detail_map.empty() ? H : read_square(o.detail_map, "--detail-map", 1, R, io::ColorEncoding::linear);
  const Tensor A_edit =
      o.color_map.empty() ? A : read_square(o.color_map, "--color-map", 3, A.size(1), io::ColorEncoding::srgb);
  if (!o.erase_mask.empty())
    H_edit = erase_detail(H_edit, read_square(o.erase_mask, "--erase-mask", 1, R, io::ColorEncoding::linear));
  pipeline::DerivedMaps derived = src.pipeline->derive_edit(src.maps.derived, A, H, A_edit, H_edit);
  pipeline::HeadRecord r = src.record;
  r.source = "edit";
  write_derived_head(src, o.out, derived, r, H_edit);
  std::cerr << "headforge: wrote " << o.out << "\n";
}

}  // namespace

void register_edit(CLI::App& app) {
  auto o = std::make_shared<EditOptions>();
  CLI::App* sub = app.add_subcommand(
      "edit", "Propagate an artist's edit of the detail map H (or the colour map A) to every derived map of a head");
  sub->add_option("dir", o->dir, "The head folder (from headforge generate --pipeline)")->required();
  sub->add_option("--detail-map", o->detail_map, "The edited H (any square size; grey or RGB, averaged)");
  sub->add_option("--color-map", o->color_map, "The edited A (any square size, sRGB)");
  sub->add_option("--erase-mask", o->erase_mask,
                  "A grey mask (any square size, white = erase): H inside it set to the surrounding skin's level");
  sub->add_option("--out", o->out, "The new head folder (must not exist, or be empty)")->required();
  sub->callback([o] {
    if (o->detail_map.empty() && o->color_map.empty() && o->erase_mask.empty())
      throw CLI::RequiredError("--detail-map, --color-map or --erase-mask");
    run_edit(*o);
  });
}

}  // namespace hf::cli
