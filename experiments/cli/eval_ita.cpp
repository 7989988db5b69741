// headforge eval ita IMAGE [--mask MASK] [--json] (spec §9.3; paper Table 3; issue 15): the mean CIELAB (sRGB ->
// linear -> XYZ under D65 -> L*a*b*, per pixel, then the mean) of an sRGB image over a mask and the Individual
// Typology Angle from those means, arctan((L* - 50) / b*) in degrees, with its skin-tone band.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "datasets/skin/colour.h"
#include "framework/core/error.h"
#include "framework/io/image/image.h"
#include "framework/ops/ops.h"

namespace hf::cli {

namespace {

struct ItaOptions {
  std::string image, mask;
  bool json = false;
};

void eval_ita(const ItaOptions& o) {
  std::error_code ec;
  HF_CHECK(std::filesystem::is_regular_file(o.image, ec), o.image, ": no such image");
  const Tensor img = io::read_image(o.image, {.file = io::ColorEncoding::srgb, .tensor = io::ColorEncoding::srgb});
  HF_CHECK(img.size(0) == 3 || img.size(0) == 4, o.image, ": ", img.size(0), " channel(s), expected RGB or RGBA");
  const Tensor rgb = slice(img, 0, 0, 3).contiguous_copy();
  const int64_t h = img.size(1), w = img.size(2);
  Tensor mask;
  int64_t inside = h * w;
  if (!o.mask.empty()) {
    HF_CHECK(std::filesystem::is_regular_file(o.mask, ec), "--mask ", o.mask, ": no such image");
    const Tensor m = io::read_image(o.mask);
    HF_CHECK(m.size(1) == h && m.size(2) == w, "--mask ", o.mask, ": ", m.size(2), "x", m.size(1),
             ", expected the image's ", w, "x", h);
    std::vector<uint8_t> bits(static_cast<size_t>(h * w));
    const std::vector<float> v = slice(m, 0, 0, 1).contiguous_copy().to_vector<float>();
    inside = 0;
    for (size_t i = 0; i < bits.size(); ++i) inside += bits[i] = v[i] >= 0.5f ? 1 : 0;  // its first channel
    HF_CHECK(inside > 0, "--mask ", o.mask, ": selects no pixel (none >= 0.5 in its first channel)");
    mask = Tensor::from_vector<uint8_t>(bits, {h, w});
  }
  const data::Lab lab = data::mean_lab_of_map(rgb, mask);
  const double ita = data::ita_degrees(lab[0], lab[2]);
  if (o.json) {
    nlohmann::ordered_json j = {{"metric", "ita"}, {"image", o.image}};
    j["mask"] = o.mask.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(o.mask);
    j["pixels"] = inside;
    j["L"] = lab[0];
    j["a"] = lab[1];
    j["b"] = lab[2];
    j["ita"] = ita;
    j["category"] = data::ita_category(ita);
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("ITA %.2f deg (%s) of %s over %lld pixels%s: mean L* %.3f, a* %.3f, b* %.3f\n", ita,
              data::ita_category(ita).c_str(), o.image.c_str(), static_cast<long long>(inside),
              o.mask.empty() ? "" : (" of --mask " + o.mask).c_str(), lab[0], lab[1], lab[2]);
}

}  // namespace

void register_eval_ita(CLI::App* eval) {
  auto o = std::make_shared<ItaOptions>();
  CLI::App* sub = eval->add_subcommand("ita", "Individual Typology Angle and mean CIELAB of an sRGB image over a mask");
  sub->add_option("IMAGE", o->image, "An sRGB image (PNG, JPEG, ...) of any size")->required();
  sub->add_option("--mask", o->mask, "A mask image of the same size (first channel >= 0.5 inside); default: every pixel");
  sub->add_flag("--json", o->json, "Print one JSON object on stdout instead of text");
  sub->callback([o] { eval_ita(*o); });
}

}  // namespace hf::cli
