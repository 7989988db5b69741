// Colour science for skin maps: sRGB <-> linear (IEC 61966-2-1), linear sRGB <-> CIE XYZ (D65) <-> CIELAB (CIE 15),
// the Individual Typology Angle (Chardon et al. 1991; spec §9.3) and RGB <-> HSV (Smith 1978) for the lip-hue metric.
#pragma once
#include <array>
#include <string>

#include "framework/core/tensor.h"

namespace hf::data {

using Rgb = std::array<double, 3>;
using Xyz = std::array<double, 3>;
using Lab = std::array<double, 3>;  // L*, a*, b*
using Hsv = std::array<double, 3>;  // h in [0, 1), s, v in [0, 1]

// Reference white D65 for CIELAB (the row sums of the sRGB->XYZ matrix, rounded as commonly tabulated).
inline constexpr Xyz kD65White = {0.95047, 1.0, 1.08883};

// The sRGB transfer curve (delegates to hf::io, the one implementation in the project).
double srgb_decode(double encoded);
double srgb_encode(double linear);

// IEC 61966-2-1 matrices (derived from the primaries' xy and D65 xy = (0.3127, 0.3290)).
Xyz linear_srgb_to_xyz(const Rgb& rgb);
Rgb xyz_to_linear_srgb(const Xyz& xyz);

// CIELAB relative to `white` (default D65 of sRGB), CIE 15:2004 with the linear segment below (6/29)^3.
Lab xyz_to_lab(const Xyz& xyz, const Xyz& white = kD65White);
Xyz lab_to_xyz(const Lab& lab, const Xyz& white = kD65White);
Lab linear_srgb_to_lab(const Rgb& rgb);
Lab srgb_to_lab(const Rgb& srgb_encoded);

// ITA = arctan((L* - 50) / b*) in degrees, plain arctan so the range is [-90, 90] (spec §9.3). For |b*| < 1e-9 the
// limit is taken: +90 above L* = 50, -90 below, 0 at exactly 50.
double ita_degrees(double L, double b);

enum class ItaCategory { very_light, light, intermediate, tan, brown, dark };
inline constexpr int kItaCategoryCount = 6;
// Spec §9.3 bands (Del Bino & Bernerd 2013): > 55 very light, 41-55 light, 28-41 intermediate, 10-28 tan,
// -30-10 brown, < -30 dark. A value on a boundary goes to the darker band (55 -> light, -30 -> dark).
ItaCategory ita_category_of(double ita);
const char* ita_category_name(ItaCategory category);  // "very light", "light", ..., "dark"
std::string ita_category(double ita);

// Mean CIELAB of an sRGB-encoded map C [3, H, W] (any float dtype) over mask [H, W] uint8 (nonzero = inside); an
// undefined mask means every texel. Per-texel Lab, then the mean.
Lab mean_lab_of_map(const Tensor& C_srgb, const Tensor& mask = Tensor());
// ITA of a map from its mean L* and b* over the mask (spec §9.3 "ITA of a texture").
double ita_of_map(const Tensor& C_srgb, const Tensor& mask = Tensor());

// HSV with every component in [0, 1]; hue 0 = red; grey has h = s = 0.
Hsv rgb_to_hsv(const Rgb& rgb);
Rgb hsv_to_rgb(const Hsv& hsv);
// Per-texel versions over float32 [3, H, W] maps.
Tensor rgb_to_hsv_map(const Tensor& rgb);
Tensor hsv_to_rgb_map(const Tensor& hsv);
// Circular hue distance min(|h1 - h2|, 1 - |h1 - h2|) in [0, 0.5] (spec §9.3).
double hue_distance(double h1, double h2);

}  // namespace hf::data
