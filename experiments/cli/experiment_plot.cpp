#include "experiments/cli/experiment_plot.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace hf::cli::tables {

namespace {

constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr int kPanelW = 300, kPanelH = 260, kTop = 40, kBottom = 70, kLeft = 50;
const float kInk[3] = {0.1f, 0.1f, 0.1f};
const float kOurs[3] = {0.20f, 0.45f, 0.75f};
const float kPaper[3] = {0.72f, 0.72f, 0.72f};

void box(OIIO::ImageBuf& img, int x0, int y0, int x1, int y1, const float* c) {
  if (x1 <= x0 || y1 <= y0) return;
  OIIO::ImageBufAlgo::fill(img, {c[0], c[1], c[2]}, OIIO::ROI(x0, x1, y0, y1, 0, 1, 0, 3));
}

// A "nice" axis top: 1, 2 or 5 times a power of ten above v.
double axis_top(double v) {
  if (!(v > 0.0)) return 1.0;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= v) return m * p;
  return 10.0 * p;
}

}  // namespace

Tensor bar_chart(const std::string& title, const std::vector<BarGroup>& groups) {
  const int W = std::max<int>(1, static_cast<int>(groups.size())) * kPanelW, H = kPanelH + kTop + kBottom;
  OIIO::ImageBuf img(OIIO::ImageSpec(W, H, 3, OIIO::TypeDesc::FLOAT));
  OIIO::ImageBufAlgo::fill(img, {1.f, 1.f, 1.f});
  const bool font = std::filesystem::exists(kFont);
  static bool warned = false;
  if (!font && !warned) {
    std::cerr << "headforge: warning: experiment: the plot's labels need the font " << kFont
              << " (Debian's fonts-dejavu-core); drawing the bars unlabelled\n";
    warned = true;
  }
  auto text = [&](int x, int y, const std::string& s, int size) {
    if (font) OIIO::ImageBufAlgo::render_text(img, x, y, s, size, kFont, {kInk[0], kInk[1], kInk[2]});
  };
  text(8, 22, title, 16);
  for (size_t g = 0; g < groups.size(); ++g) {
    const BarGroup& grp = groups[g];
    const int x0 = static_cast<int>(g) * kPanelW + kLeft, x1 = static_cast<int>(g + 1) * kPanelW - 10;
    const int y_base = kTop + kPanelH, y_top = kTop + 20;
    double vmax = 0.0;
    for (const Bar& b : grp.bars) vmax = std::max({vmax, b.value, b.high});
    const double top = axis_top(vmax);
    auto y_of = [&](double v) {
      return y_base - static_cast<int>(std::lround(std::clamp(v / top, 0.0, 1.0) * (y_base - y_top)));
    };
    text(x0, kTop + 10, grp.title, 13);
    box(img, x0 - 2, y_top, x0, y_base, kInk);  // y axis
    box(img, x0 - 2, y_base, x1, y_base + 2, kInk);
    char tick[32];
    std::snprintf(tick, sizeof tick, "%g", top);
    text(x0 - 46, y_top + 5, tick, 11);
    text(x0 - 14, y_base + 4, "0", 11);
    const int n = std::max<int>(1, static_cast<int>(grp.bars.size()));
    const int slot = (x1 - x0) / n, bw = std::max(6, slot * 3 / 5);
    for (int i = 0; i < static_cast<int>(grp.bars.size()); ++i) {
      const Bar& b = grp.bars[static_cast<size_t>(i)];
      const int bx = x0 + i * slot + (slot - bw) / 2;
      box(img, bx, y_of(b.value), bx + bw, y_base, b.paper ? kPaper : kOurs);
      if (b.high > b.low) {  // the whisker: the bootstrap interval
        const int cx = bx + bw / 2;
        box(img, cx - 1, y_of(b.high), cx + 1, y_of(b.low) + 1, kInk);
        box(img, cx - 6, y_of(b.high), cx + 6, y_of(b.high) + 2, kInk);
        box(img, cx - 6, y_of(b.low) - 1, cx + 6, y_of(b.low) + 1, kInk);
      }
      char v[32];
      std::snprintf(v, sizeof v, "%.3g", b.value);
      text(bx, y_of(std::max(b.value, b.high)) - 4, v, 11);
      // Labels on two lines below the axis when long.
      const std::string& l = b.label;
      const size_t cut = l.size() > 10 ? l.find_last_of(" -", 10) : std::string::npos;
      const bool dash = cut != std::string::npos && l[cut] == '-';
      text(bx - 4, y_base + 18, cut == std::string::npos ? l : l.substr(0, cut + (dash ? 1 : 0)), 11);
      if (cut != std::string::npos) text(bx - 4, y_base + 32, l.substr(cut + 1), 11);
    }
  }
  std::vector<float> px(static_cast<size_t>(3 * W * H));
  std::vector<float> hwc(static_cast<size_t>(3 * W * H));
  img.get_pixels(OIIO::ROI(0, W, 0, H, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, hwc.data());
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c)
        px[static_cast<size_t>((c * H + y) * W + x)] = hwc[static_cast<size_t>((y * W + x) * 3 + c)];
  return Tensor::from_vector<float>(px, {3, H, W});
}

}  // namespace hf::cli::tables
